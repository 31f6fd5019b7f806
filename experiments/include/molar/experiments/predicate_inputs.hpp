#pragma once
/// \file predicate_inputs.hpp
/// Input families for the four predicates, shared by `molar predicates bench` and the property
/// tests:
///
/// - `uniform`: every coordinate uniform in [−1, 1];
/// - `near_degenerate`: points computed to lie on a line / circle / plane / sphere (so within
///   rounding of it), then every coordinate moved by a random number of ulps in [−4, 4] with
///   std::nextafter. The exact sign is then decided by a few ulps: the case filters exist for;
/// - `degenerate`: exactly collinear / cocircular / coplanar / cospherical *integer* points (lattice
///   points on x² + y² = N and x² + y² + z² = N, lattice points of an integer plane), so the exact
///   sign is zero, optionally translated by an integer offset (still exact).
///
/// A call's arguments are `arity(p)` consecutive points of `dimension(p)` doubles.
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

#include "molar/predicates/sign.hpp"
#include "molar/triangulation/random.hpp"

namespace molar::experiments {

enum class InputFamily : std::uint8_t { uniform = 0, near_degenerate = 1, degenerate = 2 };
inline constexpr InputFamily input_families[] = {InputFamily::uniform, InputFamily::near_degenerate,
                                                 InputFamily::degenerate};
std::string_view to_string(InputFamily f) noexcept;

/// Number of points a predicate takes (3, 4, 4, 5) and their dimension (2, 2, 3, 3).
constexpr int arity(predicates::Predicate p) noexcept {
  constexpr int a[] = {3, 4, 4, 5};
  return a[static_cast<int>(p) & 3];
}
constexpr int dimension(predicates::Predicate p) noexcept { return static_cast<int>(p) < 2 ? 2 : 3; }
constexpr int doubles_per_call(predicates::Predicate p) noexcept { return arity(p) * dimension(p); }

/// Writes one call's arguments (doubles_per_call(p) doubles) of family `f` to `out`.
void make_call(predicates::Predicate p, InputFamily f, triangulation::SplitMix64& rng, double* out);

/// `count` calls' arguments back to back (count · doubles_per_call(p) doubles), seeded.
std::vector<double> make_calls(predicates::Predicate p, InputFamily f, std::size_t count, std::uint64_t seed);

/// Moves x by `ulps` representable doubles (negative: downwards), with std::nextafter.
double nudge(double x, int ulps) noexcept;

/// Integer lattice points on the circle x² + y² = n, each point 2 consecutive doubles. Used for
/// exactly cocircular inputs; the sphere x² + y² + z² = n is families.hpp's lattice_sphere.
std::vector<double> lattice_circle(std::int64_t n);

}  // namespace molar::experiments
