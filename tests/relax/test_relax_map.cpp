#define BOOST_TEST_MODULE relax_map
#include <boost/test/data/monomorphic.hpp>
#include <boost/test/data/test_case.hpp>
#include <boost/test/unit_test.hpp>

#include "map/surface_map.h"
#include "mesh/build_mesh.h"
#include "mesh/topology_report.h"
#include "relax/local_global.h"
#include "relax/progressive_sphere.h"
#include "relax/sphere_map.h"
#include "support/deformed_copy.h"
#include "support/ground_truth.h"
#include "support/mesh_fixtures.h"

#include <CGAL/Subdivision_method_3/subdivision_methods_3.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <cmath>
#include <random>

using namespace topomap;
namespace bdata = boost::unit_test::data;
using Fixture = fixtures::MeshFixture;

namespace {

struct Pair {
  Fixture source, target;
};
std::ostream& operator<<(std::ostream& o, const Pair& p) { return o << p.source.file << " -> " << p.target.file; }

const Pair kTorusPairs[] = {{{"torus.off", false, 1}, {"elk.off", true, 1}},
                            {{"torus.off", false, 1}, {"knot1.off", true, 1}},
                            {{"bumpy_torus.off", false, 1}, {"torus.off", false, 1}}};


map::MapOptions options(map::MapOptions::Relax r) {
  map::MapOptions o;
  o.relax = r;
  return o;
}

}  // namespace

BOOST_AUTO_TEST_SUITE(relax_suite)

// Relaxed maps keep every certificate and their homotopy class, and lower the energy.
BOOST_DATA_TEST_CASE(relaxed_torus_maps_keep_certificate_and_class, bdata::make(kTorusPairs), pair) {
  const mesh::Mesh source = fixtures::load_fixture(pair.source), target = fixtures::load_fixture(pair.target);
  const map::SurfaceMap raw = map::map_surfaces(source, target, options(map::MapOptions::Relax::Never));
  const map::SurfaceMap relaxed = map::map_surfaces(source, target, options(map::MapOptions::Relax::Always));
  BOOST_TEST_REQUIRE(raw.certificate.valid(), raw.certificate.problem);
  BOOST_TEST_REQUIRE(relaxed.certificate.valid(), relaxed.certificate.problem);
  BOOST_TEST(relaxed.computed == relaxed.predicted);
  BOOST_TEST(relaxed.computed == raw.computed);  // relaxing does not leave the class
  BOOST_TEST(relaxed.relaxation.energy_after < relaxed.relaxation.energy_before);
  // What is returned never measures worse than the raw map (the raw map stays otherwise).
  BOOST_TEST(relaxed.distortion.symmetric_dirichlet.mean <= raw.distortion.symmetric_dirichlet.mean);
  BOOST_TEST(relaxed.distortion.collapsed == 0u);
  // Moving the source back against the relaxed target (stage 4) never leaves a map that measures
  // worse on its meta-mesh than the same relaxation without it (torus -> elk: its vertex
  // energies fall, the meta-mesh measures worse, so the map before the move is kept).
  map::MapOptions without = options(map::MapOptions::Relax::Always);
  without.relaxation.move_source_back = false;
  const map::SurfaceMap front = map::map_surfaces(source, target, without);
  BOOST_TEST_REQUIRE(front.certificate.valid(), front.certificate.problem);
  BOOST_TEST(front.relaxation.back_iterations == 0);
  BOOST_TEST(relaxed.distortion.symmetric_dirichlet.mean <= front.distortion.symmetric_dirichlet.mean);
  BOOST_TEST_MESSAGE(pair << ": " << (relaxed.relaxation.relaxed ? "relaxed" : relaxed.relaxation.status) << ", symmetric Dirichlet "
                          << raw.distortion.symmetric_dirichlet.mean << " -> " << relaxed.distortion.symmetric_dirichlet.mean
                          << " (without moving the source back " << front.distortion.symmetric_dirichlet.mean << "; "
                          << (relaxed.relaxation.source_moved ? std::string("moved") : relaxed.relaxation.back_status) << ")");
  // Every vertex of both inputs is still a meta-vertex (the refined surfaces start with them).
  BOOST_TEST(relaxed.meta.source_vertex_at.size() >= source.number_of_vertices());
  BOOST_TEST(relaxed.meta.target_vertex_at.size() >= target.number_of_vertices());
}

// Genus 9 (a 36-gon): the base's corner copies are paired by group elements that are products
// of up to 35 side pairings with entries near 1e4, and each chart is a product of the pairings
// its vertex crossed. Formed in double they drifted (by 7e-7, and 6e-6 over the relaxation's
// steps), and the relaxation stopped before its first step ("a seam vertex's copies are not
// paired by their sides"), then the source's cut took one tile for two. Onto itself the raw map
// is the identity, which relaxing cannot improve: both sides' relaxations run and the raw map
// stays because nothing is lower. (The source's cut still fails at this genus: two crossings
// of one seam closer than its parameters' grid, which the report says.)
BOOST_AUTO_TEST_CASE(a_genus_9_self_map_relaxes_through_every_stage) {
  const mesh::Mesh m = fixtures::load_fixture({"couplingdown.off", true, 9});
  const map::SurfaceMap relaxed = map::map_surfaces(m, m, options(map::MapOptions::Relax::Always));
  BOOST_TEST_REQUIRE(relaxed.certificate.valid(), relaxed.certificate.problem);
  BOOST_TEST(relaxed.relaxation.source_iterations > 0);
  // the source's cut gets past the three failures that rounding in double caused
  for (const char* earlier : {"tiles overlap inside a target triangle", "the polygon's corners meet more than one target triangle",
                              "the two triangles of an edge see different seam crossings"})
    BOOST_TEST(relaxed.relaxation.source_status != earlier);
  BOOST_TEST(relaxed.relaxation.target_iterations > 0);
  BOOST_TEST(relaxed.relaxation.status == "relaxing did not lower the energy");
  BOOST_TEST(relaxed.relaxation.energy_before < 1.0 + 1e-9);  // the identity
  BOOST_TEST(relaxed.computed == relaxed.predicted);
}

// On the torus any class is an automorphism of the flat torus applied before relaxing: the
// measured f* is the one asked for.
BOOST_AUTO_TEST_CASE(any_torus_class_is_realized) {
  const mesh::Mesh source = fixtures::load_fixture({"torus.off", false, 1}), target = fixtures::load_fixture({"knot1.off", true, 1});
  for (const std::array<long, 4> a : {std::array<long, 4>{1, 1, 0, 1}, {0, -1, 1, 0}, {2, 1, 1, 1}}) {
    map::MapOptions o;
    o.relaxation.torus_class = a;
    const map::SurfaceMap m = map::map_surfaces(source, target, o);
    BOOST_TEST_REQUIRE(m.relaxation.relaxed, m.relaxation.status);
    BOOST_TEST_REQUIRE(m.certificate.valid(), m.certificate.problem);
    const map::Matrix wanted = {{a[3], -a[2]}, {-a[1], a[0]}};  // A^-T with the default bases
    BOOST_TEST(m.computed == wanted);
    BOOST_TEST(map::is_symplectic(m.computed));
  }
}

// Synthetic pairs with a known map: a mesh without symmetry against a smoothly deformed,
// shuffled copy of itself; --homotopy auto finds the class and the map lands near the truth.
// Genus 1 chooses among the flat torus' automorphisms, genus 2 searches the target's base.
struct Recovery {
  Fixture mesh;
  double mean, worst;  // ground-truth error bounds, over the diagonal
};
std::ostream& operator<<(std::ostream& o, const Recovery& r) { return o << r.mesh.file; }
// The goal is a mean of 1% and a maximum of 5%; these pairs measure 1.6% / 4.8% (genus 1)
// and 1.5% / 5.4% (genus 2; 1.7% / 6.1% before the source moved back against the relaxed
// target): the energy's minimum is not exactly the truth. The test holds on to that.
const Recovery kRecoveries[] = {{{"bumpy_torus.off", false, 1}, 0.02, 0.05}, {{"bumpy_double_torus.off", false, 2}, 0.02, 0.07}};

BOOST_DATA_TEST_CASE(a_deformed_copy_is_recovered, bdata::make(kRecoveries), r) {
  const mesh::Mesh a = fixtures::load_fixture(r.mesh);
  const unsigned seed = 7;
  BOOST_TEST_MESSAGE("shuffle seed " << seed);
  const fixtures::DeformedCopy c = fixtures::deformed_copy(a, seed);
  map::MapOptions o;
  o.homotopy_auto = true;
  const map::SurfaceMap m = map::map_surfaces(a, c.b, o);
  BOOST_TEST_REQUIRE(m.certificate.valid(), m.certificate.problem);
  BOOST_TEST_REQUIRE(m.relaxation.relaxed, m.relaxation.status);
  BOOST_TEST(m.candidates.size() >= 2u);
  const auto [mean, worst] = fixtures::ground_truth_error(m, a, c);
  BOOST_TEST_MESSAGE(r << ": ground-truth error mean " << mean << ", max " << worst << ", symmetric Dirichlet " << m.distortion.symmetric_dirichlet.mean
                       << "; the source moved back: " << m.relaxation.source_moved << " (" << m.relaxation.energy_symmetric_before << " -> "
                       << m.relaxation.energy_symmetric_after << ")");
  BOOST_TEST(mean <= r.mean);
  BOOST_TEST(worst <= r.worst);
  BOOST_TEST(m.distortion.symmetric_dirichlet.mean <= 1.05);
  // The class found is reported in the default bases' coordinates: asking for it again with
  // those bases' search gives a map in the same class when it is among them (f* symplectic always).
  BOOST_TEST(map::is_symplectic(m.computed));
  BOOST_TEST(m.computed == m.predicted);
}

// Above LocalGlobalStep::kDirectVertices the steps are truncated conjugate-gradient solves and
// the map stage carries momentum (relax/local_global.h, kMomentum): the bumpy torus subdivided
// once (11.7k vertices) onto its deformed copy (--homotopy auto) lands near the truth with the
// energy of a near-isometry. Measured: error mean 1.78%, max 5.99%, SD 1.0023 in 14 map steps;
// with plain truncated steps 2.08%, 6.84%, SD 1.0025 in 18 (those fail the bounds below).
BOOST_AUTO_TEST_CASE(a_large_deformed_copy_relaxes_with_momentum) {
  mesh::Mesh a = fixtures::load_fixture({"bumpy_torus.off", false, 1});
  CGAL::Subdivision_method_3::Loop_subdivision(a, CGAL::parameters::number_of_iterations(1));
  BOOST_TEST_REQUIRE(relax::LocalGlobalStep::truncated(a.number_of_vertices()));
  const fixtures::DeformedCopy c = fixtures::deformed_copy(a, 7);
  map::MapOptions o;
  o.homotopy_auto = true;
  const map::SurfaceMap m = map::map_surfaces(a, c.b, o);
  BOOST_TEST_REQUIRE(m.certificate.valid(), m.certificate.problem);
  BOOST_TEST_REQUIRE(m.relaxation.relaxed, m.relaxation.status);
  const auto [mean, worst] = fixtures::ground_truth_error(m, a, c);
  BOOST_TEST_MESSAGE("bumpy torus subdivided: ground-truth error mean " << mean << ", max " << worst << ", symmetric Dirichlet "
                                                                        << m.distortion.symmetric_dirichlet.mean << ", map steps "
                                                                        << m.relaxation.iterations);
  BOOST_TEST(m.relaxation.energy_after < m.relaxation.energy_before);
  BOOST_TEST(mean <= 0.02);
  BOOST_TEST(worst <= 0.065);
  BOOST_TEST(m.distortion.symmetric_dirichlet.mean <= 1.05);
}

// Landmarks tell a symmetric shape's maps apart. The torus of revolution onto its deformed copy
// (--homotopy auto): every turn about its axis is nearly as good, so the class and placement are
// the landmarks' to choose. Three naming the truth give the truth; three naming the truth turned
// by pi about the axis give that map instead. Either way the map is certified and each landmark
// lands near its partner.
BOOST_AUTO_TEST_CASE(landmarks_choose_among_symmetric_maps) {
  const mesh::Mesh a = fixtures::load_fixture({"torus.off", false, 1});
  const fixtures::DeformedCopy c = fixtures::deformed_copy(a, 5);
  const std::uint32_t n = static_cast<std::uint32_t>(a.number_of_vertices());
  const double diag = mesh::compute_topology_report(a).bbox_diagonal;
  mesh::Vector3 centre(0, 0, 0);
  for (mesh::Vertex v : a.vertices()) centre = centre + (a.point(v) - CGAL::ORIGIN) / n;
  // The half turn about the axis (z, through the centre), and each A vertex's nearest image.
  auto turned = [&](const mesh::Point3& p) { return mesh::Point3(2 * centre.x() - p.x(), 2 * centre.y() - p.y(), p.z()); };
  auto nearest = [&](const mesh::Point3& p) {
    mesh::Vertex best(0);
    for (mesh::Vertex v : a.vertices())
      if (CGAL::squared_distance(a.point(v), p) < CGAL::squared_distance(a.point(best), p)) best = v;
    return best;
  };
  const std::uint32_t picked[3] = {0, n / 3, (2 * n) / 3};  // B vertices (shuffled: spread at random)
  for (const bool symmetric : {false, true}) {
    map::MapOptions o;
    o.homotopy_auto = true;
    for (std::uint32_t i : picked) {
      const mesh::Vertex truth(c.order[i]);
      o.relaxation.landmarks.push_back({symmetric ? nearest(turned(a.point(truth))) : truth, mesh::Vertex(i)});
    }
    const map::SurfaceMap m = map::map_surfaces(a, c.b, o);
    BOOST_TEST_REQUIRE(m.certificate.valid(), m.certificate.problem);
    BOOST_TEST(m.computed == m.predicted);
    BOOST_TEST_REQUIRE(m.landmark_error.size() == 3u);
    for (double e : m.landmark_error) BOOST_TEST(e <= 0.03);
    // each B vertex against where the chosen correspondence puts it on A
    double mean = 0, worst = 0;
    for (std::uint32_t i = 0; i < n; ++i) {
      const mesh::Point3 want = symmetric ? turned(a.point(mesh::Vertex(c.order[i]))) : a.point(mesh::Vertex(c.order[i]));
      const double e = std::sqrt(CGAL::squared_distance(m.meta.mesh.point(m.meta.target_vertex_at[i]), want)) / diag;
      mean += e / n;
      worst = std::max(worst, e);
    }
    BOOST_TEST_MESSAGE("torus, landmarks " << (symmetric ? "turned by pi" : "true") << ": error mean " << mean << ", max " << worst
                                           << ", landmarks " << m.landmark_mean() << ", symmetric Dirichlet " << m.distortion.symmetric_dirichlet.mean);
    BOOST_TEST(mean <= 0.03);
    BOOST_TEST(worst <= 0.08);
    BOOST_TEST(m.distortion.symmetric_dirichlet.mean <= 1.1);
  }
}

// Genus 0 without features, on the sphere: a deformed, shuffled copy of libcgal-demo's homer is
// recovered within the goal, certified, and the same twice to the bit.
// The goal; this pair (the same triangulation, deformed and shuffled) measures 0.26% and
// 1.3%, symmetric Dirichlet 1.028. Remeshed (quality_bench) it is 0.59% and 4.5%.
constexpr double kGenusZeroMean = 0.01, kGenusZeroWorst = 0.05;
BOOST_AUTO_TEST_CASE(a_genus_zero_deformed_copy_is_recovered_on_the_sphere) {
  const mesh::Mesh a = fixtures::load_fixture({"homer.off", true, 0});
  const fixtures::DeformedCopy c = fixtures::deformed_copy(a, 11);
  const map::SurfaceMap m = map::map_surfaces(a, c.b), again = map::map_surfaces(a, c.b);
  BOOST_TEST_REQUIRE(m.certificate.valid(), m.certificate.problem);
  BOOST_TEST_REQUIRE(m.sphere.has_value());
  BOOST_TEST(m.sphere->relaxed);
  BOOST_TEST(m.sphere->energy_after <= m.sphere->energy_before);
  BOOST_TEST(m.computed.empty());
  const auto [mean, worst] = fixtures::ground_truth_error(m, a, c);
  BOOST_TEST_MESSAGE("homer: ground-truth error mean " << mean << ", max " << worst << ", symmetric Dirichlet " << m.distortion.symmetric_dirichlet.mean);
  BOOST_TEST(mean <= kGenusZeroMean);
  BOOST_TEST(worst <= kGenusZeroWorst);
  BOOST_TEST(m.distortion.symmetric_dirichlet.mean <= 1.06);
  BOOST_TEST_REQUIRE(again.meta.mesh.number_of_vertices() == m.meta.mesh.number_of_vertices());
  BOOST_TEST((again.meta.target_position == m.meta.target_position));
}

// data/cow_remeshed.off is libcgal-demo's cow deformed and remeshed (quality_bench's cow B): the
// stereographic embedding crowds a horn below double precision from every pole tried and was
// refused; coarse to fine it embeds, and the cow maps onto it, certified.
BOOST_AUTO_TEST_CASE(the_remeshed_cow_embeds_and_maps) {
  const mesh::Mesh cow = fixtures::load_fixture({"cow.off", true, 0}), remeshed = fixtures::load_fixture({"cow_remeshed.off", false, 0});
  const map::SurfaceMap m = map::map_surfaces(cow, remeshed);
  BOOST_TEST_REQUIRE(m.certificate.valid(), m.certificate.problem);
  BOOST_TEST_REQUIRE(m.sphere.has_value());
  BOOST_TEST(m.sphere->energy_after <= m.sphere->energy_before);
  BOOST_TEST(m.meta.source_vertex_at.size() >= cow.number_of_vertices());
  BOOST_TEST(m.meta.target_vertex_at.size() >= remeshed.number_of_vertices());
  // Against the truth (data/cow_remeshed_truth.csv, quality_bench's: each remeshed vertex's true
  // preimage on the cow): the two evened spheres sit in different minima, so the target's own
  // sphere turned into place relaxed to 8.9% of the diagonal; built up coarse to fine as a map
  // onto the cow it lands 1.1% (the bench's figure, measured on the target).
  std::ifstream truth(std::filesystem::path(TOPOMAP_DATA_DIR) / "cow_remeshed_truth.csv");
  BOOST_TEST_REQUIRE(truth.good());
  std::string line;
  std::getline(truth, line);  // header
  const double diagonal = mesh::compute_topology_report(cow).bbox_diagonal;
  double mean = 0, worst = 0;
  std::size_t n = 0;
  while (std::getline(truth, line)) {
    std::istringstream row(line);
    std::string field[4];
    for (std::string& f : field) std::getline(row, f, ',');
    const mesh::Vertex mv = m.meta.target_vertex_at.at(std::stoul(field[0]));
    const double e = std::sqrt(CGAL::squared_distance(m.meta.mesh.point(mv), mesh::Point3(std::stod(field[1]), std::stod(field[2]), std::stod(field[3])))) / diagonal;
    mean += e;
    worst = std::max(worst, e);
    ++n;
  }
  BOOST_TEST_REQUIRE(n == remeshed.number_of_vertices());
  mean /= static_cast<double>(n);
  BOOST_TEST_MESSAGE("cow -> cow remeshed: ground-truth error mean " << mean << ", max " << worst << "; symmetric Dirichlet "
                     << m.distortion.symmetric_dirichlet.mean << " (map energy " << m.sphere->energy_before << " -> "
                     << m.sphere->energy_after << "), start " << m.sphere->start);
  BOOST_TEST(m.sphere->start == "coarse to fine");
  BOOST_TEST(mean <= 0.02);
  BOOST_TEST(worst <= 0.2);
}

// The sphere embedding alone (coarse to fine, each level evened): every triangle of the remeshed
// cow, of homer and of a tetrahedron comes out positive on the sphere; a torus, which no collapses
// take down to a tetrahedron, is refused by the coarse-to-fine stage.
BOOST_AUTO_TEST_CASE(the_sphere_embedding_turns_no_triangle_over) {
  auto turned = [](const mesh::Mesh& m, const std::vector<std::array<double, 3>>& x) {
    std::size_t bad = 0;
    for (mesh::Face f : m.faces()) {
      std::vector<Eigen::Vector3d> c;
      for (mesh::Halfedge h : m.halfedges_around_face(m.halfedge(f))) {
        const auto& p = x[m.target(h).idx()];
        c.emplace_back(p[0], p[1], p[2]);
      }
      bad += c[0].dot(c[1].cross(c[2])) > 0 ? 0 : 1;
    }
    return bad;
  };
  const mesh::BuiltMesh tetra = mesh::build_manifold_mesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}});
  BOOST_TEST_REQUIRE(tetra.ok(), tetra.problem);
  for (const mesh::Mesh& m : {fixtures::load_fixture({"cow_remeshed.off", false, 0}), fixtures::load_fixture({"homer.off", true, 0}), tetra.mesh}) {
    const std::vector<std::array<double, 3>> x = relax::sphere_embedding(m);
    BOOST_TEST_REQUIRE(x.size() == m.number_of_vertices());
    for (const auto& p : x) BOOST_TEST(std::abs(std::hypot(p[0], p[1], p[2]) - 1) < 1e-12);
    BOOST_TEST(turned(m, x) == 0u);
  }
  const relax::EvenSphere nothing = [](const mesh::Mesh&, const std::vector<std::uint32_t>&, std::vector<Eigen::Vector3d>&) {};
  BOOST_TEST(!relax::progressive_sphere(fixtures::load_fixture({"torus.off", false, 1}), nothing).has_value());
}

// A coarse copy (the collapses of the sphere embedding, stopped early): homer down to 1000
// vertices, closed genus 0 still, every vertex one of homer's at its place, the marked ones kept.
BOOST_AUTO_TEST_CASE(a_coarse_copy_keeps_the_marked_vertices_and_the_topology) {
  const mesh::Mesh homer = fixtures::load_fixture({"homer.off", true, 0});
  std::vector<char> keep(homer.number_of_vertices(), 0);
  std::vector<std::uint32_t> marked;
  for (std::uint32_t v = 0; v < homer.number_of_vertices(); v += 97) {
    keep[v] = 1;
    marked.push_back(v);
  }
  const std::optional<relax::CoarseMesh> c = relax::coarsen(homer, 1000, keep);
  BOOST_TEST_REQUIRE(c.has_value());
  BOOST_TEST(c->mesh.number_of_vertices() == 1000u);
  BOOST_TEST(c->original.size() == c->mesh.number_of_vertices());
  const mesh::TopologyReport r = mesh::compute_topology_report(c->mesh);
  BOOST_TEST(r.genus == 0);
  BOOST_TEST(r.boundary_loops.empty());
  BOOST_TEST(r.components == 1u);
  for (mesh::Vertex v : c->mesh.vertices()) BOOST_TEST((c->mesh.point(v) == homer.point(mesh::Vertex(c->original[v.idx()]))));
  for (std::uint32_t v : marked) BOOST_TEST((std::find(c->original.begin(), c->original.end(), v) != c->original.end()));
  BOOST_TEST(!relax::coarsen(homer, 1000, std::vector<char>(3, 0)).has_value());  // one flag per vertex
}

// The same inputs give the same map twice, to the bit (torus and, over the hyperbolic polygon,
// genus 2).
const Pair kDeterminismPairs[] = {{{"torus.off", false, 1}, {"elk.off", true, 1}}, {{"double_torus.off", false, 2}, {"eight.off", true, 2}}};

BOOST_DATA_TEST_CASE(relaxing_is_deterministic, bdata::make(kDeterminismPairs), pair) {
  const mesh::Mesh source = fixtures::load_fixture(pair.source), target = fixtures::load_fixture(pair.target);
  const map::SurfaceMap x = map::map_surfaces(source, target), y = map::map_surfaces(source, target);
  BOOST_TEST_REQUIRE(x.relaxation.relaxed, x.relaxation.status);
  BOOST_TEST_REQUIRE(x.meta.mesh.number_of_vertices() == y.meta.mesh.number_of_vertices());
  bool same = x.meta.target_position == y.meta.target_position;
  for (mesh::Vertex v : x.meta.mesh.vertices()) same = same && x.meta.mesh.point(v) == y.meta.mesh.point(v);
  BOOST_TEST(same);
  BOOST_TEST(x.relaxation.energy_after == y.relaxation.energy_after);
}

// Genus >= 2, relaxed by default over the hyperbolic polygon: certified, in the raw map's class,
// never measuring worse than the raw map. Double torus onto the eight: relaxed, the energy
// lowered. Triple torus onto the helmet (very different shapes): the relaxed map's energy (target
// triangles against their images' chords) is lower, but measured on the meta-mesh it is worse,
// so the raw map stays and the report says why.
struct HigherGenusPair {
  Pair pair;
  bool relaxed;  // expected outcome
};
std::ostream& operator<<(std::ostream& o, const HigherGenusPair& p) { return o << p.pair; }
const HigherGenusPair kHigherGenusPairs[] = {{{{"double_torus.off", false, 2}, {"eight.off", true, 2}}, true},
                                             {{{"triple_torus.off", false, 3}, {"helmet.off", true, 3}}, false}};

BOOST_DATA_TEST_CASE(higher_genus_maps_are_relaxed_in_their_class, bdata::make(kHigherGenusPairs), p) {
  const mesh::Mesh source = fixtures::load_fixture(p.pair.source), target = fixtures::load_fixture(p.pair.target);
  const map::SurfaceMap raw = map::map_surfaces(source, target, options(map::MapOptions::Relax::Never));
  const map::SurfaceMap m = map::map_surfaces(source, target);
  BOOST_TEST_REQUIRE(m.certificate.valid(), m.certificate.problem);
  BOOST_TEST(m.computed == m.predicted);
  BOOST_TEST(m.computed == raw.computed);
  BOOST_TEST(m.distortion.symmetric_dirichlet.mean <= raw.distortion.symmetric_dirichlet.mean);
  BOOST_TEST(m.distortion.collapsed == 0u);
  BOOST_TEST(m.relaxation.source_relaxed, m.relaxation.source_status);
  BOOST_TEST(m.relaxation.energy_after < m.relaxation.energy_before);
  BOOST_TEST(m.relaxation.relaxed == p.relaxed, m.relaxation.status);
  if (m.relaxation.relaxed) {
    // The base is not pinned: the seams now cross target edges, and the corner point became a vertex.
    BOOST_TEST(m.relaxation.seam_crossings > 0u);
    BOOST_TEST(m.target.sliced.base.idx() >= target.number_of_vertices());
  } else {
    BOOST_TEST(m.relaxation.status.find("raw kept") == 0u, m.relaxation.status);
  }
  BOOST_TEST_MESSAGE(p << ": " << m.relaxation.status << ", symmetric Dirichlet " << raw.distortion.symmetric_dirichlet.mean << " -> "
                       << m.distortion.symmetric_dirichlet.mean);
}

BOOST_AUTO_TEST_SUITE_END()
