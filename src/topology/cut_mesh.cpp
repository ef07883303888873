#include "topology/cut_mesh.h"

#include "mesh/build_mesh.h"

#include <array>
#include <stdexcept>

namespace topomap::topology {

CutMesh cut_along_edges(const Mesh& mesh, const std::vector<char>& cut) {
  if (cut.size() != mesh.number_of_edges()) throw std::invalid_argument("cut_along_edges: one flag per edge");
  CutMesh out;
  // corner_copy[h]: the copy of target(h) used by face(h) (its corner at target(h)).
  std::vector<std::uint32_t> corner_copy(mesh.number_of_halfedges(), 0xffffffffu);
  std::vector<mesh::Point3> points;
  std::vector<std::array<std::uint32_t, 3>> triangles;
  for (Vertex v : mesh.vertices()) {
    // Outgoing halfedges of v counter-clockwise, starting at a cut edge if there is one; a new
    // copy starts at every cut edge (a wedge runs counter-clockwise to the next cut).
    std::vector<Halfedge> around;
    const Halfedge start = mesh.opposite(mesh.halfedge(v));
    for (Halfedge h = start;;) {
      around.push_back(h);
      h = mesh.opposite(mesh.prev(h));
      if (h == start) break;
    }
    // The mesh's own boundary edges are cuts too; the outside (a border halfedge) has no corner.
    auto is_cut = [&](Halfedge h) { return cut[mesh.edge(h).idx()] || mesh.is_border(mesh.edge(h)); };
    std::size_t first = 0;
    while (first < around.size() && !is_cut(around[first])) ++first;
    if (first == around.size()) first = 0;
    std::uint32_t copy = 0;
    bool fresh = true;
    for (std::size_t k = 0; k < around.size(); ++k) {
      const Halfedge h = around[(first + k) % around.size()];
      if (is_cut(h)) fresh = true;
      if (mesh.is_border(h)) continue;
      if (fresh) {
        copy = static_cast<std::uint32_t>(points.size());
        points.push_back(mesh.point(v));
        out.original_vertex.push_back(v);
        fresh = false;
      }
      // Face(h) has its corner at v between prev(h) (arriving) and h (leaving).
      corner_copy[mesh.prev(h).idx()] = copy;
    }
  }
  for (Face f : mesh.faces()) {
    // Corner of face f at source(h) is corner_copy[prev(h)]; vertices in face order.
    std::array<std::uint32_t, 3> t{};
    std::size_t k = 0;
    for (Halfedge h : mesh.halfedges_around_face(mesh.halfedge(f))) {
      if (k == 3) throw std::invalid_argument("cut_along_edges: the mesh has a face that is not a triangle");
      t[k++] = corner_copy[mesh.prev(h).idx()];
    }
    triangles.push_back(t);
  }
  mesh::BuiltMesh built = mesh::build_manifold_mesh(points, triangles);
  if (!built.ok()) throw std::logic_error("cut_along_edges: the cut mesh is invalid: " + built.problem);
  out.mesh = std::move(built.mesh);
  // The boundary counter-clockwise: border cycles of the cut mesh run clockwise around it.
  std::vector<Halfedge> border;
  for (Halfedge b : out.mesh.halfedges())
    if (out.mesh.is_border(b)) {
      for (Halfedge c = b;;) {
        border.push_back(c);
        c = out.mesh.next(c);
        if (c == b) break;
      }
      break;  // the first border cycle; a disk has exactly one
    }
  // Map each interior boundary halfedge back to the input: the same face (faces keep their
  // numbers), the halfedge leaving the same input vertex.
  for (auto it = border.rbegin(); it != border.rend(); ++it) {
    const Halfedge inner = out.mesh.opposite(*it);
    const Face f(out.mesh.face(inner).idx());
    const Vertex from = out.original_vertex[out.mesh.source(inner).idx()];
    Halfedge orig = mesh.halfedge(f);
    while (mesh.source(orig) != from) orig = mesh.next(orig);
    out.boundary.push_back(orig);
    out.boundary_vertices.push_back(out.mesh.source(inner));
  }
  return out;
}

}  // namespace topomap::topology
