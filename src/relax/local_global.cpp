#include "relax/local_global.h"

#include "mesh/distortion.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace topomap::relax {

double surface_area(const mesh::Mesh& m) {
  double a = 0;
  for (mesh::Face f : m.faces()) {
    const mesh::Halfedge h = m.halfedge(f);
    const mesh::Point3 &p = m.point(m.source(h)), &q = m.point(m.target(h)), &r = m.point(m.target(m.next(h)));
    a += 0.5 * std::sqrt(CGAL::cross_product(q - p, r - p).squared_length());
  }
  return a;
}

double first_flip(const Eigen::Vector2d& e1, const Eigen::Vector2d& e2, const Eigen::Vector2d& d1, const Eigen::Vector2d& d2) {
  auto cross = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); };
  const double c0 = cross(e1, e2), c1 = cross(e1, d2) + cross(d1, e2), c2 = cross(d1, d2);
  double t = std::numeric_limits<double>::infinity();
  if (std::abs(c2) < 1e-300) return c1 < 0 ? -c0 / c1 : t;
  const double disc = c1 * c1 - 4 * c2 * c0;
  if (disc < 0) return t;
  const double sq = std::sqrt(disc);
  for (double r : {(-c1 - sq) / (2 * c2), (-c1 + sq) / (2 * c2)})
    if (r > 0) t = std::min(t, r);
  return t;
}

double RestShapes::total_area() const {
  double a = 0;
  for (double x : area) a += x;
  return a;
}

RestShapes rest_shapes(const mesh::Mesh& m, const std::vector<std::array<mesh::Vertex, 3>>& corners, double scale) {
  RestShapes r;
  r.edges.reserve(corners.size());
  r.inverse.reserve(corners.size());
  r.area.reserve(corners.size());
  for (const auto& c : corners) {
    const mesh::Vector3 e1 = (m.point(c[1]) - m.point(c[0])) * scale, e2 = (m.point(c[2]) - m.point(c[0])) * scale;
    const double l1 = std::sqrt(e1.squared_length());
    const double twice = std::sqrt(CGAL::cross_product(e1, e2).squared_length());
    Eigen::Matrix2d flat;
    flat << l1, (e1 * e2) / l1, 0, twice / l1;
    r.edges.push_back({e1, e2});
    r.inverse.push_back(flat.inverse());
    r.area.push_back(twice / 2);
  }
  return r;
}

double face_energy(const RestShapes& r, std::size_t f, const mesh::Point3& y0, const mesh::Point3& y1, const mesh::Point3& y2) {
  return mesh::symmetric_dirichlet(mesh::stretch_invariants(r.edges[f][0], r.edges[f][1], y1 - y0, y2 - y0));
}

void LocalGlobalStep::begin(std::size_t vertices) {
  vertices_ = vertices;
  triplets_.clear();
  rhs_ = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(2 * vertices));
  diagonal_ = 0;
}

bool LocalGlobalStep::add(const std::array<mesh::Vertex, 3>& cv, const RestShapes& rest, std::size_t f, const std::array<Eigen::Vector3d, 3>& y,
                          const std::array<Mat32, 3>& dy, double weight) {
  const Eigen::Matrix2d& D = rest.inverse[f];
  const Eigen::Vector2d g1 = D.row(0).transpose(), g2 = D.row(1).transpose();
  const std::array<Eigen::Vector2d, 3> g{-g1 - g2, g1, g2};
  Mat32 J = Mat32::Zero();
  for (std::size_t k = 0; k < 3; ++k) J += y[k] * g[k].transpose();
  Eigen::JacobiSVD<Mat32> svd(J, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Mat32 U = svd.matrixU().leftCols<2>();
  const Eigen::Matrix2d V = svd.matrixV();
  const Eigen::Vector2d sv = svd.singularValues();
  if (!(sv[1] > 0)) return false;
  Eigen::Vector2d w;
  for (int i = 0; i < 2; ++i) w[i] = std::sqrt((sv[i] + 1) * (sv[i] * sv[i] + 1) / (sv[i] * sv[i] * sv[i]));
  const Eigen::Vector3d normal = U.col(0).cross(U.col(1));
  const Eigen::Matrix3d W = U * w.asDiagonal() * U.transpose() + w.maxCoeff() * normal * normal.transpose();
  const Mat32 C0 = W * (J - U * V.transpose());
  const double area = weight * rest.area[f];
  std::array<Mat32, 3> K;
  for (std::size_t k = 0; k < 3; ++k) K[k] = W * dy[k];
  for (std::size_t a = 0; a < 3; ++a) {
    const int ui = static_cast<int>(cv[a].idx());
    rhs_.segment<2>(2 * ui) -= area * K[a].transpose() * C0 * g[a];
    for (std::size_t b = 0; b < 3; ++b) {
      const int uj = static_cast<int>(cv[b].idx());
      const Eigen::Matrix2d block = area * g[a].dot(g[b]) * K[a].transpose() * K[b];
      for (int r = 0; r < 2; ++r)
        for (int c = 0; c < 2; ++c) triplets_.emplace_back(2 * ui + r, 2 * uj + c, block(r, c));
      if (a == b) diagonal_ += block.trace();
    }
  }
  return true;
}

void LocalGlobalStep::add_anchor(mesh::Vertex v, const Eigen::Vector3d& y, const Mat32& dy, const Eigen::Vector3d& goal, double weight) {
  const int u = static_cast<int>(v.idx());
  const Eigen::Matrix2d block = weight * dy.transpose() * dy;
  rhs_.segment<2>(2 * u) += weight * dy.transpose() * (goal - y);
  for (int r = 0; r < 2; ++r)
    for (int c = 0; c < 2; ++c) triplets_.emplace_back(2 * u + r, 2 * u + c, block(r, c));
}

void LocalGlobalStep::assemble(Eigen::SparseMatrix<double>& A) {
  // The triplets come in the same order every step of one relaxation (faces, then anchors, then
  // the proximal diagonal), so the matrix's pattern is built once and each step only adds its
  // values into their slots, in the triplets' order (the sums setFromTriplets would form).
  const bool same = pattern_.rows() == A.rows() && slot_.size() == triplets_.size() &&
                    std::equal(triplets_.begin(), triplets_.end(), keys_.begin(), [](const Eigen::Triplet<double>& t, const std::pair<int, int>& k) {
                      return t.row() == k.first && t.col() == k.second;
                    });
  if (!same) {
    keys_.clear();
    for (const auto& t : triplets_) keys_.emplace_back(t.row(), t.col());
    pattern_.resize(A.rows(), A.cols());
    pattern_.setFromTriplets(triplets_.begin(), triplets_.end());  // its values are overwritten below
    pattern_.makeCompressed();
    slot_.resize(triplets_.size());
    for (std::size_t k = 0; k < triplets_.size(); ++k) {
      const int r = triplets_[k].row(), c = triplets_[k].col();
      const int* begin = pattern_.innerIndexPtr() + pattern_.outerIndexPtr()[c];
      const int* end = pattern_.innerIndexPtr() + pattern_.outerIndexPtr()[c + 1];
      slot_[k] = static_cast<std::size_t>(std::lower_bound(begin, end, r) - pattern_.innerIndexPtr());
    }
    analyzed_ = false;
  }
  A = pattern_;
  std::fill(A.valuePtr(), A.valuePtr() + A.nonZeros(), 0.0);
  double* value = A.valuePtr();
  for (std::size_t k = 0; k < triplets_.size(); ++k) value[slot_[k]] += triplets_[k].value();
}

bool LocalGlobalStep::solve(Eigen::VectorXd& solution) {
  const int unknowns = static_cast<int>(2 * vertices_);
  const double mu = 1e-6 * diagonal_ / std::max(1, unknowns);
  for (int u = 0; u < unknowns; ++u) triplets_.emplace_back(u, u, mu);
  Eigen::SparseMatrix<double> A(unknowns, unknowns);
  assemble(A);
  if (!truncated(vertices_)) {
    if (!analyzed_) {
      direct_.analyzePattern(A);
      analyzed_ = true;
    }
    direct_.factorize(A);
    if (direct_.info() != Eigen::Success) return false;
    solution = direct_.solve(rhs_);
    return direct_.info() == Eigen::Success;
  }
  // Large meshes: conjugate gradients from the last step's direction. The step only needs to
  // be a descent direction (the line search decides), so a loose tolerance does. Measured on
  // the 25k bumpy torus: exact steps there (this factorization, or CHOLMOD's supernodal one)
  // took longer per step, and the truncated ones relaxed further (energy 1.005 against 1.56)
  // before the line search stopped them.
  iterative_.setTolerance(1e-3);
  iterative_.setMaxIterations(200);
  iterative_.compute(A);
  if (last_.size() != rhs_.size()) last_ = Eigen::VectorXd::Zero(rhs_.size());
  solution = iterative_.solveWithGuess(rhs_, last_);
  if (!solution.allFinite() || !(solution.dot(rhs_) > 0)) return false;
  last_ = solution;
  return true;
}

}  // namespace topomap::relax
