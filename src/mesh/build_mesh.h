#pragma once
// Building a Surface_mesh from triangles that topomap made itself (a cut, a refinement, a
// meta-mesh), without the full validation of user input (validate_soup.h): face by face, with
// the combinatorial checks that such a construction can still fail.
#include "mesh/mesh_types.h"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace topomap::mesh {

struct BuiltMesh {
  Mesh mesh;
  std::string problem;  // empty when the triangles form an oriented 2-manifold (with boundary)
  bool ok() const { return problem.empty(); }
};

// Vertex i is points[i]; face k is triangles[k] (same numbering). Refused (problem says which):
// a triangle with a repeated or out-of-range vertex, an edge used twice the same way or by
// three faces, a vertex with two separate fans (pinched), a vertex in no triangle.
BuiltMesh build_manifold_mesh(const std::vector<Point3>& points, const std::vector<std::array<std::uint32_t, 3>>& triangles);

}  // namespace topomap::mesh
