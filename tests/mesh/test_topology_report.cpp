#define BOOST_TEST_MODULE topology_report
#include <boost/test/data/monomorphic.hpp>
#include <boost/test/data/test_case.hpp>
#include <boost/test/unit_test.hpp>

#include "mesh/load_mesh.h"
#include "mesh/topology_report.h"

#include <algorithm>
#include <filesystem>

using namespace topomap::mesh;
namespace fs = std::filesystem;
namespace bdata = boost::unit_test::data;

namespace {

// Expected values were not produced by topomap. Genus comes from what the shapes are (a torus
// knot is a torus, "eight" is the classic genus-2 figure eight, the generated data/ meshes are
// unions of g tori by construction) and, for every file, from a separate throw-away counting
// script (its own OFF parser, V − E + F and boundary cycles of unpaired half-edges).
struct Expected {
  const char* file;       // relative to its root
  bool external;          // libcgal-demo data (true) or topomap's own data/ (false)
  bool triangulate;
  std::size_t vertices, faces;
  long genus;
  std::vector<std::size_t> loop_edges;  // boundary loop lengths in edges, sorted
};
std::ostream& operator<<(std::ostream& o, const Expected& e) { return o << e.file; }

const Expected kMeshes[] = {
    // genus 0, closed
    {"cow.off", true, false, 2904, 5804, 0, {}},
    {"triceratops.off", true, false, 2832, 5660, 0, {}},
    {"sphere.ply", true, false, 162, 320, 0, {}},
    {"colored_tetra.ply", true, false, 4, 4, 0, {}},
    {"cube_quad.off", true, true, 8, 12, 0, {}},
    // genus 1
    {"elk.off", true, false, 1645, 3290, 1, {}},
    {"knot1.off", true, false, 3200, 6400, 1, {}},
    {"rotor.off", true, false, 600, 1200, 1, {}},
    {"torus_quad.off", true, true, 25, 50, 1, {}},
    {"torus.off", false, false, 2666, 5332, 1, {}},
    // genus 2
    {"eight.off", true, false, 315, 634, 2, {}},
    {"joint.off", true, false, 221, 446, 2, {}},
    {"double-torus-example.off", true, true, 231, 466, 2, {}},
    {"double_torus.off", false, false, 4766, 9536, 2, {}},
    {"double_torus_coarse.off", false, false, 759, 1522, 2, {}},
    // genus 3
    {"helmet.off", true, false, 496, 1000, 3, {}},
    {"3torus.off", true, true, 19, 46, 3, {}},
    {"triple_torus.off", false, false, 6919, 13846, 3, {}},
    // open surfaces
    {"mannequin-devil.off", true, false, 12977, 25888, 0, {64}},
    {"lion-head.off", true, false, 8356, 16674, 0, {36}},
    {"head.off", true, false, 1487, 2918, 0, {10, 10, 38}},
    {"mech-holes-shark.off", true, false, 5246, 10192, 0, {48, 80, 80, 96}},
    {"holes.off", true, false, 4291, 8288, 0, {16, 28, 28, 28, 32, 36, 136}},
    {"blade.off", true, false, 8231, 16222, 0, {120, 120}},
    {"double-torus-3-holes.off", true, true, 228, 428, 2, {10, 14, 14}},
};

fs::path path_of(const Expected& e) {
  return (e.external ? fs::path(TOPOMAP_EXTERNAL_DATA_DIR) : fs::path(TOPOMAP_DATA_DIR)) / e.file;
}

}  // namespace

BOOST_AUTO_TEST_SUITE(topology_report_on_real_meshes)

BOOST_DATA_TEST_CASE(genus_boundaries_and_counts, bdata::make(kMeshes), e) {
  const fs::path p = path_of(e);
  BOOST_TEST_REQUIRE(fs::exists(p), p << " missing: run setup.sh to unpack the libcgal-demo data");
  const LoadedMesh m = load_mesh(p, {.triangulate = e.triangulate});
  BOOST_TEST_REQUIRE(m.ok(), (m.ok() ? "" : m.errors.front().describe()));
  const TopologyReport r = compute_topology_report(m.mesh);
  BOOST_TEST(r.vertices == e.vertices);
  BOOST_TEST(r.faces == e.faces);
  BOOST_TEST(r.components == 1u);
  BOOST_TEST(r.genus == e.genus);
  BOOST_TEST(r.orientable);
  std::vector<std::size_t> loops;
  for (const auto& l : r.boundary_loops) loops.push_back(l.edges);
  std::sort(loops.begin(), loops.end());
  BOOST_TEST(loops == e.loop_edges, boost::test_tools::per_element());
  // Internal consistency: χ = V − E + F = 2 − 2g − b, and 3F = 2E − (boundary edges).
  const long b = static_cast<long>(loops.size());
  BOOST_TEST(r.euler_characteristic == 2 - 2 * e.genus - b);
  std::size_t boundary_edges = 0;
  for (std::size_t l : loops) boundary_edges += l;
  BOOST_TEST(3 * r.faces == 2 * r.edges - boundary_edges);
  BOOST_TEST(r.bbox_diagonal > 0);
}

BOOST_AUTO_TEST_CASE(boundary_loop_length_of_a_unit_square) {
  // Two triangles forming the unit square: one loop of 4 edges and length 4.
  const Mesh m = mesh_from_valid_soup({{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}, {{0, 1, 2}, {0, 2, 3}}});
  const TopologyReport r = compute_topology_report(m);
  BOOST_TEST_REQUIRE(r.boundary_loops.size() == 1u);
  BOOST_TEST(r.boundary_loops[0].edges == 4u);
  BOOST_TEST(r.boundary_loops[0].length == 4.0);
  BOOST_TEST(r.euler_characteristic == 1);
  BOOST_TEST(r.genus == 0);
  BOOST_TEST(r.bbox_diagonal == std::sqrt(2.0));
}

BOOST_AUTO_TEST_SUITE_END()
