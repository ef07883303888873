#pragma once
// The common refinement (meta-mesh) of two triangulations A and B of the same convex polygon:
// the paper's section 3.3 "Final Mapping", steps 1-4, and section 4 "Merging meshes".
//
// Every vertex of A and B, every crossing of an A edge with a B edge, every edge piece between
// them and every face (the convex intersection of one A triangle and one B triangle). Each
// meta-vertex says how it arose and names the input elements that define it; a crossing is
// kept symbolically as its pair of edges and constructed (exactly, as rationals) only for output.
// Every decision is an exact predicate on the input doubles: coincident vertices, vertices on
// edges, collinear overlapping edges and T-junctions are all decided exactly.
//
// Contract on the inputs: both are valid triangulations (TriangulationTopology checks that) of
// the same convex polygon, sharing its corners exactly; boundary vertices of each lie exactly on
// the polygon's sides. Violations are reported with std::invalid_argument.
#include "exact/planar_triangulation.h"

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace topomap::exact {

// How a meta-vertex arose. The meaning of MetaVertex::a and ::b depends on it.
enum class MetaVertexKind : std::uint8_t {
  Both,            // A vertex a coincides with B vertex b
  AVertexInBFace,  // A vertex a lies inside B triangle b
  BVertexInAFace,  // B vertex b lies inside A triangle a
  AVertexOnBEdge,  // A vertex a lies in the interior of B edge b
  BVertexOnAEdge,  // B vertex b lies in the interior of A edge a
  Crossing,        // A edge a and B edge b cross at a point interior to both
};
std::string_view name(MetaVertexKind k);

struct MetaVertex {
  MetaVertexKind kind;
  std::uint32_t a, b;
  friend bool operator==(const MetaVertex&, const MetaVertex&) = default;
  friend auto operator<=>(const MetaVertex&, const MetaVertex&) = default;
};

// What carries a meta-edge in one input: an edge of it, or the interior of one of its triangles.
struct Support {
  enum Kind : std::uint8_t { Edge, Face } kind;
  std::uint32_t id;
  friend bool operator==(const Support&, const Support&) = default;
  friend auto operator<=>(const Support&, const Support&) = default;
};

struct MetaEdge {
  std::uint32_t v0, v1;  // meta-vertex indices
  Support a, b;
  // For an Edge support: whether v0 -> v1 runs from that edge's smaller to its larger vertex.
  std::uint8_t a_forward = 0, b_forward = 0;
};

struct MetaFace {
  std::uint32_t a_face, b_face;  // the A and B triangles whose intersection it is
  std::uint32_t first, size;     // its boundary cycle in Overlay::face_vertices
};

struct Overlay {
  std::vector<MetaVertex> vertices;
  std::vector<MetaEdge> edges;
  std::vector<MetaFace> faces;               // bounded faces only
  std::vector<std::uint32_t> face_vertices;  // counter-clockwise boundary cycles, face after face

  std::span<const std::uint32_t> cycle(std::size_t f) const {
    return {face_vertices.data() + faces[f].first, faces[f].size};
  }
  std::span<std::uint32_t> cycle(std::size_t f) { return {face_vertices.data() + faces[f].first, faces[f].size}; }
};

// The fast implementation: walks every edge of each input through the other with exact
// orientation predicates; cost proportional to the input size plus the number of crossings.
Overlay overlay(const PlanarTriangulation& a, const PlanarTriangulation& b);

// Compares two overlays of the same inputs up to numbering: the same meta-vertices with the same
// provenance, the same edges with the same supports, the same faces with the same boundary
// cycles. Returns an empty string when they agree, else the first difference.
std::string compare_overlays(const Overlay& x, const Overlay& y);

// The input point that meta-halfedge h (2k: edge k from v0 to v1, 2k+1: back) heads towards:
// the far end of the A or B edge that carries it. Directions at a meta-vertex compare by exact
// orientation of such points, so no crossing point ever has to be constructed to order them.
const Point2& heading(const Overlay& o, std::uint32_t h, const TriangulationTopology& a, const TriangulationTopology& b);
// The input point a meta-vertex is, for every kind but Crossing.
const Point2& input_point(const MetaVertex& v, const TriangulationTopology& a, const TriangulationTopology& b);

// Exact coordinates of a meta-vertex (rational for crossings).
RationalPoint2 exact_position(const Overlay& o, std::uint32_t v, const TriangulationTopology& a,
                              const TriangulationTopology& b);

// The certificate of a refinement, each part computed, never assumed.
struct OverlayCertificate {
  long euler_characteristic = 0;  // V - E + F over bounded faces: 1 for a disk
  bool faces_in_one_a_and_one_b_face = false;  // every face's edges all lie in its (A, B) pair, pairs unique
  bool faces_convex = false;                   // every face strictly convex or with collinear runs, ccw
  bool areas_sum_exactly = false;  // per A triangle, per B triangle and in total, exactly (rationals)
  bool valid() const {
    return euler_characteristic == 1 && faces_in_one_a_and_one_b_face && faces_convex && areas_sum_exactly;
  }
  std::string problem;  // the first failure, if any
};
OverlayCertificate certify_overlay(const Overlay& o, const PlanarTriangulation& a, const PlanarTriangulation& b);

}  // namespace topomap::exact
