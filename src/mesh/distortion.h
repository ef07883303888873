#pragma once
// Distortion of a piecewise-linear map between two triangulated surfaces, read triangle by
// triangle: each triangle has a copy on the source and on the target, and the linear map
// between the copies is the map's Jacobian there (the measures of ../shared/notes/map-quality.md).
//
// Both copies are first scaled to unit total area. With the Jacobian's singular values
// s1 >= s2 > 0: symmetric Dirichlet (s1^2 + s2^2 + s1^-2 + s2^-2) / 4 (1 for an isometry),
// conformal distortion s1 / s2 and area distortion |log(s1 s2)|; each is summarized by its
// source-area-weighted mean, 95th percentile and maximum. Floating point: a measurement, never
// a decision.
#include "mesh/mesh_types.h"

#include <array>
#include <cstdint>
#include <vector>

namespace topomap::mesh {

struct DistortionSummary {
  double mean = 0, p95 = 0, max = 0;
};

struct Distortion {
  DistortionSummary symmetric_dirichlet, conformal, area;
  std::size_t triangles = 0;
  std::size_t collapsed = 0;  // triangles of zero area on the target (infinite energy), left out of the summaries
};

// Singular values squared of the map from a triangle with edge vectors (e1, e2) to one with
// (f1, f2), through the Cauchy-Green tensor G_e^-1 G_f: returns {s1^2 + s2^2, (s1 s2)^2}.
std::array<double, 2> stretch_invariants(const Vector3& e1, const Vector3& e2, const Vector3& f1, const Vector3& f2);
// (s1^2 + s2^2 + s1^-2 + s2^-2) / 4 from those invariants; +infinity for a collapsed image.
double symmetric_dirichlet(const std::array<double, 2>& invariants);

// \pre source.size() == target.size(); triangles index both.
Distortion measure_distortion(const std::vector<Point3>& source, const std::vector<Point3>& target,
                              const std::vector<std::array<std::uint32_t, 3>>& triangles);

}  // namespace topomap::mesh
