#define BOOST_TEST_MODULE exact_predicates
#include <boost/test/unit_test.hpp>

#include "exact/predicates.h"

#include <cmath>
#include <cstdint>
#include <iostream>
#include <random>

using namespace topomap::exact;

namespace {
RationalPoint2 rat(const Point2& p) { return {to_rational(p.x), to_rational(p.y)}; }
}  // namespace

BOOST_AUTO_TEST_SUITE(predicates)

BOOST_AUTO_TEST_CASE(orient2d_basic_signs) {
  BOOST_TEST((orient2d(Point2{0, 0}, Point2{1, 0}, Point2{0, 1}) == Sign::Positive));
  BOOST_TEST((orient2d(Point2{0, 0}, Point2{0, 1}, Point2{1, 0}) == Sign::Negative));
  BOOST_TEST((orient2d(Point2{0, 0}, Point2{1, 1}, Point2{3, 3}) == Sign::Zero));
}

// Kettner et al., "Classroom examples of robustness problems in geometric computations": the
// 256 x 256 doubles next to (0.5, 0.5) against the line through (12, 12) and (24, 24). Plain
// double evaluation gets many signs wrong; the exact predicate must match rational arithmetic.
BOOST_AUTO_TEST_CASE(orient2d_is_exact_where_naive_double_fails) {
  const Point2 q{12, 12}, r{24, 24};
  int naive_wrong = 0, zero = 0;
  for (int i = 0; i < 256; ++i) {
    for (int j = 0; j < 256; ++j) {
      const Point2 p{0.5 + std::ldexp(i, -53), 0.5 + std::ldexp(j, -53)};
      const Sign truth = orient2d(rat(p), rat(q), rat(r));
      BOOST_TEST_REQUIRE((orient2d(p, q, r) == truth), "at (" << i << ", " << j << ")");
      const double naive = (q.x - p.x) * (r.y - p.y) - (q.y - p.y) * (r.x - p.x);
      const Sign naive_sign = naive > 0 ? Sign::Positive : naive < 0 ? Sign::Negative : Sign::Zero;
      naive_wrong += naive_sign != truth;
      zero += truth == Sign::Zero;
    }
  }
  BOOST_TEST(zero == 256);          // exactly the diagonal i == j is collinear
  BOOST_TEST(naive_wrong > 1000);   // the fixture really defeats plain doubles
}

BOOST_AUTO_TEST_CASE(double_and_rational_predicates_agree_on_near_degenerate_input) {
  const std::uint32_t seed = std::random_device{}();
  std::cout << "seed " << seed << '\n';
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  std::uniform_int_distribution<int> ulps(-3, 3);
  int zeros = 0;
  for (int i = 0; i < 20000; ++i) {
    const Point2 a{u(rng), u(rng)}, b{u(rng), u(rng)};
    const double t = u(rng);
    Point2 c{a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)};  // rounded onto the line
    for (int k = ulps(rng); k != 0; k += k > 0 ? -1 : 1) c.y = std::nextafter(c.y, k > 0 ? 2.0 : -2.0);
    const Sign fast = orient2d(a, b, c);
    const Sign slow = orient2d(rat(a), rat(b), rat(c));
    BOOST_TEST_REQUIRE((fast == slow), "seed " << seed << " case " << i);
    zeros += fast == Sign::Zero;
  }
  BOOST_TEST_MESSAGE("exactly collinear cases: " << zeros);
}

BOOST_AUTO_TEST_CASE(collinear3_decides_exactly) {
  const Point3 a{1, 0, 0}, b{0, 1, 0};
  const double e = std::ldexp(1.0, -40);
  BOOST_TEST(collinear3(a, b, {0.5 + e, 0.5 - e, 0}));
  BOOST_TEST(!collinear3(a, b, {0.5 + e, 0.5 - e + std::ldexp(1.0, -53), 0}));
  BOOST_TEST(!collinear3(a, b, {0.5, 0.5, std::ldexp(1.0, -1000)}));
  BOOST_TEST(collinear3(a, a, b));
}

BOOST_AUTO_TEST_CASE(twice_signed_area_is_exact) {
  const RationalPoint2 a{Rational(0), Rational(0)}, b{Rational(1, 3), Rational(0)},
      c{Rational(0), Rational(1, 7)};
  BOOST_TEST(twice_signed_area(a, b, c) == Rational(1, 21));
  BOOST_TEST(to_rational(0.1) != Rational(1, 10));  // 0.1 is not a decimal tenth in binary
  BOOST_TEST(to_rational(0.1) == Rational(3602879701896397, 36028797018963968));
  BOOST_CHECK_THROW(to_rational(std::nan("")), std::invalid_argument);
}

BOOST_AUTO_TEST_SUITE_END()
