#include "topology/homology.h"

#include <stdexcept>

namespace topomap::topology {
namespace {
// The next outgoing halfedge counter-clockwise around source(h) (faces are counter-clockwise).
Halfedge ccw_next_out(const Mesh& m, Halfedge h) { return m.opposite(m.prev(h)); }
}  // namespace

HomologyCoordinates::HomologyCoordinates(const Mesh& mesh, const TreeCotree& tc)
    : rank_(tc.generators.size()), weight_(mesh.number_of_halfedges() * tc.generators.size(), 0) {
  auto w = [&](Halfedge h) { return weight_.data() + h.idx() * rank_; };
  for (std::size_t i = 0; i < rank_; ++i) {
    const Halfedge h = mesh.halfedge(tc.generators[i]);
    w(h)[i] = 1;
    w(mesh.opposite(h))[i] = -1;
  }
  // Breadth-first order of faces through cotree edges, then solve leaf-first.
  const std::size_t nf = mesh.number_of_faces();
  std::vector<Halfedge> parent(nf);  // the halfedge of the face on its parent cotree edge
  std::vector<char> seen(nf, 0);
  std::vector<Face> order{*mesh.faces().begin()};
  seen[order[0].idx()] = 1;
  for (std::size_t k = 0; k < order.size(); ++k) {
    for (Halfedge h : mesh.halfedges_around_face(mesh.halfedge(order[k]))) {
      if (!tc.in_cotree[mesh.edge(h).idx()]) continue;
      const Face g = mesh.face(mesh.opposite(h));
      if (seen[g.idx()]) continue;
      seen[g.idx()] = 1;
      parent[g.idx()] = mesh.opposite(h);
      order.push_back(g);
    }
  }
  if (order.size() != nf) throw std::logic_error("homology: the cotree does not span the faces");
  for (std::size_t k = order.size(); k-- > 1;) {
    const Face f = order[k];
    const Halfedge p = parent[f.idx()];
    std::vector<long> sum(rank_, 0);
    for (Halfedge h : mesh.halfedges_around_face(mesh.halfedge(f)))
      if (h != p)
        for (std::size_t i = 0; i < rank_; ++i) sum[i] += w(h)[i];
    for (std::size_t i = 0; i < rank_; ++i) {
      w(p)[i] = static_cast<int>(-sum[i]);
      w(mesh.opposite(p))[i] = static_cast<int>(sum[i]);
    }
  }
  // The root face closes by itself (every edge is counted twice with opposite signs).
  std::vector<long> root(rank_, 0);
  for (Halfedge h : mesh.halfedges_around_face(mesh.halfedge(order[0])))
    for (std::size_t i = 0; i < rank_; ++i) root[i] += w(h)[i];
  for (long r : root)
    if (r != 0) throw std::logic_error("homology: the generator cocycles do not close");
}

std::vector<long> HomologyCoordinates::of(const Loop& loop) const {
  std::vector<long> c(rank_, 0);
  for (Halfedge h : loop)
    for (std::size_t i = 0; i < rank_; ++i) c[i] += weight_[h.idx() * rank_ + i];
  return c;
}

int algebraic_intersection(const Mesh& mesh, const Loop& a, const Loop& b) {
  if (!is_closed_walk(mesh, a) || !is_closed_walk(mesh, b))
    throw std::invalid_argument("algebraic_intersection: loops must be closed walks");
  // omega: signed crossings of b's right push-off, only on edges at b's vertices.
  std::vector<std::pair<Halfedge, int>> omega;
  for (std::size_t i = 0; i < b.size(); ++i) {
    const Halfedge in = b[i], out = b[(i + 1) % b.size()];
    // Sweep counter-clockwise from the way back (x -> y) to the way on (x -> z): the right side.
    for (Halfedge t = ccw_next_out(mesh, mesh.opposite(in)); t != out; t = ccw_next_out(mesh, t)) {
      omega.push_back({t, 1});
      omega.push_back({mesh.opposite(t), -1});
    }
  }
  long total = 0;
  if (a.size() * omega.size() < 4096) {
    for (Halfedge h : a)
      for (const auto& [g, s] : omega)
        if (g == h) total += s;
  } else {
    std::vector<int> dense(mesh.number_of_halfedges(), 0);
    for (const auto& [g, s] : omega) dense[g.idx()] += s;
    for (Halfedge h : a) total += dense[h.idx()];
  }
  return static_cast<int>(total);
}

std::vector<std::vector<int>> intersection_matrix(const Mesh& mesh, const std::vector<Loop>& loops) {
  std::vector<std::vector<int>> m(loops.size(), std::vector<int>(loops.size(), 0));
  for (std::size_t i = 0; i < loops.size(); ++i)
    for (std::size_t j = 0; j < loops.size(); ++j)
      if (i != j) m[i][j] = algebraic_intersection(mesh, loops[i], loops[j]);
  return m;
}

}  // namespace topomap::topology
