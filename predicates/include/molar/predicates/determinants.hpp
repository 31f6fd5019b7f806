#pragma once
/// \file determinants.hpp
/// The predicate determinants written once over a number type `T`, so that the `floating` backend
/// (T = double) and the `exact` backend (T = GMP rational) evaluate literally the same formula.
///
/// The formulas are those of Shewchuk (1997), §4 (stage A): coordinates are first translated so the
/// last argument is the origin, which is what makes translated inputs as accurate as untranslated
/// ones. They return *Shewchuk's* signs; the molar signs of sign.hpp are applied by the callers
/// (orient3d and insphere are negated, see sign.hpp).
namespace molar::predicates::det {

/// det[a−c, b−c]: positive for counter-clockwise a, b, c.
template <class T>
T orient2d(const double* a, const double* b, const double* c) {
  const T acx = T(a[0]) - T(c[0]), bcx = T(b[0]) - T(c[0]);
  const T acy = T(a[1]) - T(c[1]), bcy = T(b[1]) - T(c[1]);
  return acx * bcy - acy * bcx;
}

/// Shewchuk's incircle: positive when d is inside the circle of counter-clockwise a, b, c.
template <class T>
T incircle(const double* a, const double* b, const double* c, const double* d) {
  const T adx = T(a[0]) - T(d[0]), ady = T(a[1]) - T(d[1]);
  const T bdx = T(b[0]) - T(d[0]), bdy = T(b[1]) - T(d[1]);
  const T cdx = T(c[0]) - T(d[0]), cdy = T(c[1]) - T(d[1]);
  const T alift = adx * adx + ady * ady;
  const T blift = bdx * bdx + bdy * bdy;
  const T clift = cdx * cdx + cdy * cdy;
  return alift * (bdx * cdy - cdx * bdy) + blift * (cdx * ady - adx * cdy) + clift * (adx * bdy - bdx * ady);
}

/// Shewchuk's orient3d, det[a−d, b−d, c−d] (the negative of molar's orient3d).
template <class T>
T orient3d(const double* a, const double* b, const double* c, const double* d) {
  const T adx = T(a[0]) - T(d[0]), ady = T(a[1]) - T(d[1]), adz = T(a[2]) - T(d[2]);
  const T bdx = T(b[0]) - T(d[0]), bdy = T(b[1]) - T(d[1]), bdz = T(b[2]) - T(d[2]);
  const T cdx = T(c[0]) - T(d[0]), cdy = T(c[1]) - T(d[1]), cdz = T(c[2]) - T(d[2]);
  return adx * (bdy * cdz - bdz * cdy) + bdx * (cdy * adz - cdz * ady) + cdx * (ady * bdz - adz * bdy);
}

/// Shewchuk's insphere (the negative of molar's insphere): positive when e is inside the sphere
/// of a, b, c, d with det[a−d, b−d, c−d] > 0.
template <class T>
T insphere(const double* a, const double* b, const double* c, const double* d, const double* e) {
  const T aex = T(a[0]) - T(e[0]), aey = T(a[1]) - T(e[1]), aez = T(a[2]) - T(e[2]);
  const T bex = T(b[0]) - T(e[0]), bey = T(b[1]) - T(e[1]), bez = T(b[2]) - T(e[2]);
  const T cex = T(c[0]) - T(e[0]), cey = T(c[1]) - T(e[1]), cez = T(c[2]) - T(e[2]);
  const T dex = T(d[0]) - T(e[0]), dey = T(d[1]) - T(e[1]), dez = T(d[2]) - T(e[2]);
  const T ab = aex * bey - bex * aey, bc = bex * cey - cex * bey;
  const T cd = cex * dey - dex * cey, da = dex * aey - aex * dey;
  const T ac = aex * cey - cex * aey, bd = bex * dey - dex * bey;
  const T abc = aez * bc - bez * ac + cez * ab;
  const T bcd = bez * cd - cez * bd + dez * bc;
  const T cda = cez * da + dez * ac + aez * cd;
  const T dab = dez * ab + aez * bd + bez * da;
  const T alift = aex * aex + aey * aey + aez * aez;
  const T blift = bex * bex + bey * bey + bez * bez;
  const T clift = cex * cex + cey * cey + cez * cez;
  const T dlift = dex * dex + dey * dey + dez * dez;
  return (dlift * abc - clift * dab) + (blift * cda - alift * bcd);
}

/// In-circle test for four *coplanar* 3D points, projected on the coordinate axes (i, j) but
/// lifted with the full 3D squared distance. Because the points lie in a plane that is a graph over
/// the (i, j) plane, the 3D circle through a, b, c projects to the conic {lifted det = 0}, so the sign
/// is the 3D answer: positive when d is inside the circle and the projected a, b, c are
/// counter-clockwise. Callers multiply by that projected orientation.
template <class T>
T lifted_incircle(const double* a, const double* b, const double* c, const double* d, int i, int j) {
  const int k = 3 - i - j;
  const T adx = T(a[i]) - T(d[i]), ady = T(a[j]) - T(d[j]), adz = T(a[k]) - T(d[k]);
  const T bdx = T(b[i]) - T(d[i]), bdy = T(b[j]) - T(d[j]), bdz = T(b[k]) - T(d[k]);
  const T cdx = T(c[i]) - T(d[i]), cdy = T(c[j]) - T(d[j]), cdz = T(c[k]) - T(d[k]);
  const T alift = adx * adx + ady * ady + adz * adz;
  const T blift = bdx * bdx + bdy * bdy + bdz * bdz;
  const T clift = cdx * cdx + cdy * cdy + cdz * cdz;
  return alift * (bdx * cdy - cdx * bdy) + blift * (cdx * ady - adx * cdy) + clift * (adx * bdy - bdx * ady);
}

}  // namespace molar::predicates::det
