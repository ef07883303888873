#include "exact/predicates.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <cmath>
#include <stdexcept>

namespace topomap::exact {
namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;

Sign to_sign(CGAL::Orientation o) {
  return o == CGAL::LEFT_TURN ? Sign::Positive : o == CGAL::RIGHT_TURN ? Sign::Negative : Sign::Zero;
}
}  // namespace

Sign orient2d_exact(const Point2& a, const Point2& b, const Point2& c) {
  return to_sign(CGAL::orientation(K::Point_2(a.x, a.y), K::Point_2(b.x, b.y), K::Point_2(c.x, c.y)));
}

Rational twice_signed_area(const RationalPoint2& a, const RationalPoint2& b,
                           const RationalPoint2& c) {
  Rational r = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
  r.canonicalize();
  return r;
}

Sign orient2d(const RationalPoint2& a, const RationalPoint2& b, const RationalPoint2& c) {
  const int s = sgn(twice_signed_area(a, b, c));
  return s > 0 ? Sign::Positive : s < 0 ? Sign::Negative : Sign::Zero;
}

bool collinear3(const Point3& a, const Point3& b, const Point3& c) {
  return CGAL::collinear(K::Point_3(a[0], a[1], a[2]), K::Point_3(b[0], b[1], b[2]),
                         K::Point_3(c[0], c[1], c[2]));
}

Rational to_rational(double d) {
  if (!std::isfinite(d)) throw std::invalid_argument("to_rational: non-finite double");
  Rational r(d);  // mpq_set_d is exact for finite doubles
  r.canonicalize();
  return r;
}

}  // namespace topomap::exact
