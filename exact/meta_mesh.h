#pragma once
// From an Overlay to a meta-mesh that later stages lift to both surfaces: where every
// meta-vertex lies in an A and a B triangle (barycentric coordinates), attributes of either
// input interpolated there, and a triangulation of the meta-faces without degenerate triangles.
//
// Locations are derived from each meta-vertex's provenance alone, so the two overlay
// implementations give identical locations. A meta-vertex on an A edge gets weight exactly 0
// for the third vertex of its A triangle (likewise for B), so lifts of edge points stay exactly
// on the lifted edge. Weights are computed in extended precision from the input doubles and
// rounded once: within a few units in the last place. (Exact rationals: exact_position.)
#include "exact/overlay.h"

#include <array>
#include <span>
#include <vector>

namespace topomap::exact {

struct MetaVertexLocation {
  std::uint32_t a_face, b_face;          // a containing triangle of each input
  std::array<double, 3> a_bary, b_bary;  // weights of those triangles' vertices, in their order
  Point2 position;                       // the exact position, rounded
};

std::vector<MetaVertexLocation> locate_meta_vertices(const Overlay& o, const TriangulationTopology& a,
                                                     const TriangulationTopology& b);

// Per-vertex values of one input (dim numbers per vertex: positions, normals, colours, texture
// coordinates, ...) interpolated at every meta-vertex. Returns meta-vertex-major, dim per vertex.
std::vector<double> interpolate(const std::vector<MetaVertexLocation>& at, bool of_a, const PlanarTriangulation& t,
                                std::span<const double> values, int dim);

// Triangles (counter-clockwise meta-vertex triples) covering every meta-face, none degenerate,
// no new vertices; face_of[i] is the meta-face of triangle i. Ears are cut at strictly convex
// corners next to straight ones first, so at least three corners always remain.
struct MetaTriangulation {
  std::vector<std::array<std::uint32_t, 3>> triangles;
  std::vector<std::uint32_t> face_of;
};
MetaTriangulation triangulate_faces(const Overlay& o, const TriangulationTopology& a, const TriangulationTopology& b);

// The paper's optional simplification (section 4, "Merging meshes"): an edge of one input whose
// two triangles meet at a dihedral angle of at most max_dihedral (radians) in that input's 3D
// geometry does not need to be in the meta-mesh. Pieces of such edges that lie inside a triangle
// of the other input are removed where the two faces they separate merge into a convex polygon
// (greedily); vertices left straight between two edges are dropped; the merged faces are then
// triangulated as above. a_xyz, b_xyz: 3 coordinates per input vertex (the surfaces).
// face_of refers to the meta-face each triangle's region started from.
MetaTriangulation simplify(const Overlay& o, const TriangulationTopology& a, const TriangulationTopology& b,
                           std::span<const double> a_xyz, std::span<const double> b_xyz, double max_dihedral);

}  // namespace topomap::exact
