#pragma once
/// \file exact.hpp
/// `exact`: the determinants of determinants.hpp evaluated in GMP rationals through
/// Boost.Multiprecision. Every double converts to a rational exactly, so the sign is exact. Slow and
/// obviously correct: the reference every other backend is judged against.
#include "molar/predicates/sign.hpp"
#include "molar/predicates/stats.hpp"

namespace molar::predicates {

/// The GMP evaluations behind `Exact`, in molar's signs, without statistics: for other backends'
/// exact fallbacks (adaptive's coplanar in-circle and its out-of-range path), which count their
/// calls in their own sinks.
namespace exact_detail {
Sign orient2d(const double* a, const double* b, const double* c);
Sign incircle(const double* a, const double* b, const double* c, const double* d);
Sign orient3d(const double* a, const double* b, const double* c, const double* d);
Sign insphere(const double* a, const double* b, const double* c, const double* d, const double* e);
Sign lifted_incircle(const double* a, const double* b, const double* c, const double* d, int i, int j);
}  // namespace exact_detail

struct Exact {
  static constexpr std::string_view name = "exact";
  static constexpr std::string_view description =
      "exact GMP rational evaluation of every determinant: slow, the oracle";
  static constexpr bool is_exact = true;
  static constexpr StageNames stage_names{{"gmp"}, 1};

  /// This thread's counts (stats.hpp).
  static PredicateStats& stats() noexcept {
    static thread_local PredicateStats s;
    return s;
  }

  // Out of line (exact.cpp) so that GMP headers stay out of the hot-path translation units.
  static Sign orient2d(const double* a, const double* b, const double* c);
  static Sign incircle(const double* a, const double* b, const double* c, const double* d);
  static Sign orient3d(const double* a, const double* b, const double* c, const double* d);
  static Sign insphere(const double* a, const double* b, const double* c, const double* d, const double* e);
  static Sign lifted_incircle(const double* a, const double* b, const double* c, const double* d, int i,
                              int j);
};

}  // namespace molar::predicates
