#pragma once
// Dot products of doubles computed exactly, then rounded once: what iterative refinement needs
// to compute residuals of a linear system beyond working precision.
//
// Each product is split exactly into two doubles (fma), the terms are summed into a
// nonoverlapping expansion (Shewchuk's Grow-Expansion), and the expansion is rounded to a double
// with relative error below 2^-51. Products that could underflow or overflow go to GMP
// rationals instead, so the result is always the correctly signed, nearly rounded exact value.
// This header is exact.
#include <span>

namespace topomap::exact {

// sum_k a[k] * b[k], evaluated exactly and rounded. \pre a.size() == b.size(), all finite.
double rounded_dot(std::span<const double> a, std::span<const double> b);

}  // namespace topomap::exact
