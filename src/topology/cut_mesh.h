#pragma once
// Cutting a mesh along a set of its edges (surgery that returns a new mesh and the map back):
// every vertex splits into one copy per wedge between consecutive cut edges around it, and each
// cut edge becomes two boundary edges. Cutting a closed surface along a cut graph (a set of
// edges whose complement is one disk, e.g. a tree-cotree graph or a system of loops) gives a
// disk with χ = 1 and one boundary loop; the result's faces keep the input's face numbering.
#include "topology/tree_cotree.h"

#include <vector>

namespace topomap::topology {

struct CutMesh {
  Mesh mesh;
  std::vector<Vertex> original_vertex;  // cut vertex -> input vertex
  // The boundary read counter-clockwise (interior on the left): the input halfedges whose copies
  // form it, in order. Each cut edge appears twice, once per direction.
  std::vector<Halfedge> boundary;
  // The cut mesh's vertex at the start of each boundary halfedge: boundary_vertices[k] is the
  // copy of source(boundary[k]) on the boundary, in the same counter-clockwise order.
  std::vector<Vertex> boundary_vertices;
};

// \pre cut[e] for each edge of mesh; mesh oriented. The mesh's own boundary edges are cut
// edges whether flagged or not (a surface with boundary cut along a tree that meets each
// boundary loop once is a disk too); `boundary` then holds the first border cycle found.
CutMesh cut_along_edges(const Mesh& mesh, const std::vector<char>& cut);

}  // namespace topomap::topology
