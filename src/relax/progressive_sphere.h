#pragma once
// A bijective embedding of a closed genus-0 mesh on the unit sphere, built coarse to fine (in the
// manner of Praun and Hoppe 2003): the mesh is simplified by edge collapses down to a
// tetrahedron, the tetrahedron is put on the sphere, and the collapses are undone one by one,
// each restored vertex placed inside the kernel of its star (so no triangle ever turns over),
// the sphere evened out at every level by the caller's relaxation. Nothing crowds: a protrusion
// enters with few vertices and opens up before its finer vertices arrive, where a single linear
// solve (Tutte, then stereographic projection) crowds long protrusions exponentially.

#include "mesh/mesh_types.h"

#include <Eigen/Dense>

#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

namespace topomap::relax {

// Evens out `x` (unit vectors, one per vertex of `level`, no triangle turned over) in place and
// must leave every triangle positive. `original[i]` is the vertex of the full mesh that level
// vertex i is. (The caller may also move the level towards another surface: relax/sphere_map.h
// relaxes the target's levels as maps onto the source.)
using EvenSphere = std::function<void(const mesh::Mesh& level, const std::vector<std::uint32_t>& original, std::vector<Eigen::Vector3d>& x)>;

// Positions on the unit sphere, one per vertex of `m`, every triangle positively oriented
// (det(x_a, x_b, x_c) > 0 in the mesh's orientation); nullopt when the mesh cannot be collapsed
// to a tetrahedron (not a closed genus-0 manifold) or a vertex finds no place.
std::optional<std::vector<Eigen::Vector3d>> progressive_sphere(const mesh::Mesh& m, const EvenSphere& even);

// A coarser copy of a closed genus-0 mesh: the collapses above, stopped once `vertices` are
// left (or where they stall), none removing a vertex `keep` marks (one flag per vertex of m).
// Its vertices are some of m's, at their places: original[i] is the vertex of m that coarse
// vertex i is. nullopt when the level left is no manifold (not expected of a closed genus-0 m).
struct CoarseMesh {
  mesh::Mesh mesh;
  std::vector<std::uint32_t> original;
};
std::optional<CoarseMesh> coarsen(const mesh::Mesh& m, std::size_t vertices, const std::vector<char>& keep);

}  // namespace topomap::relax
