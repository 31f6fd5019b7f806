#pragma once
/// \file adaptive.hpp
/// `adaptive`: Shewchuk's adaptive-precision predicates (Shewchuk 1997, "Adaptive Precision
/// Floating-Point Arithmetic and Fast Robust Geometric Predicates", §4), written here from the
/// paper. Every predicate is evaluated in stages and returns as soon as a stage's error bound
/// certifies the sign:
///
/// - **A** (inline, this header): the double determinant of the translated coordinates (the
///   `floating` formula) with the a-priori bound `errboundA · permanent`, where the permanent is the
///   same expression with every product replaced by its absolute value (§4.2). This is the hot path.
/// - **B** (adaptive.cpp): the determinant of the *rounded* differences evaluated exactly as an
///   expansion; its estimate is within `errboundB · permanent` of the true value.
/// - **C**: if the differences were computed exactly (all tails zero) B is already exact;
///   otherwise B's estimate plus the first-order terms in the difference tails, bound
///   `errboundC · permanent + resulterrbound · |det|` (§4.3).
/// - **D**: the exact determinant of the original coordinates as an expansion (for insphere this
///   is Shewchuk's "insphereexact" formulation, a 5×5 determinant expanded along the lifted column).
/// - **W** (incircle and insphere only; not Shewchuk's): tried between A and B, unless B's
///   small-integer shortcut (exact double evaluation) applies. Stage A's formula evaluated in
///   double-word arithmetic on the exact differences, with a rigorous bound (adaptive.cpp). It
///   answers almost every nondegenerate input that A cannot — a few ulps from cocircular or
///   cospherical, or close points on a sphere whose differences are exact — at a fraction of B's
///   cost; what it cannot decide (in practice, exact zeros) goes on to B, C, D unchanged.
///   `AdaptiveT<false>` (alias `AdaptiveShewchuk`, for tests and stage tables) leaves W out and is
///   Shewchuk's four stages exactly; `Adaptive = AdaptiveT<true>` is the backend.
///
/// Statistics record which stage answered, each under its own name: 0..4 = A, B, C, D, W; 5 =
/// "B-double" and 6 = "B-int128", stage B's shortcuts for small integer differences (adaptive.cpp),
/// counted apart from the expansion stage B. The sign conventions are molar's (sign.hpp):
/// orient3d and insphere are the negatives of Shewchuk's.
///
/// Preconditions (§4): finite coordinates, no overflow or underflow in any intermediate.
#include <cmath>

#include "molar/predicates/sign.hpp"
#include "molar/predicates/stats.hpp"

namespace molar::predicates {

/// Shewchuk's error-bound constants, all derived from ε = 2^-53 (the relative rounding error of
/// a double, half an ulp of 1) as in §4.2 (stage A) and §4.3 (stages B and C).
namespace adaptive_bounds {
inline constexpr double epsilon = 0x1p-53;
inline constexpr double e = epsilon;
inline constexpr double resulterrbound = (3.0 + 8.0 * e) * e;
inline constexpr double ccwerrboundA = (3.0 + 16.0 * e) * e;
inline constexpr double ccwerrboundB = (2.0 + 12.0 * e) * e;
inline constexpr double ccwerrboundC = (9.0 + 64.0 * e) * e * e;
inline constexpr double o3derrboundA = (7.0 + 56.0 * e) * e;
inline constexpr double o3derrboundB = (3.0 + 28.0 * e) * e;
inline constexpr double o3derrboundC = (26.0 + 288.0 * e) * e * e;
inline constexpr double iccerrboundA = (10.0 + 96.0 * e) * e;
inline constexpr double iccerrboundB = (4.0 + 48.0 * e) * e;
inline constexpr double iccerrboundC = (44.0 + 576.0 * e) * e * e;
inline constexpr double isperrboundA = (16.0 + 224.0 * e) * e;
inline constexpr double isperrboundB = (5.0 + 72.0 * e) * e;
inline constexpr double isperrboundC = (71.0 + 1408.0 * e) * e * e;
/// Not Shewchuk's: the filter of `lifted_incircle` (coplanar in-circle with a 3-term lift), whose
/// every monomial passes through at most 12 roundings (3 differences counted per factor path, the
/// lift's square and two additions, the 2×2 product and difference, the outer product and two
/// additions), so |error| ≤ ((1+ε)^12 − 1)·permanent; 16ε also covers the rounding of the
/// permanent itself.
inline constexpr double liftederrboundA = 16.0 * e;
}  // namespace adaptive_bounds

/// Stages B–D, out of line (adaptive.cpp). They receive the permanent of stage A and return
/// Shewchuk's sign together with the stage that decided it. They are `pure` (the result depends
/// only on the arguments; they write no memory the caller can see) and leave the statistics to the
/// inline caller, so a loop of stage-A calls keeps its counters in registers across the rare call.
/// `double_word` chooses whether stage W is tried (AdaptiveT's parameter; incircle and insphere).
namespace adaptive_detail {
/// Stage indices in `stage_names` order.
enum Stage : int {
  stage_a = 0,
  stage_b = 1,
  stage_c = 2,
  stage_d = 3,
  stage_w = 4,
  stage_b_double = 5,
  stage_b_int128 = 6
};

/// A sign and the stage (1..6, see Stage) that decided it, packed as stage·4 + (sign + 1).
using Verdict = int;
constexpr Verdict verdict(Sign s, int stage) noexcept { return stage * 4 + (to_int(s) + 1); }
constexpr Sign verdict_sign(Verdict v) noexcept { return static_cast<Sign>((v & 3) - 1); }
constexpr int verdict_stage(Verdict v) noexcept { return v >> 2; }

[[gnu::pure]] Verdict orient2d_adapt(const double* a, const double* b, const double* c,
                                     double permanent) noexcept;
[[gnu::pure]] Verdict incircle_adapt(const double* a, const double* b, const double* c, const double* d,
                                     double permanent, bool double_word) noexcept;
[[gnu::pure]] Verdict orient3d_adapt(const double* a, const double* b, const double* c, const double* d,
                                     double permanent) noexcept;
[[gnu::pure]] Verdict insphere_adapt(const double* a, const double* b, const double* c, const double* d,
                                     const double* e, double permanent, bool double_word) noexcept;
/// Stage D alone: the exact Shewchuk-signed determinants of the original coordinates.
[[gnu::pure]] Sign orient2d_exact(const double* a, const double* b, const double* c) noexcept;
[[gnu::pure]] Sign incircle_exact(const double* a, const double* b, const double* c,
                                  const double* d) noexcept;
[[gnu::pure]] Sign orient3d_exact(const double* a, const double* b, const double* c,
                                  const double* d) noexcept;
[[gnu::pure]] Sign insphere_exact(const double* a, const double* b, const double* c, const double* d,
                                  const double* e) noexcept;
Sign lifted_incircle_exact(const double* a, const double* b, const double* c, const double* d, int i, int j);
}  // namespace adaptive_detail

/// The adaptive backend; `DoubleWord` chooses whether stage W is tried (see the file comment).
template <bool DoubleWord>
struct AdaptiveT {
  static constexpr std::string_view name = DoubleWord ? "adaptive" : "adaptive-shewchuk";
  static constexpr bool is_exact = true;
  static constexpr StageNames stage_names{{"A", "B", "C", "D", "W", "B-double", "B-int128"}, 7};

  /// This thread's counts (stats.hpp); one sink per instantiation.
  static PredicateStats& stats() noexcept {
    static thread_local PredicateStats s;
    return s;
  }

  /// Sign of det[a−c, b−c] (= molar's orient2d), Shewchuk's orient2d with stage A inline.
  static Sign orient2d(const double* a, const double* b, const double* c) noexcept {
    using namespace adaptive_bounds;
    const double acx = a[0] - c[0], bcx = b[0] - c[0];
    const double acy = a[1] - c[1], bcy = b[1] - c[1];
    const double left = acx * bcy, right = acy * bcx;
    const double det = left - right;
    const double permanent = std::abs(left) + std::abs(right);
    if (std::abs(det) >= ccwerrboundA * permanent) [[likely]] {
      const Sign s = sign_of(det);
      record(stats(), Predicate::orient2d, 0, s);
      return s;
    }
    const auto v = adaptive_detail::orient2d_adapt(a, b, c, permanent);
    const Sign s = adaptive_detail::verdict_sign(v);
    record(stats(), Predicate::orient2d, adaptive_detail::verdict_stage(v), s);
    return s;
  }

  /// molar's incircle (= Shewchuk's incircle).
  static Sign incircle(const double* a, const double* b, const double* c, const double* d) noexcept {
    using namespace adaptive_bounds;
    const double adx = a[0] - d[0], ady = a[1] - d[1];
    const double bdx = b[0] - d[0], bdy = b[1] - d[1];
    const double cdx = c[0] - d[0], cdy = c[1] - d[1];
    const double bdxcdy = bdx * cdy, cdxbdy = cdx * bdy;
    const double cdxady = cdx * ady, adxcdy = adx * cdy;
    const double adxbdy = adx * bdy, bdxady = bdx * ady;
    const double alift = adx * adx + ady * ady;
    const double blift = bdx * bdx + bdy * bdy;
    const double clift = cdx * cdx + cdy * cdy;
    const double det = alift * (bdxcdy - cdxbdy) + blift * (cdxady - adxcdy) + clift * (adxbdy - bdxady);
    const double permanent = (std::abs(bdxcdy) + std::abs(cdxbdy)) * alift +
                             (std::abs(cdxady) + std::abs(adxcdy)) * blift +
                             (std::abs(adxbdy) + std::abs(bdxady)) * clift;
    if (std::abs(det) >= iccerrboundA * permanent) [[likely]] {
      const Sign s = sign_of(det);
      record(stats(), Predicate::incircle, 0, s);
      return s;
    }
    const auto v = adaptive_detail::incircle_adapt(a, b, c, d, permanent, DoubleWord);
    const Sign s = adaptive_detail::verdict_sign(v);
    record(stats(), Predicate::incircle, adaptive_detail::verdict_stage(v), s);
    return s;
  }

  /// molar's orient3d = −(Shewchuk's orient3d, det[a−d, b−d, c−d]).
  static Sign orient3d(const double* a, const double* b, const double* c, const double* d) noexcept {
    using namespace adaptive_bounds;
    const double adx = a[0] - d[0], ady = a[1] - d[1], adz = a[2] - d[2];
    const double bdx = b[0] - d[0], bdy = b[1] - d[1], bdz = b[2] - d[2];
    const double cdx = c[0] - d[0], cdy = c[1] - d[1], cdz = c[2] - d[2];
    const double bdxcdy = bdx * cdy, cdxbdy = cdx * bdy;
    const double cdxady = cdx * ady, adxcdy = adx * cdy;
    const double adxbdy = adx * bdy, bdxady = bdx * ady;
    const double det = adz * (bdxcdy - cdxbdy) + bdz * (cdxady - adxcdy) + cdz * (adxbdy - bdxady);
    const double permanent = (std::abs(bdxcdy) + std::abs(cdxbdy)) * std::abs(adz) +
                             (std::abs(cdxady) + std::abs(adxcdy)) * std::abs(bdz) +
                             (std::abs(adxbdy) + std::abs(bdxady)) * std::abs(cdz);
    if (std::abs(det) >= o3derrboundA * permanent) [[likely]] {
      const Sign s = -sign_of(det);
      record(stats(), Predicate::orient3d, 0, s);
      return s;
    }
    const auto v = adaptive_detail::orient3d_adapt(a, b, c, d, permanent);
    const Sign s = -adaptive_detail::verdict_sign(v);
    record(stats(), Predicate::orient3d, adaptive_detail::verdict_stage(v), s);
    return s;
  }

  /// molar's insphere = −(Shewchuk's insphere).
  static Sign insphere(const double* a, const double* b, const double* c, const double* d,
                       const double* e) noexcept {
    using namespace adaptive_bounds;
    const double aex = a[0] - e[0], aey = a[1] - e[1], aez = a[2] - e[2];
    const double bex = b[0] - e[0], bey = b[1] - e[1], bez = b[2] - e[2];
    const double cex = c[0] - e[0], cey = c[1] - e[1], cez = c[2] - e[2];
    const double dex = d[0] - e[0], dey = d[1] - e[1], dez = d[2] - e[2];
    const double aexbey = aex * bey, bexaey = bex * aey;
    const double bexcey = bex * cey, cexbey = cex * bey;
    const double cexdey = cex * dey, dexcey = dex * cey;
    const double dexaey = dex * aey, aexdey = aex * dey;
    const double aexcey = aex * cey, cexaey = cex * aey;
    const double bexdey = bex * dey, dexbey = dex * bey;
    const double ab = aexbey - bexaey, bc = bexcey - cexbey, cd = cexdey - dexcey;
    const double da = dexaey - aexdey, ac = aexcey - cexaey, bd = bexdey - dexbey;
    const double abc = aez * bc - bez * ac + cez * ab;
    const double bcd = bez * cd - cez * bd + dez * bc;
    const double cda = cez * da + dez * ac + aez * cd;
    const double dab = dez * ab + aez * bd + bez * da;
    const double alift = aex * aex + aey * aey + aez * aez;
    const double blift = bex * bex + bey * bey + bez * bez;
    const double clift = cex * cex + cey * cey + cez * cez;
    const double dlift = dex * dex + dey * dey + dez * dez;
    const double det = (dlift * abc - clift * dab) + (blift * cda - alift * bcd);
    const double aez_ = std::abs(aez), bez_ = std::abs(bez), cez_ = std::abs(cez), dez_ = std::abs(dez);
    const double ab_ = std::abs(aexbey) + std::abs(bexaey), bc_ = std::abs(bexcey) + std::abs(cexbey);
    const double cd_ = std::abs(cexdey) + std::abs(dexcey), da_ = std::abs(dexaey) + std::abs(aexdey);
    const double ac_ = std::abs(aexcey) + std::abs(cexaey), bd_ = std::abs(bexdey) + std::abs(dexbey);
    const double permanent =
        (aez_ * bc_ + bez_ * ac_ + cez_ * ab_) * dlift + (dez_ * ab_ + aez_ * bd_ + bez_ * da_) * clift +
        (cez_ * da_ + dez_ * ac_ + aez_ * cd_) * blift + (bez_ * cd_ + cez_ * bd_ + dez_ * bc_) * alift;
    if (std::abs(det) >= isperrboundA * permanent) [[likely]] {
      const Sign s = -sign_of(det);
      record(stats(), Predicate::insphere, 0, s);
      return s;
    }
    const auto v = adaptive_detail::insphere_adapt(a, b, c, d, e, permanent, DoubleWord);
    const Sign s = -adaptive_detail::verdict_sign(v);
    record(stats(), Predicate::insphere, adaptive_detail::verdict_stage(v), s);
    return s;
  }

  /// See coplanar.hpp and det::lifted_incircle. A floating filter with the sound bound
  /// `liftederrboundA` (adaptive_bounds), else the GMP evaluation (a rare path: only for points in
  /// the plane of a hull face). Counted as lifted_incircle_kind, stage A or D.
  static Sign lifted_incircle(const double* a, const double* b, const double* c, const double* d, int i,
                              int j) {
    const int k = 3 - i - j;
    const double adx = a[i] - d[i], ady = a[j] - d[j], adz = a[k] - d[k];
    const double bdx = b[i] - d[i], bdy = b[j] - d[j], bdz = b[k] - d[k];
    const double cdx = c[i] - d[i], cdy = c[j] - d[j], cdz = c[k] - d[k];
    const double bdxcdy = bdx * cdy, cdxbdy = cdx * bdy;
    const double cdxady = cdx * ady, adxcdy = adx * cdy;
    const double adxbdy = adx * bdy, bdxady = bdx * ady;
    const double alift = adx * adx + ady * ady + adz * adz;
    const double blift = bdx * bdx + bdy * bdy + bdz * bdz;
    const double clift = cdx * cdx + cdy * cdy + cdz * cdz;
    const double det = alift * (bdxcdy - cdxbdy) + blift * (cdxady - adxcdy) + clift * (adxbdy - bdxady);
    const double permanent = (std::abs(bdxcdy) + std::abs(cdxbdy)) * alift +
                             (std::abs(cdxady) + std::abs(adxcdy)) * blift +
                             (std::abs(adxbdy) + std::abs(bdxady)) * clift;
    if (std::abs(det) >= adaptive_bounds::liftederrboundA * permanent) {
      const Sign s = sign_of(det);
      record(stats(), lifted_incircle_kind, adaptive_detail::stage_a, s);
      return s;
    }
    const Sign s = adaptive_detail::lifted_incircle_exact(a, b, c, d, i, j);
    record(stats(), lifted_incircle_kind, adaptive_detail::stage_d, s);
    return s;
  }
};

/// The backend.
using Adaptive = AdaptiveT<true>;
/// Shewchuk's stages A–D alone, without stage W: for tests that must reach B and C on inputs W
/// would decide, and for stage tables that compare the two.
using AdaptiveShewchuk = AdaptiveT<false>;

}  // namespace molar::predicates
