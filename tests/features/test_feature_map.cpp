#define BOOST_TEST_MODULE feature_map
#include <boost/test/unit_test.hpp>

#include "features/feature_map.h"
#include "mesh/topology_report.h"
#include "support/deformed_copy.h"
#include "support/ground_truth.h"
#include "support/mesh_fixtures.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <set>

using namespace topomap;
using namespace topomap::features;
using fixtures::MeshFixture;

namespace {

struct Pair {
  MeshFixture source, target;
  const char* features;  // under data/features/
  std::size_t boundaries;
};

const Pair kCowBull{{"cow.off", true, 0}, {"bull.off", true, 0}, "cow_bull.json", 0};
const Pair kDevilNefertiti{{"mannequin-devil.off", true, 0}, {"nefertiti.off", true, 0}, "devil_nefertiti.json", 1};
const Pair kTorusElk{{"torus.off", false, 1}, {"elk.off", true, 1}, "torus_elk.json", 0};

struct Mapped {
  mesh::Mesh source, target;
  FeatureMap map;
};

Mapped map_pair(const Pair& p, const FeatureMapOptions& options = {}) {
  Mapped m;
  m.source = fixtures::load_fixture(p.source);
  m.target = fixtures::load_fixture(p.target);
  const std::vector<FeatureSpec> specs = read_feature_file(std::filesystem::path(TOPOMAP_DATA_DIR) / "features" / p.features);
  m.map = map_with_features(m.source, m.target, resolve_curves(m.source, specs, true), resolve_curves(m.target, specs, false), options);
  return m;
}

double distance_to_segment(const mesh::Point3& p, const mesh::Point3& a, const mesh::Point3& b) {
  return std::sqrt(CGAL::squared_distance(p, mesh::Kernel::Segment_3(a, b)));
}

// Distance of p to the polyline of `curve` on m, and the arc-length position of the nearest point.
std::pair<double, double> on_polyline(const mesh::Mesh& m, const FeatureCurve& curve, const mesh::Point3& p) {
  double best = 1e300, at = 0, run = 0;
  for (std::size_t k = 0; k + 1 < curve.vertices.size(); ++k) {
    const mesh::Point3 &a = m.point(curve.vertices[k]), &b = m.point(curve.vertices[k + 1]);
    const double d = distance_to_segment(p, a, b), len = std::sqrt(CGAL::squared_distance(a, b));
    if (d < best) {
      best = d;
      const double t = std::clamp(((p - a) * (b - a)) / std::max(len * len, 1e-300), 0.0, 1.0);
      at = run + t * len;
    }
    run += len;
  }
  return {best, at};
}

double diagonal(const mesh::Mesh& m) { return mesh::compute_topology_report(m).bbox_diagonal; }

// Independent of the combinatorial check: each source curve vertex sits, in the target
// geometry of the meta-mesh, on the target curve, in the same order; and the other way round.
void check_curves_geometrically(const Mapped& m) {
  const map::MetaMesh& meta = m.map.map.meta;
  const double tol_s = 1e-9 * diagonal(m.source), tol_t = 1e-9 * diagonal(m.target);
  for (std::size_t i = 0; i < m.map.source_curves.size(); ++i) {
    const FeatureCurve &sc = m.map.source_curves[i], &tc = m.map.target_curves[i];
    if (sc.is_point()) {
      const mesh::Vertex mv = meta.source_vertex_at[sc.vertices[0].idx()];
      BOOST_TEST((mv == meta.target_vertex_at[tc.vertices[0].idx()]), "point feature " << sc.name);
      BOOST_TEST(std::sqrt(CGAL::squared_distance(meta.target_position[mv.idx()], m.target.point(tc.vertices[0]))) <= tol_t);
      continue;
    }
    double last = -1;
    for (mesh::Vertex v : sc.vertices) {
      const auto [d, at] = on_polyline(m.target, tc, meta.target_position[meta.source_vertex_at[v.idx()].idx()]);
      BOOST_TEST(d <= tol_t, sc.name << ": source vertex " << v.idx() << " lands " << d << " off the target curve");
      BOOST_TEST(at >= last, sc.name << ": out of order along the target curve");
      last = at;
    }
    last = -1;
    for (mesh::Vertex w : tc.vertices) {
      const auto [d, at] = on_polyline(m.source, sc, meta.mesh.point(meta.target_vertex_at[w.idx()]));
      BOOST_TEST(d <= tol_s, sc.name << ": target vertex " << w.idx() << " lands " << d << " off the source curve");
      BOOST_TEST(at >= last, sc.name << ": out of order along the source curve");
      last = at;
    }
  }
}

// The default map is relaxed in its cut disk (relax/disk_relax.h) and less distorted, measured
// on the meta-mesh, than the paper's construction of the same pair (--no-relax), which must
// pass every check too.
// (p95_improves: false where the relaxation does not lower the 95th percentile; see check_map's
// callers.)
void check_map(const Pair& p, bool p95_improves = true) {
  const Mapped m = map_pair(p);
  const relax::RelaxReport& rr = m.map.map.relaxation;
  BOOST_TEST(rr.relaxed, rr.status);
  BOOST_TEST(rr.energy_after < rr.energy_before);
  FeatureMapOptions raw_options;
  raw_options.relax = false;
  const Mapped raw = map_pair(p, raw_options);
  BOOST_TEST(!raw.map.map.relaxation.relaxed);
  BOOST_TEST(raw.map.map.certificate.valid(), raw.map.map.certificate.problem);
  check_curves_geometrically(raw);
  BOOST_TEST(m.map.map.distortion.symmetric_dirichlet.mean < raw.map.map.distortion.symmetric_dirichlet.mean);
  if (p95_improves) BOOST_TEST(m.map.map.distortion.symmetric_dirichlet.p95 < raw.map.map.distortion.symmetric_dirichlet.p95);
  BOOST_TEST_MESSAGE(p.features << ": symmetric Dirichlet mean " << m.map.map.distortion.symmetric_dirichlet.mean << ", p95 "
                                << m.map.map.distortion.symmetric_dirichlet.p95 << " (raw " << raw.map.map.distortion.symmetric_dirichlet.mean
                                << ", " << raw.map.map.distortion.symmetric_dirichlet.p95 << ")");
  const map::MapCertificate& c = m.map.map.certificate;
  BOOST_TEST(c.valid(), c.problem);
  BOOST_TEST(c.features_requested);
  BOOST_TEST(c.features_aligned);
  for (bool a : m.map.features.aligned) BOOST_TEST(a);
  // Sewn back: the meta-mesh has the inputs' topology (chi, boundaries) and every input vertex.
  const mesh::TopologyReport rm = mesh::compute_topology_report(m.map.map.meta.mesh);
  const mesh::TopologyReport rs = mesh::compute_topology_report(m.source);
  BOOST_TEST(rm.euler_characteristic == rs.euler_characteristic);
  BOOST_TEST(rm.boundary_loops.size() == p.boundaries);
  BOOST_TEST(rm.components == 1u);
  BOOST_TEST(m.map.map.meta.mesh.number_of_vertices() >= m.source.number_of_vertices() + m.target.number_of_vertices() / 2);
  // g' as in Table 1, measured on both double covers.
  const FeatureAlignment& fa = m.map.features;
  const long g = mesh::compute_topology_report(m.source).genus;
  BOOST_TEST(fa.expected_doubled_genus == 2 * g + static_cast<long>(fa.curves + fa.boundaries) - 1);
  BOOST_TEST(m.map.map.genus == g);
  BOOST_TEST(m.map.map.predicted.size() == static_cast<std::size_t>(2 * g));
  BOOST_TEST((m.map.map.computed == m.map.map.predicted));  // f* measured on the meta-mesh
  BOOST_TEST((fa.doubled_genus_source == fa.expected_doubled_genus));
  BOOST_TEST((fa.doubled_genus_target == fa.expected_doubled_genus));
  check_curves_geometrically(m);
  // The meta-mesh's boundary lies on both inputs' boundaries.
  if (p.boundaries > 0) {
    auto rim_distance = [](const mesh::Mesh& s, const mesh::Point3& q) {
      double best = 1e300;
      for (mesh::Halfedge h : s.halfedges())
        if (s.is_border(h)) best = std::min(best, distance_to_segment(q, s.point(s.source(h)), s.point(s.target(h))));
      return best;
    };
    const map::MetaMesh& meta = m.map.map.meta;
    double worst_s = 0, worst_t = 0;
    for (mesh::Vertex v : meta.mesh.vertices())
      if (meta.mesh.is_border(v)) {
        worst_s = std::max(worst_s, rim_distance(m.source, meta.mesh.point(v)));
        worst_t = std::max(worst_t, rim_distance(m.target, meta.target_position[v.idx()]));
      }
    BOOST_TEST(worst_s <= 1e-9 * diagonal(m.source));
    BOOST_TEST(worst_t <= 1e-9 * diagonal(m.target));
  }
}

}  // namespace

// Cases labelled "quick" (seconds each) also run under the sanitizers as test_feature_map_quick.
BOOST_AUTO_TEST_SUITE(feature_map_suite)

// Cow -> bull: mean 754 -> 18; the 95th percentile stays about 35 (raw 34): the relaxation's
// energy, taken at the target's vertices, does not see the overlay cells where the true map is
// most distorted (README, "Relaxed in the cut disk").
BOOST_AUTO_TEST_CASE(closed_genus_0_animals_with_six_features) { check_map(kCowBull, false); }

BOOST_AUTO_TEST_CASE(open_faces_with_one_boundary_and_four_features) { check_map(kDevilNefertiti); }

BOOST_AUTO_TEST_CASE(a_genus_1_pair_with_two_features, *boost::unit_test::label("quick")) { check_map(kTorusElk); }

// tau with features: the target's polygon turned by K quarter turns, the feature tree hung from
// the corresponding corner; every class certified with the features aligned, f* measured equal
// to the rotation's, four different classes, the half turn negating the unturned one.
BOOST_AUTO_TEST_CASE(rotations_combine_with_features) {
  std::vector<map::Matrix> classes;
  for (int k = 0; k < 4; ++k) {
    FeatureMapOptions o;
    o.rotate = k;
    const Mapped m = map_pair(kTorusElk, o);
    const map::MapCertificate& c = m.map.map.certificate;
    BOOST_TEST(c.valid(), "rotate " << k << ": " << c.problem);
    BOOST_TEST(c.features_aligned);
    BOOST_TEST(m.map.map.rotate == k);
    BOOST_TEST((m.map.map.computed == m.map.map.predicted), "rotate " << k);
    check_curves_geometrically(m);
    classes.push_back(m.map.map.computed);
  }
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) BOOST_TEST((classes[i] != classes[j]), "rotations " << i << " and " << j << " gave one class");
  map::Matrix negated = classes[0];
  for (auto& row : negated)
    for (long& x : row) x = -x;
  BOOST_TEST((classes[2] == negated));
  // Genus 0 has no polygon to turn.
  FeatureMapOptions turned;
  turned.rotate = 1;
  BOOST_CHECK_THROW(map_pair(kCowBull, turned), FeatureError);
}

// Basis choices with features: the cut made of another basis routed clear of the features on
// each side gives another class, f* reported in the first clear bases' coordinates and measured
// on the meta-mesh equal to the prediction; --homology finds the bases and rotation of a class
// asked for (measured equal to it; the first 3 bases a side, then 6 and 12), and refuses one
// outside the search within a second.
BOOST_AUTO_TEST_CASE(basis_choices_and_homology_combine_with_features) {
  std::set<map::Matrix> classes;
  for (const auto& [i, j] : {std::pair<std::size_t, std::size_t>{0, 0}, {1, 0}, {0, 2}, {1, 1}}) {
    FeatureMapOptions o;
    o.source_basis = i;
    o.target_basis = j;
    const Mapped m = map_pair(kTorusElk, o);
    const map::SurfaceMap& f = m.map.map;
    BOOST_TEST_CONTEXT("bases " << i << "/" << j) {
      BOOST_TEST(f.certificate.valid(), f.certificate.problem);
      BOOST_TEST(f.certificate.features_aligned);
      BOOST_TEST((f.source_basis == i && f.target_basis == j));
      BOOST_TEST((f.computed == f.predicted));
      check_curves_geometrically(m);
    }
    classes.insert(f.computed);
  }
  BOOST_TEST(classes.size() == 4u);
  // (the last one beyond the first three bases: the search goes deeper)
  for (const map::Matrix& wanted : {map::Matrix{{2, 1}, {1, 1}}, map::Matrix{{0, 1}, {-1, 0}}, map::Matrix{{5, 2}, {2, 1}}}) {
    FeatureMapOptions o;
    o.homology = wanted;
    const Mapped m = map_pair(kTorusElk, o);
    BOOST_TEST(m.map.map.certificate.valid(), m.map.map.certificate.problem);
    BOOST_TEST(m.map.map.certificate.features_aligned);
    BOOST_TEST((m.map.map.computed == wanted));
  }
  FeatureMapOptions far;
  far.homology = map::Matrix{{1, 7}, {0, 1}};
  BOOST_CHECK_THROW(map_pair(kTorusElk, far), FeatureError);
  FeatureMapOptions genus0;
  genus0.source_basis = 1;
  BOOST_CHECK_THROW(map_pair(kCowBull, genus0), FeatureError);
}

// The same for genus 2: two point features, the handles exchanged by tau = 1.
BOOST_AUTO_TEST_CASE(a_genus_2_rotation_with_point_features) {
  const mesh::Mesh s = fixtures::load_fixture({"double_torus.off", false, 2}), t = fixtures::load_fixture({"bumpy_double_torus.off", false, 2});
  const std::vector<FeatureSpec> specs = parse_features(
      R"({"features": [{"name": "p1", "source": {"vertices": [10]}, "target": {"vertices": [10]}},
                       {"name": "p2", "source": {"vertices": [500]}, "target": {"vertices": [500]}}]})");
  FeatureMapOptions o;
  o.rotate = 1;
  const FeatureMap m = map_with_features(s, t, resolve_curves(s, specs, true), resolve_curves(t, specs, false), o);
  BOOST_TEST(m.map.certificate.valid(), m.map.certificate.problem);
  BOOST_TEST(m.map.certificate.features_aligned);
  BOOST_TEST((m.map.computed == m.map.predicted));
  // Handle 1 onto handle 2 and back: f* has its 2 x 2 blocks off the diagonal.
  const map::Matrix swapped = {{0, 0, 1, 0}, {0, 0, 0, 1}, {1, 0, 0, 0}, {0, 1, 0, 0}};
  BOOST_TEST((m.map.computed == swapped));
}

BOOST_AUTO_TEST_CASE(reversed_curves_are_mapped_reversed) {
  // Reversing one target curve changes which end goes where; the map must follow.
  Mapped m;
  m.source = fixtures::load_fixture(kCowBull.source);
  m.target = fixtures::load_fixture(kCowBull.target);
  std::vector<FeatureSpec> specs = read_feature_file(std::filesystem::path(TOPOMAP_DATA_DIR) / "features" / kCowBull.features);
  std::reverse(specs[0].target.points.begin(), specs[0].target.points.end());
  const std::vector<FeatureCurve> sc = resolve_curves(m.source, specs, true), tc = resolve_curves(m.target, specs, false);
  FeatureMapOptions options;
  options.relax = false;  // the ends' order is the cut tree's; the relaxation keeps it (check_map)
  m.map = map_with_features(m.source, m.target, sc, tc, options);
  BOOST_TEST(m.map.map.certificate.valid(), m.map.map.certificate.problem);
  BOOST_TEST((m.map.map.meta.source_vertex_at[sc[0].vertices.front().idx()] == m.map.map.meta.target_vertex_at[tc[0].vertices.front().idx()]));
  check_curves_geometrically(m);
}

// Point features alone on a closed genus-0 surface (libcgal-demo's 926-vertex sphere onto
// itself, each point sent to another vertex): mapped on the sphere with the points pinned, relaxed,
// certified, every point one meta-vertex at both vertices; one point works (the cut tree needs
// two features), and --no-relax with two or more keeps the paper's cut tree.
FeatureCurve point_at(std::uint32_t v, const char* name) {
  FeatureCurve c;
  c.name = name;
  c.vertices = {mesh::Vertex(v)};
  return c;
}

BOOST_AUTO_TEST_CASE(point_features_alone_are_pinned_on_the_sphere, *boost::unit_test::label("quick")) {
  Mapped m;
  m.source = m.target = fixtures::load_fixture({"sphere966.off", true, 0});
  const std::vector<FeatureCurve> from{point_at(0, "a"), point_at(500, "b"), point_at(300, "c")}, to{point_at(10, "a"), point_at(700, "b"), point_at(100, "c")};
  for (std::size_t n : {1u, 3u}) {
    const std::vector<FeatureCurve> sc(from.begin(), from.begin() + static_cast<std::ptrdiff_t>(n)), tc(to.begin(), to.begin() + static_cast<std::ptrdiff_t>(n));
    m.map = map_with_features(m.source, m.target, sc, tc);
    const map::SurfaceMap& sm = m.map.map;
    BOOST_TEST(sm.certificate.valid(), n << " points: " << sm.certificate.problem);
    BOOST_TEST(sm.certificate.features_aligned);
    BOOST_TEST_REQUIRE(m.map.on_sphere(), n << " points: " << m.map.sphere_status);
    BOOST_TEST(sm.relaxation.relaxed);
    BOOST_TEST(m.map.features.points == n);
    BOOST_TEST(m.map.features.expected_doubled_genus == 0);  // points add no handle
    BOOST_TEST(sm.sphere->pin_residual < 1e-6);               // relaxed into place, then put there exactly
    BOOST_TEST(mesh::compute_topology_report(sm.meta.mesh).euler_characteristic == 2);
    BOOST_TEST(sm.distortion.symmetric_dirichlet.mean < 3.0, n << " points: " << sm.distortion.symmetric_dirichlet.mean);  // measured 1.02 and 1.68
    check_curves_geometrically(m);
  }
  FeatureMapOptions raw;
  raw.relax = false;
  m.map = map_with_features(m.source, m.target, {from[0], from[1]}, {to[0], to[1]}, raw);
  BOOST_TEST(m.map.map.certificate.valid(), m.map.map.certificate.problem);
  BOOST_TEST(!m.map.on_sphere());  // the cut tree
  BOOST_TEST(m.map.map.certificate.features_aligned);
  check_curves_geometrically(m);
}

// Open genus-0 surfaces without any feature curve: a disc (nefertiti, one boundary) onto a
// deformed, shuffled copy of itself needs no file (its boundary's start on the target is searched
// for), and head.off (three boundaries) onto itself with only the "boundaries" list pairing them.
BOOST_AUTO_TEST_CASE(open_surfaces_without_feature_curves, *boost::unit_test::label("quick")) {
  Mapped m;
  m.source = fixtures::load_fixture({"nefertiti.off", true, 0});
  const fixtures::DeformedCopy c = fixtures::deformed_copy(m.source, 5);
  m.target = c.b;
  m.map = map_with_features(m.source, m.target, {}, {});
  const map::SurfaceMap& sm = m.map.map;
  BOOST_TEST_REQUIRE(sm.certificate.valid(), sm.certificate.problem);
  BOOST_TEST(m.map.features.boundaries_aligned.size() == 1u);
  BOOST_TEST(m.map.features.boundaries_aligned[0]);
  BOOST_TEST(m.map.features.expected_doubled_genus == 0);  // the double of a disc is a sphere
  BOOST_TEST((m.map.features.doubled_genus_source == 0L));
  BOOST_TEST_REQUIRE(m.map.features.boundary_start.has_value());
  BOOST_TEST(m.map.features.start_energies.size() >= 8u);
  const mesh::TopologyReport r = mesh::compute_topology_report(sm.meta.mesh);
  BOOST_TEST(r.euler_characteristic == 1);
  BOOST_TEST(r.boundary_loops.size() == 1u);
  const auto [mean, worst] = fixtures::ground_truth_error(sm, m.source, c);
  BOOST_TEST_MESSAGE("nefertiti onto its deformed copy, no features: ground-truth error mean " << mean << ", max " << worst
                                                                                               << ", symmetric Dirichlet " << sm.distortion.symmetric_dirichlet.mean);
  // Measured 1.8% and 8.8%, symmetric Dirichlet 1.06, with the rim sliding in the relaxation
  // (4.8% and 12% with it fixed by arc length; #13's goal is 1% and 5%: the three corners the
  // rim is split at stay where the start search put them).
  BOOST_TEST(sm.relaxation.relaxed, sm.relaxation.status);
  BOOST_TEST(mean <= 0.025);
  BOOST_TEST(worst <= 0.10);
  BOOST_TEST(sm.distortion.symmetric_dirichlet.mean <= 1.1);
  // Three boundaries paired by the list alone: tethers between them, each loop onto its partner.
  const mesh::Mesh head = fixtures::load_fixture({"head.off", true, 0});
  const std::vector<FeatureSpec> specs = read_feature_file(std::filesystem::path(TOPOMAP_DATA_DIR) / "features" / "head_head_eyes_swapped.json");
  const std::vector<mesh::Vertex> sb = resolve_boundaries(head, specs, true), tb = resolve_boundaries(head, specs, false);
  const FeatureMap fm = map_with_features(head, head, {}, {}, sb, tb);
  BOOST_TEST(fm.map.certificate.valid(), fm.map.certificate.problem);
  BOOST_TEST(fm.features.boundaries_aligned.size() == 3u);
  for (bool a : fm.features.boundaries_aligned) BOOST_TEST(a);
  BOOST_TEST(fm.features.expected_doubled_genus == 2);
  BOOST_TEST(mesh::compute_topology_report(fm.map.meta.mesh).euler_characteristic == -1);
}

// The guide map between coarse copies (what pairs above 8000 vertices a side get): homer onto its
// deformed, shuffled copy with three curves at their true partners, the copies asked for at
// 1500 vertices. The guide is made on them, its tree beats the plain one (measured: SD 1.318
// against 1.390), the map is certified, the curves aligned, and it is near the truth: 1.6% mean,
// 10.7% max (the full-size guide here: 0.9%, 5.5%, SD 1.123, in 9.5 s against 2.1 s).
BOOST_AUTO_TEST_CASE(a_large_pairs_tether_guide_is_made_on_coarse_copies) {
  const mesh::Mesh a = fixtures::load_fixture({"homer.off", true, 0});
  const fixtures::DeformedCopy c = fixtures::deformed_copy(a, 11);
  std::vector<std::uint32_t> in_b(c.order.size());
  for (std::uint32_t i = 0; i < c.order.size(); ++i) in_b[c.order[i]] = i;
  // three curves of four edges, from spread vertices, clear of each other
  std::set<std::uint32_t> near;
  std::vector<FeatureSpec> specs;
  const std::uint32_t n = static_cast<std::uint32_t>(a.number_of_vertices());
  for (std::uint32_t from : {0u, n / 3, 2 * n / 3}) {
    std::vector<std::size_t> walk{from};
    for (int k = 0; k < 4; ++k)
      for (mesh::Vertex w : a.vertices_around_target(a.halfedge(mesh::Vertex(static_cast<mesh::Mesh::size_type>(walk.back()))))) {
        bool clear = !near.count(w.idx()) && std::find(walk.begin(), walk.end(), w.idx()) == walk.end();
        for (mesh::Vertex x : a.vertices_around_target(a.halfedge(w)))
          clear = clear && (x.idx() == walk.back() || std::find(walk.begin(), walk.end(), x.idx()) == walk.end());
        if (clear) {
          walk.push_back(w.idx());
          break;
        }
      }
    BOOST_TEST_REQUIRE(walk.size() == 5u);
    for (std::size_t v : walk)
      for (mesh::Vertex x : a.vertices_around_target(a.halfedge(mesh::Vertex(static_cast<mesh::Mesh::size_type>(v))))) near.insert(x.idx());
    FeatureSpec f;
    f.name = "c" + std::to_string(from);
    f.source.vertices = walk;
    for (std::size_t v : walk) f.target.vertices.push_back(in_b[v]);
    specs.push_back(f);
  }
  const std::vector<FeatureCurve> sc = resolve_curves(a, specs, true), tc = resolve_curves(c.b, specs, false);
  FeatureMapOptions o;
  o.coarse_guide_above = 2000;
  const FeatureMap fm = map_with_features(a, c.b, sc, tc, o);
  BOOST_TEST_REQUIRE(fm.map.certificate.valid(), fm.map.certificate.problem);
  BOOST_TEST(fm.map.certificate.features_aligned);
  BOOST_TEST(fm.features.guide_status.empty(), fm.features.guide_status);
  BOOST_TEST(fm.features.guide_vertices[0] == 1500u);
  BOOST_TEST(fm.features.guide_vertices[1] == 1500u);
  BOOST_TEST(fm.features.tether_energies.size() == 2u);
  const auto [mean, worst] = fixtures::ground_truth_error(fm.map, a, c);
  BOOST_TEST_MESSAGE("homer, 3 curves, coarse guide: ground-truth error mean " << mean << ", max " << worst << ", symmetric Dirichlet "
                                                                              << fm.map.distortion.symmetric_dirichlet.mean << " (guided "
                                                                              << fm.features.tethers_guided << ", energies "
                                                                              << fm.features.tether_energies[0] << ", "
                                                                              << fm.features.tether_energies[1] << "), guide "
                                                                              << fm.features.guide_seconds << " s, its SD " << fm.features.guide_energy);
  BOOST_TEST(fm.features.tethers_guided);
  BOOST_TEST(fm.features.tether_energies[1] < fm.features.tether_energies[0]);
  BOOST_TEST(mean <= 0.02);
  BOOST_TEST(worst <= 0.12);
}

BOOST_AUTO_TEST_CASE(topologies_it_cannot_map_are_refused, *boost::unit_test::label("quick")) {
  const mesh::Mesh cow = fixtures::load_fixture(kCowBull.source), bull = fixtures::load_fixture(kCowBull.target);
  const mesh::Mesh torus = fixtures::load_fixture({"torus.off", false, 1});
  const mesh::Mesh face = fixtures::load_fixture(kDevilNefertiti.target);
  const std::vector<FeatureSpec> specs = read_feature_file(std::filesystem::path(TOPOMAP_DATA_DIR) / "features" / kCowBull.features);
  const std::vector<FeatureCurve> sc = resolve_curves(cow, specs, true), tc = resolve_curves(bull, specs, false);
  auto message = [](const std::function<void()>& f) {
    try {
      f();
    } catch (const FeatureError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  BOOST_TEST(message([&] { map_with_features(cow, torus, sc, tc); }).find("genus differs") != std::string::npos);
  BOOST_TEST(message([&] { map_with_features(cow, face, sc, tc); }).find("boundary loops differ") != std::string::npos);
  std::vector<FeatureCurve> fewer = tc;
  fewer.pop_back();
  BOOST_TEST(message([&] { map_with_features(cow, bull, sc, fewer); }).find("unequal numbers") != std::string::npos);
  std::vector<FeatureCurve> point = tc;
  point[0].vertices.resize(1);
  point[0].path.clear();
  BOOST_TEST(message([&] { map_with_features(cow, bull, sc, point); }).find("is a curve on the source but a point on the target") != std::string::npos);
}

BOOST_AUTO_TEST_CASE(several_boundaries_are_paired_as_the_file_says, *boost::unit_test::label("quick")) {
  // head.off: neck and two eye holes. Mapped onto itself with the eyes kept, then exchanged.
  const mesh::Mesh head = fixtures::load_fixture({"head.off", true, 0});
  const double tol = 1e-9 * diagonal(head);
  auto loop_through = [&](std::size_t v) {
    std::vector<mesh::Point3> pts;
    mesh::Halfedge b0 = mesh::Mesh::null_halfedge();
    for (mesh::Halfedge h : head.halfedges_around_target(head.halfedge(mesh::Vertex(static_cast<mesh::Mesh::size_type>(v)))))
      if (head.is_border(h)) b0 = h;
    BOOST_TEST_REQUIRE((b0 != mesh::Mesh::null_halfedge()));
    std::vector<mesh::Vertex> vs;
    for (mesh::Halfedge h = b0;;) {
      vs.push_back(head.source(h));
      h = head.prev(h);
      if (h == b0) break;
    }
    return vs;
  };
  auto distance_to_loop = [&](const std::vector<mesh::Vertex>& loop, const mesh::Point3& p) {
    double d = 1e300;
    for (std::size_t k = 0; k < loop.size(); ++k)
      d = std::min(d, distance_to_segment(p, head.point(loop[k]), head.point(loop[(k + 1) % loop.size()])));
    return d;
  };
  for (const char* file : {"head_head.json", "head_head_eyes_swapped.json"}) {
    const std::vector<FeatureSpec> specs = read_feature_file(std::filesystem::path(TOPOMAP_DATA_DIR) / "features" / file);
    const std::vector<mesh::Vertex> sb = resolve_boundaries(head, specs, true), tb = resolve_boundaries(head, specs, false);
    BOOST_TEST_REQUIRE(sb.size() == 3u);
    const FeatureMap fm = map_with_features(head, head, resolve_curves(head, specs, true), resolve_curves(head, specs, false), sb, tb);
    BOOST_TEST(fm.map.certificate.valid(), file << ": " << fm.map.certificate.problem);
    BOOST_TEST(fm.features.boundaries_aligned.size() == 3u);
    const mesh::TopologyReport r = mesh::compute_topology_report(fm.map.meta.mesh);
    BOOST_TEST(r.boundary_loops.size() == 3u);
    BOOST_TEST(r.euler_characteristic == -1);
    BOOST_TEST(fm.features.expected_doubled_genus == 2);  // 0 curves + 3 boundaries - 1
    // Independently: every source vertex of boundary i lands on target boundary i.
    for (std::size_t i = 0; i < 3; ++i) {
      const std::vector<mesh::Vertex> from = loop_through(sb[i].idx()), onto = loop_through(tb[i].idx());
      double worst = 0;
      for (mesh::Vertex v : from)
        worst = std::max(worst, distance_to_loop(onto, fm.map.meta.target_position[fm.map.meta.source_vertex_at[v.idx()].idx()]));
      BOOST_TEST(worst <= tol, file << ": boundary " << i << " lands " << worst << " off its partner");
    }
  }
  // Two or more boundaries need the list; a list must name each loop once.
  std::vector<FeatureSpec> specs = read_feature_file(std::filesystem::path(TOPOMAP_DATA_DIR) / "features" / "head_head.json");
  const std::vector<FeatureCurve> curves = resolve_curves(head, specs, true);
  std::string e;
  try {
    cut_tree(head, curves);
  } catch (const FeatureError& x) {
    e = x.what();
  }
  BOOST_TEST(e.find("\"boundaries\" list (--features FILE)") != std::string::npos, e);
  specs.back().source = specs[specs.size() - 2].source;  // two markers on one eye
  e.clear();
  try {
    resolve_boundaries(head, specs, true);
  } catch (const FeatureError& x) {
    e = x.what();
  }
  BOOST_TEST(e.find("is on the same boundary loop as") != std::string::npos, e);
}


BOOST_AUTO_TEST_SUITE_END()
