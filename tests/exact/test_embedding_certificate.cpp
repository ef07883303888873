#define BOOST_TEST_MODULE embedding_certificate
#include <boost/test/unit_test.hpp>

#include "exact/embedding_certificate.h"
#include "support/planar_fixtures.h"
#include "support/test_cases.h"

#include <algorithm>
#include <cmath>

using namespace topomap;
using namespace topomap::exact;

namespace {

const std::vector<Point2> kSquare = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};

// The unit square's boundary vertices counter-clockwise from (0, 0), with their side and t.
std::vector<BoundaryConstraint> square_boundary(const PlanarTriangulation& t) {
  struct Place {
    std::uint32_t v, side;
    double t;
  };
  std::vector<Place> places;
  for (std::uint32_t v = 0; v < t.points.size(); ++v) {
    const Point2& p = t.points[v];
    if (p.y == 0 && p.x < 1) places.push_back({v, 0, p.x});
    else if (p.x == 1 && p.y < 1) places.push_back({v, 1, p.y});
    else if (p.y == 1 && p.x > 0) places.push_back({v, 2, 1 - p.x});
    else if (p.x == 0 && p.y > 0) places.push_back({v, 3, 1 - p.y});
  }
  std::sort(places.begin(), places.end(), [](const Place& a, const Place& b) { return a.side != b.side ? a.side < b.side : a.t < b.t; });
  std::vector<BoundaryConstraint> out;
  for (const Place& p : places) {
    const Point2& x = t.points[p.v];
    // t exactly: the coordinate along the side (1 - c is exact for these grid values).
    const Rational c = p.side == 0 ? to_rational(x.x) : p.side == 1 ? to_rational(x.y) : p.side == 2 ? 1 - to_rational(x.x) : 1 - to_rational(x.y);
    out.push_back({p.v, p.side, c});
  }
  return out;
}

std::uint32_t interior_vertex(const PlanarTriangulation& t) {
  for (std::uint32_t v = 0; v < t.points.size(); ++v)
    if (t.points[v].x > 0.3 && t.points[v].x < 0.7 && t.points[v].y > 0.3 && t.points[v].y < 0.7) return v;
  return kNone;
}

}  // namespace

BOOST_AUTO_TEST_SUITE(embedding_certificate_suite)

BOOST_AUTO_TEST_CASE(grids_and_perturbed_grids_are_certified) {
  for (int n : {1, 2, 7, 16}) {
    const PlanarTriangulation t = fixtures::grid(n, n);
    const EmbeddingCertificate c = certify_embedding(t, kSquare, square_boundary(t));
    BOOST_TEST(c.valid(), c.describe());
    BOOST_TEST(c.twice_area_sum == 2);
    BOOST_TEST(c.triangles == 2u * n * n);
  }
  const PlanarTriangulation p = fixtures::perturb_interior(fixtures::grid(20, 20), fixtures::run_seed(), 0.3);
  BOOST_TEST(certify_embedding(p, kSquare, square_boundary(p)).valid());
}

BOOST_AUTO_TEST_CASE(a_fold_keeps_the_area_but_not_the_orientation) {
  PlanarTriangulation t = fixtures::grid(8, 8);
  const std::uint32_t v = interior_vertex(t);
  BOOST_TEST_REQUIRE(v != kNone);
  t.points[v].x += 0.3;  // past its neighbours: its star folds over
  const EmbeddingCertificate c = certify_embedding(t, kSquare, square_boundary(t));
  BOOST_TEST(!c.valid());
  BOOST_TEST(c.flipped > 0u);
  BOOST_TEST(c.disk);
  BOOST_TEST(c.area_matches, "signed areas still add up: only orientation catches a fold");
  BOOST_TEST(!c.bad_triangles.empty());
  BOOST_TEST(non_positive_triangles(t).size() == c.flipped + c.degenerate);
}

BOOST_AUTO_TEST_CASE(a_flat_triangle_is_degenerate) {
  PlanarTriangulation t = fixtures::grid(4, 4);  // spacing 1/4: vertex (1/4, 1/4) moved onto (0, 0)-(1/2, 1/2)?
  const std::uint32_t v = interior_vertex(t);
  BOOST_TEST_REQUIRE(v != kNone);
  // Put v exactly on the line through two neighbours of one of its triangles.
  for (std::size_t f = 0; f < t.triangles.size(); ++f) {
    const auto& tri = t.triangles[f];
    const auto it = std::find(tri.begin(), tri.end(), v);
    if (it == tri.end()) continue;
    const std::size_t i = static_cast<std::size_t>(it - tri.begin());
    const Point2 a = t.points[tri[(i + 1) % 3]], b = t.points[tri[(i + 2) % 3]];
    t.points[v] = {0.5 * (a.x + b.x), 0.5 * (a.y + b.y)};
    break;
  }
  const EmbeddingCertificate c = certify_embedding(t, kSquare, square_boundary(t));
  BOOST_TEST(c.degenerate >= 1u);
  BOOST_TEST(!c.valid());
}

BOOST_AUTO_TEST_CASE(boundary_one_ulp_off_its_side_is_caught) {
  PlanarTriangulation t = fixtures::grid(6, 6);
  std::vector<BoundaryConstraint> b = square_boundary(t);
  BOOST_TEST_REQUIRE(certify_embedding(t, kSquare, b).valid());
  // A vertex of side 0 moved by one ulp below the side.
  const std::uint32_t v = b[2].vertex;
  t.points[v].y = -std::numeric_limits<double>::denorm_min();
  const EmbeddingCertificate c = certify_embedding(t, kSquare, b);
  BOOST_TEST(c.off_polygon == 1u);
  BOOST_TEST(!c.valid());
  // On the side but at the wrong parameter.
  PlanarTriangulation u = fixtures::grid(6, 6);
  b[2].t += Rational(1, 1 << 20);
  BOOST_TEST(certify_embedding(u, kSquare, b).off_polygon == 1u);
}

BOOST_AUTO_TEST_CASE(boundary_order_and_combinatorics) {
  const PlanarTriangulation t = fixtures::grid(5, 5);
  std::vector<BoundaryConstraint> b = square_boundary(t);
  // Parameters out of order.
  std::vector<BoundaryConstraint> swapped = b;
  std::swap(swapped[1].t, swapped[2].t);
  BOOST_TEST(certify_embedding(t, kSquare, swapped).boundary_order > 0u);
  // The cycle started elsewhere than at corner 0.
  std::vector<BoundaryConstraint> rotated = b;
  std::rotate(rotated.begin(), rotated.begin() + 1, rotated.end());
  BOOST_TEST(!certify_embedding(t, kSquare, rotated).valid());
  // A hole: one triangle missing makes a second boundary.
  PlanarTriangulation holed = t;
  holed.triangles.erase(holed.triangles.begin() + 12);
  const EmbeddingCertificate h = certify_embedding(holed, kSquare, b);
  BOOST_TEST(!h.disk);
  BOOST_TEST(!h.area_matches);
  BOOST_TEST_MESSAGE(h.describe());
  // A triangle used twice.
  PlanarTriangulation doubled = t;
  doubled.triangles.push_back(t.triangles[3]);
  BOOST_TEST(!certify_embedding(doubled, kSquare, b).disk);
  // A vertex in no triangle; an index out of range.
  PlanarTriangulation isolated = t;
  isolated.points.push_back({0.5, 0.5});
  BOOST_TEST(!certify_embedding(isolated, kSquare, b).disk);
  PlanarTriangulation broken = t;
  broken.triangles[0][1] = 999;
  BOOST_TEST(!certify_embedding(broken, kSquare, b).valid());
  // Too few constraints.
  b.pop_back();
  BOOST_TEST(!certify_embedding(t, kSquare, b).disk);
}

BOOST_AUTO_TEST_CASE(tiny_and_huge_coordinates_are_summed_exactly) {
  // The grid scaled by 2^-900 and 2^900 (exact): still a certified embedding of the scaled square.
  for (int e : {-900, -60, 60, 900}) {
    const PlanarTriangulation t = fixtures::scaled(fixtures::grid(9, 9), e);
    std::vector<Point2> square = kSquare;
    for (Point2& p : square) p = {std::ldexp(p.x, e), std::ldexp(p.y, e)};
    std::vector<BoundaryConstraint> b = square_boundary(fixtures::grid(9, 9));
    const EmbeddingCertificate c = certify_embedding(t, square, b);
    BOOST_TEST(c.valid(), "2^" << e << ": " << c.describe());
  }
}

BOOST_AUTO_TEST_SUITE_END()
