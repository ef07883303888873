#define BOOST_TEST_MODULE overlay
#include <boost/test/data/monomorphic.hpp>
#include <boost/test/data/test_case.hpp>
#include <boost/test/unit_test.hpp>

#include "exact/overlay.h"
#include "exact/overlay_reference.h"
#include "support/planar_fixtures.h"
#include "support/test_cases.h"

#include <functional>
#include <iostream>
#include <map>
#include <random>

using namespace topomap::exact;
namespace fx = topomap::fixtures;
namespace bdata = boost::unit_test::data;

namespace {

using fx::run_seed;
using Case = fx::PairCase;

const Case kCases[] = {
    {"grid with itself", [] { return std::pair{fx::grid(8, 8), fx::grid(8, 8)}; }},
    {"delaunay with itself", [] {
       const auto t = fx::delaunay(fx::random_square_points(run_seed(), 150, 20, 0));
       return std::pair{t, t};
     }},
    {"delaunay with its perturbed copy", [] {
       const auto t = fx::delaunay(fx::random_square_points(run_seed() + 1, 150, 20, 0));
       return std::pair{t, fx::perturb_interior(t, run_seed(), 0.01)};
     }},
    {"grid against finer grid", [] { return std::pair{fx::grid(6, 6), fx::grid(12, 12)}; }},
    {"grid against finer grid, other diagonals", [] { return std::pair{fx::grid(6, 6), fx::grid(12, 12, 0, 0, 1, 1, true)}; }},
    {"grid against half-cell shifted grid (x)", [] { return std::pair{fx::grid(8, 8), fx::half_shifted_grid(8, false)}; }},
    {"grid against half-cell shifted grid (x and y)", [] { return std::pair{fx::grid(8, 8), fx::half_shifted_grid(8, true)}; }},
    {"random lattice triangulations", [] {
       return std::pair{fx::delaunay(fx::random_square_points(run_seed() + 2, 120, 16, 16)),
                        fx::delaunay(fx::random_square_points(run_seed() + 3, 120, 16, 16))};
     }},
    {"lattice against grid on the same lattice", [] {
       return std::pair{fx::delaunay(fx::random_square_points(run_seed() + 4, 80, 12, 8)), fx::grid(8, 8)};
     }},
    {"random against random", [] {
       return std::pair{fx::delaunay(fx::random_square_points(run_seed() + 5, 200, 30, 0)),
                        fx::delaunay(fx::random_square_points(run_seed() + 6, 200, 30, 0))};
     }},
    {"octagon, random against random", [] {
       return std::pair{fx::delaunay(fx::random_octagon_points(run_seed() + 7, 150, 40)),
                        fx::delaunay(fx::random_octagon_points(run_seed() + 8, 150, 40))};
     }},
    {"points snapped to 2^-40", [] {
       return std::pair{fx::snapped(fx::random_square_points(run_seed() + 9, 150, 20, 0), 40),
                        fx::snapped(fx::random_square_points(run_seed() + 10, 150, 20, 0), 40)};
     }},
    {"points snapped to 2^-4 (many coincidences)", [] {
       return std::pair{fx::snapped(fx::random_square_points(run_seed() + 11, 60, 10, 0), 4),
                        fx::snapped(fx::random_square_points(run_seed() + 12, 60, 10, 0), 4)};
     }},
    {"huge coordinates (2^900)",
     [] { return std::pair{fx::delaunay(fx::random_square_points(run_seed() + 13, 100, 16, 0)), fx::grid(7, 5)}; },
     900},
    {"tiny coordinates (2^-1000)",
     [] { return std::pair{fx::delaunay(fx::random_square_points(run_seed() + 14, 100, 16, 16)), fx::grid(8, 8)}; },
     -1000},
    {"high valence at opposite corners", [] { return std::pair{fx::corner_fan(60, false), fx::corner_fan(60, true)}; }},
    {"high valence at the same corner", [] { return std::pair{fx::corner_fan(50, false), fx::corner_fan(37, false)}; }},
    {"corner fan against random", [] {
       return std::pair{fx::corner_fan(40, true), fx::delaunay(fx::random_square_points(run_seed() + 15, 100, 20, 0))};
     }},
};

}  // namespace

BOOST_AUTO_TEST_SUITE(overlay_stress)

// Scaling by a power of two is exact and keeps every predicate's sign, so scaled inputs are
// compared with the reference on the unscaled ones: CGAL's overlay itself crashes (SIGSEGV in
// its sweep) on coordinates near 2^900, which the fast implementation handles.
BOOST_DATA_TEST_CASE(fast_and_reference_agree_and_are_certified, bdata::make(kCases), c) {
  const auto [a0, b0] = c.make();
  const PlanarTriangulation a = fx::scaled(a0, c.exponent), b = fx::scaled(b0, c.exponent);
  const Overlay fast = overlay(a, b);
  const Overlay ref = overlay_reference(a0, b0);
  BOOST_TEST(compare_overlays(fast, ref) == "", "seed " << run_seed());
  const OverlayCertificate cf = certify_overlay(fast, a, b);
  BOOST_TEST(cf.valid(), cf.problem);
  const OverlayCertificate cr = certify_overlay(ref, a, b);
  BOOST_TEST(cr.valid(), cr.problem);
  // Swapping the roles of A and B gives the mirrored provenance.
  const Overlay swapped = overlay(b, a);
  BOOST_TEST(swapped.vertices.size() == fast.vertices.size());
  BOOST_TEST(swapped.edges.size() == fast.edges.size());
  BOOST_TEST(swapped.faces.size() == fast.faces.size());
  std::map<MetaVertexKind, int> kinds;
  for (const MetaVertex& v : fast.vertices) ++kinds[v.kind];
  BOOST_TEST_MESSAGE(c.name << ": " << fast.vertices.size() << " meta-vertices (" << kinds[MetaVertexKind::Both]
                            << " coincident, " << kinds[MetaVertexKind::Crossing] << " crossings), "
                            << fast.faces.size() << " faces");
}

BOOST_AUTO_TEST_CASE(overlay_with_itself_is_itself) {
  const auto t = fx::delaunay(fx::random_square_points(run_seed() + 20, 300, 40, 0));
  const TriangulationTopology topo(t);
  const Overlay o = overlay(t, t);
  BOOST_TEST(o.vertices.size() == t.points.size());
  BOOST_TEST(o.edges.size() == topo.edges());
  BOOST_TEST(o.faces.size() == t.triangles.size());
  for (const MetaVertex& v : o.vertices) BOOST_TEST((v.kind == MetaVertexKind::Both && v.a == v.b));
  for (const MetaFace& f : o.faces) BOOST_TEST(f.a_face == f.b_face);
}

// Independent counts: grid(4) refined by grid(8) (dyadic, so every coordinate is exact). With the
// same diagonal direction the result is grid(8): 25 coincident vertices, 56 fine vertices on
// coarse edges (40 axis-edge midpoints and 16 cell centres on the diagonals), no crossings. With
// the other diagonals, each coarse diagonal also crosses the two fine anti-diagonals it meets.
BOOST_AUTO_TEST_CASE(grid_refinement_counts) {
  auto count = [](const Overlay& o, MetaVertexKind k) {
    return std::count_if(o.vertices.begin(), o.vertices.end(), [&](const MetaVertex& v) { return v.kind == k; });
  };
  const Overlay o = overlay(fx::grid(4, 4), fx::grid(8, 8));
  BOOST_TEST(o.vertices.size() == 81u);
  BOOST_TEST(o.faces.size() == 128u);
  BOOST_TEST(count(o, MetaVertexKind::Both) == 25);
  BOOST_TEST(count(o, MetaVertexKind::BVertexOnAEdge) == 56);
  BOOST_TEST(count(o, MetaVertexKind::Crossing) == 0);
  const Overlay x = overlay(fx::grid(4, 4), fx::grid(8, 8, 0, 0, 1, 1, true));
  BOOST_TEST(count(x, MetaVertexKind::Both) == 25);
  BOOST_TEST(count(x, MetaVertexKind::BVertexOnAEdge) == 56);
  BOOST_TEST(count(x, MetaVertexKind::Crossing) == 32);
  BOOST_TEST(x.faces.size() == 128u + 2u * 32u);  // a crossing splits both triangles of its fine cell
}

BOOST_AUTO_TEST_CASE(crossings_are_exact_rationals) {
  // A: the unit square split by its main diagonal; B: by the anti-diagonal. One crossing at 1/2.
  const PlanarTriangulation a{{{0, 0}, {1, 0}, {1, 1}, {0, 1}}, {{0, 1, 2}, {0, 2, 3}}};
  const PlanarTriangulation b{{{0, 0}, {1, 0}, {1, 1}, {0, 1}}, {{0, 1, 3}, {1, 2, 3}}};
  const Overlay o = overlay(a, b);
  BOOST_TEST(o.vertices.size() == 5u);
  BOOST_TEST(o.faces.size() == 4u);
  const TriangulationTopology ta(a), tb(b);
  for (std::uint32_t v = 0; v < o.vertices.size(); ++v)
    if (o.vertices[v].kind == MetaVertexKind::Crossing) {
      const RationalPoint2 p = exact_position(o, v, ta, tb);
      BOOST_TEST((p.x == Rational(1, 2) && p.y == Rational(1, 2)));
    }
  // A crossing at a third: A's diagonal from (0,0) to (1,1), B's edge from (1,0) to (0,1/2)?
  // Use B split from (1,0) to (0,1) scaled: crossing of y=x with x + 2y = 1 is (1/3, 1/3).
  const PlanarTriangulation c{{{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0, 0.5}}, {{0, 1, 4}, {1, 2, 4}, {2, 3, 4}}};
  const Overlay oc = overlay(a, c);
  const TriangulationTopology tc(c);
  bool found = false;
  for (std::uint32_t v = 0; v < oc.vertices.size(); ++v)
    if (oc.vertices[v].kind == MetaVertexKind::Crossing) {
      const RationalPoint2 p = exact_position(oc, v, ta, tc);
      if (p.x == Rational(1, 3) && p.y == Rational(1, 3)) found = true;
    }
  BOOST_TEST(found);
  BOOST_TEST(certify_overlay(oc, a, c).valid());
}

BOOST_AUTO_TEST_CASE(contract_violations_are_reported) {
  const auto square = fx::grid(3, 3);
  BOOST_CHECK_THROW(overlay(square, fx::grid(3, 3, 0, 0, 2, 1)), std::invalid_argument);   // other polygon
  BOOST_CHECK_THROW(overlay(square, fx::grid(3, 3, -1, 0, 1, 1)), std::invalid_argument);  // other corner
  PlanarTriangulation cw = square;
  std::swap(cw.triangles[0][1], cw.triangles[0][2]);
  BOOST_CHECK_THROW(overlay(cw, square), std::invalid_argument);
  PlanarTriangulation bad_index = square;
  bad_index.triangles[0][0] = 999;
  BOOST_CHECK_THROW(overlay(square, bad_index), std::invalid_argument);
}

BOOST_AUTO_TEST_CASE(certificate_detects_a_broken_overlay) {
  const auto a = fx::grid(4, 4), b = fx::half_shifted_grid(4, true);
  Overlay o = overlay(a, b);
  BOOST_TEST_REQUIRE(certify_overlay(o, a, b).valid());
  Overlay missing_face = o;
  missing_face.faces.pop_back();  // its cycle stays in face_vertices, unreferenced
  BOOST_TEST(!certify_overlay(missing_face, a, b).valid());
  Overlay wrong_pair = o;
  wrong_pair.faces[0].b_face = (wrong_pair.faces[0].b_face + 1) % static_cast<std::uint32_t>(b.triangles.size());
  BOOST_TEST(!certify_overlay(wrong_pair, a, b).valid());
  Overlay repeated = o;  // two faces claiming one (A, B) pair
  repeated.faces[5].a_face = repeated.faces[2].a_face;
  repeated.faces[5].b_face = repeated.faces[2].b_face;
  const OverlayCertificate cr = certify_overlay(repeated, a, b);
  BOOST_TEST(!cr.valid());
  BOOST_TEST(cr.problem == "face 5 has an invalid or repeated (A, B) pair", cr.problem);
  Overlay rewired = o;  // a face side that is no meta-edge
  std::swap(rewired.cycle(4)[0], rewired.cycle(4)[1]);
  BOOST_TEST(!certify_overlay(rewired, a, b).valid());
  Overlay reversed = o;
  std::reverse(reversed.cycle(3).begin(), reversed.cycle(3).end());
  BOOST_TEST(!certify_overlay(reversed, a, b).valid());
  BOOST_TEST(compare_overlays(o, reversed) != "");
}

BOOST_AUTO_TEST_SUITE_END()
