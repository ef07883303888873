#define BOOST_TEST_MODULE harmonic_map
#include <boost/test/unit_test.hpp>

#include "mesh/load_mesh.h"
#include "mesh/validate_soup.h"
#include "param/harmonic_map.h"
#include "support/test_cases.h"

#include <CGAL/Surface_mesh_parameterization/Barycentric_mapping_parameterizer_3.h>
#include <CGAL/Surface_mesh_parameterization/Discrete_conformal_map_parameterizer_3.h>
#include <CGAL/Surface_mesh_parameterization/Error_code.h>
#include <CGAL/Surface_mesh_parameterization/parameterize.h>

#include <cmath>
#include <random>

using namespace topomap;
using namespace topomap::param;
using exact::Point2;

namespace {

// An n x n grid on [0,1]^2 (z = height(x, y)), split along one diagonal.
mesh::Mesh grid(int n, double (*height)(double, double) = nullptr, double jitter = 0, std::uint32_t seed = 1) {
  mesh::PolygonSoup soup;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-jitter, jitter);
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      double x = static_cast<double>(i) / n, y = static_cast<double>(j) / n;
      if (i > 0 && i < n && j > 0 && j < n) {
        x += u(rng) / n;
        y += u(rng) / n;
      }
      soup.points.push_back({x, y, height ? height(x, y) : 0.0});
    }
  auto at = [n](int i, int j) { return static_cast<std::size_t>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      soup.polygons.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      soup.polygons.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  BOOST_TEST_REQUIRE(mesh::validate_soup(soup).ok());
  return mesh::mesh_from_valid_soup(soup);
}

std::vector<char> border_flags(const mesh::Mesh& m) {
  std::vector<char> fixed(m.number_of_vertices(), 0);
  for (auto v : m.vertices()) fixed[v.idx()] = m.is_border(v);
  return fixed;
}

std::vector<Point2> planar_positions(const mesh::Mesh& m) {
  std::vector<Point2> p;
  for (auto v : m.vertices()) p.push_back({m.point(v).x(), m.point(v).y()});
  return p;
}

double max_distance(const std::vector<Point2>& a, const std::vector<Point2>& b) {
  double d = 0;
  for (std::size_t i = 0; i < a.size(); ++i) d = std::max({d, std::fabs(a[i].x - b[i].x), std::fabs(a[i].y - b[i].y)});
  return d;
}

namespace SMP = CGAL::Surface_mesh_parameterization;

// A CGAL border parameterizer that keeps the border where the test puts it.
struct FixedBorder {
  const std::vector<Point2>* uv = nullptr;
  template <class Mesh, class Halfedge, class UVMap, class IndexMap, class ParamMap>
  SMP::Error_code parameterize(const Mesh& m, Halfedge bhd, UVMap uvmap, IndexMap, ParamMap vpmap) {
    for (auto h : CGAL::halfedges_around_face(bhd, m)) {
      put(uvmap, source(h, m), mesh::Kernel::Point_2((*uv)[source(h, m).idx()].x, (*uv)[source(h, m).idx()].y));
      put(vpmap, source(h, m), true);
    }
    return SMP::OK;
  }
  bool is_border_convex() const { return true; }
};

// CGAL's fixed-border parameterizer P on m with the border at `border`.
template <template <class, class, class> class P>
std::vector<Point2> cgal_map(mesh::Mesh m, const std::vector<Point2>& border) {
  auto uv = m.add_property_map<mesh::Vertex, mesh::Kernel::Point_2>("v:uv").first;
  mesh::Halfedge bhd;
  for (auto h : m.halfedges())
    if (m.is_border(h)) bhd = h;
  using Solver = CGAL::Eigen_solver_traits<Eigen::SparseLU<CGAL::Eigen_sparse_matrix<double>::EigenType>>;
  P<mesh::Mesh, FixedBorder, Solver> p(FixedBorder{&border});
  BOOST_TEST_REQUIRE((SMP::parameterize(m, p, bhd, uv) == SMP::OK));
  std::vector<Point2> out;
  for (auto v : m.vertices()) out.push_back({uv[v].x(), uv[v].y()});
  return out;
}

}  // namespace

BOOST_AUTO_TEST_SUITE(harmonic_map_suite)

// CGAL's Tutte map (Barycentric_mapping_parameterizer_3) and discrete conformal map (fixed
// border, cotangent weights) solve the same systems as uniform and cotangent weights here: an
// independent implementation of the assembly, on a curved, irregular mesh with a circular border.
BOOST_AUTO_TEST_CASE(uniform_and_cotangent_agree_with_cgal) {
  const mesh::Mesh m = grid(24, [](double x, double y) { return 0.4 * std::sin(3 * x + 1) * std::cos(2 * y); }, 0.3, fixtures::run_seed());
  std::vector<Point2> border = planar_positions(m);
  for (auto v : m.vertices())
    if (m.is_border(v)) {
      const double a = std::atan2(border[v.idx()].y - 0.5, border[v.idx()].x - 0.5);
      border[v.idx()] = {std::cos(a), std::sin(a)};
    }
  const HarmonicSolver uniform(m, border_flags(m), {.weights = Weights::Uniform});
  BOOST_TEST(max_distance(uniform.solve(border), cgal_map<SMP::Barycentric_mapping_parameterizer_3>(m, border)) < 1e-12);
  const HarmonicSolver cot(m, border_flags(m), {.weights = Weights::Cotangent});
  BOOST_TEST(max_distance(cot.solve(border), cgal_map<SMP::Discrete_conformal_map_parameterizer_3>(m, border)) < 1e-12);
}

// A flat mesh with its own border reproduces itself with cotangent weights (linear precision)
// and, on the regular grid, with every weight.
BOOST_AUTO_TEST_CASE(linear_precision) {
  // Jitter 0.2 of the spacing keeps every triangle counter-clockwise (a vertex moves at most
  // 0.28 h, its opposite diagonal at most as much, and it lies 0.71 h away); at 0.3 some seeds
  // fold a triangle and the cotangent system loses the definiteness the identity relies on.
  const mesh::Mesh flat = grid(12, nullptr, 0.2, fixtures::run_seed());
  const HarmonicSolver cot(flat, border_flags(flat), {.weights = Weights::Cotangent});
  BOOST_TEST(max_distance(cot.solve(planar_positions(flat)), planar_positions(flat)) < 1e-12);
  const mesh::Mesh regular = grid(12);
  for (Weights w : {Weights::MeanValue, Weights::Cotangent, Weights::Uniform}) {
    const HarmonicSolver s(regular, border_flags(regular), {.weights = w});
    BOOST_TEST(max_distance(s.solve(planar_positions(regular)), planar_positions(regular)) < 1e-12, to_string(w));
  }
}

BOOST_AUTO_TEST_CASE(solvers_agree_and_the_factorization_is_reused) {
  const mesh::Mesh m = grid(30, [](double x, double y) { return 0.3 * std::sin(4 * x) * std::cos(3 * y); }, 0.2, 7);
  const std::vector<char> fixed = border_flags(m);
  const HarmonicSolver a(m, fixed, {.solver = LinearSolver::Cholmod});
  const HarmonicSolver b(m, fixed, {.solver = LinearSolver::SimplicialLDLT});
  std::vector<Point2> border = planar_positions(m), other(border.size()), sum(border.size());
  for (std::size_t v = 0; v < border.size(); ++v) {
    other[v] = {border[v].y * border[v].y, std::sin(border[v].x)};
    sum[v] = {border[v].x + other[v].x, border[v].y + other[v].y};
  }
  const auto xa = a.solve(border), xb = b.solve(border);
  BOOST_TEST(max_distance(xa, xb) < 1e-12);
  // Linear in the border data, with one factorization.
  const auto xo = a.solve(other), xs = a.solve(sum);
  for (std::size_t v = 0; v < xs.size(); ++v) {
    BOOST_TEST(std::fabs(xs[v].x - (xa[v].x + xo[v].x)) < 1e-12);
    BOOST_TEST(std::fabs(xs[v].y - (xa[v].y + xo[v].y)) < 1e-12);
  }
  // Fixed vertices are copied exactly; free vertices are weighted means of their neighbours,
  // so they stay inside the border's bounding box.
  for (auto v : m.vertices()) {
    if (fixed[v.idx()]) {
      BOOST_TEST(xa[v.idx()].x == border[v.idx()].x);
      BOOST_TEST(xa[v.idx()].y == border[v.idx()].y);
    } else {
      BOOST_TEST((xa[v.idx()].x > 0 && xa[v.idx()].x < 1 && xa[v.idx()].y > 0 && xa[v.idx()].y < 1));
    }
  }
  BOOST_TEST(a.free_vertices() == 29u * 29u);
  BOOST_TEST((a.solver() == LinearSolver::Cholmod && b.solver() == LinearSolver::SimplicialLDLT));
  BOOST_TEST((HarmonicSolver(m, fixed).solver() == LinearSolver::SimplicialLDLT), "automatic: LDLT at this size");
  BOOST_TEST((resolve_solver(LinearSolver::Automatic, kCholmodAbove + 1) == LinearSolver::Cholmod));
}

BOOST_AUTO_TEST_CASE(refinement_reduces_a_perturbed_solution_to_the_solution) {
  const mesh::Mesh m = grid(20, [](double x, double y) { return x * y; }, 0.25, 3);
  const HarmonicSolver s(m, border_flags(m));
  const std::vector<Point2> x = s.solve(planar_positions(m));
  std::vector<Point2> y = x;
  std::mt19937 rng(fixtures::run_seed());
  std::uniform_real_distribution<double> u(-1e-3, 1e-3);
  const std::vector<char> fixed = border_flags(m);
  for (std::size_t v = 0; v < y.size(); ++v)
    if (!fixed[v]) y[v] = {y[v].x + u(rng), y[v].y + u(rng)};
  BOOST_TEST(max_distance(x, y) > 1e-4);
  double change = 1;
  for (int i = 0; i < 4 && change > 0; ++i) change = s.refine(y);
  BOOST_TEST(max_distance(x, y) < 1e-14);
  // The high-precision path agrees on a whole region.
  std::vector<Point2> z = x;
  s.solve_region_precisely(z, s.grow_region({210}, 4));
  BOOST_TEST(max_distance(x, z) < 1e-14);
}

BOOST_AUTO_TEST_CASE(cotangent_weights_can_be_negative) {
  // Obtuse triangles: a grid squashed in y gives angles above 90 degrees opposite diagonals.
  mesh::PolygonSoup soup;
  soup.points = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0.5, 0.1, 0}, {1.5, 0.1, 0}, {1, 0.2, 0}, {1, -0.3, 0}};
  soup.polygons = {{0, 1, 3}, {1, 4, 3}, {1, 2, 4}, {3, 4, 5}, {0, 6, 1}, {6, 2, 1}};
  BOOST_TEST_REQUIRE(mesh::validate_soup(soup).ok());
  const mesh::Mesh m = mesh::mesh_from_valid_soup(soup);
  std::vector<char> fixed(m.number_of_vertices(), 1);
  fixed[1] = 0;
  const HarmonicSolver s(m, fixed, {.weights = Weights::Cotangent});
  BOOST_TEST(s.negative_weights() > 0u);
  const HarmonicSolver mv(m, fixed, {.weights = Weights::MeanValue});
  BOOST_TEST(mv.negative_weights() == 0u);
}

BOOST_AUTO_TEST_CASE(preconditions_throw) {
  const mesh::Mesh m = grid(4);
  BOOST_CHECK_THROW(HarmonicSolver(m, std::vector<char>(3, 1)), std::invalid_argument);
  BOOST_CHECK_THROW(HarmonicSolver(m, std::vector<char>(m.number_of_vertices(), 0)), std::invalid_argument);
  const HarmonicSolver s(m, border_flags(m));
  BOOST_CHECK_THROW(s.solve({}), std::invalid_argument);
  Weights w;
  BOOST_TEST(parse_weights("cotan", w));
  BOOST_TEST((w == Weights::Cotangent));
  BOOST_TEST(!parse_weights("harmonic", w));
}

BOOST_AUTO_TEST_SUITE_END()
