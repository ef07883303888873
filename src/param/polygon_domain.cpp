#include "param/polygon_domain.h"

#include <algorithm>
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

namespace {

// Partners and corner classes from the letters; genus and boundaries from Euler's formula of the
// gluing. Boundary sides (letters >= kBoundaryLetter) have no partner.
void pair_sides(PolygonDomain& d) {
  const std::size_t n = d.letters.size();
  d.partners.assign(n, PolygonDomain::kNoPartner);
  std::size_t paired = 0, unpaired = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const int l = d.letters[k];
    if (l == 0 || l <= -kBoundaryLetter) throw std::invalid_argument("polygon_domain: bad letter " + std::to_string(l));
    if (is_boundary_letter(l)) {
      if (std::count(d.letters.begin(), d.letters.end(), l) != 1) throw std::invalid_argument("polygon_domain: a boundary letter occurs twice");
      ++unpaired;
      continue;
    }
    for (std::size_t i = 0; i < n; ++i)
      if (d.letters[i] == -l) {
        if (d.partners[k] != PolygonDomain::kNoPartner) throw std::invalid_argument("polygon_domain: a letter occurs twice");
        d.partners[k] = i;
      }
    if (d.partners[k] == PolygonDomain::kNoPartner) throw std::invalid_argument("polygon_domain: a side has no partner");
    ++paired;
  }
  // Gluing side k to its partner p (reversed): corner k (start of k) meets corner p + 1 (end of p),
  // corner k + 1 meets corner p.
  std::vector<std::size_t> up(n);
  for (std::size_t k = 0; k < n; ++k) up[k] = k;
  auto find = [&](std::size_t x) {
    while (up[x] != x) x = up[x] = up[up[x]];
    return x;
  };
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t p = d.partners[k];
    if (p == PolygonDomain::kNoPartner) continue;
    up[find(k)] = find((p + 1) % n);
    up[find((k + 1) % n)] = find(p);
  }
  d.corner_class.assign(n, PolygonDomain::kNoPartner);
  std::vector<std::size_t> class_of_root(n, PolygonDomain::kNoPartner);
  std::size_t classes = 0;
  for (std::size_t k = 0; k < n; ++k) {
    std::size_t& c = class_of_root[find(k)];
    if (c == PolygonDomain::kNoPartner) c = classes++;
    d.corner_class[k] = c;
  }
  // Boundary cycles of the glued surface: each is a chain of boundary sides joined at corners.
  std::vector<char> seen(n, 0);
  d.boundaries = 0;
  for (std::size_t k = 0; k < n; ++k) {
    if (!is_boundary_letter(d.letters[k]) || seen[k]) continue;
    ++d.boundaries;
    // Follow: the boundary side starting at the class of corner k + 1.
    for (std::size_t s = k; !seen[s];) {
      seen[s] = 1;
      std::size_t next = s;
      for (std::size_t i = 0; i < n; ++i)
        if (is_boundary_letter(d.letters[i]) && d.corner_class[i] == d.corner_class[(s + 1) % n]) next = i;
      s = next;
    }
  }
  const long chi = static_cast<long>(classes) - static_cast<long>(paired / 2 + unpaired) + 1;
  d.genus = static_cast<int>((2 - chi - static_cast<long>(d.boundaries)) / 2);
}

void regular_corners(PolygonDomain& d, int n) {
  const double scale = std::ldexp(1.0, kCornerBits);
  // Side 0 horizontal at the bottom: corner k at angle -pi/2 - pi/n + 2 pi k / n.
  for (int k = 0; k < n; ++k) {
    const double angle = -std::numbers::pi / 2 - std::numbers::pi / n + 2 * std::numbers::pi * k / n;
    d.corners.push_back({std::nearbyint(std::cos(angle) * scale) / scale, std::nearbyint(std::sin(angle) * scale) / scale});
  }
  for (int k = 0; k < n; ++k)
    if (exact::orient2d(d.corner(k), d.corner(k + 1), d.corner(k + 2)) != exact::Sign::Positive)
      throw std::logic_error("polygon_domain: rounded corners are not strictly convex");
}

}  // namespace

PolygonDomain polygon_domain(int genus) {
  if (genus < 1) throw std::invalid_argument("polygon_domain: genus " + std::to_string(genus) + " has no 4g-gon");
  PolygonDomain d;
  d.letters = canonical_letters(genus);
  pair_sides(d);
  if (genus == 1) {
    d.corners = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    return d;
  }
  regular_corners(d, 4 * genus);
  return d;
}

PolygonDomain word_domain(const std::vector<int>& letters) {
  if (letters.size() < 3) throw std::invalid_argument("word_domain: a polygon needs at least 3 sides");
  if (letters.size() > 512) throw std::invalid_argument("word_domain: more than 512 sides");
  PolygonDomain d;
  d.letters = letters;
  pair_sides(d);
  regular_corners(d, static_cast<int>(letters.size()));
  return d;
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
