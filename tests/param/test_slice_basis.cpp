#define BOOST_TEST_MODULE slice_basis
#include <boost/test/data/monomorphic.hpp>
#include <boost/test/data/test_case.hpp>
#include <boost/test/unit_test.hpp>

#include "mesh/topology_report.h"
#include "param/slice_basis.h"
#include "param_fixtures.h"
#include "topology/tree_cotree.h"

#include <algorithm>
#include <cmath>
#include <map>

using namespace topomap;
using namespace topomap::param;
namespace bdata = boost::unit_test::data;

namespace {

void check_slice(const topology::BasisSet& set, const SlicedSurface& s, int genus) {
  const mesh::Mesh& m = s.surface;
  const mesh::Mesh& d = s.disk.mesh;
  // The surface is the basis mesh plus chord midpoints: same genus, old vertices unchanged,
  // new ones exactly between two old ones (their input locations sum to 1).
  const mesh::TopologyReport rs = mesh::compute_topology_report(m);
  BOOST_TEST(rs.genus == genus);
  BOOST_TEST(rs.boundary_loops.empty());
  BOOST_TEST(m.number_of_vertices() == set.mesh.number_of_vertices() + s.split_chords);
  for (auto v : set.mesh.vertices()) BOOST_TEST_REQUIRE((m.point(v) == set.mesh.point(v)));
  for (const auto& loc : s.input_location) {
    double sum = 0;
    for (const auto& [v, w] : loc) sum += w;
    BOOST_TEST(std::fabs(sum - 1) < 1e-12);
  }
  // (a) One disk.
  const mesh::TopologyReport rd = mesh::compute_topology_report(d);
  BOOST_TEST(rd.euler_characteristic == 1);
  BOOST_TEST(rd.boundary_loops.size() == 1u);
  BOOST_TEST(d.number_of_faces() == m.number_of_faces());
  // (b) Copies: the base 4g times, other loop vertices twice, every other vertex once.
  std::map<std::size_t, int> on_loops;
  for (const auto& l : s.loops)
    for (auto h : l) on_loops[m.source(h).idx()] += 1;
  std::vector<int> copies(m.number_of_vertices(), 0);
  for (auto v : s.disk.original_vertex) ++copies[v.idx()];
  for (auto v : m.vertices()) {
    const int expected = v == s.base ? 4 * genus : on_loops.count(v.idx()) ? 2 : 1;
    BOOST_TEST_REQUIRE(copies[v.idx()] == expected, "vertex " << v.idx());
  }
  // (c) Sides: 4g of them reading a1 b1 a1^-1 b1^-1 ..., each one whole loop in order, with
  //     parameters from 0 to 1 strictly increasing, and a vertex and its partner copy at t, 1 - t.
  BOOST_TEST_REQUIRE(s.sides.size() == 4u * static_cast<std::size_t>(genus));
  const PolygonDomain domain = polygon_domain(genus);
  for (std::size_t k = 0; k < s.sides.size(); ++k) {
    const DiskSide& side = s.sides[k];
    BOOST_TEST(side.letter == domain.letters[k]);
    const topology::Loop& loop = s.loops[side.loop];
    BOOST_TEST_REQUIRE(side.vertices.size() == loop.size() + 1);
    BOOST_TEST(side.parameters.front() == 0);
    BOOST_TEST(side.parameters.back() == kParameterOne);
    for (std::size_t i = 0; i < side.vertices.size(); ++i) {
      const std::size_t at = side.forward ? i : loop.size() - i;
      const mesh::Vertex expected = at < loop.size() ? m.source(loop[at]) : m.target(loop.back());
      BOOST_TEST_REQUIRE((s.disk.original_vertex[side.vertices[i].idx()] == expected));
      BOOST_TEST_REQUIRE(d.is_border(side.vertices[i]));
      if (i > 0) BOOST_TEST_REQUIRE(side.parameters[i] > side.parameters[i - 1]);
    }
    const DiskSide& partner = s.sides[domain.partner(k)];
    BOOST_TEST(partner.loop == side.loop);
    BOOST_TEST(partner.forward != side.forward);
    const std::size_t n = side.vertices.size() - 1;
    for (std::size_t i = 0; i <= n; ++i) {
      BOOST_TEST_REQUIRE((s.disk.original_vertex[side.vertices[i].idx()] == s.disk.original_vertex[partner.vertices[n - i].idx()]));
      BOOST_TEST_REQUIRE(side.parameters[i] + partner.parameters[n - i] == kParameterOne);
      if (i > 0 && i < n) BOOST_TEST_REQUIRE((side.vertices[i] != partner.vertices[n - i]), "seam copies are distinct");
    }
    // Arc-length parameters: within one step of 2^-30 of the normalized length.
    double total = 0;
    for (auto h : loop) total += std::sqrt(CGAL::squared_distance(m.point(m.source(h)), m.point(m.target(h))));
    if (side.forward) {
      double run = 0;
      for (std::size_t i = 0; i < loop.size(); ++i) {
        BOOST_TEST(std::fabs(static_cast<double>(side.parameters[i]) - run / total * static_cast<double>(kParameterOne)) <= 2.0);
        run += std::sqrt(CGAL::squared_distance(m.point(m.source(loop[i])), m.point(m.target(loop[i]))));
      }
    }
  }
  // (d) No chord: no interior edge of the disk joins two boundary vertices.
  for (auto e : d.edges()) {
    if (d.is_border(e)) continue;
    BOOST_TEST_REQUIRE(!(d.is_border(d.vertex(e, 0)) && d.is_border(d.vertex(e, 1))), "chord " << e.idx());
  }
}

}  // namespace

BOOST_AUTO_TEST_SUITE(slice_basis_suite)

BOOST_DATA_TEST_CASE(real_meshes_slice_into_the_canonical_disk, bdata::make(fixtures::kParamMeshes), f) {
  const topology::BasisSet set = fixtures::two_bases(f);
  BOOST_TEST_REQUIRE(set.bases.size() == 2u);
  for (std::size_t b = 0; b < 2; ++b) {
    const SlicedSurface s = slice_along_basis(set, b);
    BOOST_TEST_MESSAGE(f.file << " basis " << b << ": " << s.disk.mesh.number_of_vertices() << " disk vertices, "
                              << s.split_chords << " chords split");
    check_slice(set, s, f.genus);
  }
}

BOOST_AUTO_TEST_CASE(loops_that_are_not_a_canonical_basis_are_rejected) {
  const topology::BasisSet set = fixtures::two_bases({"double_torus.off", false, 2});
  const auto& b = set.bases[0];
  // Swapping a1 and b1 reverses the first handle's reading: b1 a1 b1^-1 a1^-1 is not canonical.
  std::vector<topology::Loop> swapped = b.loops;
  std::swap(swapped[0], swapped[1]);
  BOOST_CHECK_THROW(slice_along_loops(set.mesh, set.input_location, set.base, swapped), std::invalid_argument);
  // An odd number of loops, no loops, a loop not through the base.
  std::vector<topology::Loop> three(b.loops.begin(), b.loops.begin() + 3);
  BOOST_CHECK_THROW(slice_along_loops(set.mesh, set.input_location, set.base, three), std::invalid_argument);
  BOOST_CHECK_THROW(slice_along_loops(set.mesh, set.input_location, set.base, {}), std::invalid_argument);
  BOOST_CHECK_THROW(slice_along_loops(set.mesh, set.input_location, set.mesh.target(b.loops[0].front()), b.loops),
                    std::invalid_argument);
  // Only the first handle: the cut is not a disk.
  std::vector<topology::Loop> one_handle(b.loops.begin(), b.loops.begin() + 2);
  BOOST_CHECK_THROW(slice_along_loops(set.mesh, set.input_location, set.base, one_handle), std::invalid_argument);
  // The greedy tree-cotree loops overlap along tree paths: not a system of disjoint loops.
  const topology::TreeCotree tc = topology::tree_cotree(set.mesh, set.base);
  std::vector<topology::Loop> greedy;
  for (auto e : tc.generators) {
    topology::Loop l;
    auto path = [&](mesh::Vertex v) {
      std::vector<mesh::Halfedge> p;
      while (v != set.base) {
        p.push_back(tc.parent[v.idx()]);
        v = set.mesh.source(tc.parent[v.idx()]);
      }
      return std::vector<mesh::Halfedge>(p.rbegin(), p.rend());
    };
    const mesh::Halfedge h = set.mesh.halfedge(e, 0);
    for (auto x : path(set.mesh.source(h))) l.push_back(x);
    l.push_back(h);
    const auto back = path(set.mesh.target(h));
    for (auto it = back.rbegin(); it != back.rend(); ++it) l.push_back(set.mesh.opposite(*it));
    greedy.push_back(l);
  }
  BOOST_CHECK_THROW(slice_along_loops(set.mesh, set.input_location, set.base, greedy), std::invalid_argument);
  // Wrong input locations.
  BOOST_CHECK_THROW(slice_along_loops(set.mesh, {}, set.base, b.loops), std::invalid_argument);
  BOOST_CHECK_THROW(slice_along_basis(set, 7), std::invalid_argument);
}

// A chord kept whole (a closed feature curve's closing edge): on a sphere, the ring round a
// vertex cut in two halves, the ring's last edge kept. It joins the two leaf corners, which two
// sides separate each way, and stays one edge. Cut as one path instead, the same edge would
// join the two ends of one side (a fold in any convex map), and is refused.
BOOST_AUTO_TEST_CASE(kept_chords_join_two_corners) {
  const mesh::Mesh m = fixtures::load_fixture({"sphere966.off", true, 0});
  mesh::Vertex centre(0);
  while (m.degree(centre) < 6) centre = mesh::Vertex(centre.idx() + 1);
  std::vector<mesh::Vertex> ring;
  for (mesh::Halfedge h : m.halfedges_around_target(m.halfedge(centre))) ring.push_back(m.source(h));
  topology::Loop first, second, whole;
  const std::size_t mid = ring.size() / 2;
  for (std::size_t k = 0; k + 1 < ring.size(); ++k) {
    const mesh::Halfedge h = m.halfedge(ring[k], ring[k + 1]);
    BOOST_TEST_REQUIRE((h != mesh::Mesh::null_halfedge()));
    (k < mid ? first : second).push_back(h);
    whole.push_back(h);
  }
  std::vector<topology::InputLocation> at;
  for (mesh::Vertex v : m.vertices()) at.push_back({{v, 1.0}});
  const std::pair<mesh::Vertex, mesh::Vertex> chord{ring.back(), ring.front()};
  const SlicedSurface s = slice_along_paths(m, at, {first, second}, {}, {chord});
  BOOST_TEST(s.sides.size() == 4u);
  BOOST_TEST_REQUIRE(s.chord_corners.size() == 1u);
  const auto [a, b] = s.chord_corners[0];
  BOOST_TEST((s.disk.original_vertex[s.sides[a].vertices.front().idx()] == chord.first));
  BOOST_TEST((s.disk.original_vertex[s.sides[b].vertices.front().idx()] == chord.second));
  BOOST_TEST((a + 4 - b) % 4 == 2u);  // opposite corners of the square
  BOOST_TEST((s.surface.halfedge(chord.first, chord.second) != mesh::Mesh::null_halfedge()));  // not split
  // without the chord kept, it is split like any other
  const SlicedSurface plain = slice_along_paths(m, at, {first, second});
  BOOST_TEST((plain.surface.halfedge(chord.first, chord.second) == mesh::Mesh::null_halfedge()));
  BOOST_TEST(plain.split_chords == s.split_chords + 1);
  BOOST_CHECK_THROW(slice_along_paths(m, at, {whole}, {}, {chord}), std::invalid_argument);
  BOOST_CHECK_THROW(slice_along_paths(m, at, {first, second}, {}, {{ring[0], ring[2]}}), std::invalid_argument);  // no edge
}

BOOST_AUTO_TEST_SUITE_END()
