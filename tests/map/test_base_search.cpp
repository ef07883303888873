#define BOOST_TEST_MODULE base_search
#include <boost/test/data/monomorphic.hpp>
#include <boost/test/data/test_case.hpp>
#include <boost/test/unit_test.hpp>

#include "map/base_search.h"
#include "map/shape_alignment.h"
#include "map/surface_map.h"
#include "mesh/topology_report.h"
#include "support/deformed_copy.h"
#include "support/mesh_fixtures.h"

#include <Eigen/Dense>

#include <cmath>
#include <optional>

using namespace topomap;
namespace bdata = boost::unit_test::data;
using Fixture = fixtures::MeshFixture;

namespace {
const Fixture kHigherGenus[] = {{"double_torus.off", false, 2}, {"bumpy_double_torus.off", false, 2}, {"triple_torus.off", false, 3}};

mesh::Vertex highest_valence(const mesh::Mesh& m) {
  mesh::Vertex best(0);
  for (mesh::Vertex v : m.vertices())
    if (m.degree(v) > m.degree(best)) best = v;
  return best;
}
}  // namespace

BOOST_AUTO_TEST_SUITE(base_search_suite)

// Pushing a basis' loops onto the input and measuring them with the coordinates of its own base
// gives back the classes the basis search recorded: two independent computations agree.
BOOST_DATA_TEST_CASE(pushed_loops_keep_their_classes, bdata::make(kHigherGenus), f) {
  const mesh::Mesh m = fixtures::load_fixture(f);
  const mesh::Vertex base = highest_valence(m);
  const topology::BasisSet set = map::default_bases(m, 1);
  const topology::TreeCotree tc = topology::tree_cotree(m, base);
  const topology::HomologyCoordinates hc(m, tc);
  BOOST_TEST((map::classes_on_input(m, hc, set, 0) == set.bases[0].classes));
  // A basis from another base, in the default coordinates: a symplectic change of basis (the
  // intersection form is kept, so the pushed loops are a basis of H1 with iota(ai, bi) = 1).
  const topology::BasisSet other = topology::canonical_bases(m, mesh::Vertex(static_cast<mesh::Mesh::size_type>(m.number_of_vertices() / 2)));
  const std::vector<std::vector<long>> c = map::classes_on_input(m, hc, other, 0);
  const std::size_t n = c.size();
  BOOST_TEST_REQUIRE(n == static_cast<std::size_t>(2 * f.genus));
  // Q with Q D = C (D: the default basis' classes) must be an integral symplectic matrix.
  Eigen::MatrixXd dm(n, n), cm(n, n);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) {
      dm(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = static_cast<double>(set.bases[0].classes[i][j]);
      cm(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = static_cast<double>(c[i][j]);
    }
  const Eigen::MatrixXd q = cm * dm.inverse();
  map::Matrix qi(n, std::vector<long>(n));
  double off = 0;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) {
      const double x = q(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
      qi[i][j] = std::lround(x);
      off = std::max(off, std::abs(x - static_cast<double>(qi[i][j])));
    }
  BOOST_TEST(off < 1e-9);
  BOOST_TEST(map::is_symplectic(qi));
}

// The signature is intrinsic: a shuffled, rigidly moved copy gives the same numbers at the
// same point.
BOOST_AUTO_TEST_CASE(signatures_follow_the_surface_not_the_numbering) {
  const mesh::Mesh a = fixtures::load_fixture({"bumpy_double_torus.off", false, 2});
  const fixtures::DeformedCopy c = fixtures::deformed_copy(a, 3);
  const mesh::Vertex v(static_cast<mesh::Mesh::size_type>(c.order[17]));
  const std::vector<double> sa = map::distance_signature(a, v), sb = map::distance_signature(c.b, mesh::Vertex(17));
  BOOST_TEST_REQUIRE(sa.size() == sb.size());
  double diff = 0, mass = 0;
  for (std::size_t i = 0; i < sa.size(); ++i) {
    diff += std::abs(sa[i] - sb[i]);
    mass += sa[i];
  }
  BOOST_TEST(sa.back() <= 1.0 + 1e-12);
  BOOST_TEST(diff < 0.05 * mass);  // the deformation changes lengths by a few per cent
}

// On a deformed copy the best match of the source's base lies near its true image.
BOOST_AUTO_TEST_CASE(the_best_match_is_near_the_true_base) {
  const mesh::Mesh a = fixtures::load_fixture({"bumpy_double_torus.off", false, 2});
  const fixtures::DeformedCopy c = fixtures::deformed_copy(a, 5);
  const mesh::Vertex s0 = highest_valence(a);
  const std::vector<mesh::Vertex> found = map::matching_bases(a, s0, c.b, 4);
  BOOST_TEST_REQUIRE(!found.empty());
  const double diag = mesh::compute_topology_report(a).bbox_diagonal;
  double nearest = 1e300;
  for (mesh::Vertex v : found) nearest = std::min(nearest, std::sqrt(CGAL::squared_distance(a.point(mesh::Vertex(c.order[v.idx()])), a.point(s0))));
  BOOST_TEST_MESSAGE("nearest of the best 4 to the true base: " << nearest / diag << " of the diagonal");
  BOOST_TEST(nearest < 0.1 * diag);
}

namespace {
// The class of a walk on a copy (same connectivity, vertices renumbered by order), pulled back
// onto the original: the copy's halfedge u -> v is the original's order[u] -> order[v].
topology::Loop pulled_back(const mesh::Mesh& a, const fixtures::DeformedCopy& c, const topology::Loop& walk) {
  topology::Loop out;
  for (mesh::Halfedge h : walk) {
    const mesh::Halfedge g = a.halfedge(mesh::Vertex(c.order[c.b.source(h).idx()]), mesh::Vertex(c.order[c.b.target(h).idx()]));
    BOOST_TEST_REQUIRE((g != mesh::Mesh::null_halfedge()));
    out.push_back(g);
  }
  return out;
}
}  // namespace

// A rigidly moved, scaled and renumbered copy is laid back exactly: residual zero, every vertex
// onto its original.
BOOST_AUTO_TEST_CASE(rigid_alignment_lays_a_moved_copy_back) {
  const mesh::Mesh a = fixtures::load_fixture({"bumpy_double_torus.off", false, 2});
  fixtures::DeformedCopy c = fixtures::deformed_copy(a, 7);
  const double turn = 2.1, s = 1.7;  // about the axis (1, 2, 2) / 3, then scaled and shifted
  const Eigen::Matrix3d r = Eigen::AngleAxisd(turn, Eigen::Vector3d(1, 2, 2) / 3).toRotationMatrix();
  for (mesh::Vertex v : c.b.vertices()) {
    const mesh::Point3& p = a.point(mesh::Vertex(c.order[v.idx()]));
    const Eigen::Vector3d q = s * (r * Eigen::Vector3d(p.x(), p.y(), p.z())) + Eigen::Vector3d(3, -1, 4);
    c.b.point(v) = mesh::Point3(q.x(), q.y(), q.z());
  }
  const std::vector<map::RigidMotion> motions = map::rigid_alignments(a, c.b);
  BOOST_TEST_REQUIRE(motions.size() == 4u);
  for (std::size_t i = 1; i < motions.size(); ++i) BOOST_TEST(motions[i - 1].residual <= motions[i].residual);
  const map::RigidMotion& m = motions.front();
  BOOST_TEST(m.residual < 1e-9);
  BOOST_TEST(std::abs(m.scale - 1 / s) < 1e-9);
  const double diag = mesh::compute_topology_report(a).bbox_diagonal;
  double worst = 0;
  for (mesh::Vertex v : c.b.vertices()) {
    worst = std::max(worst, std::sqrt(CGAL::squared_distance(m.apply(c.b.point(v)), a.point(mesh::Vertex(c.order[v.idx()])))));
    worst = std::max(worst, std::sqrt(CGAL::squared_distance(m.inverse(m.apply(c.b.point(v))), c.b.point(v))) * s);
  }
  BOOST_TEST(worst < 1e-9 * diag);
}

// The source's basis carried onto a deformed copy by the best rigid motion: each walk, pulled back
// by the true map, is in the class of the loop it came from (two independent codes: the
// copy's transport and the original's homology coordinates).
BOOST_AUTO_TEST_CASE(transported_loops_are_in_the_true_maps_classes) {
  const mesh::Mesh a = fixtures::load_fixture({"bumpy_double_torus.off", false, 2});
  const fixtures::DeformedCopy c = fixtures::deformed_copy(a, 5);
  const topology::BasisSet set = map::default_bases(a, 1);
  const topology::TreeCotree tc = topology::tree_cotree(a, highest_valence(a));
  const topology::HomologyCoordinates hc(a, tc);
  const auto expected = map::classes_on_input(a, hc, set, 0);
  const std::vector<map::RigidMotion> motions = map::rigid_alignments(a, c.b);
  BOOST_TEST_REQUIRE(!motions.empty());
  BOOST_TEST_MESSAGE("residuals " << motions[0].residual << " " << motions[1].residual);
  BOOST_TEST(motions[0].residual < 0.5 * motions[1].residual);  // the shape is not symmetric
  const map::CarriedBasis carried = map::carry_basis(set.mesh, set.bases[0].loops, set.mesh.point(set.base), c.b, motions[0]);
  const std::vector<topology::Loop>& walks = carried.loops;
  BOOST_TEST_REQUIRE(walks.size() == expected.size());
  for (std::size_t i = 0; i < walks.size(); ++i) {
    BOOST_TEST_REQUIRE(topology::is_closed_walk(c.b, walks[i]));
    BOOST_TEST((hc.of(pulled_back(a, c, walks[i])) == expected[i]));
  }
  // A basis routed in those classes (and the source basis' arrangement at its base) on the copy
  // from the image of the base: its loops are in the classes asked for ...
  topology::BasisOptions o;
  o.preferred_classes = walks;
  o.preferred_arrangement = topology::arrangement_at_base(set.mesh, set.base, set.bases[0].loops);
  const mesh::Vertex base = carried.base;
  const topology::BasisSet routed = topology::canonical_bases(c.b, base, o);
  const topology::TreeCotree tcb = topology::tree_cotree(c.b, base);
  const topology::HomologyCoordinates hcb(c.b, tcb);
  // ... read out in the same arrangement at the base as the source's basis.
  BOOST_TEST((topology::arrangement_at_base(routed.mesh, routed.base, routed.bases[0].loops) == o.preferred_arrangement));
  const auto classes = map::classes_on_input(c.b, hcb, routed, 0);
  for (std::size_t i = 0; i < walks.size(); ++i) BOOST_TEST((classes[i] == hcb.of(walks[i])));
}

// On the symmetric double and triple torus the best motion may be a symmetry, so the classes it
// carries need not be the true map's; they are still a symplectic basis, and the basis routed
// from the image of the base is in exactly those classes and reads out in the source's
// arrangement. Each loop is first routed inside a narrow corridor around its carried walk:
// without the corridors, the triple torus' fifth loop found no route in its class beside the
// first four (they were routed elsewhere in their classes), and its first loop's search, out
// along a corridor and back, was rejected as not simple.
const Fixture kSymmetric[] = {{"double_torus.off", false, 2}, {"triple_torus.off", false, 3}};
BOOST_DATA_TEST_CASE(carried_classes_are_routed_in_the_source_arrangement, bdata::make(kSymmetric), f) {
  const mesh::Mesh a = fixtures::load_fixture(f);
  const fixtures::DeformedCopy c = fixtures::deformed_copy(a, 5);
  const topology::BasisSet set = map::default_bases(a, 1);
  // The first motion (best residual first) whose carried walks' classes are a basis of H1, as
  // `--homotopy auto` takes them.
  std::optional<map::CarriedBasis> carried;
  for (const map::RigidMotion& m : map::rigid_alignments(a, c.b)) {
    map::CarriedBasis cb = map::carry_basis(set.mesh, set.bases[0].loops, set.mesh.point(set.base), c.b, m);
    const topology::HomologyCoordinates h(c.b, topology::tree_cotree(c.b, cb.base));
    const Eigen::Index n = static_cast<Eigen::Index>(cb.loops.size());
    Eigen::MatrixXd k(n, n);
    for (Eigen::Index i = 0; i < n; ++i) {
      const std::vector<long> ci = h.of(cb.loops[static_cast<std::size_t>(i)]);
      for (Eigen::Index j = 0; j < n; ++j) k(i, j) = static_cast<double>(ci[static_cast<std::size_t>(j)]);
    }
    if (std::abs(std::abs(k.determinant()) - 1) < 1e-9) {
      carried = std::move(cb);
      break;
    }
  }
  BOOST_TEST_REQUIRE(carried.has_value());
  topology::BasisOptions o;
  o.preferred_classes = carried->loops;
  o.preferred_arrangement = topology::arrangement_at_base(set.mesh, set.base, set.bases[0].loops);
  const topology::BasisSet routed = topology::canonical_bases(c.b, carried->base, o);
  const topology::TreeCotree tcb = topology::tree_cotree(c.b, carried->base);
  const topology::HomologyCoordinates hcb(c.b, tcb);
  BOOST_TEST((topology::arrangement_at_base(routed.mesh, routed.base, routed.bases[0].loops) == o.preferred_arrangement));
  // The classes asked for, up to the cyclic order of the handles (`--rotate` chooses among those).
  const auto classes = map::classes_on_input(c.b, hcb, routed, 0);
  std::vector<std::vector<long>> asked;
  for (const topology::Loop& l : carried->loops) asked.push_back(hcb.of(l));
  bool equal = false;
  for (std::size_t k = 0; k < classes.size(); k += 2) {
    std::vector<std::vector<long>> turned(classes.begin() + static_cast<long>(k), classes.end());
    turned.insert(turned.end(), classes.begin(), classes.begin() + static_cast<long>(k));
    equal = equal || turned == asked;
  }
  BOOST_TEST(equal);
}

// A basis' classes and arrangement asked for from other bases of the same mesh: the basis routed
// there reads out in exactly those classes. From most bases the loops in the arrangement's
// sectors must wind (run out along a corridor beside an earlier loop and back), which the router
// realizes by ordering the passes through each edge, in the sectors and, failing those,
// anywhere. Measured: 6 of 6 bases on the double torus and 5 of 6 on the bumpy one (3 and 5 with
// winding routes in the sectors only, 0 and 1 without). On the triple torus, from bases far from
// the walks' own, 0 of 6: no guide passes there, and the later loops find no route in their
// classes beside the first ones (see the test above for the triple torus from its carried base).
const Fixture kGenusTwo[] = {{"double_torus.off", false, 2}, {"bumpy_double_torus.off", false, 2}};
BOOST_DATA_TEST_CASE(a_basis_is_rerouted_from_other_bases_in_its_classes, bdata::make(kGenusTwo), f) {
  const mesh::Mesh a = fixtures::load_fixture(f);
  const topology::BasisSet set = map::default_bases(a, 1);
  const topology::TreeCotree tc = topology::tree_cotree(a, highest_valence(a));
  const topology::HomologyCoordinates hc(a, tc);
  const auto expected = map::classes_on_input(a, hc, set, 0);
  const map::CarriedBasis walks = map::carry_basis(set.mesh, set.bases[0].loops, set.mesh.point(set.base), a, map::RigidMotion{});
  for (std::size_t i = 0; i < walks.loops.size(); ++i) BOOST_TEST_REQUIRE((hc.of(walks.loops[i]) == expected[i]));
  topology::BasisOptions o;
  o.preferred_classes = walks.loops;
  o.preferred_arrangement = topology::arrangement_at_base(set.mesh, set.base, set.bases[0].loops);
  const std::size_t tries = 6;
  std::size_t same = 0;
  for (std::size_t t = 0; t < tries; ++t) {
    const mesh::Vertex base(static_cast<std::uint32_t>((2 * t + 1) * a.number_of_vertices() / (2 * tries)));
    const topology::BasisSet routed = topology::canonical_bases(a, base, o);
    // Equal up to the cyclic order of the handles (`--rotate` chooses among those).
    const auto classes = map::classes_on_input(a, hc, routed, 0);
    bool equal = false;
    for (std::size_t k = 0; k < classes.size(); k += 2) {
      std::vector<std::vector<long>> turned(classes.begin() + static_cast<long>(k), classes.end());
      turned.insert(turned.end(), classes.begin(), classes.begin() + static_cast<long>(k));
      equal = equal || turned == expected;
    }
    BOOST_TEST_MESSAGE(f.file << " from vertex " << base.idx() << ": " << (equal ? "the same classes" : "other classes"));
    same += equal ? 1 : 0;
  }
  BOOST_TEST(2 * same >= tries);
}

BOOST_AUTO_TEST_SUITE_END()
