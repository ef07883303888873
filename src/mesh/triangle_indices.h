#pragma once
// A triangle mesh's faces as vertex-index triples, in face order, each in the face's orientation:
// what planar triangulations, PLY/OBJ/OFF writers and point locators take.
#include "mesh/mesh_types.h"

#include <array>
#include <cstdint>
#include <vector>

namespace topomap::mesh {

inline std::vector<std::array<std::uint32_t, 3>> triangle_indices(const Mesh& m) {
  std::vector<std::array<std::uint32_t, 3>> out;
  out.reserve(m.number_of_faces());
  for (Face f : m.faces()) {
    std::array<std::uint32_t, 3> t{};
    int i = 0;
    for (Vertex v : m.vertices_around_face(m.halfedge(f))) t[i++] = v.idx();
    out.push_back(t);
  }
  return out;
}

}  // namespace topomap::mesh
