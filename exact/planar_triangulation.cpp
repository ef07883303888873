#include "exact/planar_triangulation.h"

#include <algorithm>
#include <numeric>
#include <stdexcept>

namespace topomap::exact {

TriangulationTopology::TriangulationTopology(const PlanarTriangulation& t) : t_(&t) {
  const std::uint32_t nv = vertices(), nh = halfedges();
  auto fail = [](const std::string& why) { throw std::invalid_argument("planar triangulation: " + why); };
  for (std::uint32_t f = 0; f < triangles(); ++f) {
    const auto& tri = t.triangles[f];
    for (std::uint32_t v : tri)
      if (v >= nv) fail("triangle " + std::to_string(f) + " uses vertex " + std::to_string(v) + " of " + std::to_string(nv));
    if (orient2d(t.points[tri[0]], t.points[tri[1]], t.points[tri[2]]) != Sign::Positive)
      fail("triangle " + std::to_string(f) + " is not strictly counter-clockwise");
  }
  // Outgoing halfedges per vertex (counting sort), then opposites by scanning the target's list.
  std::vector<std::uint32_t> out_begin(nv + 1, 0), out(nh);
  for (std::uint32_t h = 0; h < nh; ++h) ++out_begin[source(h) + 1];
  std::partial_sum(out_begin.begin(), out_begin.end(), out_begin.begin());
  {
    std::vector<std::uint32_t> fill(out_begin.begin(), out_begin.end() - 1);
    for (std::uint32_t h = 0; h < nh; ++h) out[fill[source(h)]++] = h;
  }
  opposite_.assign(nh, kNone);
  for (std::uint32_t h = 0; h < nh; ++h) {
    const std::uint32_t u = source(h), v = target(h);
    for (std::uint32_t k = out_begin[u]; k < out_begin[u + 1]; ++k)
      if (out[k] != h && target(out[k]) == v)
        fail("edge (" + std::to_string(u) + ", " + std::to_string(v) + ") is used twice in one direction");
    for (std::uint32_t k = out_begin[v]; k < out_begin[v + 1]; ++k)
      if (target(out[k]) == u) opposite_[h] = out[k];
  }
  // Edges in the order of their sorted (smaller, larger) vertex pairs: per smaller vertex u, the
  // larger neighbours in increasing order. One canonical halfedge per edge: the one from the
  // smaller vertex if it exists, else the boundary halfedge from the larger.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> row;  // (larger vertex, canonical halfedge)
  edge_of_.assign(nh, kNone);
  for (std::uint32_t u = 0; u < nv; ++u) {
    row.clear();
    for (std::uint32_t k = out_begin[u]; k < out_begin[u + 1]; ++k) {
      const std::uint32_t h = out[k];
      if (target(h) > u) row.push_back({target(h), h});
    }
    // Boundary edges whose only halfedge runs from the larger vertex to u.
    for (std::uint32_t k = out_begin[u]; k < out_begin[u + 1]; ++k) {
      const std::uint32_t in = prev(out[k]);  // runs into u
      if (source(in) > u && opposite_[in] == kNone) row.push_back({source(in), in});
    }
    std::sort(row.begin(), row.end());
    for (const auto& [w, h] : row) {
      const auto e = static_cast<std::uint32_t>(edge_vertices_.size());
      edge_vertices_.push_back({u, w});
      edge_halfedge_.push_back(h);
      edge_of_[h] = e;
      if (opposite_[h] != kNone) edge_of_[opposite_[h]] = e;
    }
  }
  // Fans: every vertex used, one fan each (rotating counter-clockwise from the most clockwise
  // outgoing halfedge must visit all of its outgoing halfedges).
  first_out_.assign(nv, kNone);
  std::vector<std::uint32_t> out_degree(nv, 0);
  for (std::uint32_t h = 0; h < nh; ++h) {
    const std::uint32_t v = source(h);
    ++out_degree[v];
    if (first_out_[v] == kNone || opposite_[h] == kNone) {
      if (first_out_[v] != kNone && opposite_[first_out_[v]] == kNone)
        fail("vertex " + std::to_string(v) + " is on the boundary twice (non-manifold)");
      first_out_[v] = h;
    }
  }
  for (std::uint32_t v = 0; v < nv; ++v) {
    if (first_out_[v] == kNone) fail("vertex " + std::to_string(v) + " is in no triangle");
    std::uint32_t count = 0;
    for (std::uint32_t h = first_out_[v]; h != kNone && count <= out_degree[v];) {
      ++count;
      h = ccw_out(h);
      if (h == first_out_[v]) break;
    }
    if (count != out_degree[v]) fail("vertex " + std::to_string(v) + " is non-manifold (several fans)");
  }
}

}  // namespace topomap::exact
