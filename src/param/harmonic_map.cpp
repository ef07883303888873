#include "param/harmonic_map.h"

#include "exact/exact_dot.h"
#include "exact/precise_laplacian.h"

#include <Eigen/CholmodSupport>
#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

#include <chrono>
#include <cmath>
#include <stdexcept>

namespace topomap::param {
namespace {

using SpMat = Eigen::SparseMatrix<double>;
using mesh::Halfedge;
using mesh::Mesh;
using mesh::Vertex;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// tan(theta / 2) for the angle theta between a and b, stable at both ends: sin / (1 + cos) for
// acute angles, (1 - cos) / sin for obtuse ones.
double half_angle_tan(const mesh::Vector3& a, const mesh::Vector3& b) {
  const double la = std::sqrt(a.squared_length()), lb = std::sqrt(b.squared_length());
  const double dot = a * b, cross = std::sqrt(CGAL::cross_product(a, b).squared_length());
  return dot >= 0 ? cross / (la * lb + dot) : (la * lb - dot) / cross;
}

// Per-edge weights, indexed by edge.
std::vector<double> edge_weights(const Mesh& m, Weights kind) {
  std::vector<double> w(m.number_of_edges(), 0.0);
  if (kind == Weights::Uniform) {
    std::fill(w.begin(), w.end(), 1.0);
    return w;
  }
  if (kind == Weights::Cotangent) {
    for (auto f : m.faces())
      for (Halfedge h : m.halfedges_around_face(m.halfedge(f))) {
        const auto& pi = m.point(m.source(h));
        const auto& pj = m.point(m.target(h));
        const auto& pk = m.point(m.target(m.next(h)));
        const mesh::Vector3 a = pi - pk, b = pj - pk;
        w[m.edge(h).idx()] += 0.5 * (a * b) / std::sqrt(CGAL::cross_product(a, b).squared_length());
      }
    return w;
  }
  // Mean value: mv(i -> j) = sum over the faces at edge ij of tan(theta_i / 2) / |x_j - x_i|,
  // theta_i the face's angle at i; then symmetrized.
  std::vector<double> mv(m.number_of_halfedges(), 0.0);
  for (auto f : m.faces())
    for (Halfedge h : m.halfedges_around_face(m.halfedge(f))) {
      const Vertex i = m.source(h);
      const mesh::Vector3 a = m.point(m.target(h)) - m.point(i), b = m.point(m.source(m.prev(h))) - m.point(i);
      const double t = half_angle_tan(a, b);
      mv[h.idx()] += t / std::sqrt(a.squared_length());
      mv[m.opposite(m.prev(h)).idx()] += t / std::sqrt(b.squared_length());
    }
  for (auto e : m.edges()) w[e.idx()] = 0.5 * (mv[m.halfedge(e, 0).idx()] + mv[m.halfedge(e, 1).idx()]);
  return w;
}

}  // namespace

const char* to_string(Weights w) {
  switch (w) {
    case Weights::MeanValue: return "mean-value";
    case Weights::Cotangent: return "cotan";
    case Weights::Uniform: return "uniform";
  }
  return "?";
}
const char* to_string(LinearSolver s) {
  switch (s) {
    case LinearSolver::Automatic: return "auto";
    case LinearSolver::Cholmod: return "cholmod";
    case LinearSolver::SimplicialLDLT: return "simplicial-ldlt";
  }
  return "?";
}
bool parse_weights(const std::string& s, Weights& w) {
  for (Weights x : {Weights::MeanValue, Weights::Cotangent, Weights::Uniform})
    if (s == to_string(x)) {
      w = x;
      return true;
    }
  return false;
}

struct HarmonicSolver::Impl {
  std::size_t n = 0;
  std::vector<char> fixed;
  std::vector<int> row;                         // vertex -> row of the system, -1 if fixed
  std::vector<std::size_t> first;               // CSR over vertices: neighbours and weights
  std::vector<std::uint32_t> neighbour;
  std::vector<double> weight;
  std::size_t negative = 0;
  LinearSolver kind = LinearSolver::Cholmod;
  std::unique_ptr<Eigen::CholmodSupernodalLLT<SpMat, Eigen::Lower>> cholmod;
  std::unique_ptr<Eigen::SimplicialLDLT<SpMat, Eigen::Lower>> ldlt;
  HarmonicTimings timings;

  Eigen::MatrixX2d solve(const Eigen::MatrixX2d& b) const {
    Eigen::MatrixX2d x = cholmod ? Eigen::MatrixX2d(cholmod->solve(b)) : Eigen::MatrixX2d(ldlt->solve(b));
    if ((cholmod ? cholmod->info() : ldlt->info()) != Eigen::Success) throw std::runtime_error("harmonic map: the sparse solve failed");
    return x;
  }
};

HarmonicSolver::HarmonicSolver(const Mesh& disk, const std::vector<char>& fixed, const HarmonicOptions& options)
    : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  const auto t0 = std::chrono::steady_clock::now();
  s.n = disk.number_of_vertices();
  if (fixed.size() != s.n) throw std::invalid_argument("HarmonicSolver: one fixed flag per vertex");
  s.fixed = fixed;
  s.row.assign(s.n, -1);
  int rows = 0;
  for (std::size_t v = 0; v < s.n; ++v)
    if (!fixed[v]) s.row[v] = rows++;
  if (static_cast<std::size_t>(rows) == s.n) throw std::invalid_argument("HarmonicSolver: no fixed vertex");
  const std::vector<double> w = edge_weights(disk, options.weights);
  for (double x : w) {
    if (!std::isfinite(x)) throw std::invalid_argument("HarmonicSolver: a weight is not finite (a face is too flat)");
    if (x < 0) ++s.negative;
  }
  s.first.assign(s.n + 1, 0);
  for (auto e : disk.edges()) {
    ++s.first[disk.vertex(e, 0).idx() + 1];
    ++s.first[disk.vertex(e, 1).idx() + 1];
  }
  for (std::size_t v = 0; v < s.n; ++v) s.first[v + 1] += s.first[v];
  s.neighbour.resize(s.first[s.n]);
  s.weight.resize(s.first[s.n]);
  std::vector<std::size_t> fill(s.first.begin(), s.first.end() - 1);
  for (auto e : disk.edges()) {
    const std::uint32_t a = disk.vertex(e, 0).idx(), b = disk.vertex(e, 1).idx();
    s.neighbour[fill[a]] = b;
    s.weight[fill[a]++] = w[e.idx()];
    s.neighbour[fill[b]] = a;
    s.weight[fill[b]++] = w[e.idx()];
  }
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(s.first[s.n] + s.n);
  for (std::size_t v = 0; v < s.n; ++v) {
    if (s.row[v] < 0) continue;
    double diagonal = 0;
    for (std::size_t k = s.first[v]; k < s.first[v + 1]; ++k) {
      diagonal += s.weight[k];
      const int r = s.row[s.neighbour[k]];
      if (r >= 0 && r < s.row[v]) triplets.emplace_back(s.row[v], r, -s.weight[k]);  // lower triangle
    }
    triplets.emplace_back(s.row[v], s.row[v], diagonal);
  }
  SpMat a(rows, rows);
  a.setFromTriplets(triplets.begin(), triplets.end());
  s.timings.assembly = seconds_since(t0);
  s.kind = resolve_solver(options.solver, static_cast<std::size_t>(rows));
  const auto t1 = std::chrono::steady_clock::now();
  Eigen::ComputationInfo info;
  if (s.kind == LinearSolver::Cholmod) {
    s.cholmod = std::make_unique<Eigen::CholmodSupernodalLLT<SpMat, Eigen::Lower>>();
    s.cholmod->cholmod().print = 0;  // failures are reported by info(), not printed
    s.cholmod->compute(a);
    info = s.cholmod->info();
  } else {
    s.ldlt = std::make_unique<Eigen::SimplicialLDLT<SpMat, Eigen::Lower>>();
    s.ldlt->compute(a);
    info = s.ldlt->info();
  }
  s.timings.factorization = seconds_since(t1);
  if (info != Eigen::Success)
    throw std::runtime_error(std::string("harmonic map: the ") + to_string(options.weights) +
                             " system could not be factorized (not positive definite)");
}

HarmonicSolver::~HarmonicSolver() = default;
HarmonicSolver::HarmonicSolver(HarmonicSolver&&) noexcept = default;
HarmonicSolver& HarmonicSolver::operator=(HarmonicSolver&&) noexcept = default;

std::size_t HarmonicSolver::free_vertices() const {
  std::size_t k = 0;
  for (char f : impl_->fixed) k += !f;
  return k;
}
std::size_t HarmonicSolver::negative_weights() const { return impl_->negative; }
LinearSolver HarmonicSolver::solver() const { return impl_->kind; }
const HarmonicTimings& HarmonicSolver::timings() const { return impl_->timings; }

std::vector<exact::Point2> HarmonicSolver::solve(const std::vector<exact::Point2>& border) const {
  const Impl& s = *impl_;
  if (border.size() != s.n) throw std::invalid_argument("HarmonicSolver::solve: one position per vertex");
  const auto t0 = std::chrono::steady_clock::now();
  const Eigen::Index rows = static_cast<Eigen::Index>(free_vertices());
  Eigen::MatrixX2d b = Eigen::MatrixX2d::Zero(rows, 2);
  for (std::size_t v = 0; v < s.n; ++v) {
    if (s.row[v] < 0) continue;
    for (std::size_t k = s.first[v]; k < s.first[v + 1]; ++k)
      if (s.row[s.neighbour[k]] < 0) {
        b(s.row[v], 0) += s.weight[k] * border[s.neighbour[k]].x;
        b(s.row[v], 1) += s.weight[k] * border[s.neighbour[k]].y;
      }
  }
  const Eigen::MatrixX2d x = s.solve(b);
  std::vector<exact::Point2> out(s.n);
  for (std::size_t v = 0; v < s.n; ++v) out[v] = s.row[v] < 0 ? border[v] : exact::Point2{x(s.row[v], 0), x(s.row[v], 1)};
  impl_->timings.solve = seconds_since(t0);
  return out;
}

double HarmonicSolver::refine(std::vector<exact::Point2>& x) const {
  const Impl& s = *impl_;
  if (x.size() != s.n) throw std::invalid_argument("HarmonicSolver::refine: one position per vertex");
  const Eigen::Index rows = static_cast<Eigen::Index>(free_vertices());
  Eigen::MatrixX2d r(rows, 2);
  std::vector<double> a, c;
  for (std::size_t v = 0; v < s.n; ++v) {
    if (s.row[v] < 0) continue;
    // r_v = sum_j w_vj (x_j - x_v), exactly, then rounded.
    for (int axis = 0; axis < 2; ++axis) {
      a.clear();
      c.clear();
      for (std::size_t k = s.first[v]; k < s.first[v + 1]; ++k) {
        const exact::Point2& pj = x[s.neighbour[k]];
        a.push_back(s.weight[k]);
        c.push_back(axis == 0 ? pj.x : pj.y);
        a.push_back(-s.weight[k]);
        c.push_back(axis == 0 ? x[v].x : x[v].y);
      }
      r(s.row[v], axis) = exact::rounded_dot(a, c);
    }
  }
  const Eigen::MatrixX2d d = s.solve(r);
  double change = 0;
  for (std::size_t v = 0; v < s.n; ++v) {
    if (s.row[v] < 0) continue;
    const exact::Point2 before = x[v];
    x[v].x += d(s.row[v], 0);
    x[v].y += d(s.row[v], 1);
    change = std::max({change, std::fabs(x[v].x - before.x), std::fabs(x[v].y - before.y)});
  }
  return change;
}

void HarmonicSolver::solve_region_precisely(std::vector<exact::Point2>& x, const std::vector<std::uint32_t>& region, int bits,
                                            bool uniform) const {
  const Impl& s = *impl_;
  std::vector<std::uint32_t> local(s.n, UINT32_MAX);
  std::vector<std::uint32_t> vertices;
  for (std::uint32_t v : region)
    if (v < s.n && s.row[v] >= 0 && local[v] == UINT32_MAX) {
      local[v] = static_cast<std::uint32_t>(vertices.size());
      vertices.push_back(v);
    }
  exact::LaplacianProblem p;
  p.unknowns.resize(vertices.size());
  p.knowns.resize(vertices.size());
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    const std::uint32_t v = vertices[i];
    for (std::size_t k = s.first[v]; k < s.first[v + 1]; ++k) {
      const std::uint32_t u = s.neighbour[k];
      const double w = uniform ? 1.0 : s.weight[k];
      if (local[u] != UINT32_MAX) p.unknowns[i].push_back({local[u], w});
      else p.knowns[i].push_back({w, x[u]});
    }
  }
  const std::vector<exact::Point2> solved = exact::solve_laplacian_precisely(p, bits);
  for (std::size_t i = 0; i < vertices.size(); ++i) x[vertices[i]] = solved[i];
}

std::vector<std::uint32_t> HarmonicSolver::grow_region(const std::vector<std::uint32_t>& seeds, int rings) const {
  const Impl& s = *impl_;
  std::vector<char> in(s.n, 0);
  std::vector<std::uint32_t> frontier, out;
  for (std::uint32_t v : seeds)
    if (v < s.n && !in[v]) {
      in[v] = 1;
      frontier.push_back(v);
    }
  for (int r = 0; r < rings; ++r) {
    std::vector<std::uint32_t> next;
    for (std::uint32_t v : frontier)
      for (std::size_t k = s.first[v]; k < s.first[v + 1]; ++k)
        if (!in[s.neighbour[k]]) {
          in[s.neighbour[k]] = 1;
          next.push_back(s.neighbour[k]);
        }
    frontier = std::move(next);
  }
  for (std::uint32_t v = 0; v < s.n; ++v)
    if (in[v] && s.row[v] >= 0) out.push_back(v);
  return out;
}

}  // namespace topomap::param
