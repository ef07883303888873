#define BOOST_TEST_MODULE homology
#include <boost/test/data/monomorphic.hpp>
#include <boost/test/data/test_case.hpp>
#include <boost/test/unit_test.hpp>

#include "mesh/load_mesh.h"
#include "support/mesh_fixtures.h"
#include "topology/homology.h"

#include <CGAL/Curves_on_surface_topology.h>
#include <CGAL/Path_on_surface.h>

#include <cmath>
#include <gmpxx.h>
#include <filesystem>
#include <random>

using namespace topomap;
using namespace topomap::topology;
namespace fs = std::filesystem;
namespace bdata = boost::unit_test::data;

namespace {

// Exact determinant of a small integer matrix (Bareiss fraction-free elimination).
long long determinant(std::vector<std::vector<int>> m) {
  const std::size_t n = m.size();
  std::vector<std::vector<mpz_class>> a(n, std::vector<mpz_class>(n));
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) a[i][j] = m[i][j];
  mpz_class prev = 1;
  int sign = 1;
  for (std::size_t k = 0; k + 1 < n; ++k) {
    if (a[k][k] == 0) {
      std::size_t r = k + 1;
      while (r < n && a[r][k] == 0) ++r;
      if (r == n) return 0;
      std::swap(a[k], a[r]);
      sign = -sign;
    }
    for (std::size_t i = k + 1; i < n; ++i)
      for (std::size_t j = k + 1; j < n; ++j) a[i][j] = (a[i][j] * a[k][k] - a[i][k] * a[k][j]) / prev;
    prev = a[k][k];
  }
  return sign * a[n - 1][n - 1].get_si();
}

// A torus as an n x m grid of squares, each split in two counter-clockwise triangles in (u, v).
mesh::Mesh grid_torus(int n, int m) {
  mesh::PolygonSoup soup;
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < n; ++i) {
      const double u = 2 * M_PI * i / n, v = 2 * M_PI * j / m;
      soup.points.push_back({(2 + std::cos(v)) * std::cos(u), (2 + std::cos(v)) * std::sin(u), std::sin(v)});
    }
  auto id = [&](int i, int j) { return static_cast<std::size_t>(((j + m) % m) * n + (i + n) % n); };
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < n; ++i) {
      soup.polygons.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      soup.polygons.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return mesh::mesh_from_valid_soup(soup);
}

Loop walk(const mesh::Mesh& m, const std::vector<std::size_t>& vertices) {
  Loop l;
  for (std::size_t k = 0; k < vertices.size(); ++k) {
    const auto h = m.halfedge(mesh::Vertex(vertices[k]), mesh::Vertex(vertices[(k + 1) % vertices.size()]));
    BOOST_TEST_REQUIRE((h != mesh::Halfedge()));
    l.push_back(h);
  }
  return l;
}

long pairing(const std::vector<long>& x, const std::vector<std::vector<int>>& q, const std::vector<long>& y) {
  long s = 0;
  for (std::size_t i = 0; i < x.size(); ++i)
    for (std::size_t j = 0; j < y.size(); ++j) s += x[i] * q[i][j] * y[j];
  return s;
}

using Fixture = fixtures::MeshFixture;

const Fixture kMeshes[] = {{"torus.off", false, 1},   {"double_torus.off", false, 2}, {"triple_torus.off", false, 3},
                           {"elk.off", true, 1},      {"eight.off", true, 2},         {"helmet.off", true, 3},
                           {"knot1.off", true, 1}};

}  // namespace

BOOST_AUTO_TEST_SUITE(homology)

BOOST_AUTO_TEST_CASE(grid_torus_sign_convention) {
  const int n = 6, m = 5;
  const mesh::Mesh t = grid_torus(n, m);
  std::vector<std::size_t> row, column;
  for (int i = 0; i < n; ++i) row.push_back(static_cast<std::size_t>(i));                 // along +u
  for (int j = 0; j < m; ++j) column.push_back(static_cast<std::size_t>(j * n));          // along +v
  const Loop a = walk(t, row), b = walk(t, column);
  // (t_a x t_b) . n > 0 with n from the faces' (u, v) orientation: +1.
  BOOST_TEST(algebraic_intersection(t, a, b) == 1);
  BOOST_TEST(algebraic_intersection(t, b, a) == -1);
  BOOST_TEST(algebraic_intersection(t, a, a) == 0);
  // A parallel row meets the first nowhere and has the same class.
  std::vector<std::size_t> row2;
  for (int i = 0; i < n; ++i) row2.push_back(static_cast<std::size_t>(2 * n + i));
  const Loop a2 = walk(t, row2);
  BOOST_TEST(algebraic_intersection(t, a2, b) == 1);
  BOOST_TEST(algebraic_intersection(t, a2, a) == 0);
  const TreeCotree tc = tree_cotree(t, mesh::Vertex(0));
  const HomologyCoordinates h(t, tc);
  BOOST_TEST(h.rank() == 2u);
  BOOST_TEST((h.of(a) == h.of(a2)));
  const auto ca = h.of(a), cb = h.of(b);
  BOOST_TEST(std::abs(ca[0] * cb[1] - ca[1] * cb[0]) == 1);  // a and b form a basis
}

BOOST_DATA_TEST_CASE(generators_form_a_unimodular_basis, bdata::make(kMeshes), f) {
  const mesh::Mesh m = fixtures::load_fixture(f);
  const TreeCotree tc = tree_cotree(m, mesh::Vertex(0));
  BOOST_TEST_REQUIRE(tc.generators.size() == 2u * f.genus);
  std::vector<Loop> loops;
  for (mesh::Edge e : tc.generators) {
    loops.push_back(generator_loop(m, tc, e));
    BOOST_TEST(is_closed_walk(m, loops.back()));
    BOOST_TEST((m.source(loops.back().front()) == tc.base));
  }
  for (std::size_t i = 1; i < loops.size(); ++i) BOOST_TEST(length(m, loops[i - 1]) <= length(m, loops[i]));
  // The intersection form in any basis of H1 is antisymmetric and unimodular.
  const auto q = intersection_matrix(m, loops);
  for (std::size_t i = 0; i < q.size(); ++i)
    for (std::size_t j = 0; j < q.size(); ++j) BOOST_TEST(q[i][j] == -q[j][i]);
  BOOST_TEST(determinant(q) == 1);
  // Two independent paths agree: cocycle coordinates with the generator form, and direct
  // intersection, for the loops that the other edges close with the tree.
  const HomologyCoordinates h(m, tc);
  for (std::size_t i = 0; i < loops.size(); ++i) {
    std::vector<long> unit(loops.size(), 0);
    unit[i] = 1;
    BOOST_TEST((h.of(loops[i]) == unit));
  }
  std::mt19937 rng(7);
  int checked = 0;
  for (mesh::Edge e : m.edges()) {
    if (tc.in_tree[e.idx()] || rng() % 23 != 0) continue;
    const Loop l = generator_loop(m, tc, e);
    const auto c = h.of(l);
    for (std::size_t k = 0; k < loops.size(); ++k) {
      std::vector<long> unit(loops.size(), 0);
      unit[k] = 1;
      BOOST_TEST(algebraic_intersection(m, l, loops[k]) == pairing(c, q, unit));
      BOOST_TEST(algebraic_intersection(m, loops[k], l) == pairing(unit, q, c));
    }
    ++checked;
  }
  BOOST_TEST(checked > 10);
  // A face boundary is null-homologous and meets nothing algebraically.
  const Loop face_loop(m.halfedges_around_face(m.halfedge(*m.faces().begin())).begin(),
                       m.halfedges_around_face(m.halfedge(*m.faces().begin())).end());
  BOOST_TEST((h.of(face_loop) == std::vector<long>(loops.size(), 0)));
  for (const Loop& l : loops) BOOST_TEST(algebraic_intersection(m, face_loop, l) == 0);
}

// CGAL's Surface_mesh_topology as an independent oracle for homotopy.
BOOST_DATA_TEST_CASE(cgal_oracle_confirms_generators_are_essential_and_distinct, bdata::make(kMeshes), f) {
  const mesh::Mesh m = fixtures::load_fixture(f);
  const TreeCotree tc = tree_cotree(m, mesh::Vertex(0));
  using Path = CGAL::Surface_mesh_topology::Path_on_surface<mesh::Mesh>;
  CGAL::Surface_mesh_topology::Curves_on_surface_topology<mesh::Mesh> cst(m);
  std::vector<Path> paths;
  for (mesh::Edge e : tc.generators) {
    Path path(m);
    for (mesh::Halfedge h : generator_loop(m, tc, e)) path.push_back(h);
    BOOST_TEST_REQUIRE(path.is_closed());
    BOOST_TEST(!cst.is_contractible(path));
    paths.push_back(path);
  }
  for (std::size_t i = 0; i < paths.size(); ++i)
    for (std::size_t j = i + 1; j < paths.size(); ++j) BOOST_TEST(!cst.are_freely_homotopic(paths[i], paths[j]));
  Path face(m);
  for (mesh::Halfedge h : m.halfedges_around_face(m.halfedge(*m.faces().begin()))) face.push_back(h);
  BOOST_TEST(cst.is_contractible(face));
}

BOOST_AUTO_TEST_CASE(refuses_meshes_with_boundary) {
  const mesh::Mesh square = mesh::mesh_from_valid_soup({{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}, {{0, 1, 2}, {0, 2, 3}}});
  BOOST_CHECK_THROW(tree_cotree(square, mesh::Vertex(0)), std::invalid_argument);
}

BOOST_AUTO_TEST_SUITE_END()
