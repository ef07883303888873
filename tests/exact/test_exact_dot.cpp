#define BOOST_TEST_MODULE exact_dot
#include <boost/test/unit_test.hpp>

#include "exact/exact_dot.h"
#include "exact/predicates.h"
#include "support/test_cases.h"

#include <cmath>
#include <random>
#include <vector>

using namespace topomap;
using namespace topomap::exact;

namespace {
Rational exact_value(const std::vector<double>& a, const std::vector<double>& b) {
  Rational s = 0;
  for (std::size_t k = 0; k < a.size(); ++k) s += to_rational(a[k]) * to_rational(b[k]);
  return s;
}
// |rounded - exact| <= 2^-50 |exact|: checked in rationals.
bool close(double rounded, const Rational& exact) {
  Rational err = to_rational(rounded) - exact;
  if (err < 0) err = -err;
  Rational bound = exact < 0 ? Rational(-exact) : exact;
  mpq_div_2exp(bound.get_mpq_t(), bound.get_mpq_t(), 50);
  return err <= bound;
}
}  // namespace

BOOST_AUTO_TEST_SUITE(exact_dot_suite)

BOOST_AUTO_TEST_CASE(catastrophic_cancellation_is_exact) {
  // 1e16 * 1 + 1 * 1 - 1e16 * 1: naive evaluation gives 0 or 2.
  const std::vector<double> a = {1e16, 1.0, -1e16}, b = {1.0, 1.0, 1.0};
  BOOST_TEST(rounded_dot(a, b) == 1.0);
  // (1 + 2^-30)^2 - 1 - 2^-29 = 2^-60, invisible to a double product.
  const double x = 1 + std::ldexp(1.0, -30);
  const std::vector<double> c = {x, -1.0, -std::ldexp(1.0, -29)}, d = {x, 1.0, 1.0};
  BOOST_TEST(rounded_dot(c, d) == std::ldexp(1.0, -60));
  BOOST_TEST(rounded_dot(std::vector<double>{}, std::vector<double>{}) == 0.0);
}

BOOST_AUTO_TEST_CASE(random_ill_conditioned_sums_match_rationals) {
  std::mt19937_64 rng(fixtures::run_seed());
  std::uniform_real_distribution<double> u(-1, 1);
  std::uniform_int_distribution<int> e(-60, 60);
  for (int trial = 0; trial < 2000; ++trial) {
    const std::size_t n = 2 + trial % 14;
    std::vector<double> a, b;
    for (std::size_t k = 0; k < n; ++k) {
      a.push_back(std::ldexp(u(rng), e(rng)));
      b.push_back(std::ldexp(u(rng), e(rng)));
    }
    // Make it cancel: append the negated rounded naive sum as one more product.
    double naive = 0;
    for (std::size_t k = 0; k < n; ++k) naive += a[k] * b[k];
    a.push_back(-naive);
    b.push_back(1.0);
    const Rational exact = exact_value(a, b);
    const double r = rounded_dot(a, b);
    BOOST_TEST_REQUIRE(close(r, exact), "trial " << trial);
    BOOST_TEST_REQUIRE((r > 0) == (exact > 0));
    BOOST_TEST_REQUIRE((r == 0) == (exact == 0));
  }
}

BOOST_AUTO_TEST_CASE(underflow_and_overflow_ranges_fall_back_to_rationals) {
  const double tiny = std::ldexp(1.0, -1000), huge = std::ldexp(1.0, 1000);
  const std::vector<double> a = {tiny, tiny, -tiny}, b = {std::ldexp(1.0, -70), 3.0, 3.0};
  BOOST_TEST(close(rounded_dot(a, b), exact_value(a, b)));
  const std::vector<double> c = {huge, -huge, 1.0}, d = {std::ldexp(1.0, 20), std::ldexp(1.0, 20), 1.0};
  BOOST_TEST(rounded_dot(c, d) == 1.0);
  BOOST_CHECK_THROW(rounded_dot(std::vector<double>{1.0}, std::vector<double>{}), std::invalid_argument);
}

BOOST_AUTO_TEST_SUITE_END()
