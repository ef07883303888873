#include "topology/tree_cotree.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <queue>
#include <stdexcept>

namespace topomap::topology {
namespace {

double edge_length(const Mesh& m, Halfedge h) {
  return std::sqrt(CGAL::squared_distance(m.point(m.source(h)), m.point(m.target(h))));
}

std::size_t find(std::vector<std::size_t>& parent, std::size_t x) {
  while (parent[x] != x) x = parent[x] = parent[parent[x]];
  return x;
}

}  // namespace

TreeCotree tree_cotree(const Mesh& mesh, Vertex base) {
  for (Halfedge h : mesh.halfedges())
    if (mesh.is_border(h)) throw std::invalid_argument("tree_cotree: the mesh has a boundary");
  if (base.idx() >= mesh.number_of_vertices() || mesh.number_of_removed_vertices() != 0)
    throw std::invalid_argument("tree_cotree: invalid base vertex or mesh with removed elements");
  TreeCotree tc;
  tc.base = base;
  const std::size_t nv = mesh.number_of_vertices(), ne = mesh.number_of_edges(), nf = mesh.number_of_faces();
  tc.parent.assign(nv, Halfedge());
  tc.distance.assign(nv, std::numeric_limits<double>::infinity());
  tc.in_tree.assign(ne, 0);
  tc.in_cotree.assign(ne, 0);

  // Dijkstra from the base; ties broken by vertex index so the tree is deterministic.
  using Item = std::pair<double, std::size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  tc.distance[base.idx()] = 0;
  queue.push({0, base.idx()});
  std::vector<char> done(nv, 0);
  while (!queue.empty()) {
    const auto [d, vi] = queue.top();
    queue.pop();
    if (done[vi]) continue;
    done[vi] = 1;
    const Vertex v(static_cast<Mesh::size_type>(vi));
    for (Halfedge in : mesh.halfedges_around_target(mesh.halfedge(v))) {
      const Halfedge out = mesh.opposite(in);  // v -> w
      const Vertex w = mesh.target(out);
      const double nd = d + edge_length(mesh, out);
      if (nd < tc.distance[w.idx()]) {
        tc.distance[w.idx()] = nd;
        tc.parent[w.idx()] = out;
        queue.push({nd, w.idx()});
      }
    }
  }
  for (std::size_t v = 0; v < nv; ++v) {
    if (!done[v]) throw std::invalid_argument("tree_cotree: the mesh is not connected");
    if (v != base.idx()) tc.in_tree[mesh.edge(tc.parent[v]).idx()] = 1;
  }

  // Maximum spanning tree of the dual on non-tree edges, weighted by the loop length.
  std::vector<std::pair<double, std::size_t>> order;
  order.reserve(ne);
  for (Edge e : mesh.edges()) {
    if (tc.in_tree[e.idx()]) continue;
    const Halfedge h = mesh.halfedge(e);
    order.push_back({tc.distance[mesh.source(h).idx()] + edge_length(mesh, h) + tc.distance[mesh.target(h).idx()], e.idx()});
  }
  std::sort(order.begin(), order.end(), [](const auto& x, const auto& y) {
    return x.first != y.first ? x.first > y.first : x.second < y.second;
  });
  std::vector<std::size_t> uf(nf);
  std::iota(uf.begin(), uf.end(), 0);
  std::vector<std::pair<double, std::size_t>> leftover;
  for (const auto& [len, ei] : order) {
    const Edge e(static_cast<Mesh::size_type>(ei));
    const Halfedge h = mesh.halfedge(e);
    const std::size_t f = find(uf, mesh.face(h).idx()), g = find(uf, mesh.face(mesh.opposite(h)).idx());
    if (f != g) {
      uf[f] = g;
      tc.in_cotree[ei] = 1;
    } else {
      leftover.push_back({len, ei});
    }
  }
  std::sort(leftover.begin(), leftover.end());
  for (const auto& [len, ei] : leftover) tc.generators.push_back(Edge(static_cast<Mesh::size_type>(ei)));
  // Euler: |T| = V - 1, |C| = F - 1, so the rest is E - V - F + 2 = 2g.
  const long expected = static_cast<long>(ne) - static_cast<long>(nv) - static_cast<long>(nf) + 2;
  if (static_cast<long>(tc.generators.size()) != expected)
    throw std::logic_error("tree_cotree: " + std::to_string(tc.generators.size()) + " generators, expected " +
                           std::to_string(expected));
  return tc;
}

Loop generator_loop(const Mesh& mesh, const TreeCotree& tc, Edge e) {
  const Halfedge h = mesh.halfedge(e);
  Loop down;  // base -> source(h), collected backwards
  for (Vertex v = mesh.source(h); v != tc.base; v = mesh.source(tc.parent[v.idx()])) down.push_back(tc.parent[v.idx()]);
  std::reverse(down.begin(), down.end());
  Loop loop = std::move(down);
  loop.push_back(h);
  for (Vertex v = mesh.target(h); v != tc.base; v = mesh.source(tc.parent[v.idx()]))
    loop.push_back(mesh.opposite(tc.parent[v.idx()]));
  return loop;
}

double length(const Mesh& mesh, const Loop& loop) {
  double s = 0;
  for (Halfedge h : loop) s += edge_length(mesh, h);
  return s;
}

bool is_closed_walk(const Mesh& mesh, const Loop& loop) {
  if (loop.empty()) return false;
  for (std::size_t i = 0; i < loop.size(); ++i)
    if (mesh.target(loop[i]) != mesh.source(loop[(i + 1) % loop.size()])) return false;
  return true;
}

}  // namespace topomap::topology
