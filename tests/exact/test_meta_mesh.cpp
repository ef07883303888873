#define BOOST_TEST_MODULE meta_mesh
#include <boost/test/data/monomorphic.hpp>
#include <boost/test/data/test_case.hpp>
#include <boost/test/unit_test.hpp>

#include "exact/meta_mesh.h"
#include "support/planar_fixtures.h"
#include "support/test_cases.h"

#include <cmath>
#include <functional>
#include <iostream>
#include <map>
#include <random>
#include <set>

using namespace topomap::exact;
namespace fx = topomap::fixtures;
namespace bdata = boost::unit_test::data;

namespace {

using fx::run_seed;
using Case = fx::PairCase;

const Case kCases[] = {
    {"random against random", [] {
       return std::pair{fx::delaunay(fx::random_square_points(run_seed(), 300, 30, 0)),
                        fx::delaunay(fx::random_square_points(run_seed() + 1, 300, 30, 0))};
     }},
    {"grid against half-shifted grid", [] { return std::pair{fx::grid(8, 8), fx::half_shifted_grid(8, true)}; }},
    {"lattice against lattice", [] {
       return std::pair{fx::delaunay(fx::random_square_points(run_seed() + 2, 100, 16, 8)),
                        fx::delaunay(fx::random_square_points(run_seed() + 3, 100, 16, 8))};
     }},
    {"corner fans", [] { return std::pair{fx::corner_fan(30, false), fx::corner_fan(30, true)}; }},
    {"octagon", [] {
       return std::pair{fx::delaunay(fx::random_octagon_points(run_seed() + 4, 100, 30)),
                        fx::delaunay(fx::random_octagon_points(run_seed() + 5, 100, 30))};
     }},
};

RationalPoint2 rat(const Point2& p) { return {to_rational(p.x), to_rational(p.y)}; }

}  // namespace

BOOST_AUTO_TEST_SUITE(meta_mesh)

BOOST_DATA_TEST_CASE(locations_reproduce_exact_positions, bdata::make(kCases), c) {
  const auto [a, b] = c.make();
  const TriangulationTopology ta(a), tb(b);
  const Overlay o = overlay(a, b);
  const auto loc = locate_meta_vertices(o, ta, tb);
  BOOST_TEST_REQUIRE(loc.size() == o.vertices.size());
  double worst = 0;
  for (std::uint32_t v = 0; v < o.vertices.size(); ++v) {
    const MetaVertex& m = o.vertices[v];
    const RationalPoint2 exact = exact_position(o, v, ta, tb);
    const double ex = exact.x.get_d(), ey = exact.y.get_d();
    worst = std::max({worst, std::abs(loc[v].position.x - ex), std::abs(loc[v].position.y - ey)});
    for (int side = 0; side < 2; ++side) {
      const auto& w = side == 0 ? loc[v].a_bary : loc[v].b_bary;
      const PlanarTriangulation& t = side == 0 ? a : b;
      const auto& tri = t.triangles[side == 0 ? loc[v].a_face : loc[v].b_face];
      BOOST_TEST(std::abs(w[0] + w[1] + w[2] - 1) < 1e-15);
      double x = 0, y = 0;
      for (int k = 0; k < 3; ++k) {
        BOOST_TEST(w[k] >= -1e-15);
        x += w[k] * t.points[tri[k]].x;
        y += w[k] * t.points[tri[k]].y;
      }
      worst = std::max({worst, std::abs(x - ex), std::abs(y - ey)});
      // On an edge of this side: exactly one weight is exactly zero; at a vertex, exactly two.
      const bool own_vertex = m.kind == MetaVertexKind::Both ||
                              m.kind == (side == 0 ? MetaVertexKind::AVertexInBFace : MetaVertexKind::BVertexInAFace) ||
                              m.kind == (side == 0 ? MetaVertexKind::AVertexOnBEdge : MetaVertexKind::BVertexOnAEdge);
      const bool on_edge = m.kind == MetaVertexKind::Crossing ||
                           m.kind == (side == 0 ? MetaVertexKind::BVertexOnAEdge : MetaVertexKind::AVertexOnBEdge);
      const int zeros = (w[0] == 0) + (w[1] == 0) + (w[2] == 0);
      if (own_vertex) BOOST_TEST(zeros == 2);
      else if (on_edge) BOOST_TEST(zeros >= 1);
    }
  }
  const double scale = 4;  // both polygons fit in [0, 4]^2
  BOOST_TEST(worst <= 4 * scale * std::ldexp(1.0, -52), "worst deviation " << worst);
}

BOOST_DATA_TEST_CASE(interpolation_is_exact_on_linear_functions, bdata::make(kCases), c) {
  const auto [a, b] = c.make();
  const TriangulationTopology ta(a), tb(b);
  const Overlay o = overlay(a, b);
  const auto loc = locate_meta_vertices(o, ta, tb);
  auto f = [](const Point2& p) { return std::array<double, 2>{3 * p.x - 2 * p.y + 1, p.x + p.y}; };
  for (int side = 0; side < 2; ++side) {
    const PlanarTriangulation& t = side == 0 ? a : b;
    std::vector<double> values;
    for (const Point2& p : t.points) {
      const auto fv = f(p);
      values.insert(values.end(), fv.begin(), fv.end());
    }
    const std::vector<double> at = interpolate(loc, side == 0, t, values, 2);
    double worst = 0;
    for (std::size_t v = 0; v < loc.size(); ++v) {
      const auto want = f(loc[v].position);
      worst = std::max({worst, std::abs(at[2 * v] - want[0]), std::abs(at[2 * v + 1] - want[1])});
    }
    BOOST_TEST(worst < 1e-13, "side " << side << " worst " << worst);
  }
  BOOST_CHECK_THROW(interpolate(loc, true, a, std::vector<double>(3), 2), std::invalid_argument);
}

BOOST_DATA_TEST_CASE(face_triangulation_is_valid_and_covers_exactly, bdata::make(kCases), c) {
  const auto [a, b] = c.make();
  const TriangulationTopology ta(a), tb(b);
  const Overlay o = overlay(a, b);
  const MetaTriangulation t = triangulate_faces(o, ta, tb);
  std::size_t expected = 0;
  for (const MetaFace& f : o.faces) expected += f.size - 2;
  BOOST_TEST(t.triangles.size() == expected);
  std::vector<RationalPoint2> pos(o.vertices.size());
  for (std::uint32_t v = 0; v < o.vertices.size(); ++v) pos[v] = exact_position(o, v, ta, tb);
  Rational total = 0, polygon = 0;
  std::size_t degenerate = 0;
  for (const auto& tri : t.triangles) {
    const Rational area = twice_signed_area(pos[tri[0]], pos[tri[1]], pos[tri[2]]);
    degenerate += sgn(area) <= 0;
    total += area;
  }
  for (const auto& tri : a.triangles) polygon += twice_signed_area(rat(a.points[tri[0]]), rat(a.points[tri[1]]), rat(a.points[tri[2]]));
  BOOST_TEST(degenerate == 0u);
  BOOST_TEST((total == polygon));
}

namespace {

// A valid triangulation of the polygon: no degenerate triangle, exact area, conforming (every
// directed edge once, every interior edge shared by two triangles), Euler characteristic 1.
void expect_valid_triangulation(const MetaTriangulation& t, const Overlay& o, const TriangulationTopology& ta,
                                const TriangulationTopology& tb, const PlanarTriangulation& a) {
  std::vector<RationalPoint2> pos(o.vertices.size());
  for (std::uint32_t v = 0; v < o.vertices.size(); ++v) pos[v] = exact_position(o, v, ta, tb);
  Rational total = 0, polygon = 0;
  std::size_t degenerate = 0;
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
  std::set<std::uint32_t> used;
  for (const auto& tri : t.triangles) {
    const Rational area = twice_signed_area(pos[tri[0]], pos[tri[1]], pos[tri[2]]);
    degenerate += sgn(area) <= 0;
    total += area;
    for (int i = 0; i < 3; ++i) {
      ++directed[{tri[i], tri[(i + 1) % 3]}];
      used.insert(tri[i]);
    }
  }
  for (const auto& tri : a.triangles) polygon += twice_signed_area(rat(a.points[tri[0]]), rat(a.points[tri[1]]), rat(a.points[tri[2]]));
  BOOST_TEST(degenerate == 0u);
  BOOST_TEST((total == polygon));
  std::size_t repeated = 0, undirected = 0, boundary = 0;
  for (const auto& [e, n] : directed) {
    repeated += n > 1;
    const bool has_twin = directed.count({e.second, e.first}) > 0;
    boundary += !has_twin;
    undirected += has_twin ? (e.first < e.second) : 1;
  }
  BOOST_TEST(repeated == 0u);
  const long euler = static_cast<long>(used.size()) - static_cast<long>(undirected) + static_cast<long>(t.triangles.size());
  BOOST_TEST(euler == 1);
  // The boundary is the polygon's: as many boundary edges as the unsimplified meta-mesh has,
  // less the straight crossings dropped from it (none: crossings are interior).
  std::size_t meta_boundary = 0;
  for (const MetaEdge& e : o.edges)
    meta_boundary += e.a.kind == Support::Edge && ta.opposite(ta.edge_halfedge(e.a.id)) == kNone;
  BOOST_TEST(boundary == meta_boundary);
}

std::vector<double> lift(const PlanarTriangulation& t, std::function<double(double, double)> z) {
  std::vector<double> xyz;
  for (const Point2& p : t.points) xyz.insert(xyz.end(), {p.x, p.y, z(p.x, p.y)});
  return xyz;
}

}  // namespace

BOOST_DATA_TEST_CASE(simplification_keeps_a_valid_conforming_triangulation, bdata::make(kCases), c) {
  const auto [a, b] = c.make();
  const TriangulationTopology ta(a), tb(b);
  const Overlay o = overlay(a, b);
  const MetaTriangulation full = triangulate_faces(o, ta, tb);
  expect_valid_triangulation(full, o, ta, tb, a);
  auto flat = [](double, double) { return 0.0; };
  // Not a quadric: on a quadric like x^2 + y^2 the two triangles of a grid cell are coplanar.
  auto bowl = [](double x, double y) { return std::sin(3 * x) * std::cos(2 * y) + x * x * y; };
  // Both flat: every interior edge is removable where convexity allows.
  const MetaTriangulation s = simplify(o, ta, tb, lift(a, flat), lift(b, flat), 1e-9);
  expect_valid_triangulation(s, o, ta, tb, a);
  BOOST_TEST(s.triangles.size() < full.triangles.size());
  BOOST_TEST_MESSAGE(c.name << ": " << full.triangles.size() << " triangles, " << s.triangles.size() << " when flat");
  // A negative bound removes nothing, whatever the geometry.
  const MetaTriangulation none = simplify(o, ta, tb, lift(a, bowl), lift(b, bowl), -1);
  BOOST_TEST(none.triangles.size() == full.triangles.size());
  // Curved inputs with a loose bound (0.2 rad) still simplify, and stay valid.
  const MetaTriangulation loose = simplify(o, ta, tb, lift(a, bowl), lift(b, bowl), 0.2);
  expect_valid_triangulation(loose, o, ta, tb, a);
  // Only A flat: only A-edge pieces inside B triangles go.
  const MetaTriangulation half = simplify(o, ta, tb, lift(a, flat), lift(b, bowl), 1e-9);
  expect_valid_triangulation(half, o, ta, tb, a);
  BOOST_TEST(half.triangles.size() <= full.triangles.size());
  BOOST_CHECK_THROW(simplify(o, ta, tb, std::vector<double>(2), lift(b, flat), 0.1), std::invalid_argument);
}

BOOST_AUTO_TEST_SUITE_END()
