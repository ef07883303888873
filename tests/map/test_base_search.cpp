#define BOOST_TEST_MODULE base_search
#include <boost/test/data/monomorphic.hpp>
#include <boost/test/data/test_case.hpp>
#include <boost/test/unit_test.hpp>

#include "map/base_search.h"
#include "map/surface_map.h"
#include "mesh/topology_report.h"
#include "support/deformed_copy.h"
#include "support/mesh_fixtures.h"

#include <Eigen/Dense>

#include <cmath>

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

BOOST_AUTO_TEST_SUITE_END()
