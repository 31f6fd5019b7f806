// Stages B, C and D of the adaptive predicates (Shewchuk 1997, §4.3), and the double-word stage W
// of incircle and insphere (not Shewchuk's, see below); stage A is inline in adaptive.hpp. Written
// from the paper's description of the staged evaluation. Also the safe range, the exact rescaling
// and the GMP fallback that make them exact at every magnitude (at the end). Over 600 lines on
// purpose: the four predicates' stages share the file-private expansion helpers below.
#include "molar/predicates/adaptive.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <initializer_list>

#if (defined(__x86_64__) || defined(__i386__)) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
#endif

#include "molar/predicates/determinants.hpp"
#include "molar/predicates/exact.hpp"
#include "molar/predicates/expansion.hpp"

namespace molar::predicates::adaptive_detail {
namespace {

namespace ex = expansion;
using namespace adaptive_bounds;

// noinline keeps the stage-A callers small; not `cold`, which would also optimize these loops for size.
#define MOLAR_COLD [[gnu::noinline]]

/// A rounded difference and its roundoff tail: the exact difference is v + t (§4.3). Arithmetic
/// on Tail keeps the first-order part only — (v1 + t1)(v2 + t2) ≈ v1·v2 + (v1·t2 + t1·v2) — which
/// is exactly what stage C adds to the exact value of stage B: the terms of degree one in the tails,
/// computed in floating point. The neglected higher-order terms and the roundoff of this
/// computation are what errboundC·permanent covers.
struct Tail {
  double v, t;
};
inline Tail operator*(Tail a, Tail b) noexcept { return {a.v * b.v, a.v * b.t + a.t * b.v}; }
inline Tail operator+(Tail a, Tail b) noexcept { return {a.v + b.v, a.t + b.t}; }
inline Tail operator-(Tail a, Tail b) noexcept { return {a.v - b.v, a.t - b.t}; }

inline Tail diff(double a, double b) noexcept {
  const double v = a - b;
  return {v, ex::two_diff_tail(a, b, v)};
}

// ---- stage W: a double-word filter ---------------------------------------------------------------
//
// Not in Shewchuk's paper. For incircle and insphere, stage B (the exact expansion of the rounded
// differences' determinant) is expensive, and usually wasted: on inputs a few ulps from
// cospherical three calls in four ended at stage C after paying for B, and Delaunay on a million
// random points of a sphere sent 9.3M of its 17.9M insphere calls to B (close points have exact
// differences, so B was exact, and slow: 2.5 µs). Stage W evaluates the *same formula tree* as
// stage A in double-word ("double-double") arithmetic on the exact differences v + t, which are
// double-words already, and certifies the sign when |det| ≥ dwerrbound · permanent.
//
// Why that bound is sound. The two operations (expansion.hpp, DoubleWord) are those analysed by
// Joldes, Muller and Popescu (2017): addition with relative error ≤ 3u² + 13u³ and a product with
// relative error ≤ 8u²(1 + 3u) (tests/unit/expansion_test.cpp measures both). So every operation returns
// its exact result on its computed operands times (1 + δ), |δ| ≤ θ = 16u² (u = 2^-53). Over an
// expression tree of + and × whose paths have at most D operations, the computed value differs
// from the exact one by at most ((1 + θ)^D − 1) · Σ|monomials| (the forward error of products of
// (1 + δ) factors, Higham 2002, §3.1), and Σ|monomials| is the permanent of stage A evaluated
// exactly on |v + t| ≤ |v| / (1 − u). D is 8 for insphere and 5 for incircle, so the error is at
// most 129u² · (1 + 15u) · permanent (the factor also covers stage A's rounded permanent), and
// |hi| ≥ 2^-97 · permanent = 512u² · permanent certifies the sign of hi + lo with room to spare.
// Like every stage, it assumes no underflow (here of the low words) or overflow.
inline constexpr double dwerrbound = 0x1p-97;  // 512u², see above

// Stage W's cost is its double-word products, and their cost is the exact product of the high
// words: Dekker's splitting takes 17 operations, a fused multiply-add 2, and both give the same
// exact error term, so the results are identical bit for bit. Each stage W is therefore a template
// on `Fma`, compiled twice: plainly, and in a function for targets with FMA instructions, chosen
// once per process from the CPU's features (a Debian binary cannot assume them). On a 1M-point
// sphere, where 70% of insphere calls reach stage W, it was 38% of the build (perf).
#if (defined(__x86_64__) || defined(__i386__)) && (defined(__GNUC__) || defined(__clang__))
#define MOLAR_FMA_DISPATCH 1
const bool cpu_has_fma = [] {
  __builtin_cpu_init();  // needed before constructors have run
  return __builtin_cpu_supports("fma") != 0;
}();
#define MOLAR_TARGET_FMA [[gnu::target("fma")]]
#else
#define MOLAR_FMA_DISPATCH 0
const bool cpu_has_fma = false;
#endif

/// Stage W's value for incircle on the exact differences d = (adx, ady, bdx, bdy, cdx, cdy) (see
/// above): depth 5.
template <bool Fma>
[[gnu::always_inline]] inline StageW incircle_w(const Tail (&d)[6]) noexcept {
  using DW = ex::DoubleWordT<Fma>;
  const auto dw = [](Tail x) { return DW{x.v, x.t}; };
  const DW ax = dw(d[0]), ay = dw(d[1]), bx = dw(d[2]), by = dw(d[3]), cx = dw(d[4]), cy = dw(d[5]);
  const DW al = ax * ax + ay * ay, bl = bx * bx + by * by, cl = cx * cx + cy * cy;
  const DW w = (al * (bx * cy - cx * by) + bl * (cx * ay - ax * cy)) + cl * (ax * by - bx * ay);
  return {w.hi, w.lo};
}

/// Stage W's value for insphere on the exact differences (aex, aey, aez, bex, ..., dez): stage A's
/// tree in double-words; depth 8.
template <bool Fma>
[[gnu::always_inline]] inline StageW insphere_w(const Tail (&d)[12]) noexcept {
  using DW = ex::DoubleWordT<Fma>;
  const auto dw = [](Tail x) { return DW{x.v, x.t}; };
  const DW ax = dw(d[0]), ay = dw(d[1]), az = dw(d[2]), bx = dw(d[3]), by = dw(d[4]), bz = dw(d[5]),
           cx = dw(d[6]), cy = dw(d[7]), cz = dw(d[8]), dx = dw(d[9]), dy = dw(d[10]), dz = dw(d[11]);
  const DW ab = ax * by - bx * ay, bc = bx * cy - cx * by, cd = cx * dy - dx * cy;
  const DW da = dx * ay - ax * dy, ac = ax * cy - cx * ay, bd = bx * dy - dx * by;
  const DW abc = (az * bc - bz * ac) + cz * ab;
  const DW bcd = (bz * cd - cz * bd) + dz * bc;
  const DW cda = (cz * da + dz * ac) + az * cd;
  const DW dab = (dz * ab + az * bd) + bz * da;
  const DW al = (ax * ax + ay * ay) + az * az, bl = (bx * bx + by * by) + bz * bz;
  const DW cl = (cx * cx + cy * cy) + cz * cz, dl = (dx * dx + dy * dy) + dz * dz;
  const DW w = (dl * abc - cl * dab) + (bl * cda - al * bcd);
  return {w.hi, w.lo};
}

#if MOLAR_FMA_DISPATCH
MOLAR_TARGET_FMA StageW incircle_w_fma(const Tail (&d)[6]) noexcept { return incircle_w<true>(d); }
#endif

#if MOLAR_FMA_DISPATCH && defined(MOLAR_INSPHERE_PAIRS)
// insphere's stage W, FMA build, two lanes at a time: the lane pairing of insphere_det_pairs
// (adaptive.hpp) applied to insphere_w's double-word tree, each lane's double-word operation the
// scalar one (the same IEEE operations on the same operands in the same order: AccurateDWPlusDW,
// the FMA product), so the value is the scalar build's bit for bit (StageW.
// TheFmaBuildIsThePlainOneBitForBit compares it with the plain build). Where the two lanes of a
// sum differ in sign, the subtracted lane's product is negated in both words, which is what the
// scalar operator− does to its operand. The scalar tree waits on
// chains of about 20 dependent operations per double-word sum; two lanes halve the instructions.
// On a 1M-point sphere, where 55% of insphere calls reach stage W, the scalar form was 31% of the
// build.
using w_pair = insphere_pair;
struct DoubleWordPair {
  w_pair hi, lo;
};
#define MOLAR_W_PAIR [[gnu::always_inline, gnu::target("fma")]] inline
MOLAR_W_PAIR void two_sum2(w_pair a, w_pair b, w_pair& x, w_pair& y) noexcept {
  x = a + b;
  const w_pair b_virtual = x - a, a_virtual = x - b_virtual;
  y = (a - a_virtual) + (b - b_virtual);
}
MOLAR_W_PAIR void fast_two_sum2(w_pair a, w_pair b, w_pair& x, w_pair& y) noexcept {
  x = a + b;
  y = b - (x - a);
}
MOLAR_W_PAIR DoubleWordPair operator+(DoubleWordPair x, DoubleWordPair y) noexcept {
  w_pair sh, sl, th, tl, vh, vl, zh, zl;
  two_sum2(x.hi, y.hi, sh, sl);
  two_sum2(x.lo, y.lo, th, tl);
  fast_two_sum2(sh, sl + th, vh, vl);
  fast_two_sum2(vh, tl + vl, zh, zl);
  return {zh, zl};
}
MOLAR_W_PAIR DoubleWordPair operator-(DoubleWordPair x, DoubleWordPair y) noexcept {
  return x + DoubleWordPair{-y.hi, -y.lo};
}
MOLAR_W_PAIR DoubleWordPair operator*(DoubleWordPair x, DoubleWordPair y) noexcept {
  const w_pair ch = x.hi * y.hi;
  const w_pair cl1 = _mm_fmsub_pd(x.hi, y.hi, ch);  // fma(x, y, −ch): the exact product's tail
  const w_pair cl2 = x.hi * y.lo + x.lo * y.hi;
  w_pair zh, zl;
  fast_two_sum2(ch, cl1 + cl2, zh, zl);
  return {zh, zl};
}
/// Lanes (i, j) of two pairs, in both words.
template <int I, int J>
MOLAR_W_PAIR DoubleWordPair lanes(DoubleWordPair p, DoubleWordPair q) noexcept {
  return {__builtin_shufflevector(p.hi, q.hi, I, J), __builtin_shufflevector(p.lo, q.lo, I, J)};
}
MOLAR_W_PAIR DoubleWordPair swapped(DoubleWordPair p) noexcept { return lanes<1, 0>(p, p); }
/// The first lane negated in both words (the scalar operator−'s operand), the second unchanged.
MOLAR_W_PAIR DoubleWordPair minus_first(DoubleWordPair p) noexcept {
  const w_pair sign = {-1.0, 1.0};
  return {p.hi * sign, p.lo * sign};
}
MOLAR_W_PAIR DoubleWordPair pair_of(Tail x, Tail y) noexcept { return {w_pair{x.v, y.v}, w_pair{x.t, y.t}}; }

MOLAR_TARGET_FMA StageW insphere_w_fma(const Tail (&d)[12]) noexcept {
  using DWP = DoubleWordPair;
  const DWP x_ac = pair_of(d[0], d[6]), y_ac = pair_of(d[1], d[7]), z_ac = pair_of(d[2], d[8]);
  const DWP x_bd = pair_of(d[3], d[9]), y_bd = pair_of(d[4], d[10]), z_bd = pair_of(d[5], d[11]);
  const DWP x_ab = lanes<0, 2>(x_ac, x_bd), y_ab = lanes<0, 2>(y_ac, y_bd);
  const DWP x_cd = lanes<1, 3>(x_ac, x_bd), y_cd = lanes<1, 3>(y_ac, y_bd);
  // [ab cd] = [ax·by − bx·ay, cx·dy − dx·cy]
  const DWP ab_cd = x_ac * y_bd - x_bd * y_ac;
  // [bc da] = [bx·cy − cx·by, dx·ay − ax·dy]
  const DWP bc_da = x_bd * swapped(y_ac) - swapped(x_ac) * y_bd;
  // [ac bd] = [ax·cy − cx·ay, bx·dy − dx·by]
  const DWP ac_bd = x_ab * y_cd - x_cd * y_ab;
  const DWP z_ca = swapped(z_ac), z_db = swapped(z_bd);
  // [abc cda] = [(az·bc − bz·ac) + cz·ab, (cz·da + dz·ac) + az·cd]
  const DWP abc_cda = (z_ac * bc_da + minus_first(z_bd * lanes<0, 0>(ac_bd, ac_bd))) + z_ca * ab_cd;
  // [bcd dab] = [(bz·cd − cz·bd) + dz·bc, (dz·ab + az·bd) + bz·da]
  const DWP bcd_dab = (z_bd * swapped(ab_cd) + minus_first(z_ca * lanes<1, 1>(ac_bd, ac_bd))) + z_db * bc_da;
  // [al cl], [bl dl] = (x·x + y·y) + z·z
  const DWP lift_ac = (x_ac * x_ac + y_ac * y_ac) + z_ac * z_ac;
  const DWP lift_bd = (x_bd * x_bd + y_bd * y_bd) + z_bd * z_bd;
  // [dl·abc − cl·dab, bl·cda − al·bcd], whose lanes are added last
  const DWP halves = swapped(lift_bd) * abc_cda - swapped(lift_ac) * swapped(bcd_dab);
  using DW = ex::DoubleWordT<true>;
  const DW w = DW{halves.hi[0], halves.lo[0]} + DW{halves.hi[1], halves.lo[1]};
  return {w.hi, w.lo};
}
#undef MOLAR_W_PAIR
#elif MOLAR_FMA_DISPATCH
MOLAR_TARGET_FMA StageW insphere_w_fma(const Tail (&d)[12]) noexcept { return insphere_w<true>(d); }
#endif

StageW incircle_stage_w(const Tail (&d)[6], bool fma) noexcept {
#if MOLAR_FMA_DISPATCH
  if (fma) return incircle_w_fma(d);
#endif
  return incircle_w<false>(d);
}
StageW insphere_stage_w(const Tail (&d)[12], bool fma) noexcept {
#if MOLAR_FMA_DISPATCH
  if (fma) return insphere_w_fma(d);
#endif
  return insphere_w<false>(d);
}

/// Stage B's shortcuts for integer differences. When every difference is an integer below 2^k in
/// magnitude, every intermediate of the formula (determinants.hpp, the same tree as stage A) is an
/// integer below 2^53 — so the double evaluation is exact and *is* stage B's value — or, for a
/// larger k, below 2^127, so a 128-bit integer evaluation is. Either costs a small multiple of
/// stage A instead of expansion products. With M = 2^k, 2×2 minors are below 2M² and lifts below
/// 2M² (3M² in 3D), so the largest intermediate, the final sum, is below 12M⁴ for incircle, 6M³ for
/// orient3d and 72M⁵ for insphere: k = 12, 16, 9 keep it below 2^53, k = 30, 41, 24 below 2^127.
/// This is the common degenerate case: grids, lattice spheres, integer rings, also under exact
/// translations.
template <int k, class... T>
bool small_integers(T... t) noexcept {
  static_assert(k < 63);
  constexpr double limit = static_cast<double>(std::int64_t{1} << k);
  return ((std::abs(t.v) < limit && static_cast<double>(static_cast<std::int64_t>(t.v)) == t.v) && ...);
}

/// GCC's 128-bit integers for the shortcut above, as a number type for the determinant templates.
/// Built from a double through int64 (the values are integers below 2^41): the direct conversion
/// is a libgcc call that cost 9% of a Delaunay run on an integer lattice sphere.
struct Int128 {
  __extension__ using type = __int128;
  type v;
  Int128(type x) noexcept : v(x) {}
  explicit Int128(double x) noexcept : v(static_cast<std::int64_t>(x)) {}
  friend Int128 operator+(Int128 a, Int128 b) noexcept { return a.v + b.v; }
  friend Int128 operator-(Int128 a, Int128 b) noexcept { return a.v - b.v; }
  friend Int128 operator*(Int128 a, Int128 b) noexcept { return a.v * b.v; }
};

// (Not an overload of sign_of: it would hide sign_of(double) from unqualified calls here.)
inline Sign sign_of_int128(Int128 x) noexcept {
  return x.v > 0 ? Sign::positive : (x.v < 0 ? Sign::negative : Sign::zero);
}

/// The differences as points against the origin, so that the determinant templates evaluate them
/// (not the coordinates, which need not be integers) in 128-bit integers.
template <int n>
struct Translated {
  double p[n][3];
  double origin[3] = {0, 0, 0};
};

/// Exact 2×2 minor p_x·q_y − q_x·p_y of doubles as a 4-component expansion (may hold zeros).
inline void minor2(double px, double py, double qx, double qy, double* h) noexcept {
  double l1, l0, r1, r0;
  ex::two_product(px, qy, l1, l0);
  ex::two_product(qx, py, r1, r0);
  ex::two_two_diff(l1, l0, r1, r0, h);
}

/// h = e·f exactly (Σ_k scale(e, f_k)); h, s1, s2 each have room for 2·elen·flen.
int product(int elen, const double* e, int flen, const double* f, double* h, double* s1, double* s2) {
  int n = ex::scale_expansion_zeroelim(elen, e, f[0], h);
  for (int k = 1; k < flen; ++k) {
    const int m = ex::scale_expansion_zeroelim(elen, e, f[k], s1);
    const int total = ex::expansion_sum_zeroelim(n, h, m, s1, s2);
    for (int i = 0; i < total; ++i) h[i] = s2[i];
    n = total;
  }
  return n;
}

Sign expansion_sign(int n, const double* e) { return static_cast<Sign>(ex::sign(n, e)); }

// ---- exact determinants of the original coordinates (stage D) ------------------------------
//
// Shewchuk's translated determinants equal determinants of homogeneous rows: subtracting the last
// row turns det[(p, 1)] into det[p − last] (and the lifted column |p|² into |p − last|² after
// column operations). Evaluating the homogeneous form needs no differences, so every entry is an
// input double or an exact square, and the cofactor expansion is exact in expansion arithmetic.

/// det of rows (x, y, 1) for p, q, r: pq + qr + rp in 2×2 minors; room for 12.
int minor3(const double* p, const double* q, const double* r, double* h) {
  double pq[4], qr[4], rp[4], s[8];
  minor2(p[0], p[1], q[0], q[1], pq);
  minor2(q[0], q[1], r[0], r[1], qr);
  minor2(r[0], r[1], p[0], p[1], rp);
  const int n = ex::expansion_sum_zeroelim(4, pq, 4, qr, s);
  return ex::expansion_sum_zeroelim(n, s, 4, rp, h);
}

/// det of rows (x, y, z, 1) for rows 0..3 given their z and the 3×3 minors M_i = det of the rows
/// other than i (each of `len[i]` ≤ 12 components), expanded along z:
/// z_0·M_0 − z_1·M_1 + z_2·M_2 − z_3·M_3; room for 96.
int along_z(const double z[4], const double* const m[4], const int len[4], double* h) {
  double t[4][24], u[48], v[48];
  int n[4];
  for (int i = 0; i < 4; ++i)
    n[i] = ex::scale_expansion_zeroelim(len[i], m[i], i % 2 == 0 ? z[i] : -z[i], t[i]);
  const int nu = ex::expansion_sum_zeroelim(n[0], t[0], n[1], t[1], u);
  const int nv = ex::expansion_sum_zeroelim(n[2], t[2], n[3], t[3], v);
  return ex::expansion_sum_zeroelim(nu, u, nv, v, h);
}

/// det of rows (x, y, z, 1) for p, q, r, s (along_z); room for 96.
int minor4(const double* p, const double* q, const double* r, const double* s, double* h) {
  double m[4][12];
  const double* rows[4] = {p, q, r, s};
  const double* minors[4];
  int len[4];
  double z[4];
  for (int i = 0; i < 4; ++i) {
    const double* o[3];
    int k = 0;
    for (int j = 0; j < 4; ++j)
      if (j != i) o[k++] = rows[j];
    len[i] = minor3(o[0], o[1], o[2], m[i]);
    minors[i] = m[i];
    z[i] = rows[i][2];
  }
  return along_z(z, minors, len, h);
}

/// |p|² over the first `dim` coordinates as an exact expansion; room for 6.
int lift(const double* p, int dim, double* h) {
  double x1, x0, y1, y0, xy[4];
  ex::two_product(p[0], p[0], x1, x0);
  ex::two_product(p[1], p[1], y1, y0);
  ex::two_two_sum(x1, x0, y1, y0, xy);
  if (dim == 2) {
    int n = 0;
    for (double c : xy)
      if (c != 0.0) h[n++] = c;
    if (n == 0) h[n++] = 0.0;
    return n;
  }
  double z[2];
  ex::two_product(p[2], p[2], z[1], z[0]);
  return ex::expansion_sum_zeroelim(4, xy, 2, z, h);
}

/// h = (x² + y² + z²)·m exactly (z = 0 for the 2D lift), compressed: the lift is formed as a
/// compressed expansion first (usually 2–3 components), so the product costs a few scalings of m
/// instead of the six of Σ x·(x·m); h has room for 12·mlen (the lift has at most 6 components).
int lift_times(int mlen, const double* m, double x, double y, double z, double* h) {
  const double p[3] = {x, y, z};
  double w[6];
  const int nw = ex::compress(lift(p, z == 0.0 ? 2 : 3, w), w, w);
  double s1[288], s2[288];  // 2·mlen·nw with mlen ≤ 24
  const int n = product(mlen, m, nw, w, h, s1, s2);
  return ex::compress(n, h, h);
}

}  // namespace

// ---- orient2d ----------------------------------------------------------------------------------

Sign orient2d_exact(const double* a, const double* b, const double* c) noexcept {
  double h[12];
  const int n = minor3(a, b, c, h);
  return expansion_sign(n, h);
}

static Verdict orient2d_stages(const double* a, const double* b, const double* c, double permanent) noexcept {
  const Tail acx = diff(a[0], c[0]), bcx = diff(b[0], c[0]);
  const Tail acy = diff(a[1], c[1]), bcy = diff(b[1], c[1]);
  // Stage B: the rounded differences' determinant, exactly.
  double B[4];
  minor2(acx.v, acy.v, bcx.v, bcy.v, B);
  double det = ex::estimate(4, B);
  if (std::abs(det) >= ccwerrboundB * permanent) {
    return verdict(sign_of(det), stage_b);
  }
  if (acx.t == 0.0 && acy.t == 0.0 && bcx.t == 0.0 && bcy.t == 0.0) {
    return verdict(sign_of(det), stage_b);  // B was exact
  }
  // Stage C: add the first-order tail terms.
  det += (acx * bcy - acy * bcx).t;
  if (std::abs(det) >= ccwerrboundC * permanent + resulterrbound * std::abs(det)) {
    return verdict(sign_of(det), stage_c);
  }
  return verdict(orient2d_exact(a, b, c), stage_d);
}

// ---- incircle ----------------------------------------------------------------------------------

Sign incircle_exact(const double* a, const double* b, const double* c, const double* d) noexcept {
  const double* rows[4] = {a, b, c, d};
  double m[12], w[6], t[4][96], s1[96], s2[96], u[192], v[192], h[384];
  int len[4];
  for (int i = 0; i < 4; ++i) {
    const double* o[3];
    int k = 0;
    for (int j = 0; j < 4; ++j)
      if (j != i) o[k++] = rows[j];
    // Cofactor signs along the lifted column (index 2 of rows (x, y, w, 1)): + − + −.
    const int nm = minor3(o[0], o[1], o[2], m);
    if (i % 2 == 1)
      for (int q = 0; q < nm; ++q) m[q] = -m[q];
    const int nw = lift(rows[i], 2, w);
    len[i] = product(nm, m, nw, w, t[i], s1, s2);
  }
  const int nu = ex::expansion_sum_zeroelim(len[0], t[0], len[1], t[1], u);
  const int nv = ex::expansion_sum_zeroelim(len[2], t[2], len[3], t[3], v);
  const int n = ex::expansion_sum_zeroelim(nu, u, nv, v, h);
  return expansion_sign(n, h);
}

static Verdict incircle_stages(const double* a, const double* b, const double* c, const double* d,
                               double permanent, bool double_word) noexcept {
  const Tail adx = diff(a[0], d[0]), ady = diff(a[1], d[1]);
  const Tail bdx = diff(b[0], d[0]), bdy = diff(b[1], d[1]);
  const Tail cdx = diff(c[0], d[0]), cdy = diff(c[1], d[1]);
  const bool exact_differences =
      adx.t == 0.0 && ady.t == 0.0 && bdx.t == 0.0 && bdy.t == 0.0 && cdx.t == 0.0 && cdy.t == 0.0;
  if (exact_differences && small_integers<12>(adx, ady, bdx, bdy, cdx, cdy)) {
    return verdict(sign_of(det::incircle<double>(a, b, c, d)), stage_b_double);
  }
  if (exact_differences && small_integers<30>(adx, ady, bdx, bdy, cdx, cdy)) {
    const Translated<3> t{{{adx.v, ady.v, 0}, {bdx.v, bdy.v, 0}, {cdx.v, cdy.v, 0}}};
    return verdict(sign_of_int128(det::incircle<Int128>(t.p[0], t.p[1], t.p[2], t.origin)), stage_b_int128);
  }
  if (double_word) {
    const StageW w = incircle_stage_w({adx, ady, bdx, bdy, cdx, cdy}, cpu_has_fma);
    if (std::abs(w.hi) >= dwerrbound * permanent) return verdict(sign_of(w.hi), stage_w);
  }
  // Stage B: Σ (x² + y²)·minor over the rounded differences, exactly.
  double bc[4], ca[4], ab[4], ta[96], tb[96], tc[96], tab[192], B[288];  // 12·4 per lift
  minor2(bdx.v, bdy.v, cdx.v, cdy.v, bc);
  minor2(cdx.v, cdy.v, adx.v, ady.v, ca);
  minor2(adx.v, ady.v, bdx.v, bdy.v, ab);
  // Compress (§2.8) first: the minors usually need 2 of their 4 components, which halves the
  // work of the products that follow.
  const int nbc = ex::compress(4, bc, bc), nca = ex::compress(4, ca, ca), nab0 = ex::compress(4, ab, ab);
  const int na = lift_times(nbc, bc, adx.v, ady.v, 0.0, ta);
  const int nb = lift_times(nca, ca, bdx.v, bdy.v, 0.0, tb);
  const int nc = lift_times(nab0, ab, cdx.v, cdy.v, 0.0, tc);
  const int nab = ex::expansion_sum_zeroelim(na, ta, nb, tb, tab);
  const int n = ex::expansion_sum_zeroelim(nab, tab, nc, tc, B);
  double det = ex::estimate(n, B);
  if (std::abs(det) >= iccerrboundB * permanent) {
    return verdict(sign_of(det), stage_b);
  }
  if (exact_differences) {
    return verdict(expansion_sign(n, B), stage_b);
  }
  // Stage C.
  const Tail alift = adx * adx + ady * ady, blift = bdx * bdx + bdy * bdy, clift = cdx * cdx + cdy * cdy;
  const Tail first =
      alift * (bdx * cdy - cdx * bdy) + blift * (cdx * ady - adx * cdy) + clift * (adx * bdy - bdx * ady);
  det += first.t;
  if (std::abs(det) >= iccerrboundC * permanent + resulterrbound * std::abs(det)) {
    return verdict(sign_of(det), stage_c);
  }
  return verdict(incircle_exact(a, b, c, d), stage_d);
}

// ---- orient3d ----------------------------------------------------------------------------------

Sign orient3d_exact(const double* a, const double* b, const double* c, const double* d) noexcept {
  double h[96];
  const int n = minor4(a, b, c, d, h);
  return expansion_sign(n, h);
}

static Verdict orient3d_stages(const double* a, const double* b, const double* c, const double* d,
                               double permanent) noexcept {
  const Tail adx = diff(a[0], d[0]), ady = diff(a[1], d[1]), adz = diff(a[2], d[2]);
  const Tail bdx = diff(b[0], d[0]), bdy = diff(b[1], d[1]), bdz = diff(b[2], d[2]);
  const Tail cdx = diff(c[0], d[0]), cdy = diff(c[1], d[1]), cdz = diff(c[2], d[2]);
  const bool exact_differences = adx.t == 0.0 && ady.t == 0.0 && adz.t == 0.0 && bdx.t == 0.0 &&
                                 bdy.t == 0.0 && bdz.t == 0.0 && cdx.t == 0.0 && cdy.t == 0.0 && cdz.t == 0.0;
  if (exact_differences && small_integers<exact_bits_orient3d>(adx, ady, adz, bdx, bdy, bdz, cdx, cdy, cdz)) {
    return verdict(sign_of(det::orient3d<double>(a, b, c, d)), stage_b_double);
  }
  if (exact_differences && small_integers<41>(adx, ady, adz, bdx, bdy, bdz, cdx, cdy, cdz)) {
    const Translated<3> t{{{adx.v, ady.v, adz.v}, {bdx.v, bdy.v, bdz.v}, {cdx.v, cdy.v, cdz.v}}};
    return verdict(sign_of_int128(det::orient3d<Int128>(t.p[0], t.p[1], t.p[2], t.origin)), stage_b_int128);
  }
  // Stage B: adz·bc + bdz·ca + cdz·ab over the rounded differences, exactly.
  double bc[4], ca[4], ab[4], ta[8], tb[8], tc[8], tab[16], B[24];
  minor2(bdx.v, bdy.v, cdx.v, cdy.v, bc);
  minor2(cdx.v, cdy.v, adx.v, ady.v, ca);
  minor2(adx.v, ady.v, bdx.v, bdy.v, ab);
  const int nbc = ex::compress(4, bc, bc), nca = ex::compress(4, ca, ca), nab0 = ex::compress(4, ab, ab);
  const int na = ex::scale_expansion_zeroelim(nbc, bc, adz.v, ta);
  const int nb = ex::scale_expansion_zeroelim(nca, ca, bdz.v, tb);
  const int nc = ex::scale_expansion_zeroelim(nab0, ab, cdz.v, tc);
  const int nab = ex::expansion_sum_zeroelim(na, ta, nb, tb, tab);
  const int n = ex::expansion_sum_zeroelim(nab, tab, nc, tc, B);
  double det = ex::estimate(n, B);
  if (std::abs(det) >= o3derrboundB * permanent) {
    return verdict(sign_of(det), stage_b);
  }
  if (exact_differences) {
    return verdict(expansion_sign(n, B), stage_b);
  }
  // Stage C.
  const Tail first =
      adz * (bdx * cdy - cdx * bdy) + bdz * (cdx * ady - adx * cdy) + cdz * (adx * bdy - bdx * ady);
  det += first.t;
  if (std::abs(det) >= o3derrboundC * permanent + resulterrbound * std::abs(det)) {
    return verdict(sign_of(det), stage_c);
  }
  return verdict(orient3d_exact(a, b, c, d), stage_d);
}

// ---- insphere ----------------------------------------------------------------------------------

Sign insphere_exact(const double* a, const double* b, const double* c, const double* d,
                    const double* e) noexcept {
  // 5×5 determinant of rows (x, y, z, |p|², 1), expanded along the lifted column (index 3):
  // −w_a·M(bcde) + w_b·M(acde) − w_c·M(abde) + w_d·M(abce) − w_e·M(abcd), each M along z
  // (along_z, as in minor4) and each of its 3×3 minors as three 2×2 ones (as in minor3). The five
  // 4×4 minors share their minors: 10 distinct 3×3 and 10 distinct 2×2 ones, formed once here
  // instead of the 20 and 60 that calling minor4 five times forms (stage D is reached mostly by
  // exact zeros, which need the whole expansion: contours' 59k calls were 5% of their build). Each
  // 4×4 minor and each lift is compressed before it is multiplied: the product's cost is the
  // product of the lengths.
  const double* rows[5] = {a, b, c, d, e};
  // Rare path; the ~140 KB of scratch is kept off the stack (sized for the longest expansions:
  // compression shortens them in practice, not in the worst case).
  static thread_local double t[5][1152], s1[1152], s2[1152], u[2304], v[2304], uv[4608], h[5760];
  double pair[5][5][4];  // pair[i][j], i < j: the 2×2 minor x_i·y_j − x_j·y_i
  for (int i = 0; i < 5; ++i)
    for (int j = i + 1; j < 5; ++j) minor2(rows[i][0], rows[i][1], rows[j][0], rows[j][1], pair[i][j]);
  double triple[5][5][5][12];  // triple[i][j][k], i < j < k: det of rows (x, y, 1), room for 12
  int triple_len[5][5][5];
  for (int i = 0; i < 5; ++i)
    for (int j = i + 1; j < 5; ++j)
      for (int k = j + 1; k < 5; ++k) {
        // ij + jk + ki, where ki = −ik
        double ki[4], s[8];
        for (int q = 0; q < 4; ++q) ki[q] = -pair[i][k][q];
        const int n = ex::expansion_sum_zeroelim(4, pair[i][j], 4, pair[j][k], s);
        triple_len[i][j][k] = ex::expansion_sum_zeroelim(n, s, 4, ki, triple[i][j][k]);
      }
  int len[5];
  for (int i = 0; i < 5; ++i) {
    int o[4];
    for (int j = 0, q = 0; j < 5; ++j)
      if (j != i) o[q++] = j;
    // minor4 of rows o (ascending) from the shared 3×3 minors
    const double* minors[4];
    int lens[4];
    double z[4];
    for (int q = 0; q < 4; ++q) {
      int r[3];
      for (int j = 0, x = 0; j < 4; ++j)
        if (j != q) r[x++] = o[j];
      minors[q] = triple[r[0]][r[1]][r[2]];
      lens[q] = triple_len[r[0]][r[1]][r[2]];
      z[q] = rows[o[q]][2];
    }
    double m[96];
    const int nm = ex::compress(along_z(z, minors, lens, m), m, m);
    if (i % 2 == 0)
      for (int q = 0; q < nm; ++q) m[q] = -m[q];
    double w[6];
    const int nw = ex::compress(lift(rows[i], 3, w), w, w);
    len[i] = product(nm, m, nw, w, t[i], s1, s2);
  }
  const int nu = ex::expansion_sum_zeroelim(len[0], t[0], len[1], t[1], u);
  const int nv = ex::expansion_sum_zeroelim(len[2], t[2], len[3], t[3], v);
  const int nuv = ex::expansion_sum_zeroelim(nu, u, nv, v, uv);
  const int n = ex::expansion_sum_zeroelim(nuv, uv, len[4], t[4], h);
  return expansion_sign(n, h);
}

static Verdict insphere_stages(const double* a, const double* b, const double* c, const double* d,
                               const double* e, double permanent, bool double_word) noexcept {
  const Tail aex = diff(a[0], e[0]), aey = diff(a[1], e[1]), aez = diff(a[2], e[2]);
  const Tail bex = diff(b[0], e[0]), bey = diff(b[1], e[1]), bez = diff(b[2], e[2]);
  const Tail cex = diff(c[0], e[0]), cey = diff(c[1], e[1]), cez = diff(c[2], e[2]);
  const Tail dex = diff(d[0], e[0]), dey = diff(d[1], e[1]), dez = diff(d[2], e[2]);
  const bool exact_differences = aex.t == 0.0 && aey.t == 0.0 && aez.t == 0.0 && bex.t == 0.0 &&
                                 bey.t == 0.0 && bez.t == 0.0 && cex.t == 0.0 && cey.t == 0.0 &&
                                 cez.t == 0.0 && dex.t == 0.0 && dey.t == 0.0 && dez.t == 0.0;
  if (exact_differences &&
      small_integers<exact_bits_insphere>(aex, aey, aez, bex, bey, bez, cex, cey, cez, dex, dey, dez)) {
    return verdict(sign_of(det::insphere<double>(a, b, c, d, e)), stage_b_double);
  }
  if (exact_differences && small_integers<24>(aex, aey, aez, bex, bey, bez, cex, cey, cez, dex, dey, dez)) {
    const Translated<4> t{
        {{aex.v, aey.v, aez.v}, {bex.v, bey.v, bez.v}, {cex.v, cey.v, cez.v}, {dex.v, dey.v, dez.v}}};
    return verdict(sign_of_int128(det::insphere<Int128>(t.p[0], t.p[1], t.p[2], t.p[3], t.origin)),
                   stage_b_int128);
  }
  if (double_word) {
    const StageW w =
        insphere_stage_w({aex, aey, aez, bex, bey, bez, cex, cey, cez, dex, dey, dez}, cpu_has_fma);
    if (std::abs(w.hi) >= dwerrbound * permanent) return verdict(sign_of(w.hi), stage_w);
  }
  // Stage B: (dlift·abc − clift·dab) + (blift·cda − alift·bcd) over the rounded differences,
  // exactly, with the 3×3 minors built from the six 2×2 minors as in stage A.
  double ab[4], bc[4], cd[4], da[4], ac[4], bd[4];
  minor2(aex.v, aey.v, bex.v, bey.v, ab);
  minor2(bex.v, bey.v, cex.v, cey.v, bc);
  minor2(cex.v, cey.v, dex.v, dey.v, cd);
  minor2(dex.v, dey.v, aex.v, aey.v, da);
  minor2(aex.v, aey.v, cex.v, cey.v, ac);
  minor2(bex.v, bey.v, dex.v, dey.v, bd);
  // Compressed (§2.8) as they are formed: each product below then costs a fraction.
  int len[6] = {ex::compress(4, ab, ab), ex::compress(4, bc, bc), ex::compress(4, cd, cd),
                ex::compress(4, da, da), ex::compress(4, ac, ac), ex::compress(4, bd, bd)};
  auto length = [&](const double* m) {
    const double* all[6] = {ab, bc, cd, da, ac, bd};
    for (int i = 0; i < 6; ++i)
      if (all[i] == m) return len[i];
    return 4;
  };
  // minor3(z1, m1, z2, m2, z3, m3) = z1·m1 + z2·m2 + z3·m3, compressed; room for 24.
  auto minor3 = [&](double z1, const double* m1, double z2, const double* m2, double z3, const double* m3,
                    double* h) {
    double t1[8], t2[8], t3[8], t12[16];
    const int n1 = ex::scale_expansion_zeroelim(length(m1), m1, z1, t1);
    const int n2 = ex::scale_expansion_zeroelim(length(m2), m2, z2, t2);
    const int n3 = ex::scale_expansion_zeroelim(length(m3), m3, z3, t3);
    const int n12 = ex::expansion_sum_zeroelim(n1, t1, n2, t2, t12);
    const int n = ex::expansion_sum_zeroelim(n12, t12, n3, t3, h);
    return ex::compress(n, h, h);
  };
  double abc[24], bcd[24], cda[24], dab[24];
  const int nabc = minor3(aez.v, bc, -bez.v, ac, cez.v, ab, abc);
  const int nbcd = minor3(bez.v, cd, -cez.v, bd, dez.v, bc, bcd);
  const int ncda = minor3(cez.v, da, dez.v, ac, aez.v, cd, cda);
  const int ndab = minor3(dez.v, ab, aez.v, bd, bez.v, da, dab);
  double td[288], tc[288], tb[288], ta[288], u[576], v[576], B[1152];  // 12·24 per lift
  const int nd = lift_times(nabc, abc, dex.v, dey.v, dez.v, td);
  const int nc = lift_times(ndab, dab, cex.v, cey.v, cez.v, tc);
  for (int i = 0; i < nc; ++i) tc[i] = -tc[i];
  const int nb = lift_times(ncda, cda, bex.v, bey.v, bez.v, tb);
  const int na = lift_times(nbcd, bcd, aex.v, aey.v, aez.v, ta);
  for (int i = 0; i < na; ++i) ta[i] = -ta[i];
  const int nu = ex::expansion_sum_zeroelim(nd, td, nc, tc, u);
  const int nv = ex::expansion_sum_zeroelim(nb, tb, na, ta, v);
  const int n = ex::expansion_sum_zeroelim(nu, u, nv, v, B);
  double det = ex::estimate(n, B);
  if (std::abs(det) >= isperrboundB * permanent) {
    return verdict(sign_of(det), stage_b);
  }
  if (exact_differences) {
    return verdict(expansion_sign(n, B), stage_b);
  }
  // Stage C.
  const Tail tab = aex * bey - bex * aey, tbc = bex * cey - cex * bey, tcd = cex * dey - dex * cey;
  const Tail tda = dex * aey - aex * dey, tac = aex * cey - cex * aey, tbd = bex * dey - dex * bey;
  const Tail tabc = aez * tbc - bez * tac + cez * tab;
  const Tail tbcd = bez * tcd - cez * tbd + dez * tbc;
  const Tail tcda = cez * tda + dez * tac + aez * tcd;
  const Tail tdab = dez * tab + aez * tbd + bez * tda;
  const Tail alift = aex * aex + aey * aey + aez * aez;
  const Tail blift = bex * bex + bey * bey + bez * bez;
  const Tail clift = cex * cex + cey * cey + cez * cez;
  const Tail dlift = dex * dex + dey * dey + dez * dez;
  const Tail first = (dlift * tabc - clift * tdab) + (blift * tcda - alift * tbcd);
  det += first.t;
  if (std::abs(det) >= isperrboundC * permanent + resulterrbound * std::abs(det)) {
    return verdict(sign_of(det), stage_c);
  }
  return verdict(insphere_exact(a, b, c, d, e), stage_d);
}

// ---- every magnitude: the safe range, exact rescaling, GMP ---------------------------------------
//
// The stages above are exact, and their bounds sound, when no operation overflows and every
// operation obeys the standard model fl(x∘y) = (x∘y)(1+δ), |δ| ≤ ε, or is exact. Both hold for the
// coordinates of a call of degree d (orient2d 2, orient3d 3, incircle 4, insphere 5) when:
//
// - (no overflow) every |x| < 2^hi(d), hi(d) = ⌊980/d⌋ − 1: differences are below 2^(hi+1), a
//   monomial of degree d below 2^980, a sum of the at most 2^9 monomials of any stage below 2^989,
//   and Dekker's split multiplies a factor (of degree < d) by 2^27 + 1, all far below 2^1024;
// - (no harmful underflow) every nonzero x has its lowest set bit at 2^g or above, g(d) =
//   −⌊1074/d⌋ + 6. Then every quantity that the stages form exactly by additions from the
//   coordinates (differences, tails, expansion components) is a multiple of 2^g, every product
//   of degree k ≤ d of such quantities, rounded or exact, is a multiple of 2^(k·g) ≥ 2^-1074 + 6k,
//   so a product that lands in the subnormal range is exactly representable (no rounding at all),
//   the error term of two_product and the partial products of Dekker's algorithm are
//   representable, and everything else rounds in the normal range, relatively.
//
// The range test on the hot side of the slow path uses magnitudes, not lowest bits: |x| ≥
// 2^(g+52) implies a lowest bit ≥ 2^g. Outside the range, the call's coordinates are all scaled by
// 2^k: exact when no bit is lost (lowest bit + k ≥ −1074) and nothing overflows, and the predicates
// are homogeneous polynomials of degree d in the coordinates (translation-invariant
// determinants), so the sign of p(2^k·x) = 2^(k·d)·p(x) is the sign of p(x). k puts the largest
// coordinate just below 2^hi; if the lowest bit then sits below 2^g (from the top bit of the largest
// coordinate to the lowest bit of the smallest the call spans more than hi − g − 1 binades: 1019,
// 676, 505, 402 for d = 2, 3, 4, 5), no scaling fits and the call is evaluated in GMP rationals.
namespace {

constexpr double pow2(int k) {
  double x = 1.0;
  for (; k > 0; --k) x *= 2.0;
  for (; k < 0; ++k) x *= 0.5;
  return x;
}
constexpr int safe_high(int d) { return 980 / d - 1; }
constexpr int safe_lowest_bit(int d) { return -(1074 / d) + 6; }

/// Whether every coordinate is 0 or has a magnitude in [2^(g+52), 2^hi).
template <int d>
bool in_safe_range(const double* x, int n) noexcept {
  constexpr double lo = pow2(safe_lowest_bit(d) + 52), hi = pow2(safe_high(d));
  bool ok = true;
  for (int i = 0; i < n; ++i) {
    const double m = std::abs(x[i]);
    ok &= (m >= lo && m < hi) || m == 0.0;
  }
  return ok;
}

/// Exponent of the lowest set bit of a nonzero finite double.
int lowest_bit(double x) noexcept {
  std::uint64_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  const int biased = static_cast<int>((bits >> 52) & 0x7ff);
  std::uint64_t m = bits & ((std::uint64_t{1} << 52) - 1);
  if (biased != 0) m |= std::uint64_t{1} << 52;
  return (biased == 0 ? -1074 : biased - 1075) + std::countr_zero(m);
}

/// Scales the n coordinates of `x` by one power of two into `y` so that they lie in the safe range
/// of degree d (see above); false if no power of two does (the magnitudes are too far apart).
template <int d>
bool rescale(const double* x, int n, double* y) noexcept {
  int top = -2000, low = 2000;
  for (int i = 0; i < n; ++i)
    if (x[i] != 0.0) {
      top = std::max(top, std::ilogb(x[i]));
      low = std::min(low, lowest_bit(x[i]));
    }
  const int k = top == -2000 ? 0 : safe_high(d) - 1 - top;
  if (top != -2000 && low + k < safe_lowest_bit(d)) return false;
  for (int i = 0; i < n; ++i) y[i] = std::ldexp(x[i], k);
  return true;
}

/// The call's coordinates, gathered in one array (points of `dim` coordinates each).
template <int n, int dim>
struct Gathered {
  double x[n * dim];
  explicit Gathered(std::initializer_list<const double*> pts) noexcept {
    int i = 0;
    for (const double* p : pts)
      for (int c = 0; c < dim; ++c) x[i++] = p[c];
  }
  const double* point(int i) const noexcept { return x + i * dim; }
};

Verdict restaged(Verdict v) noexcept { return verdict(verdict_sign(v), stage_scaled); }

}  // namespace

MOLAR_COLD Verdict orient2d_adapt(const double* a, const double* b, const double* c,
                                  double permanent) noexcept {
  const Gathered<3, 2> in{a, b, c};
  if (in_safe_range<2>(in.x, 6)) [[likely]]
    return orient2d_stages(a, b, c, permanent);
  Gathered<3, 2> s = in;
  if (!rescale<2>(in.x, 6, s.x)) return verdict(exact_detail::orient2d(a, b, c), stage_gmp);
  double det, p;
  if (orient2d_a(s.point(0), s.point(1), s.point(2), det, p)) return verdict(sign_of(det), stage_scaled);
  return restaged(orient2d_stages(s.point(0), s.point(1), s.point(2), p));
}

MOLAR_COLD Verdict incircle_adapt(const double* a, const double* b, const double* c, const double* d,
                                  double permanent, bool double_word) noexcept {
  const Gathered<4, 2> in{a, b, c, d};
  if (in_safe_range<4>(in.x, 8)) [[likely]]
    return incircle_stages(a, b, c, d, permanent, double_word);
  Gathered<4, 2> s = in;
  if (!rescale<4>(in.x, 8, s.x)) return verdict(exact_detail::incircle(a, b, c, d), stage_gmp);
  double det, p;
  if (incircle_a(s.point(0), s.point(1), s.point(2), s.point(3), det, p))
    return verdict(sign_of(det), stage_scaled);
  return restaged(incircle_stages(s.point(0), s.point(1), s.point(2), s.point(3), p, double_word));
}

MOLAR_COLD Verdict orient3d_adapt(const double* a, const double* b, const double* c, const double* d,
                                  double permanent) noexcept {
  const Gathered<4, 3> in{a, b, c, d};
  if (in_safe_range<3>(in.x, 12)) [[likely]]
    return orient3d_stages(a, b, c, d, permanent);
  Gathered<4, 3> s = in;
  // exact_detail answers in molar's sign; the verdicts here carry Shewchuk's (the negative).
  if (!rescale<3>(in.x, 12, s.x)) return verdict(-exact_detail::orient3d(a, b, c, d), stage_gmp);
  double det, p;
  if (orient3d_a(s.point(0), s.point(1), s.point(2), s.point(3), det, p))
    return verdict(sign_of(det), stage_scaled);
  return restaged(orient3d_stages(s.point(0), s.point(1), s.point(2), s.point(3), p));
}

MOLAR_COLD Verdict insphere_adapt(const double* a, const double* b, const double* c, const double* d,
                                  const double* e, double permanent, bool double_word) noexcept {
  const Gathered<5, 3> in{a, b, c, d, e};
  if (in_safe_range<5>(in.x, 15)) [[likely]]
    return insphere_stages(a, b, c, d, e, permanent, double_word);
  Gathered<5, 3> s = in;
  if (!rescale<5>(in.x, 15, s.x)) return verdict(-exact_detail::insphere(a, b, c, d, e), stage_gmp);
  double det, p;
  if (insphere_a(s.point(0), s.point(1), s.point(2), s.point(3), s.point(4), det, p))
    return verdict(sign_of(det), stage_scaled);
  return restaged(
      insphere_stages(s.point(0), s.point(1), s.point(2), s.point(3), s.point(4), p, double_word));
}

bool stage_w_uses_fma() noexcept { return cpu_has_fma; }

StageW insphere_stage_w_value(const double* a, const double* b, const double* c, const double* d,
                              const double* e, bool fma) noexcept {
  const Tail t[12] = {diff(a[0], e[0]), diff(a[1], e[1]), diff(a[2], e[2]), diff(b[0], e[0]),
                      diff(b[1], e[1]), diff(b[2], e[2]), diff(c[0], e[0]), diff(c[1], e[1]),
                      diff(c[2], e[2]), diff(d[0], e[0]), diff(d[1], e[1]), diff(d[2], e[2])};
  return insphere_stage_w(t, fma && cpu_has_fma);
}

StageW incircle_stage_w_value(const double* a, const double* b, const double* c, const double* d,
                              bool fma) noexcept {
  const Tail t[6] = {diff(a[0], d[0]), diff(a[1], d[1]), diff(b[0], d[0]),
                     diff(b[1], d[1]), diff(c[0], d[0]), diff(c[1], d[1])};
  return incircle_stage_w(t, fma && cpu_has_fma);
}

Verdict lifted_incircle_adapt(const double* a, const double* b, const double* c, const double* d, int i,
                              int j) {
  // Rare path (coplanar points on a hull face), but on a grid's flat hull every cocircular
  // quadruple of a face comes here. With differences below 2^12 in magnitude, minors are below
  // 2M², lifts below 3M² and the sum below 18M⁴ < 2^53 (M = 2^12): the double formula is exact.
  const int k = 3 - i - j;
  const Tail adx = diff(a[i], d[i]), ady = diff(a[j], d[j]), adz = diff(a[k], d[k]);
  const Tail bdx = diff(b[i], d[i]), bdy = diff(b[j], d[j]), bdz = diff(b[k], d[k]);
  const Tail cdx = diff(c[i], d[i]), cdy = diff(c[j], d[j]), cdz = diff(c[k], d[k]);
  const bool exact_differences = adx.t == 0.0 && ady.t == 0.0 && adz.t == 0.0 && bdx.t == 0.0 &&
                                 bdy.t == 0.0 && bdz.t == 0.0 && cdx.t == 0.0 && cdy.t == 0.0 && cdz.t == 0.0;
  if (exact_differences && small_integers<12>(adx, ady, adz, bdx, bdy, bdz, cdx, cdy, cdz))
    return verdict(sign_of(det::lifted_incircle<double>(a, b, c, d, i, j)), stage_b_double);
  // Otherwise the GMP evaluation of the same formula.
  return verdict(exact_detail::lifted_incircle(a, b, c, d, i, j), stage_gmp);
}

}  // namespace molar::predicates::adaptive_detail
