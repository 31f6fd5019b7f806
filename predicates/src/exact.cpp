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

Sign Exact::orient2d(const double* a, const double* b, const double* c) {
  const Sign s = sign_of_rational(det::orient2d<Rational>(a, b, c));
  record(stats(), Predicate::orient2d, 0, s);
  return s;
}
Sign Exact::incircle(const double* a, const double* b, const double* c, const double* d) {
  const Sign s = sign_of_rational(det::incircle<Rational>(a, b, c, d));
  record(stats(), Predicate::incircle, 0, s);
  return s;
}
Sign Exact::orient3d(const double* a, const double* b, const double* c, const double* d) {
  const Sign s = -sign_of_rational(det::orient3d<Rational>(a, b, c, d));
  record(stats(), Predicate::orient3d, 0, s);
  return s;
}
Sign Exact::insphere(const double* a, const double* b, const double* c, const double* d,
                     const double* e) {
  const Sign s = -sign_of_rational(det::insphere<Rational>(a, b, c, d, e));
  record(stats(), Predicate::insphere, 0, s);
  return s;
}
Sign Exact::lifted_incircle(const double* a, const double* b, const double* c, const double* d,
                            int i, int j) {
  return sign_of_rational(det::lifted_incircle<Rational>(a, b, c, d, i, j));
}

}  // namespace molar::predicates
