#pragma once
// Where the classes a user means come from when two shapes are alike and posed alike in space
// (`--homotopy auto` on genus >= 2, beside map/base_search.h).
//
// Two independently built canonical systems need not correspond even from corresponding base
// vertices: on a symmetric shape, loops of equal length are chosen differently on the two
// sides. But a rigid motion that lays the target onto the source (both at unit area) carries
// the source's loops across: each loop, point by point to the nearest target vertex, joined by
// shortest edge paths, is a closed walk on the target in the class the shapes' correspondence
// gives it. A target basis routed in those classes (topology::BasisOptions::preferred_classes)
// from the image of the source's base is then a candidate in the class a user means.
//
// The motions: the principal axes of both (area-weighted second moments), every proper way of
// matching them (four), each refined by iterative closest points. Floating point throughout:
// the motions only suggest classes, which the map then measures on its certified meta-mesh.
#include "mesh/mesh_types.h"
#include "topology/homology.h"

#include <array>
#include <vector>

namespace topomap::map {

// x on the target (input coordinates) -> rotation * (x - target_centre) * scale + source_centre.
struct RigidMotion {
  std::array<double, 9> rotation{1, 0, 0, 0, 1, 0, 0, 0, 1};  // row by row, det +1
  mesh::Point3 source_centre{0, 0, 0}, target_centre{0, 0, 0};
  double scale = 1;          // sqrt(source area / target area)
  double residual = 0;       // area-weighted RMS distance of the moved target's vertices to the
                             // source's nearest vertices, over sqrt(source area)
  mesh::Point3 apply(const mesh::Point3& target_point) const;
  mesh::Point3 inverse(const mesh::Point3& source_point) const;
};

// The principal-axis motions refined by ICP, best (least residual) first.
std::vector<RigidMotion> rigid_alignments(const mesh::Mesh& source, const mesh::Mesh& target);

// A basis carried onto `target` by `motion`: its loops, given as closed walks on `from` (any
// mesh whose points are in the source's frame, e.g. a basis' subdivided mesh), become closed edge
// walks on `target` (a loop whose image collapses to one vertex comes back empty), and its base
// point the target vertex nearest to the motion's image of it.
struct CarriedBasis {
  std::vector<topology::Loop> loops;
  mesh::Vertex base;
};
CarriedBasis carry_basis(const mesh::Mesh& from, const std::vector<topology::Loop>& loops, const mesh::Point3& base_point,
                         const mesh::Mesh& target, const RigidMotion& motion);

}  // namespace topomap::map
