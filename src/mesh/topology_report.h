#pragma once
// The topological summary of a valid mesh: counts, boundary loops, Euler characteristic, genus.
//
// Computed by walking the halfedge structure (boundary loops) and counting (V − E + F); for a
// connected orientable surface with b boundary loops, genus g = (2 − χ − b) / 2.
#include "mesh/mesh_types.h"

#include <cstddef>
#include <vector>

namespace topomap::mesh {

struct BoundaryLoop {
  std::size_t edges = 0;   // number of boundary edges in the loop
  double length = 0;       // sum of their Euclidean lengths
  std::size_t first_vertex = 0;  // smallest vertex index on the loop
};

struct TopologyReport {
  std::size_t vertices = 0, edges = 0, faces = 0;
  std::size_t components = 0;
  std::vector<BoundaryLoop> boundary_loops;  // sorted by first_vertex
  long euler_characteristic = 0;
  long genus = 0;
  bool orientable = true;
  double bbox_diagonal = 0;
};

// \pre mesh is a valid, connected, oriented triangle mesh (as load_mesh returns it).
TopologyReport compute_topology_report(const Mesh& mesh);

}  // namespace topomap::mesh
