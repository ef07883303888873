#define BOOST_TEST_MODULE point_features
#include <boost/test/unit_test.hpp>

#include "features/feature_map.h"
#include "mesh/topology_report.h"
#include "support/deformed_copy.h"
#include "support/ground_truth.h"
#include "support/mesh_fixtures.h"

#include <cmath>

using namespace topomap;
using namespace topomap::features;

// Point features alone on closed genus-0 surfaces, on real meshes (the small sphere's cases are
// in test_feature_map): the map is made on the sphere with the points pinned and relaxed.

namespace {

FeatureCurve point_at(mesh::Vertex v) {
  FeatureCurve c;
  c.name = "p" + std::to_string(v.idx());
  c.vertices = {v};
  return c;
}

// Every point one meta-vertex, at its source vertex on the source and its target vertex on the
// target (within 1e-9 of the diagonal; the meta-mesh positions are computed independently of
// the pinning, from the overlay's barycentric coordinates).
void check_points(const FeatureMap& fm, const mesh::Mesh& source, const mesh::Mesh& target) {
  const map::MetaMesh& meta = fm.map.meta;
  const double ds = mesh::compute_topology_report(source).bbox_diagonal, dt = mesh::compute_topology_report(target).bbox_diagonal;
  for (std::size_t i = 0; i < fm.source_curves.size(); ++i) {
    const mesh::Vertex s = fm.source_curves[i].vertices.front(), t = fm.target_curves[i].vertices.front();
    const mesh::Vertex mv = meta.source_vertex_at[s.idx()];
    BOOST_TEST((mv == meta.target_vertex_at[t.idx()]), "point " << i);
    BOOST_TEST(std::sqrt(CGAL::squared_distance(meta.mesh.point(mv), source.point(s))) <= 1e-9 * ds);
    BOOST_TEST(std::sqrt(CGAL::squared_distance(meta.target_position[mv.idx()], target.point(t))) <= 1e-9 * dt);
  }
}

}  // namespace

BOOST_AUTO_TEST_SUITE(point_features_suite)

// A deformed, shuffled copy of homer with one and three points at their true partners: the map
// is recovered within #13's goal (mean 1%, max 5% of the diagonal), the points exactly.
BOOST_AUTO_TEST_CASE(a_deformed_copy_with_points_is_recovered) {
  const mesh::Mesh a = fixtures::load_fixture({"homer.off", true, 0});
  const fixtures::DeformedCopy c = fixtures::deformed_copy(a, 11);
  std::vector<std::uint32_t> in_b(c.order.size());
  for (std::uint32_t i = 0; i < c.order.size(); ++i) in_b[c.order[i]] = i;
  const std::uint32_t n = static_cast<std::uint32_t>(a.number_of_vertices());
  std::vector<FeatureCurve> sc, tc;
  for (std::uint32_t v : {0u, n / 3, 2 * n / 3}) {
    sc.push_back(point_at(mesh::Vertex(v)));
    tc.push_back(point_at(mesh::Vertex(in_b[v])));
  }
  for (std::size_t k : {1u, 3u}) {
    const FeatureMap fm = map_with_features(a, c.b, {sc.begin(), sc.begin() + static_cast<std::ptrdiff_t>(k)}, {tc.begin(), tc.begin() + static_cast<std::ptrdiff_t>(k)});
    BOOST_TEST_REQUIRE(fm.map.certificate.valid(), fm.map.certificate.problem);
    BOOST_TEST_REQUIRE(fm.on_sphere(), fm.sphere_status);
    BOOST_TEST(fm.map.certificate.features_aligned);
    check_points(fm, a, c.b);
    const auto [mean, worst] = fixtures::ground_truth_error(fm.map, a, c);
    BOOST_TEST_MESSAGE("homer, " << k << " points: ground-truth error mean " << mean << ", max " << worst << ", symmetric Dirichlet "
                                 << fm.map.distortion.symmetric_dirichlet.mean);
    BOOST_TEST(mean <= 0.01);
    BOOST_TEST(worst <= 0.05);
    BOOST_TEST(fm.map.distortion.symmetric_dirichlet.mean <= 1.06);
  }
}

// Different shapes: cow onto bull with the eight feature curves' first points (legs, tail, nose,
// horns) matched. The cut tree through eight points measured a mean symmetric Dirichlet energy
// of about 1350; on the sphere, relaxed, 4.9 (the pair without any feature: 4.9).
BOOST_AUTO_TEST_CASE(cow_onto_bull_with_eight_points) {
  const mesh::Mesh cow = fixtures::load_fixture({"cow.off", true, 0}), bull = fixtures::load_fixture({"bull.off", true, 0});
  const std::vector<FeatureSpec> specs = read_feature_file(std::filesystem::path(TOPOMAP_DATA_DIR) / "features" / "cow_bull.json");
  std::vector<FeatureCurve> sc = resolve_curves(cow, specs, true), tc = resolve_curves(bull, specs, false);
  for (auto* side : {&sc, &tc})
    for (FeatureCurve& c : *side) {
      c.vertices.resize(1);
      c.path.clear();
    }
  const FeatureMap fm = map_with_features(cow, bull, sc, tc);
  BOOST_TEST_REQUIRE(fm.map.certificate.valid(), fm.map.certificate.problem);
  BOOST_TEST_REQUIRE(fm.on_sphere(), fm.sphere_status);
  check_points(fm, cow, bull);
  BOOST_TEST_MESSAGE("cow -> bull, 8 points: symmetric Dirichlet mean " << fm.map.distortion.symmetric_dirichlet.mean << ", p95 "
                                                                      << fm.map.distortion.symmetric_dirichlet.p95);
  BOOST_TEST(fm.map.distortion.symmetric_dirichlet.mean < 10.0);
  BOOST_TEST(fm.map.distortion.symmetric_dirichlet.p95 < 30.0);
}

// A disc (nefertiti, one boundary) onto its deformed, shuffled copy with three points: the cut
// tree's tethers on the target run beside the images of the source's under the featureless
// disc map, so the relaxed map lands as near the truth as that map does (independent tethers
// forced one shortest path onto another: 4x the error on the benchmark's devil).
BOOST_AUTO_TEST_CASE(a_disc_with_three_points_follows_the_featureless_map) {
  const mesh::Mesh a = fixtures::load_fixture({"nefertiti.off", true, 0});
  const fixtures::DeformedCopy c = fixtures::deformed_copy(a, 5);
  std::vector<std::uint32_t> in_b(c.order.size());
  for (std::uint32_t i = 0; i < c.order.size(); ++i) in_b[c.order[i]] = i;
  std::vector<FeatureCurve> sc, tc;
  // interior vertices spread over the face
  std::vector<std::uint32_t> interior;
  for (mesh::Vertex v : a.vertices())
    if (!a.is_border(v)) interior.push_back(v.idx());
  for (std::size_t k : {interior.size() / 5, interior.size() / 2, 4 * interior.size() / 5}) {
    sc.push_back(point_at(mesh::Vertex(interior[k])));
    tc.push_back(point_at(mesh::Vertex(in_b[interior[k]])));
  }
  const FeatureMap featureless = map_with_features(a, c.b, {}, {});
  const FeatureMap fm = map_with_features(a, c.b, sc, tc);
  BOOST_TEST_REQUIRE(fm.map.certificate.valid(), fm.map.certificate.problem);
  BOOST_TEST(fm.features.tethers_guided, fm.features.guide_status);
  BOOST_TEST(fm.features.guide_vertices[0] == a.number_of_vertices());  // a disc's guide: full size
  BOOST_TEST(fm.features.guide_vertices[1] == c.b.number_of_vertices());
  BOOST_TEST(fm.features.tethers == 3u);
  BOOST_TEST(fm.features.boundaries_aligned.size() == 1u);
  BOOST_TEST(fm.features.boundaries_aligned[0]);
  check_points(fm, a, c.b);
  const auto [mean, worst] = fixtures::ground_truth_error(fm.map, a, c);
  const auto [mean0, worst0] = fixtures::ground_truth_error(featureless.map, a, c);
  BOOST_TEST_MESSAGE("nefertiti, 3 points: ground-truth error mean " << mean << ", max " << worst << ", symmetric Dirichlet "
                     << fm.map.distortion.symmetric_dirichlet.mean << " (no feature: " << mean0 << ", " << worst0 << ", "
                     << featureless.map.distortion.symmetric_dirichlet.mean << ")");
  BOOST_TEST(fm.map.relaxation.relaxed, fm.map.relaxation.status);
  BOOST_TEST(mean <= std::max(0.01, 1.25 * mean0));
  BOOST_TEST(worst <= std::max(0.05, 1.25 * worst0));
  BOOST_TEST(fm.map.distortion.symmetric_dirichlet.mean <= 1.1);
}

BOOST_AUTO_TEST_SUITE_END()
