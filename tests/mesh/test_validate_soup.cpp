#define BOOST_TEST_MODULE validate_soup
#include <boost/test/unit_test.hpp>

#include "mesh/validate_soup.h"

#include <cmath>
#include <limits>
#include <set>

using namespace topomap::mesh;

namespace {

PolygonSoup tetrahedron() {
  return {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}}};
}

// The single error a soup must produce, and a fragment its detail must contain.
void expect_error(const PolygonSoup& soup, Status status, const std::string& detail_part,
                  const ValidationOptions& options = {}) {
  const ValidationResult r = validate_soup(soup, options);
  BOOST_TEST_REQUIRE(!r.ok());
  BOOST_TEST(std::string(name(r.errors.front().status)) == std::string(name(status)));
  BOOST_TEST(r.errors.front().describe().find(detail_part) != std::string::npos,
             "'" << r.errors.front().describe() << "' lacks '" << detail_part << "'");
}

}  // namespace

BOOST_AUTO_TEST_SUITE(validate_soup_statuses)

BOOST_AUTO_TEST_CASE(valid_tetrahedron) {
  const ValidationResult r = validate_soup(tetrahedron());
  BOOST_TEST(r.ok());
  BOOST_TEST(r.edges == 6u);
  BOOST_TEST(r.components == 1u);
  BOOST_TEST(r.warnings.empty());
}

BOOST_AUTO_TEST_CASE(no_faces) { expect_error({tetrahedron().points, {}}, Status::NoFaces, "0 faces"); }

BOOST_AUTO_TEST_CASE(invalid_vertex_index) {
  PolygonSoup s = tetrahedron();
  s.polygons[2] = {0, 3, 9};
  expect_error(s, Status::InvalidVertexIndex, "face 2 uses vertex 9");
}

BOOST_AUTO_TEST_CASE(non_finite_coordinates) {
  for (double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                     -std::numeric_limits<double>::infinity()}) {
    PolygonSoup s = tetrahedron();
    s.points[3][1] = bad;
    expect_error(s, Status::NonFiniteCoordinate, "vertex 3");
  }
}

BOOST_AUTO_TEST_CASE(degenerate_polygon) {
  PolygonSoup s = tetrahedron();
  s.polygons[1] = {0, 1};
  expect_error(s, Status::DegeneratePolygon, "face 1");
}

BOOST_AUTO_TEST_CASE(non_triangles_are_counted_or_triangulated) {
  PolygonSoup cube{{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}},
                   {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}}};
  expect_error(cube, Status::NonTriangleFaces, "6 of 6 faces");
  const ValidationResult r = validate_soup(cube, {.triangulate = true});
  BOOST_TEST(r.ok());
  BOOST_TEST(r.soup.polygons.size() == 12u);
  BOOST_TEST(r.edges == 18u);
}

BOOST_AUTO_TEST_CASE(repeated_vertex) {
  PolygonSoup s = tetrahedron();
  s.polygons[3] = {1, 2, 1};
  expect_error(s, Status::RepeatedVertexInFace, "face 3");
}

BOOST_AUTO_TEST_CASE(zero_area_is_decided_exactly) {
  // Vertex 4 splits edge (1, 2) exactly; a flat face (4, 2, 1) keeps the surface closed.
  const double e = std::ldexp(1.0, -40);
  PolygonSoup s{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0.5 + e, 0.5 - e, 0}},
                {{0, 2, 4}, {0, 4, 1}, {4, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}}};
  expect_error(s, Status::ZeroAreaFace, "face 2");
  // One ulp off the line: a sliver, but not degenerate. A tolerance test would wrongly refuse it.
  s.points[4][1] = std::nextafter(s.points[4][1], 1.0);
  BOOST_TEST(validate_soup(s).ok());
}

BOOST_AUTO_TEST_CASE(duplicate_face_in_either_orientation) {
  PolygonSoup s = tetrahedron();
  s.polygons.push_back({3, 2, 1});
  expect_error(s, Status::DuplicateFace, "faces 3 and 4");
}

BOOST_AUTO_TEST_CASE(non_manifold_edge) {
  PolygonSoup s{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}}, {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}}};
  expect_error(s, Status::NonManifoldEdge, "edge (0, 1) is shared by 3 faces");
}

BOOST_AUTO_TEST_CASE(non_manifold_vertex) {
  PolygonSoup s = tetrahedron();
  s.points.insert(s.points.end(), {{-1, 0, 0}, {0, -1, 0}, {0, 0, -1}});
  s.polygons.insert(s.polygons.end(), {{0, 5, 4}, {0, 4, 6}, {0, 6, 5}, {4, 5, 6}});
  expect_error(s, Status::NonManifoldVertex, "vertex 0 joins 2");
}

BOOST_AUTO_TEST_CASE(inconsistent_orientation_versus_non_orientable) {
  PolygonSoup s = tetrahedron();
  s.polygons[2] = {0, 2, 3};
  expect_error(s, Status::InconsistentOrientation, "face 2");

  // A Moebius strip of 6 quads split into triangles: no orientation exists.
  PolygonSoup m;
  for (int i = 0; i < 6; ++i) {
    const double a = 2 * M_PI * i / 6;
    for (double w : {-0.3, 0.3})
      m.points.push_back({(1 + w * std::cos(a / 2)) * std::cos(a), (1 + w * std::cos(a / 2)) * std::sin(a),
                          w * std::sin(a / 2)});
  }
  for (std::size_t i = 0; i < 6; ++i) {
    const std::size_t a0 = 2 * i, a1 = 2 * i + 1, b0 = i < 5 ? 2 * i + 2 : 1, b1 = i < 5 ? 2 * i + 3 : 0;
    m.polygons.push_back({a0, b0, b1});
    m.polygons.push_back({a0, b1, a1});
  }
  expect_error(m, Status::NonOrientable, "no consistent orientation");
}

BOOST_AUTO_TEST_CASE(several_components) {
  PolygonSoup s = tetrahedron();
  for (int i = 0; i < 4; ++i) s.points.push_back({s.points[i][0] + 5, s.points[i][1], s.points[i][2]});
  for (int f = 0; f < 4; ++f) {
    auto p = s.polygons[f];
    for (auto& v : p) v += 4;
    s.polygons.push_back(p);
  }
  expect_error(s, Status::MultipleComponents, "2 components");
}

BOOST_AUTO_TEST_CASE(isolated_vertices_are_dropped_with_a_warning) {
  PolygonSoup s = tetrahedron();
  s.points.insert(s.points.begin() + 2, {9, 9, 9});  // file vertex 2 is unused
  for (auto& p : s.polygons)
    for (auto& v : p) v += v >= 2;
  const ValidationResult r = validate_soup(s);
  BOOST_TEST(r.ok());
  BOOST_TEST_REQUIRE(r.warnings.size() == 1u);
  BOOST_TEST(r.warnings.front().find("vertex 2") != std::string::npos);
  BOOST_TEST(r.soup.points.size() == 4u);
  const std::vector<std::size_t> expected{0, 1, 3, 4};
  BOOST_TEST(r.input_vertex == expected, boost::test_tools::per_element());
  // The compacted soup is the original tetrahedron.
  BOOST_TEST((r.soup.polygons == tetrahedron().polygons));
}

BOOST_AUTO_TEST_CASE(messages_use_file_numbering_after_compaction) {
  PolygonSoup s = tetrahedron();
  s.points.insert(s.points.begin(), {9, 9, 9});  // isolated file vertex 0 shifts all others
  for (auto& p : s.polygons)
    for (auto& v : p) ++v;
  s.polygons[2] = {1, 3, 4};  // face 2 flipped: it repeats the directions of its neighbours' edges
  expect_error(s, Status::InconsistentOrientation, "edge (1, 3)");
}

BOOST_AUTO_TEST_CASE(every_status_has_a_distinct_message) {
  std::set<std::string> seen;
  const Status all[] = {
#define TOPOMAP_LIST(n, text) Status::n,
      TOPOMAP_MESH_STATUSES(TOPOMAP_LIST)
#undef TOPOMAP_LIST
  };
  for (Status s : all) BOOST_TEST(seen.insert(std::string(message(s))).second, name(s));
}

BOOST_AUTO_TEST_SUITE_END()

// build_manifold_mesh: the light builder for meshes topomap makes itself. Each defect the
// soup validator would find combinatorially must be refused here too.
#include "mesh/build_mesh.h"

BOOST_AUTO_TEST_SUITE(build_manifold_mesh_checks)

namespace {
std::vector<Point3> tetra_points() { return {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}; }
using Tris = std::vector<std::array<std::uint32_t, 3>>;
const Tris kTetra{{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
}  // namespace

BOOST_AUTO_TEST_CASE(closed_and_open_surfaces_are_built_with_their_numbering) {
  const BuiltMesh b = build_manifold_mesh(tetra_points(), kTetra);
  BOOST_TEST_REQUIRE(b.ok(), b.problem);
  BOOST_TEST(b.mesh.number_of_faces() == 4u);
  BOOST_TEST(b.mesh.is_valid(false));
  for (std::size_t k = 0; k < kTetra.size(); ++k) {
    std::vector<std::uint32_t> got;
    for (Vertex v : b.mesh.vertices_around_face(b.mesh.halfedge(Face(static_cast<std::uint32_t>(k))))) got.push_back(v.idx());
    std::rotate(got.begin(), std::min_element(got.begin(), got.end()), got.end());
    std::vector<std::uint32_t> want(kTetra[k].begin(), kTetra[k].end());
    std::rotate(want.begin(), std::min_element(want.begin(), want.end()), want.end());
    BOOST_TEST(got == want);
  }
  const BuiltMesh open = build_manifold_mesh(tetra_points(), Tris(kTetra.begin(), kTetra.begin() + 3));
  BOOST_TEST(open.ok(), open.problem);
}

BOOST_AUTO_TEST_CASE(defects_are_refused_with_a_reason) {
  auto problem = [](std::vector<Point3> p, Tris t) { return build_manifold_mesh(p, t).problem; };
  BOOST_TEST(problem(tetra_points(), {{0, 0, 1}}).find("repeated") != std::string::npos);
  BOOST_TEST(problem(tetra_points(), {{0, 1, 7}}).find("missing") != std::string::npos);
  // Same edge twice the same way (inconsistent orientation).
  BOOST_TEST(problem(tetra_points(), {{0, 1, 2}, {0, 1, 3}}).find("non-manifold") != std::string::npos);
  // Three faces on one edge.
  std::vector<Point3> five = tetra_points();
  five.push_back({1, 1, 1});
  BOOST_TEST(!problem(five, {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}}).empty());
  // Isolated vertex.
  BOOST_TEST(problem(five, kTetra).find("in no triangle") != std::string::npos);
  // Two tetrahedra sharing one vertex: a pinched vertex.
  std::vector<Point3> pinched = tetra_points();
  for (const Point3& q : tetra_points()) pinched.push_back({-q.x(), -q.y(), -q.z()});
  Tris two = kTetra;
  for (auto t : kTetra) {
    for (auto& v : t) v = v == 0 ? 0 : v + 4;
    two.push_back(t);
  }
  pinched.erase(pinched.begin() + 4);  // vertex 4 (a copy of 0) unused: renumber 5..7 -> 4..6
  for (std::size_t k = 4; k < two.size(); ++k)
    for (auto& v : two[k]) v = v == 0 ? 0 : v - 1;
  BOOST_TEST(problem(pinched, two).find("manifold") != std::string::npos);  // refused by add_face or the fan count
}

BOOST_AUTO_TEST_SUITE_END()
