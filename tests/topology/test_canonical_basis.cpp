#define BOOST_TEST_MODULE canonical_basis
#include <boost/test/data/monomorphic.hpp>
#include <boost/test/data/test_case.hpp>
#include <boost/test/unit_test.hpp>

#include "mesh/load_mesh.h"
#include "mesh/topology_report.h"
#include "support/mesh_fixtures.h"
#include "topology/canonical_basis.h"
#include "topology/cut_mesh.h"
#include "topology/polygon_schema.h"

#include <CGAL/Curves_on_surface_topology.h>
#include <CGAL/Path_on_surface.h>

#include <gmpxx.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <set>

using namespace topomap;
using namespace topomap::topology;
namespace fs = std::filesystem;
namespace bdata = boost::unit_test::data;

namespace {

using Fixture = fixtures::MeshFixture;
const Fixture kMeshes[] = {{"torus.off", false, 1},  {"elk.off", true, 1},    {"knot1.off", true, 1},
                           {"double_torus.off", false, 2}, {"eight.off", true, 2}, {"joint.off", true, 2},
                           {"helmet.off", true, 3},  {"triple_torus.off", false, 3}};


const BasisOptions kOptions{.cover = {.layers = 2, .length_factor = 1.5, .max_candidates = 40}, .count = 5, .keep_clear = {}, .preferred_classes = {}, .preferred_arrangement = {}};

std::vector<std::vector<long>> standard_form(std::size_t n) {
  std::vector<std::vector<long>> j(n, std::vector<long>(n, 0));
  for (std::size_t i = 0; i + 1 < n; i += 2) {
    j[i][i + 1] = 1;
    j[i + 1][i] = -1;
  }
  return j;
}

// Exact inverse of an integer matrix with determinant +-1, as rationals.
std::vector<std::vector<mpq_class>> inverse(const std::vector<std::vector<long>>& a) {
  const std::size_t n = a.size();
  std::vector<std::vector<mpq_class>> m(n, std::vector<mpq_class>(2 * n));
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j) m[i][j] = a[i][j];
    m[i][n + i] = 1;
  }
  for (std::size_t c = 0; c < n; ++c) {
    std::size_t p = c;
    while (m[p][c] == 0) ++p;
    std::swap(m[p], m[c]);
    const mpq_class d = m[c][c];
    for (auto& x : m[c]) x /= d;
    for (std::size_t r = 0; r < n; ++r)
      if (r != c && m[r][c] != 0) {
        const mpq_class f = m[r][c];
        for (std::size_t k = 0; k < 2 * n; ++k) m[r][k] -= f * m[c][k];
      }
  }
  std::vector<std::vector<mpq_class>> inv(n, std::vector<mpq_class>(n));
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) inv[i][j] = m[i][n + j];
  return inv;
}

// Checks (a) to (d) of the basis issue for one basis on the set's mesh.
// Cuts the mesh along the loops (letters 1..n, in order), checks the result is one disk, and
// returns its boundary word as cut_along_edges walks it, each side one letter; base_copies: how
// many corners of the disk are copies of the base.
Word cut_disk_word(const mesh::Mesh& m, const std::vector<Loop>& loops, Vertex base, std::size_t& base_copies) {
  std::vector<char> cut(m.number_of_edges(), 0);
  std::map<std::size_t, int> letter;  // halfedge -> signed letter
  for (std::size_t i = 0; i < loops.size(); ++i)
    for (Halfedge h : loops[i]) {
      cut[m.edge(h).idx()] = 1;
      letter[h.idx()] = static_cast<int>(i + 1);
      letter[m.opposite(h).idx()] = -static_cast<int>(i + 1);
    }
  const CutMesh disk = cut_along_edges(m, cut);
  const mesh::TopologyReport r = mesh::compute_topology_report(disk.mesh);
  BOOST_TEST(r.euler_characteristic == 1);
  BOOST_TEST(r.boundary_loops.size() == 1u);
  base_copies = 0;
  for (Vertex v : disk.original_vertex) base_copies += v == base;
  Word w;
  for (Halfedge h : disk.boundary) {
    const int x = letter.at(h.idx());
    if (w.empty() || w.back() != x) w.push_back(x);
  }
  // Each side of the disk is one whole loop: collapse runs of the same letter.
  while (w.size() > 1 && w.front() == w.back()) w.pop_back();
  return w;
}

void check_basis(const BasisSet& set, const HomologyBasis& b, int genus, const std::string& what) {
  const mesh::Mesh& m = set.mesh;
  const std::size_t n = 2 * static_cast<std::size_t>(genus);
  BOOST_TEST_CONTEXT(what) {
    BOOST_TEST_REQUIRE(b.loops.size() == n);
    // (a) simple loops through the base, meeting only there, sharing no edge.
    std::map<std::size_t, int> vertex_use;
    std::set<std::size_t> edges;
    for (const Loop& l : b.loops) {
      BOOST_TEST_REQUIRE(is_closed_walk(m, l));
      BOOST_TEST((m.source(l.front()) == set.base));
      std::set<std::size_t> own;
      for (Halfedge h : l) {
        BOOST_TEST(own.insert(m.source(h).idx()).second, "a loop repeats a vertex");
        BOOST_TEST(edges.insert(m.edge(h).idx()).second, "two loops share an edge");
      }
      for (std::size_t v : own)
        if (v != set.base.idx()) ++vertex_use[v];
    }
    for (const auto& [v, k] : vertex_use) BOOST_TEST(k == 1, "vertex " << v << " is on " << k << " loops");
    // (b) the intersection matrix, computed directly on the mesh, is the standard form J.
    const auto q = intersection_matrix(m, b.loops);
    const auto j = standard_form(n);
    for (std::size_t r = 0; r < n; ++r)
      for (std::size_t c = 0; c < n; ++c) BOOST_TEST(q[r][c] == j[r][c], "iota(" << r << ", " << c << ")");
    // (c) cutting along the loops gives one disk whose boundary reads a1 b1 a1^-1 b1^-1 ...
    std::size_t copies = 0;
    Word w = cut_disk_word(m, b.loops, set.base, copies);
    BOOST_TEST(copies == 2 * n);
    if (!b.counter_clockwise) {
      std::reverse(w.begin(), w.end());
      for (int& x : w) x = -x;
    }
    Word canonical;
    for (int i = 0; i < genus; ++i)
      for (int x : {2 * i + 1, 2 * i + 2, -(2 * i + 1), -(2 * i + 2)}) canonical.push_back(x);
    BOOST_TEST(same_cyclic_word(w, canonical), "boundary word " << to_string(w));
    // (d) CGAL's Surface_mesh_topology: essential, pairwise not freely homotopic, and the
    //     product of the commutators is contractible.
    using Path = CGAL::Surface_mesh_topology::Path_on_surface<mesh::Mesh>;
    CGAL::Surface_mesh_topology::Curves_on_surface_topology<mesh::Mesh> cst(m);
    std::vector<Path> paths, inverses;
    for (const Loop& l : b.loops) {
      Path p(m), pi(m);
      for (Halfedge h : l) p.push_back(h);
      for (auto it = l.rbegin(); it != l.rend(); ++it) pi.push_back(m.opposite(*it));
      BOOST_TEST(!cst.is_contractible(p));
      paths.push_back(p);
      inverses.push_back(pi);
    }
    for (std::size_t x = 0; x < n; ++x)
      for (std::size_t y = x + 1; y < n; ++y) {
        BOOST_TEST(!cst.are_freely_homotopic(paths[x], paths[y]));
        BOOST_TEST(!cst.are_freely_homotopic(paths[x], inverses[y]));
      }
    Path product(m);
    for (std::size_t i = 0; i < n; i += 2)
      for (const Path* part : {&paths[i], &paths[i + 1], &inverses[i], &inverses[i + 1]})
        for (std::size_t k = 0; k < part->length(); ++k) product.push_back((*part)[k]);
    BOOST_TEST_REQUIRE(product.is_closed());
    BOOST_TEST(cst.is_contractible(product));
  }
}

// The initial system a basis was normalized from (HomologyBasis::initial): 2g simple loops
// through the base, disjoint elsewhere, that cut the surface into one disk whose boundary reads
// initial_word (in one of its two readings), with a unimodular intersection matrix (a basis of
// H1), checked on the mesh directly.
void check_initial_system(const BasisSet& set, const HomologyBasis& b, int genus, const std::string& what) {
  const mesh::Mesh& m = set.mesh;
  const std::size_t n = 2 * static_cast<std::size_t>(genus);
  BOOST_TEST_CONTEXT(what << ", initial system") {
    BOOST_TEST_REQUIRE(b.initial.size() == n);
    std::set<std::size_t> vertices, edges;
    for (const Loop& l : b.initial) {
      BOOST_TEST_REQUIRE(is_closed_walk(m, l));
      BOOST_TEST((m.source(l.front()) == set.base));
      for (Halfedge h : l) {
        if (m.source(h) != set.base) BOOST_TEST(vertices.insert(m.source(h).idx()).second, "loops meet away from the base");
        BOOST_TEST(edges.insert(m.edge(h).idx()).second, "an edge is walked twice");
      }
    }
    std::size_t copies = 0;
    const Word w = cut_disk_word(m, b.initial, set.base, copies);
    BOOST_TEST(copies == 2 * n);
    Word other(w.rbegin(), w.rend());
    for (int& x : other) x = -x;
    BOOST_TEST((same_cyclic_word(w, b.initial_word) || same_cyclic_word(other, b.initial_word)),
               "boundary word " << to_string(w) << ", reported " << to_string(b.initial_word));
    const auto q = intersection_matrix(m, b.initial);
    std::vector<std::vector<mpq_class>> a(n, std::vector<mpq_class>(n));
    for (std::size_t x = 0; x < n; ++x)
      for (std::size_t y = 0; y < n; ++y) a[x][y] = q[x][y];
    mpq_class det = 1;
    for (std::size_t c = 0; c < n; ++c) {
      std::size_t p = c;
      while (p < n && a[p][c] == 0) ++p;
      BOOST_TEST_REQUIRE(p < n, "singular intersection matrix");
      if (p != c) {
        std::swap(a[p], a[c]);
        det = -det;
      }
      det *= a[c][c];
      for (std::size_t rr = c + 1; rr < n; ++rr) {
        const mpq_class f = a[rr][c] / a[c][c];
        for (std::size_t k = c; k < n; ++k) a[rr][k] -= f * a[c][k];
      }
    }
    BOOST_TEST((det == 1 || det == -1), "determinant " << det);
  }
}

Vertex highest_degree_vertex(const mesh::Mesh& m) {
  Vertex base(0);
  for (Vertex v : m.vertices())
    if (m.degree(v) > m.degree(base)) base = v;
  return base;
}

}  // namespace

BOOST_AUTO_TEST_SUITE(canonical_basis)

BOOST_DATA_TEST_CASE(first_five_bases_are_canonical_and_distinct, bdata::make(kMeshes), f) {
  const mesh::Mesh input = fixtures::load_fixture(f);
  const BasisSet set = canonical_bases(input, Vertex(0), kOptions);
  BOOST_TEST_REQUIRE(set.bases.size() == 5u);
  BOOST_TEST_MESSAGE(f.file << ": " << input.number_of_vertices() << " -> " << set.mesh.number_of_vertices()
                            << " vertices, " << set.ucs_layers << " layers");
  for (std::size_t k = 0; k < set.bases.size(); ++k) {
    check_basis(set, set.bases[k], f.genus, "basis " + std::to_string(k));
    check_initial_system(set, set.bases[k], f.genus, "basis " + std::to_string(k));
  }
  // (e) classes: each basis is symplectic for the input's form, and basis k relative to basis 0
  //     is an integer symplectic matrix with determinant 1; the bases are distinct.
  const TreeCotree tc = tree_cotree(input, Vertex(0));
  std::vector<Loop> gens;
  for (Edge e : tc.generators) gens.push_back(generator_loop(input, tc, e));
  const auto q = intersection_matrix(input, gens);
  const std::size_t n = 2 * static_cast<std::size_t>(f.genus);
  const auto j = standard_form(n);
  const auto c0_inv = inverse(set.bases[0].classes);
  std::set<std::set<std::vector<long>>> distinct;
  for (const HomologyBasis& b : set.bases) {
    const auto& c = b.classes;
    for (std::size_t x = 0; x < n; ++x)
      for (std::size_t y = 0; y < n; ++y) {
        long v = 0;
        for (std::size_t s = 0; s < n; ++s)
          for (std::size_t t = 0; t < n; ++t) v += c[x][s] * q[s][t] * c[y][t];
        BOOST_TEST(v == j[x][y]);
      }
    // R = C_k C_0^-1: integer, R J R^T = J, det 1.
    std::vector<std::vector<mpq_class>> rel(n, std::vector<mpq_class>(n, 0));
    for (std::size_t x = 0; x < n; ++x)
      for (std::size_t y = 0; y < n; ++y)
        for (std::size_t s = 0; s < n; ++s) rel[x][y] += c[x][s] * c0_inv[s][y];
    std::vector<std::vector<long>> ri(n, std::vector<long>(n));
    for (std::size_t x = 0; x < n; ++x)
      for (std::size_t y = 0; y < n; ++y) {
        BOOST_TEST(rel[x][y].get_den() == 1);
        ri[x][y] = rel[x][y].get_num().get_si();
      }
    for (std::size_t x = 0; x < n; ++x)
      for (std::size_t y = 0; y < n; ++y) {
        long v = 0;
        for (std::size_t s = 0; s < n; ++s)
          for (std::size_t t = 0; t < n; ++t) v += ri[x][s] * j[s][t] * ri[y][t];
        BOOST_TEST(v == j[x][y]);
      }
    std::set<std::vector<long>> key;
    for (const auto& row : c) {
      std::vector<long> neg = row;
      for (long& t : neg) t = -t;
      key.insert(std::min(row, neg));
    }
    distinct.insert(key);
  }
  BOOST_TEST(distinct.size() == set.bases.size());
  // Every vertex of the subdivided mesh lies on the input surface where its location says.
  double worst = 0;
  for (Vertex v : set.mesh.vertices()) {
    double x = 0, y = 0, z = 0, w = 0;
    for (const auto& [u, t] : set.input_location[v.idx()]) {
      x += t * input.point(u).x();
      y += t * input.point(u).y();
      z += t * input.point(u).z();
      w += t;
    }
    BOOST_TEST(std::abs(w - 1) < 1e-12);
    const auto& p = set.mesh.point(v);
    worst = std::max({worst, std::abs(p.x() - x), std::abs(p.y() - y), std::abs(p.z() - z)});
  }
  BOOST_TEST(worst < 1e-9);
}

namespace {
mesh::Mesh grid_torus(int n, int m, double tube) {
  mesh::PolygonSoup soup;
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < n; ++i) {
      const double u = 2 * M_PI * i / n, v = 2 * M_PI * j / m;
      soup.points.push_back({(2 + tube * std::cos(v)) * std::cos(u), (2 + tube * std::cos(v)) * std::sin(u), tube * std::sin(v)});
    }
  auto id = [&](int i, int j) { return static_cast<std::size_t>(((j + m) % m) * n + (i + n) % n); };
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < n; ++i) {
      soup.polygons.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      soup.polygons.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return mesh::mesh_from_valid_soup(soup);
}
}  // namespace

// libcgal-demo meshes the routing refused (coverage_bench, 2026-12-17). On the elephant and the
// anchor an early loop took the class a later one was asked for, and routing that one then
// separated the surface ("no route", "not one disk"); on the refined elephant a loop needs more
// crossings of the reference loops than the bounded counts follow (the parity search finds it).
// The coupling and the turbine (genus 9, 11) were beyond the search's genus: their initial
// classes are the tree-cotree generators' (no homology cover above genus 6).
// On joint.off (genus 2) one candidate set of classes cannot be routed (the cut along its loops
// is not one disk): the enumeration skips it and still gives three bases.
// Each gets its bases through its highest-degree vertex, each checked in full (CGAL's
// Surface_mesh_topology among the checks).
struct OnceRefused {
  Fixture mesh;
  std::size_t count;  // bases asked for
};
std::ostream& operator<<(std::ostream& o, const OnceRefused& r) { return o << r.mesh; }
const OnceRefused kOnceRefused[] = {
    {{"elephant.off", true, 3}, 3}, {{"anchor.off", true, 4}, 3}, {{"anchor_dense.off", true, 4}, 3}, {{"refined_elephant.off", true, 3}, 1},
    {{"couplingdown.off", true, 9}, 1}, {{"turbine.off", true, 11}, 1}, {{"joint.off", true, 2}, 3}};
BOOST_DATA_TEST_CASE(meshes_once_refused_get_their_bases, bdata::make(kOnceRefused), f) {
  const mesh::Mesh input = fixtures::load_fixture(f.mesh);
  const Vertex base = highest_degree_vertex(input);
  BasisOptions options;
  options.count = f.count;
  const BasisSet set = canonical_bases(input, base, options);
  BOOST_TEST_REQUIRE(set.bases.size() == f.count);
  for (std::size_t k = 0; k < set.bases.size(); ++k)
    check_basis(set, set.bases[k], f.mesh.genus, std::string(f.mesh.file) + " basis " + std::to_string(k));
}

// Beyond the candidate search's classes: the bundled torus' shortest classes give 15 bases (the
// search at its widest); Dehn twists of those supply more, each a canonical basis again, all
// distinct (`topomap basis --count 30` gives 30).
BOOST_AUTO_TEST_CASE(dehn_twists_extend_the_enumeration) {
  const mesh::Mesh input = fixtures::load_fixture({"torus.off", false, 1});
  const Vertex base = highest_degree_vertex(input);
  BasisOptions options;
  options.count = 17;
  const BasisSet set = canonical_bases(input, base, options);
  BOOST_TEST_REQUIRE(set.bases.size() == 17u);
  std::set<std::set<std::vector<long>>> distinct;
  for (std::size_t k = 0; k < set.bases.size(); ++k) {
    check_basis(set, set.bases[k], 1, "torus basis " + std::to_string(k));
    std::set<std::vector<long>> key;
    for (std::vector<long> c : set.bases[k].classes) {
      std::vector<long> neg = c;
      for (long& t : neg) t = -t;
      key.insert(std::min(c, neg));
    }
    distinct.insert(key);
  }
  BOOST_TEST(distinct.size() == 17u);
}

// A handle three triangles around: any two loops through the base share vertices until the
// mesh is subdivided around them.
BOOST_AUTO_TEST_CASE(thin_handle_needs_subdivision) {
  for (const auto& [n, m] : {std::pair{3, 3}, std::pair{24, 3}, std::pair{3, 24}}) {
    const mesh::Mesh t = grid_torus(n, m, 0.05);
    BasisOptions options;
    options.count = 2;
    const BasisSet set = canonical_bases(t, Vertex(0), options);
    BOOST_TEST(set.mesh.number_of_vertices() > t.number_of_vertices());
    for (std::size_t k = 0; k < set.bases.size(); ++k)
      check_basis(set, set.bases[k], 1, std::to_string(n) + "x" + std::to_string(m) + " basis " + std::to_string(k));
  }
}

BOOST_AUTO_TEST_CASE(refuses_genus_zero) {
  const mesh::Mesh tet = mesh::mesh_from_valid_soup(
      {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}}});
  BOOST_CHECK_THROW(canonical_bases(tet, Vertex(0)), std::invalid_argument);
}

BOOST_AUTO_TEST_CASE(loops_keep_clear_of_edges_asked_for) {
  const mesh::Mesh m = fixtures::load_fixture({"torus.off", false, 1});
  const Vertex base(0);
  // The edges the default basis crosses (split by its routing) are the ones to keep clear.
  const BasisSet plain = canonical_bases(m, base);
  BasisOptions o;
  for (mesh::Edge e : m.edges()) {
    const mesh::Halfedge h = m.halfedge(e);
    if (plain.mesh.halfedge(m.source(h), m.target(h)) == mesh::Mesh::null_halfedge() && m.source(h) != base && m.target(h) != base &&
        o.keep_clear.size() < 4)
      o.keep_clear.emplace_back(m.source(h), m.target(h));
  }
  BOOST_TEST_REQUIRE(!o.keep_clear.empty());
  const BasisSet set = canonical_bases(m, base, o);
  std::set<std::size_t> ends;
  for (const auto& [u, w] : o.keep_clear) {
    BOOST_TEST((set.mesh.halfedge(u, w) != mesh::Mesh::null_halfedge()));  // not crossed
    ends.insert(u.idx());
    ends.insert(w.idx());
  }
  for (const Loop& l : set.bases[0].loops)
    for (mesh::Halfedge h : l) BOOST_TEST(!ends.count(set.mesh.source(h).idx()), "a loop touches an edge kept clear");
}

BOOST_AUTO_TEST_SUITE_END()
