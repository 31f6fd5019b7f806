#pragma once
/// \file floating.hpp
/// `floating`: the plain double-precision determinant, Shewchuk's stage A without its error bound.
/// Fast and wrong near degeneracies — it is the backend the study expects to break.
#include "molar/predicates/determinants.hpp"
#include "molar/predicates/sign.hpp"
#include "molar/predicates/stats.hpp"

namespace molar::predicates {

struct Floating {
  static constexpr std::string_view name = "floating";
  static constexpr std::string_view description =
      "plain double determinants: fast and wrong near degeneracies, the one expected to break";
  static constexpr bool is_exact = false;
  static constexpr StageNames stage_names{{"double"}, 1};

  /// This thread's counts (stats.hpp).
  static PredicateStats& stats() noexcept {
    static thread_local PredicateStats s;
    return s;
  }

  static Sign orient2d(const double* a, const double* b, const double* c) noexcept {
    const Sign s = sign_of(det::orient2d<double>(a, b, c));
    record(stats(), Predicate::orient2d, 0, s);
    return s;
  }
  static Sign incircle(const double* a, const double* b, const double* c, const double* d) noexcept {
    const Sign s = sign_of(det::incircle<double>(a, b, c, d));
    record(stats(), Predicate::incircle, 0, s);
    return s;
  }
  static Sign orient3d(const double* a, const double* b, const double* c, const double* d) noexcept {
    const Sign s = -sign_of(det::orient3d<double>(a, b, c, d));
    record(stats(), Predicate::orient3d, 0, s);
    return s;
  }
  static Sign insphere(const double* a, const double* b, const double* c, const double* d,
                       const double* e) noexcept {
    const Sign s = -sign_of(det::insphere<double>(a, b, c, d, e));
    record(stats(), Predicate::insphere, 0, s);
    return s;
  }
  /// See coplanar.hpp: lifted in-circle of coplanar points on axes (i, j).
  static Sign lifted_incircle(const double* a, const double* b, const double* c, const double* d, int i,
                              int j) noexcept {
    const Sign s = sign_of(det::lifted_incircle<double>(a, b, c, d, i, j));
    record(stats(), lifted_incircle_kind, 0, s);
    return s;
  }
};

}  // namespace molar::predicates
