#define BOOST_TEST_MODULE surface_map
#include <boost/test/data/monomorphic.hpp>
#include <boost/test/data/test_case.hpp>
#include <boost/test/unit_test.hpp>

#include "exact/point_locator.h"
#include "map/surface_map.h"
#include "mesh/topology_report.h"
#include "support/mesh_fixtures.h"

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Polygon_mesh_processing/bbox.h>

#include <set>

using namespace topomap;
namespace bdata = boost::unit_test::data;
using Fixture = fixtures::MeshFixture;

namespace {

struct Pair {
  Fixture source, target;
};
std::ostream& operator<<(std::ostream& o, const Pair& p) { return o << p.source.file << " -> " << p.target.file; }

// Every same-genus pair of the real meshes the param suites use.
const Pair kPairs[] = {
    {{"torus.off", false, 1}, {"elk.off", true, 1}},       {{"torus.off", false, 1}, {"knot1.off", true, 1}},
    {{"elk.off", true, 1}, {"knot1.off", true, 1}},        {{"double_torus.off", false, 2}, {"eight.off", true, 2}},
    {{"double_torus.off", false, 2}, {"joint.off", true, 2}}, {{"eight.off", true, 2}, {"joint.off", true, 2}},
    {{"triple_torus.off", false, 3}, {"helmet.off", true, 3}}};

using Tree = CGAL::AABB_tree<CGAL::AABB_traits<mesh::Kernel, CGAL::AABB_face_graph_triangle_primitive<mesh::Mesh>>>;

double diagonal(const mesh::Mesh& m) {
  const CGAL::Bbox_3 b = CGAL::Polygon_mesh_processing::bbox(m);
  return std::sqrt(std::pow(b.xmax() - b.xmin(), 2) + std::pow(b.ymax() - b.ymin(), 2) + std::pow(b.zmax() - b.zmin(), 2));
}

// The largest distance from the points to the surface, relative to its bounding-box diagonal.
double deviation(const mesh::Mesh& surface, const std::vector<mesh::Point3>& points) {
  Tree tree(faces(surface).first, faces(surface).second, surface);
  tree.accelerate_distance_queries();
  double worst = 0;
  for (const auto& p : points) worst = std::max(worst, std::sqrt(tree.squared_distance(p)));
  return worst / diagonal(surface);
}

}  // namespace

BOOST_AUTO_TEST_SUITE(surface_map_suite)

BOOST_DATA_TEST_CASE(every_pair_maps_for_every_rotation, bdata::make(kPairs), pair) {
  const mesh::Mesh source = fixtures::load_fixture(pair.source), target = fixtures::load_fixture(pair.target);
  const int g = pair.source.genus;
  const topology::BasisSet ss = map::default_bases(source, 2), ts = map::default_bases(target, 1);
  std::set<map::Matrix> seen;
  for (int k = 0; k < (g == 1 ? 4 : g); ++k) {
    map::MapOptions o;
    o.rotate = k;
    // (the paper's construction for g >= 2, to keep the suite's time: tests/relax relaxes those)
    if (g >= 2) o.relax = map::MapOptions::Relax::Never;
    const map::SurfaceMap m = map::map_surfaces(ss, ts, o);
    BOOST_TEST_MESSAGE(pair << " rotate " << k << ": " << m.meta.mesh.number_of_vertices() << " meta-vertices");
    BOOST_TEST_REQUIRE(m.certificate.valid(), "rotate " << k << ": " << m.certificate.problem);
    // chi = 2 - 2g, computed here from the mesh.
    const mesh::TopologyReport r = mesh::compute_topology_report(m.meta.mesh);
    BOOST_TEST(r.euler_characteristic == 2 - 2 * g);
    BOOST_TEST(r.boundary_loops.empty());
    BOOST_TEST(static_cast<long>(r.vertices) - static_cast<long>(r.edges) + static_cast<long>(r.faces) == 2 - 2 * g);
    // Every vertex of both inputs is a distinct meta-vertex at the same place.
    std::set<std::size_t> images;
    for (std::size_t v = 0; v < source.number_of_vertices(); ++v) {
      const mesh::Vertex x = m.meta.source_vertex_at[v];
      images.insert(x.idx());
      BOOST_TEST_REQUIRE(std::sqrt(CGAL::squared_distance(m.meta.mesh.point(x), source.point(mesh::Vertex(static_cast<mesh::Mesh::size_type>(v))))) <=
                         1e-12 * diagonal(source));
    }
    BOOST_TEST(images.size() == source.number_of_vertices());
    images.clear();
    for (std::size_t v = 0; v < target.number_of_vertices(); ++v) {
      const mesh::Vertex x = m.meta.target_vertex_at[v];
      images.insert(x.idx());
      BOOST_TEST_REQUIRE(std::sqrt(CGAL::squared_distance(m.meta.target_position[x.idx()],
                                                          target.point(mesh::Vertex(static_cast<mesh::Mesh::size_type>(v))))) <=
                         1e-12 * diagonal(target));
    }
    BOOST_TEST(images.size() == target.number_of_vertices());
    // Morph at T = 0 and T = 1: every meta-vertex on the source and on the target surface.
    std::vector<mesh::Point3> at0(m.meta.mesh.points().begin(), m.meta.mesh.points().end());
    BOOST_TEST(deviation(source, at0) <= 1e-9);
    BOOST_TEST(deviation(target, m.meta.target_position) <= 1e-9);
    // f*: measured on the meta-mesh = predicted, symplectic, different per rotation.
    BOOST_TEST((m.computed == m.predicted));
    BOOST_TEST(map::is_symplectic(m.computed));
    BOOST_TEST(seen.insert(m.computed).second, "rotation " << k << " repeats an induced map");
  }
}

BOOST_AUTO_TEST_CASE(homology_requests_are_realized_by_bases_and_rotations) {
  const mesh::Mesh source = fixtures::load_fixture({"double_torus.off", false, 2});
  const mesh::Mesh target = fixtures::load_fixture({"eight.off", true, 2});
  const topology::BasisSet ss = map::default_bases(source, 3), ts = map::default_bases(target, 3);
  // Every predicted matrix of the search is symplectic, and realize_homology finds each again.
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = 0; j < 3; ++j)
      for (int k = 0; k < 2; ++k) {
        const map::Matrix f = map::predicted_homology(ss, ts, i, j, k);
        BOOST_TEST_REQUIRE(map::is_symplectic(f));
        const auto c = map::realize_homology(ss, ts, f);
        BOOST_TEST_REQUIRE(c.has_value());
        BOOST_TEST((map::predicted_homology(ss, ts, c->source_basis, c->target_basis, c->rotate) == f));
      }
  // A non-trivial one, built and measured.
  const map::Matrix f = map::predicted_homology(ss, ts, 2, 1, 1);
  const auto c = map::realize_homology(ss, ts, f);
  map::MapOptions o;
  o.source_basis = c->source_basis;
  o.target_basis = c->target_basis;
  o.rotate = c->rotate;
  o.relax = map::MapOptions::Relax::Never;
  const map::SurfaceMap m = map::map_surfaces(ss, ts, o);
  BOOST_TEST_REQUIRE(m.certificate.valid(), m.certificate.problem);
  BOOST_TEST((m.computed == f));
  // Not symplectic, wrong size.
  BOOST_TEST(!map::is_symplectic({{1, 0, 0, 0}, {0, 2, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}}));
  BOOST_TEST(!map::is_symplectic({{1, 0}, {0, 1}, {0, 0}}));
  BOOST_TEST(!map::realize_homology(ss, ts, {{1, 1, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}}).has_value());
}

// The preview's correspondence (point location of target vertices in the source's embedding)
// and the full map (exact overlay, meta-mesh) are two code paths for the same map: every target
// vertex must land at the same source position.
BOOST_AUTO_TEST_CASE(preview_correspondence_agrees_with_the_meta_mesh) {
  const mesh::Mesh source = fixtures::load_fixture({"double_torus.off", false, 2});
  const mesh::Mesh target = fixtures::load_fixture({"joint.off", true, 2});
  const topology::BasisSet ss = map::default_bases(source, 1), ts = map::default_bases(target, 1);
  map::MapOptions o;
  o.rotate = 1;
  o.relax = map::MapOptions::Relax::Never;  // the preview is the raw map's correspondence
  const map::SurfaceMap m = map::map_surfaces(ss, ts, o);
  BOOST_TEST_REQUIRE(m.certificate.valid(), m.certificate.problem);
  const exact::PlanarTriangulation sp = m.source.planar();
  const exact::PointLocator locator(sp);
  const mesh::Mesh& sd = m.source.sliced.disk.mesh;
  double worst = 0;
  for (std::uint32_t d = 0; d < m.target.uv.size(); ++d) {
    const auto at = locator.locate(m.target.uv[d]);
    BOOST_TEST_REQUIRE(at.has_value(), "target disk vertex " << d);
    double p[3] = {0, 0, 0};
    for (int k = 0; k < 3; ++k)
      for (int i = 0; i < 3; ++i) p[i] += at->barycentric[k] * sd.point(mesh::Vertex(sp.triangles[at->triangle][k]))[i];
    const mesh::Vertex meta = m.meta.target_vertex_at[m.target.sliced.disk.original_vertex[d].idx()];
    worst = std::max(worst, std::sqrt(CGAL::squared_distance(mesh::Point3(p[0], p[1], p[2]), m.meta.mesh.point(meta))));
  }
  BOOST_TEST(worst <= 1e-9 * diagonal(source), "largest disagreement " << worst);
  BOOST_TEST(!locator.locate({5, 5}).has_value());
}

BOOST_AUTO_TEST_CASE(what_cannot_be_mapped_is_refused) {
  const mesh::Mesh torus = fixtures::load_fixture({"torus.off", false, 1});
  const mesh::Mesh two = fixtures::load_fixture({"double_torus.off", false, 2});
  BOOST_CHECK_THROW(map::map_surfaces(torus, two), std::invalid_argument);
  map::MapOptions o;
  o.rotate = 4;
  BOOST_CHECK_THROW(map::map_surfaces(torus, torus, o), std::invalid_argument);
  o.rotate = 2;
  BOOST_CHECK_THROW(map::map_surfaces(two, two, o), std::invalid_argument);
  const mesh::Mesh open = fixtures::load_fixture({"edge_cases/open_square.off", false, 0});
  BOOST_CHECK_THROW(map::map_surfaces(open, open), std::invalid_argument);
  // Rotating the loops keeps them loops through the base; the torus's quarter turn is (b, a^-1).
  const topology::BasisSet s = map::default_bases(torus, 1);
  const auto r = map::rotate_loops(s.mesh, s.bases[0].loops, 1);
  BOOST_TEST((r[0] == s.bases[0].loops[1]));
  BOOST_TEST(r[1].size() == s.bases[0].loops[0].size());
  BOOST_TEST((s.mesh.opposite(r[1].front()) == s.bases[0].loops[0].back()));
}

BOOST_AUTO_TEST_SUITE_END()
