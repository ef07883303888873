#define BOOST_TEST_MODULE precise_laplacian
#include <boost/test/unit_test.hpp>

#include "exact/precise_laplacian.h"
#include "support/test_cases.h"

#include <cmath>
#include <random>

using namespace topomap;
using namespace topomap::exact;

namespace {

// Gaussian elimination in rationals, for comparison: the exact solution's x coordinates.
std::vector<Rational> rational_solve(const LaplacianProblem& p) {
  const std::size_t n = p.unknowns.size();
  std::vector<std::vector<Rational>> a(n, std::vector<Rational>(n + 1, 0));
  for (std::size_t i = 0; i < n; ++i) {
    for (const auto& u : p.unknowns[i]) {
      a[i][i] += to_rational(u.weight);
      a[i][u.index] -= to_rational(u.weight);
    }
    for (const auto& k : p.knowns[i]) {
      a[i][i] += to_rational(k.weight);
      a[i][n] += to_rational(k.weight) * to_rational(k.value.x);
    }
  }
  for (std::size_t c = 0; c < n; ++c)
    for (std::size_t r = c + 1; r < n; ++r) {
      if (a[r][c] == 0) continue;
      const Rational f = a[r][c] / a[c][c];
      for (std::size_t k = c; k <= n; ++k) a[r][k] -= f * a[c][k];
    }
  std::vector<Rational> x(n);
  for (std::size_t r = n; r-- > 0;) {
    Rational s = a[r][n];
    for (std::size_t k = r + 1; k < n; ++k) s -= a[r][k] * x[k];
    x[r] = s / a[r][r];
  }
  return x;
}

}  // namespace

BOOST_AUTO_TEST_SUITE(precise_laplacian_suite)

BOOST_AUTO_TEST_CASE(a_path_interpolates_linearly) {
  // 0 - x1 - ... - x9 - 10 with unit weights: x_i = i exactly.
  LaplacianProblem p;
  p.unknowns.resize(9);
  p.knowns.resize(9);
  for (std::uint32_t i = 0; i < 9; ++i) {
    if (i > 0) p.unknowns[i].push_back({i - 1, 1.0});
    if (i < 8) p.unknowns[i].push_back({i + 1, 1.0});
  }
  p.knowns[0].push_back({1.0, {0, 5}});
  p.knowns[8].push_back({1.0, {10, 5}});
  const auto x = solve_laplacian_precisely(p);
  for (std::size_t i = 0; i < 9; ++i) {
    BOOST_TEST(x[i].x == static_cast<double>(i + 1));
    BOOST_TEST(x[i].y == 5.0);
  }
}

BOOST_AUTO_TEST_CASE(weights_over_forty_orders_of_magnitude_match_the_rational_solution) {
  std::mt19937 rng(fixtures::run_seed());
  std::uniform_int_distribution<int> exponent(-70, 70);
  std::uniform_real_distribution<double> u(0.5, 1.0), value(-1, 1);
  for (int trial = 0; trial < 20; ++trial) {
    const std::uint32_t n = 12;
    LaplacianProblem p;
    p.unknowns.resize(n);
    p.knowns.resize(n);
    auto link = [&](std::uint32_t i, std::uint32_t j) {
      const double w = std::ldexp(u(rng), exponent(rng));
      p.unknowns[i].push_back({j, w});
      p.unknowns[j].push_back({i, w});
    };
    for (std::uint32_t i = 0; i + 1 < n; ++i) link(i, i + 1);
    for (std::uint32_t i = 0; i + 3 < n; i += 2) link(i, i + 3);
    p.knowns[0].push_back({std::ldexp(u(rng), exponent(rng)), {value(rng), value(rng)}});
    p.knowns[n - 1].push_back({std::ldexp(u(rng), exponent(rng)), {value(rng), value(rng)}});
    p.knowns[n / 2].push_back({std::ldexp(u(rng), exponent(rng)), {value(rng), value(rng)}});
    const auto x = solve_laplacian_precisely(p, 512);
    const auto exact = rational_solve(p);
    for (std::size_t i = 0; i < n; ++i) {
      // The nearest double (512 bits leave a margin far beyond this system's condition).
      Rational err = to_rational(x[i].x) - exact[i], bound = exact[i];
      if (err < 0) err = -err;
      if (bound < 0) bound = -bound;
      mpq_div_2exp(bound.get_mpq_t(), bound.get_mpq_t(), 52);
      BOOST_TEST_REQUIRE(err <= bound, "trial " << trial << " unknown " << i);
    }
  }
}

BOOST_AUTO_TEST_CASE(an_indefinite_system_is_refused) {
  LaplacianProblem p;
  p.unknowns = {{{1, -3.0}}, {{0, -3.0}}};
  p.knowns = {{{1.0, {0, 0}}}, {{1.0, {1, 1}}}};
  BOOST_CHECK_THROW(solve_laplacian_precisely(p), std::runtime_error);
}

BOOST_AUTO_TEST_SUITE_END()
