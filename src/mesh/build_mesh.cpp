#include "mesh/build_mesh.h"

namespace topomap::mesh {

BuiltMesh build_manifold_mesh(const std::vector<Point3>& points, const std::vector<std::array<std::uint32_t, 3>>& triangles) {
  BuiltMesh out;
  Mesh& m = out.mesh;
  m.reserve(static_cast<Mesh::size_type>(points.size()), static_cast<Mesh::size_type>(3 * triangles.size() / 2 + 3),
            static_cast<Mesh::size_type>(triangles.size()));
  for (const Point3& p : points) m.add_vertex(p);
  for (std::size_t k = 0; k < triangles.size(); ++k) {
    const auto& t = triangles[k];
    if (t[0] >= points.size() || t[1] >= points.size() || t[2] >= points.size() || t[0] == t[1] || t[1] == t[2] ||
        t[0] == t[2]) {
      out.problem = "triangle " + std::to_string(k) + " has a repeated or missing vertex";
      return out;
    }
    // Surface_mesh refuses a face that would orient an edge twice the same way or make an edge
    // or a vertex impossible to link.
    if (m.add_face(Vertex(t[0]), Vertex(t[1]), Vertex(t[2])) == Mesh::null_face()) {
      out.problem = "triangle " + std::to_string(k) + " makes an edge or a vertex non-manifold";
      return out;
    }
  }
  // One umbrella per vertex: the halfedges into it, counted directly, are the ones its
  // circulator visits (a pinched vertex would have two disjoint fans).
  std::vector<std::uint32_t> into(m.number_of_vertices(), 0);
  for (Halfedge h : m.halfedges()) ++into[m.target(h).idx()];
  for (Vertex v : m.vertices()) {
    if (m.is_isolated(v)) {
      out.problem = "vertex " + std::to_string(v.idx()) + " is in no triangle";
      return out;
    }
    if (into[v.idx()] != m.degree(v)) {
      out.problem = "vertex " + std::to_string(v.idx()) + " is not manifold";
      return out;
    }
  }
  return out;
}

}  // namespace topomap::mesh
