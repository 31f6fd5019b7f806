#pragma once
/// \file expansion.hpp
/// Error-free transformations and expansion arithmetic, after Shewchuk (1997), "Adaptive Precision
/// Floating-Point Arithmetic and Fast Robust Geometric Predicates", §2.
///
/// An *expansion* is an array of doubles `e[0..n)` whose exact sum is the represented value, stored
/// in order of increasing magnitude with nonoverlapping components (§2.2). Zero components may be
/// present; the `_zeroelim` routines never emit them (except a single 0 for the value zero, so that
/// every result has length ≥ 1).
///
/// Everything here is exact only when every `+ - *` rounds once to nearest-even in IEEE double: the
/// build uses `-ffp-contract=off` (no silent fusion of `a*b - c` into an FMA, which would make
/// Two-Product's error term vanish), SSE2 arithmetic (no x87 double rounding) and no `-ffast-math`.
/// tests/unit/expansion_test.cpp checks this property as built.
///
/// Preconditions (§2.1): no overflow or underflow in any intermediate.
#include <cmath>

namespace molar::predicates::expansion {

/// Veltkamp's splitter 2^⌈53/2⌉ + 1 (§2.5, Theorem 17).
inline constexpr double splitter = 134217729.0;  // 2^27 + 1

/// Fast-Two-Sum (§2.4, Theorem 6, after Dekker): x + y = a + b exactly with x = fl(a + b).
/// Precondition: |a| ≥ |b| (or a == 0).
inline void fast_two_sum(double a, double b, double& x, double& y) noexcept {
  x = a + b;
  const double b_virtual = x - a;
  y = b - b_virtual;
}

/// Two-Sum (§2.4, Theorem 7, after Knuth): x + y = a + b exactly with x = fl(a + b); no
/// precondition on the magnitudes.
inline void two_sum(double a, double b, double& x, double& y) noexcept {
  x = a + b;
  const double b_virtual = x - a;
  const double a_virtual = x - b_virtual;
  const double b_round = b - b_virtual;
  const double a_round = a - a_virtual;
  y = a_round + b_round;
}

/// Two-Diff: x + y = a − b exactly with x = fl(a − b).
inline void two_diff(double a, double b, double& x, double& y) noexcept {
  x = a - b;
  const double b_virtual = a - x;
  const double a_virtual = x + b_virtual;
  const double b_round = b_virtual - b;
  const double a_round = a - a_virtual;
  y = a_round + b_round;
}

/// The roundoff tail of x = fl(a − b), i.e. (a − b) − x exactly.
inline double two_diff_tail(double a, double b, double x) noexcept {
  const double b_virtual = a - x;
  const double a_virtual = x + b_virtual;
  const double b_round = b_virtual - b;
  const double a_round = a - a_virtual;
  return a_round + b_round;
}

/// Split (§2.5, Theorem 17, Dekker/Veltkamp): a = hi + lo exactly, each half with at most 26
/// significant bits, so that products of halves are exact in double.
inline void split(double a, double& hi, double& lo) noexcept {
  const double c = splitter * a;
  const double a_big = c - a;
  hi = c - a_big;
  lo = a - hi;
}

/// Two-Product (§2.5, Theorem 18, after Dekker): x + y = a·b exactly with x = fl(a·b), using
/// splitting only (no FMA), so it is exact on any IEEE double hardware.
inline void two_product(double a, double b, double& x, double& y) noexcept {
  x = a * b;
  double a_hi, a_lo, b_hi, b_lo;
  split(a, a_hi, a_lo);
  split(b, b_hi, b_lo);
  const double err1 = x - a_hi * b_hi;
  const double err2 = err1 - a_lo * b_hi;
  const double err3 = err2 - a_hi * b_lo;
  y = a_lo * b_lo - err3;
}

/// Two-Product with b already split into (b_hi, b_lo) (§2.5: saves a split when one factor is
/// reused, as in Scale-Expansion).
inline void two_product_presplit(double a, double b, double b_hi, double b_lo, double& x,
                                 double& y) noexcept {
  x = a * b;
  double a_hi, a_lo;
  split(a, a_hi, a_lo);
  const double err1 = x - a_hi * b_hi;
  const double err2 = err1 - a_lo * b_hi;
  const double err3 = err2 - a_hi * b_lo;
  y = a_lo * b_lo - err3;
}

/// Two-Product through an explicit fused multiply-add: y = fma(a, b, −x) is the exact error of
/// x = fl(a·b). Selected explicitly by callers; exact whether std::fma is hardware or emulated.
inline void two_product_fma(double a, double b, double& x, double& y) noexcept {
  x = a * b;
  y = std::fma(a, b, -x);
}

/// Two-One-Sum: the 3-component expansion (x2, x1, x0) = (a1 + a0) + b, without zero elimination.
inline void two_one_sum(double a1, double a0, double b, double& x2, double& x1, double& x0) noexcept {
  double i;
  two_sum(a0, b, i, x0);
  two_sum(a1, i, x2, x1);
}

/// Two-One-Diff: (x2, x1, x0) = (a1 + a0) − b.
inline void two_one_diff(double a1, double a0, double b, double& x2, double& x1, double& x0) noexcept {
  double i;
  two_diff(a0, b, i, x0);
  two_sum(a1, i, x2, x1);
}

/// Two-Two-Sum: the 4-component expansion x[0..4) = (a1 + a0) + (b1 + b0), smallest first; the
/// unrolled Expansion-Sum of two 2-component expansions (§2.6).
inline void two_two_sum(double a1, double a0, double b1, double b0, double* x) noexcept {
  double j, k1;
  two_one_sum(a1, a0, b0, j, k1, x[0]);
  two_one_sum(j, k1, b1, x[3], x[2], x[1]);
}

/// Two-Two-Diff: x[0..4) = (a1 + a0) − (b1 + b0), smallest first.
inline void two_two_diff(double a1, double a0, double b1, double b0, double* x) noexcept {
  double j, k1;
  two_one_diff(a1, a0, b0, j, k1, x[0]);
  two_one_diff(j, k1, b1, x[3], x[2], x[1]);
}

/// Grow-Expansion with zero elimination (§2.6, Theorem 10): h = e + b. h has room for elen + 1
/// components; returns the length of h. h may not alias e.
inline int grow_expansion_zeroelim(int elen, const double* e, double b, double* h) noexcept {
  double q = b;
  int hn = 0;
  for (int i = 0; i < elen; ++i) {
    double hh;
    two_sum(q, e[i], q, hh);
    if (hh != 0.0) h[hn++] = hh;
  }
  if (q != 0.0 || hn == 0) h[hn++] = q;
  return hn;
}

/// Fast-Expansion-Sum with zero elimination (§2.6, Theorem 13): h = e + f. The components of e
/// and f are merged by magnitude, then accumulated with one Fast-Two-Sum and Two-Sums. Requires
/// round-to-nearest-even and strongly nonoverlapping inputs (which every routine here produces);
/// the output is strongly nonoverlapping. h has room for elen + flen; returns its length. h may
/// not alias e or f.
inline int expansion_sum_zeroelim(int elen, const double* e, int flen, const double* f, double* h) noexcept {
  int ei = 0, fi = 0;
  // next(): the next merged component, smaller magnitude first.
  auto next = [&]() noexcept -> double {
    if (fi >= flen || (ei < elen && std::abs(e[ei]) <= std::abs(f[fi]))) return e[ei++];
    return f[fi++];
  };
  const int total = elen + flen;
  if (total == 0) {
    h[0] = 0.0;
    return 1;
  }
  double q = next();
  int hn = 0;
  if (total >= 2) {
    const double g2 = next();
    double hh;
    fast_two_sum(g2, q, q, hh);
    if (hh != 0.0) h[hn++] = hh;
    for (int k = 2; k < total; ++k) {
      two_sum(q, next(), q, hh);
      if (hh != 0.0) h[hn++] = hh;
    }
  }
  if (q != 0.0 || hn == 0) h[hn++] = q;
  return hn;
}

/// h = e − f (negates f into scratch `neg`, room for flen).
inline int expansion_diff_zeroelim(int elen, const double* e, int flen, const double* f, double* neg,
                                   double* h) noexcept {
  for (int i = 0; i < flen; ++i) neg[i] = -f[i];
  return expansion_sum_zeroelim(elen, e, flen, neg, h);
}

/// Scale-Expansion with zero elimination (§2.7, Theorem 19): h = b·e. h has room for 2·elen;
/// returns its length. Preserves nonadjacency (hence strong nonoverlap). h may not alias e.
inline int scale_expansion_zeroelim(int elen, const double* e, double b, double* h) noexcept {
  double b_hi, b_lo;
  split(b, b_hi, b_lo);
  double q, hh;
  two_product_presplit(e[0], b, b_hi, b_lo, q, hh);
  int hn = 0;
  if (hh != 0.0) h[hn++] = hh;
  for (int i = 1; i < elen; ++i) {
    double product_hi, product_lo, sum;
    two_product_presplit(e[i], b, b_hi, b_lo, product_hi, product_lo);
    two_sum(q, product_lo, sum, hh);
    if (hh != 0.0) h[hn++] = hh;
    fast_two_sum(product_hi, sum, q, hh);
    if (hh != 0.0) h[hn++] = hh;
  }
  if (q != 0.0 || hn == 0) h[hn++] = q;
  return hn;
}

/// Compress (§2.8): an expansion of the same value with (nearly) the fewest components, so that
/// later products and sums on it are cheaper. Two sweeps of Fast-Two-Sum: top-down, keeping a
/// component whenever the running sum has a roundoff; then bottom-up over the kept ones. The output
/// is nonoverlapping (nonadjacent under round-to-even), smallest first, without zeros. h has room
/// for elen and may alias e.
inline int compress(int elen, const double* e, double* h) noexcept {
  if (elen == 0) {
    h[0] = 0.0;
    return 1;
  }
  // Top-down: h[bottom..elen) receives the kept sums, largest last.
  int bottom = elen - 1;
  double q = e[elen - 1];
  for (int i = elen - 2; i >= 0; --i) {
    double sum, tail;
    fast_two_sum(q, e[i], sum, tail);
    if (tail != 0.0) {
      h[bottom--] = sum;
      q = tail;
    } else {
      q = sum;
    }
  }
  h[bottom] = q;
  // Bottom-up: accumulate from the smallest kept component, emitting nonzero roundoffs.
  int top = 0;
  q = h[bottom];
  for (int i = bottom + 1; i < elen; ++i) {
    double sum, tail;
    fast_two_sum(h[i], q, sum, tail);
    if (tail != 0.0) h[top++] = tail;
    q = sum;
  }
  h[top++] = q;
  return top;
}

/// Estimate (§2.8): the floating-point sum of the components, smallest first; within a relative
/// error of about ε of the exact value for a nonoverlapping expansion.
inline double estimate(int elen, const double* e) noexcept {
  double q = e[0];
  for (int i = 1; i < elen; ++i) q += e[i];
  return q;
}

/// The sign of a nonoverlapping expansion whose components are all nonzero (a `_zeroelim` result):
/// the sign of its largest component.
inline int sign(int elen, const double* e) noexcept {
  const double top = e[elen - 1];
  return top > 0 ? 1 : (top < 0 ? -1 : 0);
}

// ---- double-word numbers ---------------------------------------------------------------------

/// A double-word ("double-double") number hi + lo with |lo| ≤ ulp(hi)/2, as analysed by Joldes,
/// Muller and Popescu (2017, "Tight and rigorous error bounds for basic building blocks of
/// double-word arithmetic", ACM TOMS 44(2)). Not exact: each operation returns its exact result
/// times (1 + δ), with |δ| bounded below in units of u² (u = 2^-53). Used by the adaptive
/// predicates' stage W, whose error bound rests on those two bounds.
/// `Fma`: the exact product of the high words through a fused multiply-add (two_product_fma)
/// rather than Dekker's splitting; both give the exact error term, so every result is the same bit
/// for bit, and only code compiled for a target with FMA instructions should choose it (adaptive.cpp).
template <bool Fma>
struct DoubleWordT {
  double hi, lo;
};
using DoubleWord = DoubleWordT<false>;

/// AccurateDWPlusDW (ibid., Algorithm 6): relative error ≤ 3u² + 13u³, cancellation included.
template <bool F>
inline DoubleWordT<F> operator+(DoubleWordT<F> x, DoubleWordT<F> y) noexcept {
  double sh, sl, th, tl, vh, vl, zh, zl;
  two_sum(x.hi, y.hi, sh, sl);
  two_sum(x.lo, y.lo, th, tl);
  const double c = sl + th;
  fast_two_sum(sh, c, vh, vl);
  const double w = tl + vl;
  fast_two_sum(vh, w, zh, zl);
  return {zh, zl};
}
template <bool F>
inline DoubleWordT<F> operator-(DoubleWordT<F> x, DoubleWordT<F> y) noexcept {
  return x + DoubleWordT<F>{-y.hi, -y.lo};
}

/// Double-word product: the high words' product exactly (Dekker, or the FMA), the two cross
/// products and their sum rounded, the low·low product dropped, one Fast-Two-Sum. Counting those
/// four roundings (u²·|xy| each for the cross products, 2u² for their sum, 3u² for adding them to
/// the exact tail) and the dropped term (u²) gives a relative error ≤ 8u²(1 + 3u); the
/// -ffp-contract=off build keeps the cross products from being fused, which the count assumes.
template <bool F>
inline DoubleWordT<F> operator*(DoubleWordT<F> x, DoubleWordT<F> y) noexcept {
  double ch, cl1, zh, zl;
  if constexpr (F)
    two_product_fma(x.hi, y.hi, ch, cl1);
  else
    two_product(x.hi, y.hi, ch, cl1);
  const double cl2 = x.hi * y.lo + x.lo * y.hi;
  const double cl3 = cl1 + cl2;
  fast_two_sum(ch, cl3, zh, zl);
  return {zh, zl};
}

}  // namespace molar::predicates::expansion
