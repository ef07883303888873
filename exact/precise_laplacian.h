#pragma once
// Dirichlet problems of a weighted graph Laplacian solved in high precision (MPFR): the repair
// path when a double-precision solve of a harmonic map loses the accuracy an embedding needs.
//
// Unknowns 0..n-1; row i is sum_j w_ij (x_j - x_i) = 0 over its neighbours, each either another
// unknown or a known point. Weights are doubles taken exactly; the system is assembled and
// factorized (LDL^T, no pivoting: the matrix is a symmetric diagonally dominant M-matrix when the
// weights are positive) with `bits` of precision and the solution rounded to the nearest doubles.
// Dense storage with sparse column updates, in a breadth-first order from the known neighbours:
// meant for the few hundred vertices around a failure, not for whole meshes.
#include "exact/predicates.h"

#include <cstdint>
#include <vector>

namespace topomap::exact {

struct LaplacianProblem {
  struct Unknown {
    std::uint32_t index;
    double weight;
  };
  struct Known {
    double weight;
    Point2 value;
  };
  std::vector<std::vector<Unknown>> unknowns;  // per row, its unknown neighbours (symmetric weights)
  std::vector<std::vector<Known>> knowns;      // per row, its known neighbours
};

// \pre every row has a neighbour; weights positive or at least the matrix positive definite.
// Throws std::runtime_error if a pivot is not positive.
std::vector<Point2> solve_laplacian_precisely(const LaplacianProblem& p, int bits = 256);

}  // namespace topomap::exact
