#include "exact/planar_triangulation.h"

#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <unordered_map>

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
  // Directed edge -> halfedge; opposites; edge numbering by sorted vertex pairs.
  std::unordered_map<std::uint64_t, std::uint32_t> directed;
  directed.reserve(nh);
  auto key = [](std::uint64_t a, std::uint64_t b) { return a << 32 | b; };
  for (std::uint32_t h = 0; h < nh; ++h)
    if (!directed.emplace(key(source(h), target(h)), h).second)
      fail("edge (" + std::to_string(source(h)) + ", " + std::to_string(target(h)) + ") is used twice in one direction");
  opposite_.assign(nh, kNone);
  std::vector<std::uint32_t> canonical;  // one halfedge per undirected edge
  canonical.reserve(nh / 2 + nv);
  for (std::uint32_t h = 0; h < nh; ++h) {
    auto it = directed.find(key(target(h), source(h)));
    if (it != directed.end()) opposite_[h] = it->second;
    if (it == directed.end() || source(h) < target(h)) canonical.push_back(h);
  }
  std::vector<std::array<std::uint32_t, 2>> pairs(canonical.size());
  for (std::size_t i = 0; i < canonical.size(); ++i) {
    const std::uint32_t a = source(canonical[i]), b = target(canonical[i]);
    pairs[i] = {std::min(a, b), std::max(a, b)};
  }
  std::vector<std::uint32_t> order(canonical.size());
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](std::uint32_t x, std::uint32_t y) { return pairs[x] < pairs[y]; });
  edge_vertices_.resize(order.size());
  edge_halfedge_.resize(order.size());
  edge_of_.assign(nh, kNone);
  for (std::uint32_t e = 0; e < order.size(); ++e) {
    const std::uint32_t h = canonical[order[e]];
    edge_vertices_[e] = pairs[order[e]];
    edge_halfedge_[e] = source(h) == pairs[order[e]][0] || opposite_[h] == kNone ? h : opposite_[h];
    edge_of_[h] = e;
    if (opposite_[h] != kNone) edge_of_[opposite_[h]] = e;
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
