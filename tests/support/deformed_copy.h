#pragma once
// A synthetic pair with a known map: a mesh against a smoothly deformed copy of itself whose
// vertices are shuffled (B's vertex i is A's vertex order[i]).
#include "mesh/load_mesh.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

namespace topomap::fixtures {

struct DeformedCopy {
  mesh::Mesh b;
  std::vector<std::uint32_t> order;  // B's vertex i is A's vertex order[i]
};

// Anisotropic scale, a bend round z and a turn: smooth and orientation preserving.
inline DeformedCopy deformed_copy(const mesh::Mesh& a, unsigned seed) {
  const std::uint32_t n = static_cast<std::uint32_t>(a.number_of_vertices());
  DeformedCopy c;
  c.order.resize(n);
  for (std::uint32_t i = 0; i < n; ++i) c.order[i] = i;
  std::mt19937 rng(seed);
  std::shuffle(c.order.begin(), c.order.end(), rng);
  std::vector<std::uint32_t> position(n);
  for (std::uint32_t i = 0; i < n; ++i) position[c.order[i]] = i;
  for (std::uint32_t i = 0; i < n; ++i) {
    const mesh::Point3& p = a.point(mesh::Vertex(c.order[i]));
    const double x = 1.05 * p.x(), y = 0.96 * p.y(), z = 1.02 * p.z(), bend = 0.1 * x;
    c.b.add_vertex(mesh::Point3(x * std::cos(bend) - y * std::sin(bend) + 1, x * std::sin(bend) + y * std::cos(bend), z - 2));
  }
  for (mesh::Face f : a.faces()) {
    std::array<mesh::Vertex, 3> v;
    int k = 0;
    for (mesh::Vertex x : a.vertices_around_face(a.halfedge(f))) v[static_cast<std::size_t>(k++)] = mesh::Vertex(position[x.idx()]);
    c.b.add_face(v[0], v[1], v[2]);
  }
  return c;
}

}  // namespace topomap::fixtures
