#pragma once
// The relaxation core both relaxations share (the glued polygon of genus >= 1, relax_map.h, and
// the sphere of genus 0, sphere_map.h): one local-global step of the symmetric Dirichlet energy
// (Rabinovich et al., "Scalable locally injective mappings", 2017).
//
// A mesh moves; each of its vertices has two unknowns (a move in its chart, or in its tangent
// plane). Each energy term is a triangle with a rest shape (a mesh triangle at some scale) and
// its current corners y_k in space, each moving with its vertex as y_k + dy_k delta (dy_k the
// 3 x 2 derivative). The triangle's Jacobian is then linear in the moves, and the local-global
// weights of symmetric Dirichlet make the step a reweighted least-squares one that descends
// the energy. What the step means (charts, images on another surface) and the line search that
// keeps triangles from folding belong to the caller. Floating point: nothing here decides topology.
#include "mesh/mesh_types.h"

#include <Eigen/Dense>
#include <Eigen/IterativeLinearSolvers>
#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

#include <array>
#include <utility>
#include <vector>

namespace topomap::relax {

using Mat32 = Eigen::Matrix<double, 3, 2>;

// The share of a moving mesh's own parameterization energy (on the polygon, on the sphere)
// beside the map's energy: small, but a barrier against triangles that flatten where the
// images' chords on the other surface do not see it (a long thin triangle over a curved part).
inline constexpr double kParameterizationWeight = 0.05;

// The share of a map stage's last step carried into its next (heavy-ball momentum) where the
// steps are truncated solves (LocalGlobalStep::truncated): conjugate gradients cut
// short leave the smooth part of each step behind, and the stage crawls (108 map steps on the
// 25k bumpy torus, the last ones lowering the energy by 1e-4 of itself). With 0.7 of the last
// step kept it stopped after 55 steps at a lower energy; 0.9 (measured without the restart)
// overshot into a worse minimum (1.54 against 1.005). Exact steps (smaller meshes) do not
// crawl: there momentum only moved the result (the bumpy torus' worst error 5.5% against 4.8%,
// the elk's SD 4.2 against 4.0), and the evening of each embedding keeps plain steps (it moved
// the elk's map to SD 6.4), as does the cut disk's relaxation with features
// (relax/disk_relax.cpp: on armadillo onto the bull refined, 26k + 25k vertices, 8 features,
// momentum relaxed in 18.5 s against 15.1 s, to SD 254 against 247).
inline constexpr double kMomentum = 0.7;

// The first time t > 0 at which a planar triangle with edges e1 + t d1, e2 + t d2 (from one
// corner) turns over: the smallest positive root of cross(e1 + t d1, e2 + t d2), or +infinity.
double first_flip(const Eigen::Vector2d& e1, const Eigen::Vector2d& e2, const Eigen::Vector2d& d1, const Eigen::Vector2d& d2);

// The mesh's total area.
double surface_area(const mesh::Mesh& m);

// Per face, its rest triangle: the mesh triangle (corners as given) times `scale`.
struct RestShapes {
  std::vector<std::array<mesh::Vector3, 2>> edges;  // edges from corner 0
  std::vector<Eigen::Matrix2d> inverse;             // inverse of the flattened edge matrix
  std::vector<double> area;
  double total_area() const;
};
RestShapes rest_shapes(const mesh::Mesh& m, const std::vector<std::array<mesh::Vertex, 3>>& corners, double scale);

// Symmetric Dirichlet of face f's rest triangle onto the triangle y0 y1 y2 (infinite when that
// one is flat).
double face_energy(const RestShapes& r, std::size_t f, const mesh::Point3& y0, const mesh::Point3& y1, const mesh::Point3& y2);

class LocalGlobalStep {
 public:
  LocalGlobalStep() = default;
  // A copy starts afresh (solvers are not copied; the next solve analyses again).
  LocalGlobalStep(const LocalGlobalStep&) {}
  LocalGlobalStep& operator=(const LocalGlobalStep&) {
    analyzed_ = false;
    last_.resize(0);
    keys_.clear();
    slot_.clear();
    pattern_.resize(0, 0);
    return *this;
  }
  // Starts a step for `vertices` moving vertices (2 unknowns each).
  void begin(std::size_t vertices);
  // Adds face f's term, weighted by weight times its rest area; false when its triangle is flat.
  bool add(const std::array<mesh::Vertex, 3>& corners, const RestShapes& rest, std::size_t f, const std::array<Eigen::Vector3d, 3>& y,
           const std::array<Mat32, 3>& dy, double weight);
  // Adds weight |y + dy delta - goal|^2 for one vertex (a point pulled onto a place: a pinned
  // feature point, say).
  void add_anchor(mesh::Vertex v, const Eigen::Vector3d& y, const Mat32& dy, const Eigen::Vector3d& goal, double weight);
  // The moves (2 per vertex) that minimize the model, with a small proximal term that keeps the
  // system definite and the step local. A factorization up to kDirectVertices vertices (its
  // pattern analysed once), conjugate gradients from the last step's moves above. False when
  // the solve failed.
  bool solve(Eigen::VectorXd& moves);
  // The model's right-hand side: minus its gradient at no move (valid after solve).
  const Eigen::VectorXd& rhs() const { return rhs_; }

  static constexpr std::size_t kDirectVertices = 10000;
  // Whether a step of `vertices` moving vertices is solved by truncated conjugate gradients.
  static bool truncated(std::size_t vertices) { return vertices > kDirectVertices; }

 private:
  std::size_t vertices_ = 0;
  std::vector<Eigen::Triplet<double>> triplets_;
  Eigen::VectorXd rhs_;
  double diagonal_ = 0;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> direct_;
  bool analyzed_ = false;
  Eigen::ConjugateGradient<Eigen::SparseMatrix<double>, Eigen::Lower | Eigen::Upper> iterative_;
  Eigen::VectorXd last_;
  // the matrix's pattern, kept while the triplets' (row, column) sequence stays the same
  std::vector<std::pair<int, int>> keys_;
  std::vector<std::size_t> slot_;
  Eigen::SparseMatrix<double> pattern_;
  void assemble(Eigen::SparseMatrix<double>& A);
};

}  // namespace topomap::relax
