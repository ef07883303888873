#pragma once
// Harmonic maps of a disk with a fixed border (the paper's energy (1) with mean-value weights,
// section 3.3): each free vertex is placed where sum_j w_ij (x_j - x_i) = 0.
//
// Mean-value weights (Floater 2003) are positive but not symmetric; they are symmetrized,
// w_ij = (mv_ij + mv_ji) / 2, which keeps them positive and makes the system symmetric positive
// definite, so it is solved by a sparse Cholesky factorization (CHOLMOD's supernodal LLT, or
// Eigen's SimplicialLDLT). With positive weights and a convex border that has no chord, the
// exact solution is an embedding (Tutte, Floater). Cotangent weights are the discrete Dirichlet
// energy itself but can be negative, and then the map can fold; uniform weights are Tutte's.
//
// A HarmonicSolver keeps the factorization, so new border positions (another domain, another
// homotopy class) cost one solve. Solving is floating point; `refine` computes the residual of
// the double-weight system exactly (exact/exact_dot.h) and corrects with the same
// factorization, which converges to the solution rounded to double when the double solve lost
// accuracy. Whether the result is an embedding is decided elsewhere, exactly.
#include "exact/predicates.h"
#include "mesh/mesh_types.h"

#include <memory>
#include <string>
#include <vector>

namespace topomap::param {

enum class Weights { MeanValue, Cotangent, Uniform };
// Automatic: SimplicialLDLT below 400k free vertices, CHOLMOD above (param_bench measures the
// crossover: CHOLMOD's supernodal factorization wins only on large systems here).
enum class LinearSolver { Automatic, Cholmod, SimplicialLDLT };
inline constexpr std::size_t kCholmodAbove = 400000;
// The solver `requested` means for a system of `free_vertices` unknowns (never Automatic).
inline LinearSolver resolve_solver(LinearSolver requested, std::size_t free_vertices) {
  if (requested != LinearSolver::Automatic) return requested;
  return free_vertices > kCholmodAbove ? LinearSolver::Cholmod : LinearSolver::SimplicialLDLT;
}

const char* to_string(Weights w);
const char* to_string(LinearSolver s);
// Parses "mean-value" | "cotan" | "uniform"; false if unknown.
bool parse_weights(const std::string& s, Weights& w);

struct HarmonicOptions {
  Weights weights = Weights::MeanValue;
  LinearSolver solver = LinearSolver::Automatic;
};

struct HarmonicTimings {
  double assembly = 0, factorization = 0, solve = 0;  // seconds
};

class HarmonicSolver {
 public:
  // Assembles the system on the free (not fixed) vertices of `disk` and factorizes it.
  // \pre fixed.size() == disk.number_of_vertices(), at least one fixed vertex; no face of zero
  // area. Throws std::invalid_argument if a weight is not finite, std::runtime_error if the
  // factorization fails (with cotangent weights: the system is not positive definite).
  HarmonicSolver(const mesh::Mesh& disk, const std::vector<char>& fixed, const HarmonicOptions& options = {});
  ~HarmonicSolver();
  HarmonicSolver(HarmonicSolver&&) noexcept;
  HarmonicSolver& operator=(HarmonicSolver&&) noexcept;

  // Positions of all vertices: fixed ones copied from `border` (indexed by vertex; other entries
  // ignored), free ones solved.
  std::vector<exact::Point2> solve(const std::vector<exact::Point2>& border) const;
  // One step of iterative refinement of `x` (all vertices; fixed ones are not changed). Returns
  // the largest change of a coordinate.
  double refine(std::vector<exact::Point2>& x) const;
  // Re-solves the free vertices of `region` in `bits` of precision (exact/precise_laplacian.h),
  // every other vertex held at its position in x. For the few hundred vertices around a failure.
  // With `uniform`, the region's rows use weight 1 on every edge instead (Tutte's map, which
  // spreads multi-scale regions far less unevenly): the last resort when the harmonic solution
  // itself is not representable in double precision.
  void solve_region_precisely(std::vector<exact::Point2>& x, const std::vector<std::uint32_t>& region, int bits = 256,
                              bool uniform = false) const;
  // The free vertices within `rings` edges of `seeds` (seeds included when free).
  std::vector<std::uint32_t> grow_region(const std::vector<std::uint32_t>& seeds, int rings) const;

  std::size_t free_vertices() const;
  LinearSolver solver() const;  // the one used (never Automatic)
  std::size_t negative_weights() const;  // edges with w_ij < 0 (cotangent weights only)
  const HarmonicTimings& timings() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace topomap::param
