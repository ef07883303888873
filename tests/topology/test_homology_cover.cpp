#define BOOST_TEST_MODULE homology_cover
#include <boost/test/data/monomorphic.hpp>
#include <boost/test/data/test_case.hpp>
#include <boost/test/unit_test.hpp>

#include "mesh/load_mesh.h"
#include "support/mesh_fixtures.h"
#include "topology/homology_cover.h"

#include <CGAL/Curves_on_surface_topology.h>
#include <CGAL/Path_on_surface.h>

#include <gmpxx.h>

#include <filesystem>
#include <set>

using namespace topomap;
using namespace topomap::topology;
namespace fs = std::filesystem;
namespace bdata = boost::unit_test::data;

namespace {

using Fixture = fixtures::MeshFixture;
const Fixture kMeshes[] = {{"torus.off", false, 1}, {"double_torus.off", false, 2}, {"triple_torus.off", false, 3},
                           {"elk.off", true, 1},    {"eight.off", true, 2},         {"helmet.off", true, 3}};


// Rank over Q of integer row vectors.
std::size_t rank_of(std::vector<std::vector<long>> rows) {
  std::vector<std::vector<mpq_class>> a;
  for (const auto& r : rows) a.emplace_back(r.begin(), r.end());
  std::size_t rank = 0;
  const std::size_t cols = a.empty() ? 0 : a[0].size();
  for (std::size_t c = 0; c < cols && rank < a.size(); ++c) {
    std::size_t p = rank;
    while (p < a.size() && a[p][c] == 0) ++p;
    if (p == a.size()) continue;
    std::swap(a[p], a[rank]);
    for (std::size_t i = 0; i < a.size(); ++i)
      if (i != rank && a[i][c] != 0) {
        const mpq_class f = a[i][c] / a[rank][c];
        for (std::size_t j = c; j < cols; ++j) a[i][j] -= f * a[rank][j];
      }
    ++rank;
  }
  return rank;
}

}  // namespace

BOOST_AUTO_TEST_SUITE(homology_cover)

BOOST_DATA_TEST_CASE(shortest_loop_per_class, bdata::make(kMeshes), f) {
  const mesh::Mesh m = fixtures::load_fixture(f);
  const TreeCotree tc = tree_cotree(m, mesh::Vertex(0));
  const HomologyCoordinates h(m, tc);
  const CoverSearch s = shortest_loops_by_class(m, tc, h, {.layers = 2, .length_factor = 2.0, .max_candidates = 60});
  BOOST_TEST_MESSAGE(f.file << ": " << s.candidates.size() << " candidates, " << s.states_explored
                            << " states, layers used " << s.layers_used);
  BOOST_TEST_REQUIRE(!s.candidates.empty());
  std::set<std::vector<long>> classes;
  for (std::size_t i = 0; i < s.candidates.size(); ++i) {
    const CandidateLoop& c = s.candidates[i];
    BOOST_TEST(is_closed_walk(m, c.loop));
    BOOST_TEST((m.source(c.loop.front()) == tc.base));
    BOOST_TEST((h.of(c.loop) == c.homology));  // the walk really is in the class it was found for
    BOOST_TEST(std::abs(length(m, c.loop) - c.length) <= 1e-9 * c.length);
    if (i > 0) BOOST_TEST(s.candidates[i - 1].length <= c.length);
    std::vector<long> neg = c.homology;
    for (long& x : neg) x = -x;
    BOOST_TEST(!classes.count(neg));
    BOOST_TEST(classes.insert(c.homology).second);
  }
  // Independent: the shortest essential loop through the base closes one non-tree edge with
  // the shortest-path tree (Erickson-Whittlesey), here among loops of nonzero class.
  double best = std::numeric_limits<double>::infinity();
  for (mesh::Edge e : m.edges()) {
    if (tc.in_tree[e.idx()]) continue;
    const Loop l = generator_loop(m, tc, e);
    const auto c = h.of(l);
    if (std::any_of(c.begin(), c.end(), [](long x) { return x != 0; })) best = std::min(best, length(m, l));
  }
  BOOST_TEST(std::abs(s.candidates.front().length - best) <= 1e-9 * best,
             "cover " << s.candidates.front().length << " vs tree loops " << best);
  // Enough candidates to span H1.
  std::vector<std::vector<long>> rows;
  for (const auto& c : s.candidates) rows.push_back(c.homology);
  BOOST_TEST(rank_of(rows) == 2u * f.genus);
  // Direct intersection numbers of candidates agree with their classes under the generator form.
  std::vector<Loop> gens;
  for (mesh::Edge e : tc.generators) gens.push_back(generator_loop(m, tc, e));
  const auto q = intersection_matrix(m, gens);
  const std::size_t k = std::min<std::size_t>(s.candidates.size(), 8);
  for (std::size_t i = 0; i < k; ++i)
    for (std::size_t j = 0; j < k; ++j) {
      long predicted = 0;
      for (std::size_t x = 0; x < q.size(); ++x)
        for (std::size_t y = 0; y < q.size(); ++y)
          predicted += s.candidates[i].homology[x] * q[x][y] * s.candidates[j].homology[y];
      BOOST_TEST(algebraic_intersection(m, s.candidates[i].loop, s.candidates[j].loop) == predicted);
    }
}

BOOST_DATA_TEST_CASE(cgal_oracle_candidates_are_essential, bdata::make(kMeshes), f) {
  const mesh::Mesh m = fixtures::load_fixture(f);
  const TreeCotree tc = tree_cotree(m, mesh::Vertex(0));
  const HomologyCoordinates h(m, tc);
  const CoverSearch s = shortest_loops_by_class(m, tc, h, {.layers = 2, .length_factor = 2.0, .max_candidates = 12});
  CGAL::Surface_mesh_topology::Curves_on_surface_topology<mesh::Mesh> cst(m);
  for (const CandidateLoop& c : s.candidates) {
    CGAL::Surface_mesh_topology::Path_on_surface<mesh::Mesh> p(m);
    for (mesh::Halfedge x : c.loop) p.push_back(x);
    BOOST_TEST(!cst.is_contractible(p));
  }
}

BOOST_AUTO_TEST_CASE(bad_options_are_refused) {
  const mesh::Mesh m = fixtures::load_fixture({"torus.off", false, 1});
  const TreeCotree tc = tree_cotree(m, mesh::Vertex(0));
  const HomologyCoordinates h(m, tc);
  BOOST_CHECK_THROW(shortest_loops_by_class(m, tc, h, {.layers = 0}), std::invalid_argument);
  BOOST_CHECK_THROW(shortest_loops_by_class(m, tc, h, {.layers = 16}), std::invalid_argument);
}

BOOST_AUTO_TEST_SUITE_END()
