#include "mesh/topology_report.h"

#include <CGAL/bounding_box.h>

#include <algorithm>
#include <cmath>

namespace topomap::mesh {

TopologyReport compute_topology_report(const Mesh& mesh) {
  TopologyReport r;
  r.vertices = mesh.number_of_vertices();
  r.edges = mesh.number_of_edges();
  r.faces = mesh.number_of_faces();
  r.euler_characteristic =
      static_cast<long>(r.vertices) - static_cast<long>(r.edges) + static_cast<long>(r.faces);

  // Components by a walk over vertex neighbourhoods.
  std::vector<char> reached(mesh.number_of_vertices(), 0);
  std::vector<Vertex> stack;
  for (Vertex seed : mesh.vertices()) {
    if (reached[seed.idx()]) continue;
    ++r.components;
    reached[seed.idx()] = 1;
    stack.push_back(seed);
    while (!stack.empty()) {
      const Vertex v = stack.back();
      stack.pop_back();
      for (Vertex w : mesh.vertices_around_target(mesh.halfedge(v))) {
        if (!reached[w.idx()]) {
          reached[w.idx()] = 1;
          stack.push_back(w);
        }
      }
    }
  }

  std::vector<char> seen(mesh.number_of_halfedges(), 0);
  for (Halfedge h : mesh.halfedges()) {
    if (!mesh.is_border(h) || seen[h.idx()]) continue;
    BoundaryLoop loop;
    loop.first_vertex = mesh.source(h).idx();
    Halfedge c = h;
    do {
      seen[c.idx()] = 1;
      ++loop.edges;
      loop.length += std::sqrt(CGAL::squared_distance(mesh.point(mesh.source(c)), mesh.point(mesh.target(c))));
      loop.first_vertex = std::min<std::size_t>(loop.first_vertex, mesh.source(c).idx());
      c = mesh.next(c);
    } while (c != h);
    r.boundary_loops.push_back(loop);
  }
  std::sort(r.boundary_loops.begin(), r.boundary_loops.end(),
            [](const BoundaryLoop& a, const BoundaryLoop& b) { return a.first_vertex < b.first_vertex; });

  const long b = static_cast<long>(r.boundary_loops.size());
  r.genus = (2 * static_cast<long>(r.components) - r.euler_characteristic - b) / 2;
  if (r.vertices > 0) {
    std::vector<Point3> pts(mesh.points().begin(), mesh.points().end());
    const auto box = CGAL::bounding_box(pts.begin(), pts.end());
    r.bbox_diagonal = std::sqrt(CGAL::squared_distance(box.min(), box.max()));
  }
  return r;
}

}  // namespace topomap::mesh
