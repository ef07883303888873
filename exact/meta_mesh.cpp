#include "exact/meta_mesh.h"

#include <algorithm>
#include <stdexcept>

namespace topomap::exact {
namespace {

using LD = long double;

LD det(const Point2& p, const Point2& q, const Point2& r) {
  return (LD(q.x) - p.x) * (LD(r.y) - p.y) - (LD(q.y) - p.y) * (LD(r.x) - p.x);
}

int corner_of(const PlanarTriangulation& t, std::uint32_t face, std::uint32_t v) {
  for (int i = 0; i < 3; ++i)
    if (t.triangles[face][i] == v) return i;
  throw std::logic_error("meta_mesh: vertex not in its triangle");
}

// A point of the edge carried by halfedge h at parameter s from source(h) towards target(h).
void on_halfedge(const TriangulationTopology& t, std::uint32_t h, LD s, std::uint32_t& face, std::array<double, 3>& w) {
  face = t.face(h);
  w = {0, 0, 0};
  w[h % 3] = static_cast<double>(1 - s);
  w[(h % 3 + 1) % 3] = static_cast<double>(s);
}

// Parameter along p0 -> p1 where the line through q0, q1 crosses it.
LD crossing_parameter(const Point2& p0, const Point2& p1, const Point2& q0, const Point2& q1) {
  const LD d0 = det(q0, q1, p0), d1 = det(q0, q1, p1);
  return d0 / (d0 - d1);
}

// Parameter of a point p on segment p0 -> p1 (collinear), along its longer axis.
LD along(const Point2& p0, const Point2& p1, const Point2& p) {
  const LD dx = LD(p1.x) - p0.x, dy = LD(p1.y) - p0.y;
  return std::abs(dx) >= std::abs(dy) ? (LD(p.x) - p0.x) / dx : (LD(p.y) - p0.y) / dy;
}

// Location in triangulation t of a meta-vertex, described by what it is in t.
void locate_side(const TriangulationTopology& t, const TriangulationTopology& other, const MetaVertex& m, bool side_a,
                 std::uint32_t& face, std::array<double, 3>& w) {
  const PlanarTriangulation& tri = t.triangulation();
  const std::uint32_t own = side_a ? m.a : m.b, foreign = side_a ? m.b : m.a;
  const bool is_own_vertex =
      m.kind == MetaVertexKind::Both ||
      m.kind == (side_a ? MetaVertexKind::AVertexInBFace : MetaVertexKind::BVertexInAFace) ||
      m.kind == (side_a ? MetaVertexKind::AVertexOnBEdge : MetaVertexKind::BVertexOnAEdge);
  if (is_own_vertex) {
    face = t.face(t.first_out(own));
    w = {0, 0, 0};
    w[corner_of(tri, face, own)] = 1;
    return;
  }
  if (m.kind == (side_a ? MetaVertexKind::BVertexInAFace : MetaVertexKind::AVertexInBFace)) {
    face = own;
    const auto& v = tri.triangles[face];
    const Point2& p = other.point(foreign);
    const LD area = det(t.point(v[0]), t.point(v[1]), t.point(v[2]));
    const LD w0 = det(p, t.point(v[1]), t.point(v[2])) / area, w1 = det(t.point(v[0]), p, t.point(v[2])) / area;
    w = {static_cast<double>(w0), static_cast<double>(w1), static_cast<double>(1 - w0 - w1)};
    return;
  }
  const std::uint32_t h = t.edge_halfedge(own);
  const Point2 &s = t.point(t.source(h)), &e = t.point(t.target(h));
  if (m.kind == MetaVertexKind::Crossing) {
    const auto [q0, q1] = other.edge_vertices(foreign);
    on_halfedge(t, h, crossing_parameter(s, e, other.point(q0), other.point(q1)), face, w);
  } else {  // a vertex of the other input on this edge
    on_halfedge(t, h, along(s, e, other.point(foreign)), face, w);
  }
}

}  // namespace

std::vector<MetaVertexLocation> locate_meta_vertices(const Overlay& o, const TriangulationTopology& a,
                                                     const TriangulationTopology& b) {
  std::vector<MetaVertexLocation> out(o.vertices.size());
  for (std::size_t i = 0; i < o.vertices.size(); ++i) {
    const MetaVertex& m = o.vertices[i];
    MetaVertexLocation& l = out[i];
    locate_side(a, b, m, true, l.a_face, l.a_bary);
    locate_side(b, a, m, false, l.b_face, l.b_bary);
    if (m.kind == MetaVertexKind::Crossing) {
      const auto [i0, i1] = a.edge_vertices(m.a);
      const auto [j0, j1] = b.edge_vertices(m.b);
      const Point2 &p0 = a.point(i0), &p1 = a.point(i1);
      const LD s = crossing_parameter(p0, p1, b.point(j0), b.point(j1));
      l.position = {static_cast<double>(p0.x + s * (LD(p1.x) - p0.x)), static_cast<double>(p0.y + s * (LD(p1.y) - p0.y))};
    } else {
      l.position = input_point(m, a, b);
    }
  }
  return out;
}

std::vector<double> interpolate(const std::vector<MetaVertexLocation>& at, bool of_a, const PlanarTriangulation& t,
                                std::span<const double> values, int dim) {
  if (dim <= 0 || values.size() != t.points.size() * static_cast<std::size_t>(dim))
    throw std::invalid_argument("interpolate: expected " + std::to_string(dim) + " values per input vertex");
  std::vector<double> out(at.size() * dim);
  for (std::size_t i = 0; i < at.size(); ++i) {
    const auto& tri = t.triangles[of_a ? at[i].a_face : at[i].b_face];
    const auto& w = of_a ? at[i].a_bary : at[i].b_bary;
    for (int k = 0; k < dim; ++k) {
      LD v = 0;
      for (int c = 0; c < 3; ++c)
        if (w[c] != 0) v += LD(w[c]) * values[tri[c] * static_cast<std::size_t>(dim) + k];
      out[i * dim + k] = static_cast<double>(v);
    }
  }
  return out;
}

MetaTriangulation triangulate_faces(const Overlay& o, const TriangulationTopology& a, const TriangulationTopology& b) {
  // Halfedges around each meta-vertex, to find the one from v to a neighbour.
  const auto nv = static_cast<std::uint32_t>(o.vertices.size());
  std::vector<std::uint32_t> begin(nv + 1, 0), list(2 * o.edges.size());
  for (const MetaEdge& e : o.edges) {
    ++begin[e.v0 + 1];
    ++begin[e.v1 + 1];
  }
  for (std::uint32_t v = 0; v < nv; ++v) begin[v + 1] += begin[v];
  {
    std::vector<std::uint32_t> fill(begin.begin(), begin.end() - 1);
    for (std::uint32_t k = 0; k < o.edges.size(); ++k) {
      list[fill[o.edges[k].v0]++] = 2 * k;
      list[fill[o.edges[k].v1]++] = 2 * k + 1;
    }
  }
  auto halfedge = [&](std::uint32_t from, std::uint32_t to) {
    for (std::uint32_t i = begin[from]; i < begin[from + 1]; ++i) {
      const MetaEdge& e = o.edges[list[i] / 2];
      if ((list[i] % 2 ? e.v0 : e.v1) == to) return list[i];
    }
    throw std::logic_error("triangulate_faces: a face side is not a meta-edge");
  };

  MetaTriangulation out;
  out.triangles.reserve(o.face_vertices.size());
  std::vector<std::uint32_t> ring;
  std::vector<std::uint8_t> corner;
  for (std::uint32_t f = 0; f < o.faces.size(); ++f) {
    const auto cyc = o.cycle(f);
    const std::size_t n = cyc.size();
    ring.assign(cyc.begin(), cyc.end());
    corner.assign(n, 1);
    std::size_t corners = n;
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint32_t u = cyc[(i + n - 1) % n], v = cyc[i], w = cyc[(i + 1) % n];
      if (o.vertices[v].kind == MetaVertexKind::Crossing) continue;  // always a strict corner
      const Point2& c = input_point(o.vertices[v], a, b);
      if (orient2d(c, heading(o, halfedge(v, u), a, b), heading(o, halfedge(v, w), a, b)) == Sign::Zero) {
        corner[i] = 0;
        --corners;
      }
    }
    if (corners < 3) throw std::logic_error("triangulate_faces: face " + std::to_string(f) + " has fewer than 3 corners");
    while (ring.size() > 3) {
      const std::size_t m = ring.size();
      std::size_t ear = m;
      for (std::size_t i = 0; i < m && ear == m; ++i)
        if (corner[i] && (!corner[(i + m - 1) % m] || !corner[(i + 1) % m])) ear = i;
      if (ear == m) ear = 0;  // all corners: any ear will do
      const std::size_t p = (ear + m - 1) % m, q = (ear + 1) % m;
      out.triangles.push_back({ring[p], ring[ear], ring[q]});
      out.face_of.push_back(f);
      corner[p] = corner[q] = 1;  // cutting next to a straight vertex makes it a corner
      ring.erase(ring.begin() + static_cast<std::ptrdiff_t>(ear));
      corner.erase(corner.begin() + static_cast<std::ptrdiff_t>(ear));
    }
    out.triangles.push_back({ring[0], ring[1], ring[2]});
    out.face_of.push_back(f);
  }
  return out;
}

}  // namespace topomap::exact
