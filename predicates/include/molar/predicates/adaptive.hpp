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
///   cost; what it cannot decide (in practice, exact zeros) goes on to B, C, D unchanged. Its
///   products use FMA instructions where the CPU has them (chosen at run time; the same bits).
///   `AdaptiveT<false>` (alias `AdaptiveShewchuk`, for tests and stage tables) leaves W out and is
///   Shewchuk's four stages exactly; `Adaptive = AdaptiveT<true>` is the backend.
///
/// Statistics record which stage answered, each under its own name: 0..4 = A, B, C, D, W; 5 =
/// "B-double" and 6 = "B-int128", stage B's shortcuts for small integer differences (adaptive.cpp),
/// counted apart from the expansion stage B; 7 = "scaled" and 8 = "gmp", the exact paths for
/// calls outside the safe range (see "Every magnitude" below); 9 = "static", stage A with a bound
/// computed once per run from the extents of the points (the overloads taking a `StaticFilter`,
/// see "the static filter" below), which skips the permanent and changes no answer. The sign
/// conventions are molar's (sign.hpp): orient3d and insphere are the negatives of Shewchuk's.
///
/// Every magnitude. Shewchuk's stages are exact only if no intermediate overflows or underflows
/// (§4); `adaptive` is exact for *every* finite input, subnormals, 1.7e308 and mixed magnitudes in
/// one call included, in two steps:
/// - stage A's certificate holds for every finite input: its bound adds an absolute term for the
///   error of products that underflow, `underflow · (1 + sum of the factors they are multiplied
///   by)` (derived per predicate below), and it is tested as `|det| − bound ≥ 0`, which is false
///   when an intermediate overflowed (∞ − ∞ is NaN: an overflow anywhere makes the permanent ∞,
///   because every intermediate of det is bounded by the matching one of the permanent);
/// - the later stages first check the call's coordinates against the range in which stages B, C,
///   D and W are exact (adaptive.cpp, `safe range`); outside it, the coordinates are scaled by a
///   power of two chosen for the call, which is exact and keeps the sign of these homogeneous
///   polynomials (stage "scaled"), or, when the call's magnitudes are too far apart for any one
///   scaling, evaluated in GMP rationals (stage "gmp").
/// The filter's extra terms cost 3–12% of stage A on uniform inputs (measured with `molar
/// predicates bench`; adaptive stays within 1.3× of floating).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include "molar/predicates/backend.hpp"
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
/// Not Shewchuk's: the absolute error of one product that underflows is at most η = 2^-1075 (half
/// the spacing of subnormals; sums and differences that underflow are exact, Hauser 1996). Stage
/// A multiplies such a product by at most the other factors of its monomial, so its total error is
/// below Σ over products of η·(the magnitude of the factors it is multiplied by later), and each
/// filter bounds that sum by `underflow · (F + 1)` with F a sum it already has at hand: orient2d
/// F = 0 (2η); orient3d F = Σ|z| (≤ 2η·Σ|z| + 3η); incircle and lifted_incircle F = Σ lifts
/// (≤ 5η·Σlifts + 3η, using |minor| ≤ Σ lifts); insphere F = Σlifts·(Σ|z| + 1) (≤ η·(Σlifts·(14Σ|z|
/// + 3) + 4), using |3×3 minor| ≤ Σ|z|·Σlifts). 32η = 2^-1070 would cover each with room for the
/// roundings of F; the constant is 2^-1020 instead, 2^50 times more, so that the bound is a normal
/// number: arithmetic on subnormals takes a microcode assist (measured: uniform orient3d 12.6 →
/// 46–84 ns with 2^-1070). The looser term only sends calls whose determinant is below ~2^-1020·F
/// to the later stages, which are exact there too.
inline constexpr double underflow = 0x1p-1020;
}  // namespace adaptive_bounds

/// Stages B–D, out of line (adaptive.cpp). They receive the permanent of stage A and return
/// Shewchuk's sign together with the stage that decided it. They are `pure` (the result depends
/// only on the arguments; they write no memory the caller can see) and leave the statistics to the
/// inline caller. `double_word` chooses whether stage W is tried (AdaptiveT's parameter; incircle
/// and insphere).
namespace adaptive_detail {
/// Stage indices in `stage_names` order.
enum Stage : int {
  stage_a = 0,
  stage_b = 1,
  stage_c = 2,
  stage_d = 3,
  stage_w = 4,
  stage_b_double = 5,
  stage_b_int128 = 6,
  stage_scaled = 7,
  stage_gmp = 8,
  stage_static = 9
};

/// A sign and the stage (1..8, see Stage) that decided it, packed as stage·4 + (sign + 1).
using Verdict = int;
constexpr Verdict verdict(Sign s, int stage) noexcept { return stage * 4 + (to_int(s) + 1); }
constexpr Sign verdict_sign(Verdict v) noexcept { return static_cast<Sign>((v & 3) - 1); }
constexpr int verdict_stage(Verdict v) noexcept { return v >> 2; }

/// True when each difference is 0 or at least 2^-340 in magnitude, so that no product of up to three
/// of them underflows (2^-1020 is normal). Then a zero permanent means every monomial of the
/// determinant is exactly zero — a rounded difference is zero exactly when the true one is — and
/// so is the determinant: the exact zeros of axis-aligned coplanar or collinear points (a quarter of
/// a grid's orient3d calls) are answered in stage A rather than sent on by the underflow term.
template <class... D>
[[gnu::always_inline]] inline bool no_product_underflows(D... d) noexcept {
  return ((d == 0.0 || std::abs(d) >= 0x1p-340) && ...);
}

// ---- stage A: Shewchuk's determinant and permanent, filter valid at every magnitude -------------
// Each returns whether the sign of `det` (Shewchuk's sign) is certain, and the permanent for the
// later stages. They are inline for the hot path and shared with the scaled path (adaptive.cpp).

[[gnu::always_inline]] inline bool orient2d_a(const double* a, const double* b, const double* c, double& det,
                                              double& permanent) noexcept {
  using namespace adaptive_bounds;
  const double acx = a[0] - c[0], bcx = b[0] - c[0];
  const double acy = a[1] - c[1], bcy = b[1] - c[1];
  const double left = acx * bcy, right = acy * bcx;
  det = left - right;
  permanent = std::abs(left) + std::abs(right);
  return std::abs(det) - (ccwerrboundA * permanent + underflow) >= 0.0 ||
         (permanent == 0.0 && no_product_underflows(acx, bcx, acy, bcy));
}

[[gnu::always_inline]] inline bool incircle_a(const double* a, const double* b, const double* c,
                                              const double* d, double& det, double& permanent) noexcept {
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
  det = alift * (bdxcdy - cdxbdy) + blift * (cdxady - adxcdy) + clift * (adxbdy - bdxady);
  permanent = (std::abs(bdxcdy) + std::abs(cdxbdy)) * alift + (std::abs(cdxady) + std::abs(adxcdy)) * blift +
              (std::abs(adxbdy) + std::abs(bdxady)) * clift;
  const double lifts = alift + blift + clift;
  return std::abs(det) - (iccerrboundA * permanent + underflow * (lifts + 1.0)) >= 0.0;
}

/// Stage A of orient3d: `det`, and when `WithPermanent` its permanent, the bound |det| is tested
/// against and the certificate (without it neither is evaluated nor written: the static filter's
/// form, which needs only det).
template <bool WithPermanent = true>
[[gnu::always_inline]] inline bool orient3d_terms(const double* a, const double* b, const double* c,
                                                  const double* d, double& det, double& permanent,
                                                  double& bound) noexcept {
  using namespace adaptive_bounds;
  const double adx = a[0] - d[0], ady = a[1] - d[1], adz = a[2] - d[2];
  const double bdx = b[0] - d[0], bdy = b[1] - d[1], bdz = b[2] - d[2];
  const double cdx = c[0] - d[0], cdy = c[1] - d[1], cdz = c[2] - d[2];
  const double bdxcdy = bdx * cdy, cdxbdy = cdx * bdy;
  const double cdxady = cdx * ady, adxcdy = adx * cdy;
  const double adxbdy = adx * bdy, bdxady = bdx * ady;
  det = adz * (bdxcdy - cdxbdy) + bdz * (cdxady - adxcdy) + cdz * (adxbdy - bdxady);
  if constexpr (!WithPermanent) return false;
  const double adz_ = std::abs(adz), bdz_ = std::abs(bdz), cdz_ = std::abs(cdz);
  permanent = (std::abs(bdxcdy) + std::abs(cdxbdy)) * adz_ + (std::abs(cdxady) + std::abs(adxcdy)) * bdz_ +
              (std::abs(adxbdy) + std::abs(bdxady)) * cdz_;
  bound = o3derrboundA * permanent + underflow * ((adz_ + bdz_ + cdz_) + 1.0);
  return std::abs(det) - bound >= 0.0 ||
         (permanent == 0.0 && no_product_underflows(adx, ady, adz, bdx, bdy, bdz, cdx, cdy, cdz));
}

[[gnu::always_inline]] inline bool orient3d_a(const double* a, const double* b, const double* c,
                                              const double* d, double& det, double& permanent) noexcept {
  double bound;
  return orient3d_terms<true>(a, b, c, d, det, permanent, bound);
}

/// Stage A of insphere, in the two forms of `orient3d_terms`.
template <bool WithPermanent = true>
[[gnu::always_inline]] inline bool insphere_terms(const double* a, const double* b, const double* c,
                                                  const double* d, const double* e, double& det,
                                                  double& permanent, double& bound) noexcept {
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
  det = (dlift * abc - clift * dab) + (blift * cda - alift * bcd);
  if constexpr (!WithPermanent) return false;
  const double aez_ = std::abs(aez), bez_ = std::abs(bez), cez_ = std::abs(cez), dez_ = std::abs(dez);
  const double ab_ = std::abs(aexbey) + std::abs(bexaey), bc_ = std::abs(bexcey) + std::abs(cexbey);
  const double cd_ = std::abs(cexdey) + std::abs(dexcey), da_ = std::abs(dexaey) + std::abs(aexdey);
  const double ac_ = std::abs(aexcey) + std::abs(cexaey), bd_ = std::abs(bexdey) + std::abs(dexbey);
  permanent = (aez_ * bc_ + bez_ * ac_ + cez_ * ab_) * dlift +
              (dez_ * ab_ + aez_ * bd_ + bez_ * da_) * clift +
              (cez_ * da_ + dez_ * ac_ + aez_ * cd_) * blift + (bez_ * cd_ + cez_ * bd_ + dez_ * bc_) * alift;
  const double lifts = (alift + blift) + (clift + dlift), zs = (aez_ + bez_) + (cez_ + dez_);
  bound = isperrboundA * permanent + underflow * (lifts * (zs + 1.0) + 1.0);
  return std::abs(det) - bound >= 0.0;
}

[[gnu::always_inline]] inline bool insphere_a(const double* a, const double* b, const double* c,
                                              const double* d, const double* e, double& det,
                                              double& permanent) noexcept {
  double bound;
  return insphere_terms<true>(a, b, c, d, e, det, permanent, bound);
}

/// Stage B's small-integer shortcut (adaptive.cpp, small_integers) and the static filter's exact
/// case: when every difference of a call is an integer below 2^k in magnitude, k = 16 for
/// orient3d and 9 for insphere, every intermediate of stage A's tree is an integer below 2^53.
inline constexpr int exact_bits_orient3d = 16;
inline constexpr int exact_bits_insphere = 9;

// ---- the static filter: stage A's bound at the run's largest differences -------------------------
// Stage A certifies a sign when fl(|det| − bound) ≥ 0, that is when |det| ≥ bound, and `bound` is a
// floating-point expression of + and × in the absolute values of the call's rounded differences
// (|fl(a·b)| = fl(|a|·|b|)). Rounding to nearest is monotone, so on non-negative operands every +
// and × is monotone in each operand, and the same expression evaluated at per-axis bounds X ≥ |aex|,
// Y ≥ |aey|, Z ≥ |aez| (for every difference of the call) is at least the call's bound. The
// functions below are those expressions, term for term in stage A's order of evaluation, at the
// bounds. For points in a box of extents X = fl(xmax − xmin), ...: |a_x − e_x| ≤ xmax − xmin, so
// |fl(a_x − e_x)| ≤ X, again by monotonicity. A call with fl(|det| − static bound) ≥ 0 therefore
// passes stage A with the same det, and gets stage A's sign: the filter changes no answer, only
// which calls skip the permanent. An overflow makes the call's bound infinite (file comment), hence
// the static one, which no |det| passes; infinite or NaN extents give an infinite or NaN bound,
// which no call passes either.
[[gnu::always_inline]] inline double orient3d_static_bound(double x, double y, double z) noexcept {
  using namespace adaptive_bounds;
  const double xy = x * y + x * y;                      // |bdxcdy| + |cdxbdy|, and the other two
  const double permanent = (xy * z + xy * z) + xy * z;  // ... · adz_ + ... · bdz_ + ... · cdz_
  return o3derrboundA * permanent + underflow * ((z + z + z) + 1.0);
}

[[gnu::always_inline]] inline double insphere_static_bound(double x, double y, double z) noexcept {
  using namespace adaptive_bounds;
  const double xy = x * y + x * y;                // ab_, bc_, cd_, da_, ac_, bd_
  const double minor = z * xy + z * xy + z * xy;  // aez_ * bc_ + bez_ * ac_ + cez_ * ab_, ...
  const double lift = x * x + y * y + z * z;      // alift, ...
  const double permanent = minor * lift + minor * lift + minor * lift + minor * lift;
  const double lifts = (lift + lift) + (lift + lift), zs = (z + z) + (z + z);
  return isperrboundA * permanent + underflow * (lifts * (zs + 1.0) + 1.0);
}

// ---- the static filter at a call's own differences ----------------------------------------------
// Where the run's extents are far larger than a cavity (stacked contours, rings), the static bound
// fails on most insphere calls that stage A certifies. The same expression at the call's own
// largest differences (CGAL's semi-static filter, with stage A's bound) is a cheaper test than the
// permanent: X = max(|fl(a_x − e_x)|, |fl(b_x − e_x)|, |fl(c_x − e_x)|, |fl(d_x − e_x)|), and Y, Z
// alike, bound the call's rounded differences as the run's extents do, so by the argument above
// fl(|det| − insphere_static_bound(X, Y, Z)) ≥ 0 implies that stage A certifies the same det. And
// when every coordinate of the run is an integer and X, Y, Z < 2^9 (exact_bits_insphere), every
// difference is an exact integer below 2^9 (fl(p − e) < 2^9 implies that the integer p − e is below
// 2^53, hence representable), so the det is exact, as in the static filter's integer case. A NaN
// difference may drop out of the maxima; its det is NaN, which passes neither test.
// (The same for orient3d, tried on the walk's calls that fail the static bound, made 1M stacked
// contours 5% slower, one thread, interleaved: it is not used.)

/// Per-axis largest |fl(p − e)| over p = a, b, c, d.
[[gnu::always_inline]] inline std::array<double, 3> insphere_largest_differences(
    const double* a, const double* b, const double* c, const double* d, const double* e) noexcept {
  std::array<double, 3> m;
  for (int k = 0; k < 3; ++k)
    m[k] = std::max(std::max(std::abs(a[k] - e[k]), std::abs(b[k] - e[k])),
                    std::max(std::abs(c[k] - e[k]), std::abs(d[k] - e[k])));
  return m;
}
/// Whether stage A certifies det, decided from the call's largest differences m (a sufficient test).
[[gnu::always_inline]] inline bool insphere_locally_certified(double det,
                                                              const std::array<double, 3>& m) noexcept {
  return std::abs(det) - insphere_static_bound(m[0], m[1], m[2]) >= 0.0;
}
/// Whether stage A's det is exact for integer coordinates whose differences are below m per axis
/// (a call's largest differences, or the run's extents: the static filter's integer case).
[[gnu::always_inline]] inline bool insphere_exact_for_integers(const std::array<double, 3>& m) noexcept {
  constexpr double limit = double(std::int64_t{1} << exact_bits_insphere);
  return m[0] < limit && m[1] < limit && m[2] < limit;
}

// ---- the static filter's insphere determinant, two lanes at a time ----------------------------
// The filtered insphere needs stage A's det and nothing else, bit for bit (the argument above is
// about that very value). `insphere_det_pairs` evaluates the same expression tree as
// insphere_terms, each operation on the same two operands in the same order, but two independent
// operations per instruction in the two lanes of a 128-bit vector (GCC/Clang vector extensions:
// SSE2 on x86-64, NEON on AArch64; IEEE-754 lane by lane, and -ffp-contract=off forbids fusing):
//   [aex aey] ... from one load per point;  [ab cd], [bc da], [ac bd] = the six 2×2 minors;
//   [abc cda], [bcd dab];  [alift clift], [blift dlift];
//   [dlift·abc − clift·dab, blift·cda − alift·bcd], whose lanes are added last.
// x − y is computed as x + (−y) where the lanes' signs differ; both are the same IEEE operation.
// In the scalar form GCC spills a dozen of the 16 registers' values to the stack; the pairs fit.
#if defined(__GNUC__) && (defined(__clang__) || __GNUC__ >= 12)
#define MOLAR_INSPHERE_PAIRS 1
typedef double insphere_pair __attribute__((vector_size(16)));
[[gnu::always_inline]] inline insphere_pair load_pair(const double* p) noexcept {
  insphere_pair v;
  __builtin_memcpy(&v, p, sizeof v);
  return v;
}
[[gnu::always_inline]] inline double insphere_det_pairs(const double* a, const double* b, const double* c,
                                                        const double* d, const double* e) noexcept {
  using v2 = insphere_pair;
  const v2 exy = load_pair(e), ez = {e[2], e[2]};
  const v2 axy = load_pair(a) - exy, bxy = load_pair(b) - exy;
  const v2 cxy = load_pair(c) - exy, dxy = load_pair(d) - exy;
  const v2 z_ab = v2{a[2], b[2]} - ez, z_cd = v2{c[2], d[2]} - ez;  // [aez bez], [cez dez]
  const v2 x_ac = __builtin_shufflevector(axy, cxy, 0, 2), y_ac = __builtin_shufflevector(axy, cxy, 1, 3);
  const v2 x_bd = __builtin_shufflevector(bxy, dxy, 0, 2), y_bd = __builtin_shufflevector(bxy, dxy, 1, 3);
  const v2 x_ab = __builtin_shufflevector(axy, bxy, 0, 2), y_ab = __builtin_shufflevector(axy, bxy, 1, 3);
  const v2 x_cd = __builtin_shufflevector(cxy, dxy, 0, 2), y_cd = __builtin_shufflevector(cxy, dxy, 1, 3);
  // ab = aex·bey − bex·aey, cd = cex·dey − dex·cey
  const v2 ab_cd = x_ac * y_bd - x_bd * y_ac;
  // bc = bex·cey − cex·bey, da = dex·aey − aex·dey
  const v2 bc_da =
      x_bd * __builtin_shufflevector(y_ac, y_ac, 1, 0) - __builtin_shufflevector(x_ac, x_ac, 1, 0) * y_bd;
  // ac = aex·cey − cex·aey, bd = bex·dey − dex·bey
  const v2 ac_bd = x_ab * y_cd - x_cd * y_ab;
  const v2 z_ac = __builtin_shufflevector(z_ab, z_cd, 0, 2), z_bd = __builtin_shufflevector(z_ab, z_cd, 1, 3);
  const v2 z_ca = __builtin_shufflevector(z_ac, z_ac, 1, 0), z_db = __builtin_shufflevector(z_bd, z_bd, 1, 0);
  const v2 minus_plus = {-1.0, 1.0};
  // abc = (aez·bc − bez·ac) + cez·ab,  cda = (cez·da + dez·ac) + aez·cd
  const v2 abc_cda =
      (z_ac * bc_da + (z_bd * minus_plus) * __builtin_shufflevector(ac_bd, ac_bd, 0, 0)) + z_ca * ab_cd;
  // bcd = (bez·cd − cez·bd) + dez·bc,  dab = (dez·ab + aez·bd) + bez·da
  const v2 bcd_dab = (z_bd * __builtin_shufflevector(ab_cd, ab_cd, 1, 0) +
                      (z_ca * minus_plus) * __builtin_shufflevector(ac_bd, ac_bd, 1, 1)) +
                     z_db * bc_da;
  // alift = (aex·aex + aey·aey) + aez·aez, ...
  const v2 lift_ac = (x_ac * x_ac + y_ac * y_ac) + z_ac * z_ac;
  const v2 lift_bd = (x_bd * x_bd + y_bd * y_bd) + z_bd * z_bd;
  // det = (dlift·abc − clift·dab) + (blift·cda − alift·bcd)
  const v2 halves =
      __builtin_shufflevector(lift_bd, lift_bd, 1, 0) * abc_cda -
      __builtin_shufflevector(lift_ac, lift_ac, 1, 0) * __builtin_shufflevector(bcd_dab, bcd_dab, 1, 0);
  return halves[0] + halves[1];
}

/// Stage A's permanent and bound for insphere (insphere_terms'), bit for bit, in the lanes of
/// insphere_det_pairs: [ab_ cd_], [bc_ da_], [ac_ bd_] = the six minors' absolute products;
/// [T1 T3], [T4 T2] = the four terms that multiply dlift, blift, alift, clift; their products with
/// the lifts, then added in insphere_terms' order (T1·dlift + T2·clift) + T3·blift + T4·alift. The
/// fallback of the filtered insphere, which has the determinant already (insphere_unfiltered).
/// Its first lines repeat insphere_det_pairs' loads and shuffles on purpose: with both taking them
/// from one shared function, GCC allocated the determinant's registers differently and the 1M
/// uniform build (whose 43M filtered calls run that determinant) was 0.7-1% slower, in 12 of 14
/// interleaved pairs.
[[gnu::always_inline]] inline double insphere_permanent_pairs(const double* a, const double* b,
                                                              const double* c, const double* d,
                                                              const double* e, double& bound) noexcept {
  using namespace adaptive_bounds;
  using v2 = insphere_pair;
  const auto abs2 = [](v2 x) { return v2{std::abs(x[0]), std::abs(x[1])}; };
  const v2 exy = load_pair(e), ez = {e[2], e[2]};
  const v2 axy = load_pair(a) - exy, bxy = load_pair(b) - exy;
  const v2 cxy = load_pair(c) - exy, dxy = load_pair(d) - exy;
  const v2 z_ab = v2{a[2], b[2]} - ez, z_cd = v2{c[2], d[2]} - ez;
  const v2 x_ac = __builtin_shufflevector(axy, cxy, 0, 2), y_ac = __builtin_shufflevector(axy, cxy, 1, 3);
  const v2 x_bd = __builtin_shufflevector(bxy, dxy, 0, 2), y_bd = __builtin_shufflevector(bxy, dxy, 1, 3);
  const v2 x_ab = __builtin_shufflevector(axy, bxy, 0, 2), y_ab = __builtin_shufflevector(axy, bxy, 1, 3);
  const v2 x_cd = __builtin_shufflevector(cxy, dxy, 0, 2), y_cd = __builtin_shufflevector(cxy, dxy, 1, 3);
  // [ab_ cd_] = [|aex·bey| + |bex·aey|, |cex·dey| + |dex·cey|], and so on
  const v2 ab_cd = abs2(x_ac * y_bd) + abs2(x_bd * y_ac);
  const v2 bc_da = abs2(x_bd * __builtin_shufflevector(y_ac, y_ac, 1, 0)) +
                   abs2(__builtin_shufflevector(x_ac, x_ac, 1, 0) * y_bd);
  const v2 ac_bd = abs2(x_ab * y_cd) + abs2(x_cd * y_ab);
  const v2 z_ac = __builtin_shufflevector(z_ab, z_cd, 0, 2), z_bd = __builtin_shufflevector(z_ab, z_cd, 1, 3);
  const v2 za_ac = abs2(z_ac), za_bd = abs2(z_bd);  // [aez_ cez_], [bez_ dez_]
  const v2 za_ca = __builtin_shufflevector(za_ac, za_ac, 1, 0),
           za_db = __builtin_shufflevector(za_bd, za_bd, 1, 0);
  // [T1 T3] = [(aez_·bc_ + bez_·ac_) + cez_·ab_, (cez_·da_ + dez_·ac_) + aez_·cd_]
  const v2 t13 = (za_ac * bc_da + za_bd * __builtin_shufflevector(ac_bd, ac_bd, 0, 0)) + za_ca * ab_cd;
  // [T4 T2] = [(bez_·cd_ + cez_·bd_) + dez_·bc_, (dez_·ab_ + aez_·bd_) + bez_·da_]
  const v2 t42 = (za_bd * __builtin_shufflevector(ab_cd, ab_cd, 1, 0) +
                  za_ca * __builtin_shufflevector(ac_bd, ac_bd, 1, 1)) +
                 za_db * bc_da;
  const v2 lift_ac = (x_ac * x_ac + y_ac * y_ac) + z_ac * z_ac;                 // [alift clift]
  const v2 lift_bd = (x_bd * x_bd + y_bd * y_bd) + z_bd * z_bd;                 // [blift dlift]
  const v2 t13_lifted = t13 * __builtin_shufflevector(lift_bd, lift_bd, 1, 0);  // [T1·dlift T3·blift]
  const v2 t42_lifted = t42 * lift_ac;                                          // [T4·alift T2·clift]
  const double permanent = ((t13_lifted[0] + t42_lifted[1]) + t13_lifted[1]) + t42_lifted[0];
  const double lifts = (lift_ac[0] + lift_bd[0]) + (lift_ac[1] + lift_bd[1]);
  const double zs = (za_ac[0] + za_bd[0]) + (za_ac[1] + za_bd[1]);
  bound = isperrboundA * permanent + underflow * (lifts * (zs + 1.0) + 1.0);
  return permanent;
}
#endif

/// Stage A of `lifted_incircle` (coplanar in-circle on axes (i, j), lifted with all three).
[[gnu::always_inline]] inline bool lifted_incircle_a(const double* a, const double* b, const double* c,
                                                     const double* d, int i, int j, double& det) noexcept {
  using namespace adaptive_bounds;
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
  det = alift * (bdxcdy - cdxbdy) + blift * (cdxady - adxcdy) + clift * (adxbdy - bdxady);
  const double permanent = (std::abs(bdxcdy) + std::abs(cdxbdy)) * alift +
                           (std::abs(cdxady) + std::abs(adxcdy)) * blift +
                           (std::abs(adxbdy) + std::abs(bdxady)) * clift;
  const double lifts = alift + blift + clift;
  return std::abs(det) - (liftederrboundA * permanent + underflow * (lifts + 1.0)) >= 0.0;
}

// ---- the later stages, out of line ---------------------------------------------------------------

[[gnu::pure]] Verdict orient2d_adapt(const double* a, const double* b, const double* c,
                                     double permanent) noexcept;
[[gnu::pure]] Verdict incircle_adapt(const double* a, const double* b, const double* c, const double* d,
                                     double permanent, bool double_word) noexcept;
[[gnu::pure]] Verdict orient3d_adapt(const double* a, const double* b, const double* c, const double* d,
                                     double permanent) noexcept;
[[gnu::pure]] Verdict insphere_adapt(const double* a, const double* b, const double* c, const double* d,
                                     const double* e, double permanent, bool double_word) noexcept;
/// Stage D alone: the exact Shewchuk-signed determinants of the original coordinates, as
/// expansions. Exact only inside the safe range of adaptive.cpp (the `*_adapt` functions check it).
[[gnu::pure]] Sign orient2d_exact(const double* a, const double* b, const double* c) noexcept;
[[gnu::pure]] Sign incircle_exact(const double* a, const double* b, const double* c,
                                  const double* d) noexcept;
[[gnu::pure]] Sign orient3d_exact(const double* a, const double* b, const double* c,
                                  const double* d) noexcept;
[[gnu::pure]] Sign insphere_exact(const double* a, const double* b, const double* c, const double* d,
                                  const double* e) noexcept;
/// Stage W's double-word value (adaptive.cpp).
struct StageW {
  double hi, lo;
};
/// Whether this process runs stage W's FMA build (the CPU has FMA instructions; adaptive.cpp).
bool stage_w_uses_fma() noexcept;
/// Stage W's value of insphere (a..e) or incircle (a..d), by the plain build or, with `fma` and
/// where stage_w_uses_fma(), by the FMA build (for tests: the two must agree bit for bit).
StageW insphere_stage_w_value(const double* a, const double* b, const double* c, const double* d,
                              const double* e, bool fma) noexcept;
StageW incircle_stage_w_value(const double* a, const double* b, const double* c, const double* d,
                              bool fma) noexcept;
/// The coplanar in-circle's exact path: the double evaluation when the differences are small
/// integers (stage "B-double"), else GMP rationals (exact at every magnitude, stage "gmp").
Verdict lifted_incircle_adapt(const double* a, const double* b, const double* c, const double* d, int i,
                              int j);
}  // namespace adaptive_detail

/// The adaptive backend; `DoubleWord` chooses whether stage W is tried (see the file comment).
template <bool DoubleWord>
struct AdaptiveT {
  static constexpr std::string_view name = DoubleWord ? "adaptive" : "adaptive-shewchuk";
  static constexpr std::string_view description =
      DoubleWord ? "Shewchuk's adaptive-precision stages A-D (1997) plus a double-word stage, exact at every "
                   "magnitude"
                 : "Shewchuk's four stages A-D alone (a test configuration of adaptive)";
  static constexpr bool is_exact = true;
  static constexpr StageNames stage_names{
      {"A", "B", "C", "D", "W", "B-double", "B-int128", "scaled", "gmp", "static"}, 10};

  /// This thread's counts (stats.hpp); one sink per instantiation.
  static PredicateStats& stats() noexcept {
    static thread_local PredicateStats s;
    return s;
  }

  /// Sign of det[a−c, b−c] (= molar's orient2d), Shewchuk's orient2d with stage A inline.
  static Sign orient2d(const double* a, const double* b, const double* c) noexcept {
    double det, permanent;
    if (adaptive_detail::orient2d_a(a, b, c, det, permanent)) [[likely]] {
      const Sign s = sign_of(det);
      record(stats(), Predicate::orient2d, adaptive_detail::stage_a, s);
      return s;
    }
    const auto v = adaptive_detail::orient2d_adapt(a, b, c, permanent);
    const Sign s = adaptive_detail::verdict_sign(v);
    record(stats(), Predicate::orient2d, adaptive_detail::verdict_stage(v), s);
    return s;
  }

  /// molar's incircle (= Shewchuk's incircle).
  static Sign incircle(const double* a, const double* b, const double* c, const double* d) noexcept {
    double det, permanent;
    if (adaptive_detail::incircle_a(a, b, c, d, det, permanent)) [[likely]] {
      const Sign s = sign_of(det);
      record(stats(), Predicate::incircle, adaptive_detail::stage_a, s);
      return s;
    }
    const auto v = adaptive_detail::incircle_adapt(a, b, c, d, permanent, DoubleWord);
    const Sign s = adaptive_detail::verdict_sign(v);
    record(stats(), Predicate::incircle, adaptive_detail::verdict_stage(v), s);
    return s;
  }

  /// molar's orient3d = −(Shewchuk's orient3d, det[a−d, b−d, c−d]).
  static Sign orient3d(const double* a, const double* b, const double* c, const double* d) noexcept {
    double det, permanent;
    if (adaptive_detail::orient3d_a(a, b, c, d, det, permanent)) [[likely]] {
      const Sign s = -sign_of(det);
      record(stats(), Predicate::orient3d, adaptive_detail::stage_a, s);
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
    double det, permanent;
    const bool certified = adaptive_detail::insphere_a(a, b, c, d, e, det, permanent);
    return insphere_after_a(a, b, c, d, e, certified, det, permanent);
  }

  /// The static filter for points whose coordinates lie in a box of extents x, y, z (each the
  /// rounded max − min of an axis; see "the static filter" above). With `integers` (every
  /// coordinate of those points is an integer) and extents below 2^k, every difference is an exact
  /// integer below 2^k, and k = exact_bits_insphere (orient3d: exact_bits_orient3d) keeps every
  /// intermediate of stage A's tree an integer below 2^53 (the argument of stage B's "B-double"
  /// shortcut, adaptive.cpp): the double determinant is exact, its sign — zero included — is the
  /// answer, and the bound is 0. A 100³ grid sends a third of its insphere calls, the exact zeros,
  /// through stage A and B-double otherwise.
  static StaticFilter static_filter(double x, double y, double z, bool integers = false) noexcept {
    constexpr double o3d = double(std::int64_t{1} << adaptive_detail::exact_bits_orient3d);
    return {.orient3d = integers && x < o3d && y < o3d && z < o3d
                            ? 0.0
                            : adaptive_detail::orient3d_static_bound(x, y, z),
            .insphere = integers && adaptive_detail::insphere_exact_for_integers({x, y, z})
                            ? 0.0
                            : adaptive_detail::insphere_static_bound(x, y, z),
            .integers = integers};
  }

  /// orient3d of points inside the box `f` was made for: the determinant alone against the static
  /// bound, else the staged evaluation. The same sign as `orient3d(a, b, c, d)`.
  static Sign orient3d(const double* a, const double* b, const double* c, const double* d,
                       const StaticFilter& f) noexcept {
    double det, unused, unused_bound;
    adaptive_detail::orient3d_terms<false>(a, b, c, d, det, unused, unused_bound);
    if (std::abs(det) - f.orient3d >= 0.0) [[likely]] {
      const Sign s = -sign_of(det);
      record(stats(), Predicate::orient3d, adaptive_detail::stage_static, s);
      return s;
    }
    return orient3d_unfiltered(a, b, c, d);
  }

  /// insphere with the static filter, as orient3d above.
  static Sign insphere(const double* a, const double* b, const double* c, const double* d, const double* e,
                       const StaticFilter& f) noexcept {
#ifdef MOLAR_INSPHERE_PAIRS
    const double det = adaptive_detail::insphere_det_pairs(a, b, c, d, e);
#else
    double det, unused, unused_bound;
    adaptive_detail::insphere_terms<false>(a, b, c, d, e, det, unused, unused_bound);
#endif
    if (std::abs(det) - f.insphere >= 0.0) [[likely]] {
      const Sign s = -sign_of(det);
      record(stats(), Predicate::insphere, adaptive_detail::stage_static, s);
      return s;
    }
    return insphere_unfiltered(a, b, c, d, e, det, f.integers);
  }

 private:
  // The filtered forms' fallbacks, out of line: inlined, the compiler shared the determinant's
  // products between the filter and stage A and kept them alive across the test, spilling a dozen
  // of them to the stack on the hot path (113 instructions per filtered insphere call).
  [[gnu::noinline]] static Sign orient3d_unfiltered(const double* a, const double* b, const double* c,
                                                    const double* d) noexcept {
    return orient3d(a, b, c, d);
  }
  // insphere's is stage A without a second determinant: `det` is the call's (the filter's, stage A's
  // bit for bit), so only the permanent is computed (the determinant's half of insphere_terms is
  // dead code here). Where the static bound fails on most calls (a sphere's points: all of them;
  // stacked contours: 83%) this was a sixth of their predicate work.
  //
  // Before the permanent it tries the static bound at the call's own differences (adaptive_detail::
  // insphere_locally_certified), while that certifies enough of the calls it is tried on
  // (LocalFilterUse): 1M points, stacked contours: 23.4M of the 23.5M that stage A certifies; rings:
  // all 41M; a sphere's points: 0.5M of 7.4M. One thread, interleaved builds: rings 7.5% faster
  // (with the exact case below), contours 0–2%, sphere and uniform unchanged. Counted as stage A,
  // whose test it implies with the same determinant. After stage A, with integer coordinates, the
  // exact case decides a call before the later stages (rings' 5M exact zeros): counted as
  // B-double, the stage of theirs that decides those calls (inside adaptive.cpp's safe range of
  // magnitudes; beyond it they would count it as scaled). Neither changes a sign, and whether the
  // first is tried changes no count.
  [[gnu::noinline]] static Sign insphere_unfiltered(const double* a, const double* b, const double* c,
                                                    const double* d, const double* e, double det,
                                                    bool integers) noexcept {
    // The local tests in a function of their own: sharing this one, they cost the calls that skip
    // them (a sphere's: 58 more instructions per call, 3% of the build).
    const bool local = local_filter_use().worth_trying();
    if (local || integers) return insphere_locally(a, b, c, d, e, det, local, integers);
    return insphere_from_permanent(a, b, c, d, e, det);
  }
  [[gnu::noinline]] static Sign insphere_locally(const double* a, const double* b, const double* c,
                                                 const double* d, const double* e, double det, bool local,
                                                 bool integers) noexcept {
    std::array<double, 3> largest{};
    if (local) {
      largest = adaptive_detail::insphere_largest_differences(a, b, c, d, e);
      const bool certified = adaptive_detail::insphere_locally_certified(det, largest);
      local_filter_use().count(certified);
      if (certified) [[likely]]
        return insphere_after_a(a, b, c, d, e, true, det, 0.0);
    }
    // An exact zero needs no permanent: stage A never certifies det = 0 (its bound has a positive
    // underflow term), so the exact case below would answer it, as B-double (rings: 5M calls).
    if (integers && det == 0.0) {
      if (!local) largest = adaptive_detail::insphere_largest_differences(a, b, c, d, e);
      if (adaptive_detail::insphere_exact_for_integers(largest)) {
        record(stats(), Predicate::insphere, adaptive_detail::stage_b_double, Sign::zero);
        return Sign::zero;
      }
    }
    double permanent;
    if (stage_a_certifies(a, b, c, d, e, det, permanent)) [[likely]]
      return insphere_after_a(a, b, c, d, e, true, det, permanent);
    // (The maxima only now when the local test was skipped: most calls end in stage A.)
    if (!local) largest = adaptive_detail::insphere_largest_differences(a, b, c, d, e);
    if (integers && adaptive_detail::insphere_exact_for_integers(largest)) {
      const Sign s = -sign_of(det);
      record(stats(), Predicate::insphere, adaptive_detail::stage_b_double, s);
      return s;
    }
    return insphere_after_a(a, b, c, d, e, false, det, permanent);
  }
  /// Stage A's test of det (the call's), computing only the permanent.
  [[gnu::always_inline]] static bool stage_a_certifies(const double* a, const double* b, const double* c,
                                                       const double* d, const double* e, double det,
                                                       double& permanent) noexcept {
#ifdef MOLAR_INSPHERE_PAIRS
    double bound;
    permanent = adaptive_detail::insphere_permanent_pairs(a, b, c, d, e, bound);
#else
    double recomputed, bound;
    adaptive_detail::insphere_terms<true>(a, b, c, d, e, recomputed, permanent, bound);
#endif
    return std::abs(det) - bound >= 0.0;
  }
  /// Stage A from the permanent, then the later stages.
  [[gnu::always_inline]] static Sign insphere_from_permanent(const double* a, const double* b,
                                                             const double* c, const double* d,
                                                             const double* e, double det) noexcept {
    double permanent;
    const bool certified = stage_a_certifies(a, b, c, d, e, det, permanent);
    return insphere_after_a(a, b, c, d, e, certified, det, permanent);
  }

 public:  // (for the tests)
  /// Whether insphere_unfiltered tries the local filter first: a score per thread, +2 for a call
  /// it certifies, −3 for one it does not, kept in [−64, 64], and tried while the score is not
  /// negative, or on every 64th call otherwise (so that a run whose calls change recovers it). It
  /// pays off where it certifies more than about 3 in 5 of the calls tried: the test costs about
  /// 6 ns, the permanent it saves about 10 (1M points, one thread: tried on every call, a sphere's
  /// 17M calls that it fails cost 0.1 s, 3% of the build).
  struct LocalFilterUse {
    int score = 0;
    unsigned skipped = 0;
    bool worth_trying() noexcept { return score >= 0 || (++skipped & 63u) == 0; }
    void count(bool certified) noexcept { score = std::clamp(score + (certified ? 2 : -3), -64, 64); }
  };
  static LocalFilterUse& local_filter_use() noexcept {
    static thread_local LocalFilterUse use;
    return use;
  }

 private:
  /// Stage A's sign when it certified one, else the later stages' (the two forms' common end).
  [[gnu::always_inline]] static Sign insphere_after_a(const double* a, const double* b, const double* c,
                                                      const double* d, const double* e, bool certified,
                                                      double det, double permanent) noexcept {
    if (certified) [[likely]] {
      const Sign s = -sign_of(det);
      record(stats(), Predicate::insphere, adaptive_detail::stage_a, s);
      return s;
    }
    const auto v = adaptive_detail::insphere_adapt(a, b, c, d, e, permanent, DoubleWord);
    const Sign s = -adaptive_detail::verdict_sign(v);
    record(stats(), Predicate::insphere, adaptive_detail::verdict_stage(v), s);
    return s;
  }

 public:
  /// See coplanar.hpp and det::lifted_incircle. A floating filter with the sound bound
  /// `liftederrboundA` (adaptive_bounds), else the exact evaluation (a rare path: only for points
  /// in the plane of a hull face). Counted as lifted_incircle_kind, stage A, B-double or gmp.
  static Sign lifted_incircle(const double* a, const double* b, const double* c, const double* d, int i,
                              int j) {
    double det;
    if (adaptive_detail::lifted_incircle_a(a, b, c, d, i, j, det)) {
      const Sign s = sign_of(det);
      record(stats(), lifted_incircle_kind, adaptive_detail::stage_a, s);
      return s;
    }
    const auto v = adaptive_detail::lifted_incircle_adapt(a, b, c, d, i, j);
    const Sign s = adaptive_detail::verdict_sign(v);
    record(stats(), lifted_incircle_kind, adaptive_detail::verdict_stage(v), s);
    return s;
  }
};

/// The backend.
using Adaptive = AdaptiveT<true>;
/// Shewchuk's stages A–D alone, without stage W: for tests that must reach B and C on inputs W
/// would decide, and for stage tables that compare the two.
using AdaptiveShewchuk = AdaptiveT<false>;

}  // namespace molar::predicates
