#include "molar/predicates/exact.hpp"

#include <boost/multiprecision/gmp.hpp>

#include "molar/predicates/determinants.hpp"

namespace molar::predicates {
namespace {
using Rational = boost::multiprecision::mpq_rational;

Sign sign_of_rational(const Rational& r) {
  const int s = r.sign();
  return s > 0 ? Sign::positive : (s < 0 ? Sign::negative : Sign::zero);
}
}  // namespace

namespace exact_detail {
Sign orient2d(const double* a, const double* b, const double* c) {
  return sign_of_rational(det::orient2d<Rational>(a, b, c));
}
Sign incircle(const double* a, const double* b, const double* c, const double* d) {
  return sign_of_rational(det::incircle<Rational>(a, b, c, d));
}
Sign orient3d(const double* a, const double* b, const double* c, const double* d) {
  return -sign_of_rational(det::orient3d<Rational>(a, b, c, d));
}
Sign insphere(const double* a, const double* b, const double* c, const double* d, const double* e) {
  return -sign_of_rational(det::insphere<Rational>(a, b, c, d, e));
}
Sign lifted_incircle(const double* a, const double* b, const double* c, const double* d, int i, int j) {
  return sign_of_rational(det::lifted_incircle<Rational>(a, b, c, d, i, j));
}
}  // namespace exact_detail

Sign Exact::orient2d(const double* a, const double* b, const double* c) {
  const Sign s = exact_detail::orient2d(a, b, c);
  record(stats(), Predicate::orient2d, 0, s);
  return s;
}
Sign Exact::incircle(const double* a, const double* b, const double* c, const double* d) {
  const Sign s = exact_detail::incircle(a, b, c, d);
  record(stats(), Predicate::incircle, 0, s);
  return s;
}
Sign Exact::orient3d(const double* a, const double* b, const double* c, const double* d) {
  const Sign s = exact_detail::orient3d(a, b, c, d);
  record(stats(), Predicate::orient3d, 0, s);
  return s;
}
Sign Exact::insphere(const double* a, const double* b, const double* c, const double* d, const double* e) {
  const Sign s = exact_detail::insphere(a, b, c, d, e);
  record(stats(), Predicate::insphere, 0, s);
  return s;
}
Sign Exact::lifted_incircle(const double* a, const double* b, const double* c, const double* d, int i,
                            int j) {
  const Sign s = exact_detail::lifted_incircle(a, b, c, d, i, j);
  record(stats(), lifted_incircle_kind, 0, s);
  return s;
}

}  // namespace molar::predicates
