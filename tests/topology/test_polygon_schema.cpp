#define BOOST_TEST_MODULE polygon_schema
#include <boost/test/data/monomorphic.hpp>
#include <boost/test/data/test_case.hpp>
#include <boost/test/unit_test.hpp>

#include "mesh/load_mesh.h"
#include "mesh/topology_report.h"
#include "support/mesh_fixtures.h"
#include "support/test_cases.h"
#include "topology/cut_mesh.h"
#include "topology/homology.h"
#include "topology/polygon_schema.h"

#include <filesystem>
#include <map>
#include <random>

using namespace topomap;
using namespace topomap::topology;
namespace fs = std::filesystem;
namespace bdata = boost::unit_test::data;

namespace {

Word canonical_word(int g) {
  Word w;
  for (int i = 0; i < g; ++i)
    for (int x : {2 * i + 1, 2 * i + 2, -(2 * i + 1), -(2 * i + 2)}) w.push_back(x);
  return w;
}

// The intersection form of the canonical word's letters: iota(x_i, y_i) = sign, else 0.
long form(const std::vector<long>& a, const std::vector<long>& b, long sign) {
  long s = 0;
  for (std::size_t i = 0; i + 1 < a.size(); i += 2) s += sign * (a[i] * b[i + 1] - a[i + 1] * b[i]);
  return s;
}

std::vector<long> signed_class(const Normalization& n, int letter) {
  std::vector<long> c = n.classes[std::abs(letter)];
  if (letter < 0)
    for (long& x : c) x = -x;
  return c;
}

}  // namespace

BOOST_AUTO_TEST_SUITE(polygon_schema)

BOOST_AUTO_TEST_CASE(recognizes_words) {
  BOOST_TEST(is_canonical(canonical_word(1)));
  BOOST_TEST(is_canonical(canonical_word(3)));
  BOOST_TEST(is_canonical(Word{2, -1, -2, 1}));                   // y x^-1 y^-1 x: a rotation of a block
  BOOST_TEST(!is_canonical(Word{1, 2, 3, -1, -2, -3, 4, -4}));  // not blocks
  BOOST_TEST(!is_one_vertex_orientable(Word{1, 2, 1, -2}));      // 1 twice forwards
  BOOST_TEST(is_one_vertex_orientable(Word{1, 2, 3, 4, -1, -2, -3, -4}));
  BOOST_TEST(normalize(canonical_word(2)).moves.empty());
  BOOST_CHECK_THROW(normalize(Word{1, 1, -1, -1}), std::invalid_argument);
}

// Random cut-and-paste scrambles of canonical words, normalized back: the final handles are a
// symplectic basis for the form of the original letters.
BOOST_AUTO_TEST_CASE(normalizes_scrambled_words_to_symplectic_bases) {
  std::mt19937 rng(fixtures::run_seed());
  for (int trial = 0; trial < 300; ++trial) {
    const int g = 1 + trial % 4;
    Word w = canonical_word(g);
    // Scramble: random moves, each replacing a random letter by a diagonal, relabelled so the
    // word keeps letters 1..2g; classes tracked over the canonical letters.
    std::vector<std::vector<long>> cls(2 * g + 1, std::vector<long>(2 * g, 0));
    for (int k = 1; k <= 2 * g; ++k) cls[k][k - 1] = 1;
    for (int step = 0; step < 6; ++step) {
      const std::size_t m = w.size();
      const std::size_t i = rng() % m, j = (i + 1 + rng() % (m - 1)) % m;
      const int paste = w[rng() % m];
      std::vector<long> cd(2 * g, 0);
      for (std::size_t k = i; k != j; k = (k + 1) % m)
        for (int t = 0; t < 2 * g; ++t) cd[t] += (w[k] > 0 ? 1 : -1) * cls[std::abs(w[k])][t];
      const bool paste_in_piece = [&] {  // paste's inverse must be in the other piece
        bool a = false, b = false;
        for (std::size_t k = i; k != j; k = (k + 1) % m) {
          a = a || w[k] == paste;
          b = b || w[k] == -paste;
        }
        return a != b;
      }();
      if (!paste_in_piece) continue;
      Word next = cut_paste(w, {i, j, paste, 2 * g + 1});
      for (int& x : next)
        if (std::abs(x) == 2 * g + 1) x = x > 0 ? std::abs(paste) : -std::abs(paste);
      cls[std::abs(paste)] = cd;
      w = next;
      BOOST_TEST_REQUIRE(is_one_vertex_orientable(w), "trial " << trial << ": " << to_string(w));
    }
    const Normalization n = normalize(w);
    BOOST_TEST_REQUIRE(is_canonical(n.word));
    BOOST_TEST(n.handles.size() == static_cast<std::size_t>(g));
    BOOST_TEST(n.moves.size() <= 2u * g);
    // Classes over the canonical letters: compose through the scramble's classes.
    auto over_canonical = [&](int letter) {
      const std::vector<long> c = signed_class(n, letter);  // over the scrambled word's letters
      std::vector<long> out(2 * g, 0);
      for (int k = 0; k < 2 * g; ++k)
        for (int t = 0; t < 2 * g; ++t) out[t] += c[k] * cls[k + 1][t];
      return out;
    };
    for (std::size_t a = 0; a < n.handles.size(); ++a)
      for (std::size_t b = 0; b < n.handles.size(); ++b) {
        const auto xa = over_canonical(n.handles[a].first), ya = over_canonical(n.handles[a].second);
        const auto xb = over_canonical(n.handles[b].first), yb = over_canonical(n.handles[b].second);
        BOOST_TEST(form(xa, yb, 1) == (a == b ? 1 : 0), "trial " << trial << " word " << to_string(w));
        BOOST_TEST(form(xa, xb, 1) == 0);
        BOOST_TEST(form(ya, yb, 1) == 0);
      }
  }
}

using Fixture = fixtures::MeshFixture;
const Fixture kMeshes[] = {{"torus.off", false, 1}, {"double_torus.off", false, 2}, {"triple_torus.off", false, 3},
                           {"eight.off", true, 2},  {"helmet.off", true, 3}};

// The greedy cut graph opens each mesh to a disk; its boundary word is a one-vertex schema whose
// normalization is a symplectic basis for the mesh's own intersection form.
BOOST_DATA_TEST_CASE(greedy_cut_to_canonical_homology_basis, bdata::make(kMeshes), f) {
  const mesh::Mesh m = fixtures::load_fixture(f);
  const TreeCotree tc = tree_cotree(m, mesh::Vertex(0));
  std::vector<char> cut(m.number_of_edges(), 0);
  std::vector<Loop> loops;
  std::map<std::size_t, int> letter_of;  // generator edge -> letter
  for (std::size_t i = 0; i < tc.generators.size(); ++i) {
    loops.push_back(generator_loop(m, tc, tc.generators[i]));
    for (mesh::Halfedge h : loops.back()) cut[m.edge(h).idx()] = 1;
    letter_of[tc.generators[i].idx()] = static_cast<int>(i + 1);
  }
  std::size_t cut_edges = 0;
  for (char c : cut) cut_edges += c;
  const CutMesh disk = cut_along_edges(m, cut);
  const mesh::TopologyReport r = mesh::compute_topology_report(disk.mesh);
  BOOST_TEST(r.euler_characteristic == 1);
  BOOST_TEST_REQUIRE(r.boundary_loops.size() == 1u);
  BOOST_TEST(disk.boundary.size() == 2 * cut_edges);
  std::map<std::size_t, int> seen;
  for (mesh::Halfedge h : disk.boundary) ++seen[h.idx()];
  for (const auto& [h, k] : seen) BOOST_TEST(k == 1);  // each direction of each cut edge once
  // The schema: generator edges along the boundary, signed by direction.
  Word w;
  for (mesh::Halfedge h : disk.boundary) {
    auto it = letter_of.find(m.edge(h).idx());
    if (it != letter_of.end()) w.push_back(h == m.halfedge(m.edge(h), 0) ? it->second : -it->second);
  }
  BOOST_TEST_REQUIRE(is_one_vertex_orientable(w), to_string(w));
  const Normalization n = normalize(w);
  BOOST_TEST_MESSAGE(f.file << ": greedy word " << to_string(w) << " -> " << to_string(n.word) << " in "
                            << n.moves.size() << " moves");
  const auto q = intersection_matrix(m, loops);
  auto iota = [&](int a, int b) {
    const auto ca = signed_class(n, a), cb = signed_class(n, b);
    long s = 0;
    for (std::size_t i = 0; i < ca.size(); ++i)
      for (std::size_t j = 0; j < cb.size(); ++j) s += ca[i] * q[i][j] * cb[j];
    return s;
  };
  const long sign = iota(n.handles[0].first, n.handles[0].second);
  BOOST_TEST(std::abs(sign) == 1);
  for (std::size_t a = 0; a < n.handles.size(); ++a)
    for (std::size_t b = 0; b < n.handles.size(); ++b) {
      BOOST_TEST(iota(n.handles[a].first, n.handles[b].second) == (a == b ? sign : 0));
      BOOST_TEST(iota(n.handles[a].first, n.handles[b].first) == 0);
      BOOST_TEST(iota(n.handles[a].second, n.handles[b].second) == 0);
    }
}

BOOST_AUTO_TEST_SUITE_END()
