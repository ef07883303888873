#pragma once
// Small vector helpers shared by the sphere stages (relax/progressive_sphere.cpp,
// relax/sphere_map.cpp): points of the unit sphere as Eigen vectors.
#include "mesh/mesh_types.h"

#include <Eigen/Dense>

namespace topomap::relax::sphere {

using Vec3 = Eigen::Vector3d;

// det(a, b, c): positive when a, b, c turn counter-clockwise seen from outside the sphere.
inline double det3(const Vec3& a, const Vec3& b, const Vec3& c) { return a.dot(b.cross(c)); }
inline Vec3 vec(const mesh::Point3& p) { return {p.x(), p.y(), p.z()}; }
inline mesh::Point3 point(const Vec3& v) { return mesh::Point3(v[0], v[1], v[2]); }

}  // namespace topomap::relax::sphere
