#include "map/base_search.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <stdexcept>

namespace topomap::map {
namespace {

using mesh::Face;
using mesh::Halfedge;
using mesh::Mesh;
using mesh::Vertex;

double edge_length(const Mesh& m, Halfedge h) { return std::sqrt(CGAL::squared_distance(m.point(m.source(h)), m.point(m.target(h)))); }

std::vector<double> geodesic_distances(const Mesh& m, Vertex from) {
  std::vector<double> d(m.number_of_vertices(), std::numeric_limits<double>::infinity());
  using Item = std::pair<double, std::uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  d[from.idx()] = 0;
  queue.push({0, from.idx()});
  while (!queue.empty()) {
    const auto [dv, v] = queue.top();
    queue.pop();
    if (dv > d[v]) continue;
    for (Halfedge h : m.halfedges_around_target(m.halfedge(Vertex(v)))) {
      const std::uint32_t w = m.source(h).idx();
      const double dw = dv + edge_length(m, h);
      if (dw < d[w]) {
        d[w] = dw;
        queue.push({dw, w});
      }
    }
  }
  return d;
}

std::vector<double> signature(const Mesh& m, Vertex v, const std::vector<double>& area, double total, std::size_t bins) {
  const std::vector<double> d = geodesic_distances(m, v);
  const double unit = 1 / std::sqrt(total);
  std::vector<double> cdf(bins, 0);
  for (std::size_t x = 0; x < d.size(); ++x) {
    const double at = d[x] * unit * static_cast<double>(bins) / 2;  // bin b holds distances up to 2 (b + 1) / bins
    const std::size_t b = std::isfinite(at) ? static_cast<std::size_t>(std::min<double>(static_cast<double>(bins), std::floor(at))) : bins;
    if (b < bins) cdf[b] += area[x] / total;
  }
  for (std::size_t b = 1; b < bins; ++b) cdf[b] += cdf[b - 1];
  return cdf;
}

double l1(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0;
  for (std::size_t i = 0; i < a.size(); ++i) s += std::abs(a[i] - b[i]);
  return s;
}

}  // namespace

std::vector<double> vertex_areas(const Mesh& m, double& total) {
  std::vector<double> a(m.number_of_vertices(), 0);
  total = 0;
  for (Face f : m.faces()) {
    const Halfedge h = m.halfedge(f);
    const Vertex u = m.source(h), v = m.target(h), w = m.target(m.next(h));
    const double area = 0.5 * std::sqrt(CGAL::cross_product(m.point(v) - m.point(u), m.point(w) - m.point(u)).squared_length());
    for (Vertex x : {u, v, w}) a[x.idx()] += area / 3;
    total += area;
  }
  return a;
}

std::vector<double> distance_signature(const Mesh& m, Vertex v, std::size_t bins) {
  double total = 0;
  const std::vector<double> area = vertex_areas(m, total);
  return signature(m, v, area, total, bins);
}

std::vector<Vertex> matching_bases(const Mesh& source, Vertex source_base, const Mesh& target, std::size_t count, std::size_t samples) {
  const std::vector<double> want = distance_signature(source, source_base);
  double total = 0;
  const std::vector<double> area = vertex_areas(target, total);
  // Farthest-point samples of the target (by geodesic distance), from vertex 0.
  std::vector<Vertex> spread;
  std::vector<double> nearest(target.number_of_vertices(), std::numeric_limits<double>::infinity());
  Vertex next(0);
  while (spread.size() < std::min(samples, static_cast<std::size_t>(target.number_of_vertices()))) {
    spread.push_back(next);
    const std::vector<double> d = geodesic_distances(target, next);
    for (std::size_t x = 0; x < d.size(); ++x) nearest[x] = std::min(nearest[x], d[x]);
    next = Vertex(static_cast<Mesh::size_type>(std::max_element(nearest.begin(), nearest.end()) - nearest.begin()));
    if (!(nearest[next.idx()] > 0)) break;
  }
  std::vector<std::pair<double, Vertex>> ranked;
  for (Vertex v : spread) ranked.emplace_back(l1(signature(target, v, area, total, want.size()), want), v);
  std::stable_sort(ranked.begin(), ranked.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<Vertex> out;
  for (std::size_t i = 0; i < ranked.size() && out.size() < count; ++i) out.push_back(ranked[i].second);
  return out;
}

std::vector<std::vector<long>> classes_on_input(const Mesh& input, const topology::HomologyCoordinates& hc, const topology::BasisSet& set,
                                                std::size_t i) {
  auto heaviest = [&](Vertex v) {
    const topology::InputLocation& l = set.input_location.at(v.idx());
    if (l.empty()) throw std::logic_error("classes_on_input: a vertex has no input location");
    std::pair<double, std::uint32_t> best{-1, 0};
    for (const auto& [x, w] : l)
      if (w > best.first || (w == best.first && x.idx() < best.second)) best = {w, x.idx()};
    return Vertex(best.second);
  };
  std::vector<std::vector<long>> out;
  for (const topology::Loop& loop : set.bases.at(i).loops) {
    topology::Loop walk;
    for (Halfedge h : loop) {
      const Vertex a = heaviest(set.mesh.source(h)), b = heaviest(set.mesh.target(h));
      if (a == b) continue;
      const Halfedge g = input.halfedge(a, b);
      if (g == Mesh::null_halfedge()) throw std::logic_error("classes_on_input: a loop edge leaves its input face");
      walk.push_back(g);
    }
    out.push_back(hc.of(walk));
  }
  return out;
}

}  // namespace topomap::map
