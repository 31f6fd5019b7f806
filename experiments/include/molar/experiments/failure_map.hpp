#pragma once
/// \file failure_map.hpp
/// The "classroom example" of Kettner, Mehlhorn, Pion, Schirra and Yap (2008), "Classroom examples
/// of robustness problems in geometric computations", §3: the sign of orient2d(p, q, r) for
/// p = (0.5 + i·u, 0.5 + j·u) on a size × size grid of *adjacent* doubles (u = 2^-53, the spacing
/// of doubles in [0.5, 1)), q = (12, 12), r = (24, 24). The line qr is y = x, so the exact sign is
/// that of j − i — which the map computes exactly (with the `exact` backend) rather than assumes.
///
/// orient3d analogue (molar's construction): q = (12, 12, 12), r = (24, 24, 24) and s = (3, 5, 7)
/// span the plane x − 2y + z = 0, which contains (0.5, 0.5, 0.5); the grid is
/// p = (0.5 + i·u, 0.5 + j·u, 0.5) and the map is the sign of orient3d(p, q, r, s). The plane
/// crosses the grid along i = 2j, a line of exactly degenerate cells, and the pivot s forces
/// rounding in every difference p − s.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "molar/predicates/sign.hpp"

namespace molar::experiments {

struct FailureMap {
  predicates::Predicate predicate = predicates::Predicate::orient2d;
  std::string backend;
  int size = 0;
  /// Row-major, cell (i, j) at index j·size + i: the backend's sign and the exact sign (−1, 0, 1).
  std::vector<std::int8_t> sign, exact_sign;
  std::int64_t disagreements = 0;                     ///< cells where sign ≠ exact_sign
  std::int64_t positive = 0, negative = 0, zero = 0;  ///< the backend's sign counts
};

/// The grid point p of cell (i, j): 2 or 3 doubles written to `p`.
void failure_map_point(predicates::Predicate predicate, int i, int j, double* p);

/// Computes the map; `predicate` must be orient2d or orient3d and `backend` one of the backend
/// names (std::invalid_argument otherwise), size ≥ 1.
FailureMap compute_failure_map(predicates::Predicate predicate, std::string_view backend, int size);

/// Binary PGM (P5): negative → black (0), zero → grey (128), positive → white (255); row j = 0 at
/// the bottom, as in the paper's figures.
void write_failure_map_pgm(const FailureMap& map, const std::string& path);
/// The same image as an 8-bit greyscale PNG (zlib).
void write_failure_map_png(const FailureMap& map, const std::string& path);
/// CSV with header "i,j,sign,exact_sign".
void write_failure_map_csv(const FailureMap& map, const std::string& path);

/// The map as a record for papers/ (one JSON object, written as one line of a JSON Lines file):
/// `kind` "failure-map", `schema` 1, `predicate`, `backend`, `size`, `u` ("2^-53"), the sign
/// counts, `disagreements`, `signs` and `exact_signs` (one string per row j = 0, 1, …, one
/// character per cell i: '-', '0' or '+') and `provenance` (as in a run record). Documented in
/// papers/README.md ("Failure maps as records").
nlohmann::json failure_map_record(const FailureMap& map);

}  // namespace molar::experiments
