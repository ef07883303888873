#pragma once
// Landmarks: corresponding points a user gives on the two surfaces (`topomap map --landmarks`).
// Soft, never exact (point features are the exact kind): they choose among homotopy classes and
// placements, and pull the map towards them while it relaxes, on the glued polygon
// (relax_map.h) and on the sphere (sphere_map.h) alike.
#include "mesh/mesh_types.h"

#include <cstddef>
#include <utility>
#include <vector>

namespace topomap::relax {

// A source input vertex and the target input vertex a user says corresponds to it.
struct Landmark {
  mesh::Vertex source, target;
};

// Landmark errors are distances over the bounding-box diagonal of the surface they are measured
// on (their mean over the landmarks); two within this of each other are a tie.
inline constexpr double kLandmarkTolerance = 0.02;

// The pull: a landmark's image 1% of the diagonal from its partner adds 1e-3 to the map's energy
// (about 1 at its least), so it decides where the energy does not (a symmetry of the shape) and
// gives way where the energy does (a landmark placed roughly).
inline constexpr double kLandmarkPull = 10;

// The candidate to keep among (landmark error, energy) pairs: the least energy without
// landmarks (errors NaN); with them, the least energy among those whose error is within
// kLandmarkTolerance of the least error. Candidates with an infinite or NaN energy never win
// over finite ones. \pre not empty
std::size_t choose_candidate(const std::vector<std::pair<double, double>>& error_energy);

}  // namespace topomap::relax
