#include "param/polygon_domain.h"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace topomap::param {

std::vector<int> canonical_letters(int genus) {
  std::vector<int> w;
  for (int i = 0; i < genus; ++i)
    for (int x : {2 * i + 1, 2 * i + 2, -(2 * i + 1), -(2 * i + 2)}) w.push_back(x);
  return w;
}

PolygonDomain polygon_domain(int genus) {
  if (genus < 1) throw std::invalid_argument("polygon_domain: genus " + std::to_string(genus) + " has no 4g-gon");
  PolygonDomain d;
  d.genus = genus;
  d.letters = canonical_letters(genus);
  if (genus == 1) {
    d.corners = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    return d;
  }
  const int n = 4 * genus;
  const double scale = std::ldexp(1.0, kCornerBits);
  // Side 0 horizontal at the bottom: corner k at angle -pi/2 - pi/n + 2 pi k / n.
  for (int k = 0; k < n; ++k) {
    const double angle = -std::numbers::pi / 2 - std::numbers::pi / n + 2 * std::numbers::pi * k / n;
    d.corners.push_back({std::nearbyint(std::cos(angle) * scale) / scale, std::nearbyint(std::sin(angle) * scale) / scale});
  }
  for (int k = 0; k < n; ++k)
    if (exact::orient2d(d.corner(k), d.corner(k + 1), d.corner(k + 2)) != exact::Sign::Positive)
      throw std::logic_error("polygon_domain: rounded corners are not strictly convex");
  return d;
}

std::size_t PolygonDomain::partner(std::size_t k) const {
  // Within each block x y x^-1 y^-1 the partner is two sides away.
  return k % 4 < 2 ? k + 2 : k - 2;
}

exact::Point2 PolygonDomain::side_point(std::size_t k, std::int64_t j) const {
  if (j < 0 || j > kParameterOne) throw std::invalid_argument("PolygonDomain::side_point: parameter out of [0, 1]");
  // Integers: corner c = C / 2^20 with |C| <= 2^20, so C * 2^30 + j * (D - C) has at most 52 bits
  // and the point is that integer times 2^-50, exactly.
  const double scale = std::ldexp(1.0, kCornerBits);
  auto coordinate = [&](double c0, double c1) {
    const auto a = static_cast<std::int64_t>(c0 * scale), b = static_cast<std::int64_t>(c1 * scale);
    const std::int64_t value = a * kParameterOne + j * (b - a);
    return std::ldexp(static_cast<double>(value), -(kCornerBits + kParameterBits));
  };
  const exact::Point2& p = corner(k);
  const exact::Point2& q = corner(k + 1);
  return {coordinate(p.x, q.x), coordinate(p.y, q.y)};
}

exact::RationalPoint2 PolygonDomain::exact_side_point(std::size_t k, const exact::Rational& t) const {
  const exact::Point2& p = corner(k);
  const exact::Point2& q = corner(k + 1);
  const exact::Rational px = exact::to_rational(p.x), py = exact::to_rational(p.y);
  exact::RationalPoint2 r{px + t * (exact::to_rational(q.x) - px), py + t * (exact::to_rational(q.y) - py)};
  r.x.canonicalize();
  r.y.canonicalize();
  return r;
}

exact::Rational PolygonDomain::twice_area() const {
  exact::Rational a = 0;
  for (std::size_t k = 0; k < sides(); ++k) {
    const exact::Point2& p = corner(k);
    const exact::Point2& q = corner(k + 1);
    a += exact::to_rational(p.x) * exact::to_rational(q.y) - exact::to_rational(p.y) * exact::to_rational(q.x);
  }
  return a;
}

}  // namespace topomap::param
