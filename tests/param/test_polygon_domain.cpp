#define BOOST_TEST_MODULE polygon_domain
#include <boost/test/unit_test.hpp>

#include "param/polygon_domain.h"
#include "support/test_cases.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

using namespace topomap;
using namespace topomap::param;
using exact::Rational;

namespace {
Rational q(double d) { return exact::to_rational(d); }
}  // namespace

BOOST_AUTO_TEST_SUITE(polygon_domain_suite)

BOOST_AUTO_TEST_CASE(genus_one_is_the_unit_square) {
  const PolygonDomain d = polygon_domain(1);
  BOOST_TEST_REQUIRE(d.sides() == 4u);
  const double expected[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  for (int k = 0; k < 4; ++k) {
    BOOST_TEST(d.corners[k].x == expected[k][0]);
    BOOST_TEST(d.corners[k].y == expected[k][1]);
  }
  BOOST_TEST(d.twice_area() == 2);
  // a1 along the bottom, a1^-1 along the top: the pairing t -> 1 - t is the translation by (0, 1).
  for (std::int64_t j : {std::int64_t{0}, std::int64_t{12345}, kParameterOne / 3, kParameterOne}) {
    const exact::Point2 p = d.side_point(0, j), r = d.side_point(2, kParameterOne - j);
    BOOST_TEST(r.x == p.x);
    BOOST_TEST(r.y == p.y + 1);
  }
}

BOOST_AUTO_TEST_CASE(regular_polygons_are_exact_convex_and_nearly_regular) {
  for (int g = 2; g <= 8; ++g) {
    const PolygonDomain d = polygon_domain(g);
    const std::size_t n = 4 * static_cast<std::size_t>(g);
    BOOST_TEST_REQUIRE(d.sides() == n);
    Rational shoelace = 0;
    for (std::size_t k = 0; k < n; ++k) {
      const exact::Point2 &p = d.corner(k), &r = d.corner(k + 1);
      // On the 2^-20 grid, within 2^-21 of the regular polygon's corner.
      for (double c : {p.x, p.y}) BOOST_TEST(std::ldexp(c, kCornerBits) == std::nearbyint(std::ldexp(c, kCornerBits)));
      const double angle = -std::numbers::pi / 2 - std::numbers::pi / static_cast<double>(n) + 2 * std::numbers::pi * static_cast<double>(k) / static_cast<double>(n);
      BOOST_TEST(std::fabs(p.x - std::cos(angle)) <= std::ldexp(1.0, -21) + 1e-15);
      BOOST_TEST(std::fabs(p.y - std::sin(angle)) <= std::ldexp(1.0, -21) + 1e-15);
      BOOST_TEST((exact::orient2d(p, r, d.corner(k + 2)) == exact::Sign::Positive), "convex at corner " << k + 1);
      shoelace += q(p.x) * q(r.y) - q(p.y) * q(r.x);
    }
    BOOST_TEST(d.twice_area() == shoelace);
    BOOST_TEST(d.corner(0).y == d.corner(1).y, "side 0 is horizontal");
  }
}

BOOST_AUTO_TEST_CASE(letters_read_the_canonical_word_and_partners_invert) {
  for (int g = 1; g <= 5; ++g) {
    const PolygonDomain d = polygon_domain(g);
    for (std::size_t k = 0; k < d.sides(); ++k) {
      const int block = static_cast<int>(k / 4), pos = static_cast<int>(k % 4);
      const int expected = (pos % 2 == 0 ? 2 * block + 1 : 2 * block + 2) * (pos < 2 ? 1 : -1);
      BOOST_TEST(d.letters[k] == expected);
      BOOST_TEST(d.letters[d.partner(k)] == -d.letters[k]);
      BOOST_TEST(d.partner(d.partner(k)) == k);
    }
  }
}

BOOST_AUTO_TEST_CASE(side_points_are_exact_doubles_on_their_side) {
  std::mt19937_64 rng(fixtures::run_seed());
  std::uniform_int_distribution<std::int64_t> param(0, kParameterOne);
  for (int g = 1; g <= 6; ++g) {
    const PolygonDomain d = polygon_domain(g);
    for (std::size_t k = 0; k < d.sides(); ++k) {
      BOOST_TEST(d.side_point(k, 0).x == d.corner(k).x);
      BOOST_TEST(d.side_point(k, 0).y == d.corner(k).y);
      BOOST_TEST(d.side_point(k, kParameterOne).x == d.corner(k + 1).x);
      BOOST_TEST(d.side_point(k, kParameterOne).y == d.corner(k + 1).y);
      for (int i = 0; i < 200; ++i) {
        const std::int64_t j = param(rng);
        Rational t(static_cast<long>(j));
        mpq_div_2exp(t.get_mpq_t(), t.get_mpq_t(), kParameterBits);
        const exact::Point2 p = d.side_point(k, j);
        // Independent: the rational point c_k + t (c_k+1 - c_k), computed here.
        const Rational x = q(d.corner(k).x) + t * (q(d.corner(k + 1).x) - q(d.corner(k).x));
        const Rational y = q(d.corner(k).y) + t * (q(d.corner(k + 1).y) - q(d.corner(k).y));
        BOOST_TEST_REQUIRE(q(p.x) == x, "genus " << g << " side " << k << " j " << j);
        BOOST_TEST_REQUIRE(q(p.y) == y);
        const exact::RationalPoint2 e = d.exact_side_point(k, t);
        BOOST_TEST(e.x == x);
        BOOST_TEST(e.y == y);
        BOOST_TEST((exact::orient2d(d.corner(k), d.corner(k + 1), p) == exact::Sign::Zero));
      }
    }
  }
}

BOOST_AUTO_TEST_CASE(bad_arguments_throw) {
  BOOST_CHECK_THROW(polygon_domain(0), std::invalid_argument);
  BOOST_CHECK_THROW(polygon_domain(-3), std::invalid_argument);
  const PolygonDomain d = polygon_domain(2);
  BOOST_CHECK_THROW(d.side_point(0, -1), std::invalid_argument);
  BOOST_CHECK_THROW(d.side_point(0, kParameterOne + 1), std::invalid_argument);
}

BOOST_AUTO_TEST_CASE(canonical_domains_pair_sides_and_glue_all_corners_to_one_point) {
  for (int g = 1; g <= 5; ++g) {
    const PolygonDomain d = polygon_domain(g);
    BOOST_TEST(d.genus == g);
    BOOST_TEST(d.boundaries == 0u);
    for (std::size_t k = 0; k < d.sides(); ++k) {
      BOOST_TEST(d.letters[d.partner(k)] == -d.letters[k]);
      BOOST_TEST(d.partner(d.partner(k)) == k);
      BOOST_TEST(d.corner_class[k] == 0u);  // every corner is the base vertex
    }
  }
}

BOOST_AUTO_TEST_CASE(word_domains_of_cut_trees) {
  // A sphere cut along a path of m edges-paths 1..m: the word 1 2 .. m -m .. -1, genus 0, and
  // m + 1 points (the tree's vertices) as corner classes.
  for (int m = 2; m <= 15; ++m) {
    std::vector<int> w;
    for (int i = 1; i <= m; ++i) w.push_back(i);
    for (int i = m; i >= 1; --i) w.push_back(-i);
    const PolygonDomain d = word_domain(w);
    BOOST_TEST(d.sides() == 2u * static_cast<std::size_t>(m));
    BOOST_TEST(d.genus == 0);
    BOOST_TEST(d.boundaries == 0u);
    std::size_t classes = 0;
    for (std::size_t c : d.corner_class) classes = std::max(classes, c + 1);
    BOOST_TEST(classes == static_cast<std::size_t>(m + 1));
    // The leaf at the far end (corner m) is alone; an inner tree vertex joins two corners.
    BOOST_TEST(std::count(d.corner_class.begin(), d.corner_class.end(), d.corner_class[static_cast<std::size_t>(m)]) == 1);
    BOOST_TEST(d.corner_class[1] == d.corner_class[2u * static_cast<std::size_t>(m) - 1]);
    for (std::size_t k = 0; k < d.sides(); ++k)
      BOOST_TEST((exact::orient2d(d.corner(k), d.corner(k + 1), d.corner(k + 2)) == exact::Sign::Positive));
  }
  // The canonical word through word_domain gives the same pairing as polygon_domain.
  const PolygonDomain c = word_domain(canonical_letters(3)), p = polygon_domain(3);
  BOOST_TEST(c.genus == 3);
  BOOST_TEST(c.partners == p.partners);
  BOOST_TEST(c.corner_class == p.corner_class);
  // A tree attached to one boundary: B 1 2 -2 -1 is a disk (genus 0, one boundary).
  const PolygonDomain b = word_domain({kBoundaryLetter, 1, 2, -2, -1});
  BOOST_TEST(b.genus == 0);
  BOOST_TEST(b.boundaries == 1u);
  BOOST_TEST(b.partner(0) == PolygonDomain::kNoPartner);
  BOOST_TEST(b.corner_class[0] == b.corner_class[1]);  // the boundary side starts and ends where the tree meets it
  // A torus with a boundary: a b a^-1 b^-1 B.
  const PolygonDomain t = word_domain({1, 2, -1, -2, kBoundaryLetter});
  BOOST_TEST(t.genus == 1);
  BOOST_TEST(t.boundaries == 1u);
}

BOOST_AUTO_TEST_CASE(bad_words_throw) {
  BOOST_CHECK_THROW(word_domain({1, -1}), std::invalid_argument);               // two sides
  BOOST_CHECK_THROW(word_domain({1, 2, -1}), std::invalid_argument);            // 2 has no partner
  BOOST_CHECK_THROW(word_domain({1, 1, -1, -1}), std::invalid_argument);        // a letter twice
  BOOST_CHECK_THROW(word_domain({1, 0, -1}), std::invalid_argument);            // letter 0
  BOOST_CHECK_THROW(word_domain({kBoundaryLetter, kBoundaryLetter, 1, -1}), std::invalid_argument);
  BOOST_CHECK_THROW(word_domain(std::vector<int>(600, 1)), std::invalid_argument);
}

BOOST_AUTO_TEST_SUITE_END()
