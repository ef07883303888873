#pragma once
// A triangulation of a convex polygon in the plane, with the adjacency the overlay walks on.
//
// Points are doubles, taken as the exact binary rationals they are. Triangles are
// counter-clockwise. Halfedge 3t+i runs from triangles[t][i] to triangles[t][(i+1)%3]; its
// opposite is the halfedge of the neighbouring triangle, or kNone on the polygon's boundary.
// Edges are numbered by the sorted (smaller, larger) vertex pairs, so that two implementations
// built on the same input name the same edge by the same number. This header is exact.
#include "exact/predicates.h"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace topomap::exact {

inline constexpr std::uint32_t kNone = 0xffffffffu;

struct PlanarTriangulation {
  std::vector<Point2> points;
  std::vector<std::array<std::uint32_t, 3>> triangles;  // counter-clockwise
};

// Adjacency of a PlanarTriangulation, checked on construction.
class TriangulationTopology {
 public:
  // Throws std::invalid_argument naming the first problem: an index out of range, a triangle
  // that is not strictly counter-clockwise (exact orient2d), an edge used twice in one
  // direction or by more than two triangles, an isolated vertex, or a non-manifold vertex.
  explicit TriangulationTopology(const PlanarTriangulation& t);

  const PlanarTriangulation& triangulation() const { return *t_; }
  std::uint32_t vertices() const { return static_cast<std::uint32_t>(t_->points.size()); }
  std::uint32_t triangles() const { return static_cast<std::uint32_t>(t_->triangles.size()); }
  std::uint32_t halfedges() const { return 3 * triangles(); }
  std::uint32_t edges() const { return static_cast<std::uint32_t>(edge_vertices_.size()); }

  std::uint32_t source(std::uint32_t h) const { return t_->triangles[h / 3][h % 3]; }
  std::uint32_t target(std::uint32_t h) const { return t_->triangles[h / 3][(h % 3 + 1) % 3]; }
  std::uint32_t next(std::uint32_t h) const { return h - h % 3 + (h % 3 + 1) % 3; }
  std::uint32_t prev(std::uint32_t h) const { return h - h % 3 + (h % 3 + 2) % 3; }
  std::uint32_t opposite(std::uint32_t h) const { return opposite_[h]; }
  std::uint32_t face(std::uint32_t h) const { return h / 3; }
  std::uint32_t edge(std::uint32_t h) const { return edge_of_[h]; }
  const std::array<std::uint32_t, 2>& edge_vertices(std::uint32_t e) const { return edge_vertices_[e]; }
  // A halfedge of edge e running from edge_vertices(e)[0] to [1], or the reverse if that side is
  // the outside (then returned with its direction reversed: check source()).
  std::uint32_t edge_halfedge(std::uint32_t e) const { return edge_halfedge_[e]; }
  // The outgoing halfedge of v that is most clockwise (on the boundary: the one with no
  // opposite), so that rotating counter-clockwise from it visits the whole fan.
  std::uint32_t first_out(std::uint32_t v) const { return first_out_[v]; }
  // The next outgoing halfedge counter-clockwise around source(h), or kNone past the boundary.
  std::uint32_t ccw_out(std::uint32_t h) const { return opposite_[prev(h)]; }
  bool on_boundary(std::uint32_t v) const { return opposite_[first_out_[v]] == kNone; }
  const Point2& point(std::uint32_t v) const { return t_->points[v]; }

 private:
  const PlanarTriangulation* t_;
  std::vector<std::uint32_t> opposite_, edge_of_, edge_halfedge_, first_out_;
  std::vector<std::array<std::uint32_t, 2>> edge_vertices_;
};

}  // namespace topomap::exact
