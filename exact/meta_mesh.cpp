#include "exact/meta_mesh.h"

#include <algorithm>
#include <cmath>
#include <numeric>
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

namespace {

// Halfedges around each meta-vertex, to find the one between two neighbours.
class HalfedgeIndex {
 public:
  explicit HalfedgeIndex(const Overlay& o) : o_(o), begin_(o.vertices.size() + 1, 0), list_(2 * o.edges.size()) {
    for (const MetaEdge& e : o.edges) {
      ++begin_[e.v0 + 1];
      ++begin_[e.v1 + 1];
    }
    for (std::size_t v = 0; v < o.vertices.size(); ++v) begin_[v + 1] += begin_[v];
    std::vector<std::uint32_t> fill(begin_.begin(), begin_.end() - 1);
    for (std::uint32_t k = 0; k < o.edges.size(); ++k) {
      list_[fill[o.edges[k].v0]++] = 2 * k;
      list_[fill[o.edges[k].v1]++] = 2 * k + 1;
    }
  }
  std::uint32_t find(std::uint32_t from, std::uint32_t to) const {
    for (std::uint32_t i = begin_[from]; i < begin_[from + 1]; ++i) {
      const MetaEdge& e = o_.edges[list_[i] / 2];
      if ((list_[i] % 2 ? e.v0 : e.v1) == to) return list_[i];
    }
    throw std::logic_error("meta_mesh: a face side is not a meta-edge");
  }

 private:
  const Overlay& o_;
  std::vector<std::uint32_t> begin_, list_;
};

// Orientation of the turn u -> v -> w at v (a polygon side pair, interior on the left), decided
// from input points only.
Sign turn(const Overlay& o, const HalfedgeIndex& hx, std::uint32_t u, std::uint32_t v, std::uint32_t w,
          const TriangulationTopology& a, const TriangulationTopology& b) {
  const std::uint32_t to_u = hx.find(v, u), to_w = hx.find(v, w);
  const MetaVertex& m = o.vertices[v];
  if (m.kind == MetaVertexKind::Crossing) {
    // The four pieces in counter-clockwise order: towards a1 (0), the B end left of a0 -> a1
    // (1), a0 (2), the other B end (3); opposite pieces are exactly pi apart. The interior spans
    // the sectors from v -> w round to v -> u: one is a left turn, two straight, three right.
    const auto [a0, a1] = a.edge_vertices(m.a);
    const auto [b0, b1] = b.edge_vertices(m.b);
    const bool b1_left = orient2d(a.point(a0), a.point(a1), b.point(b1)) == Sign::Positive;
    auto rank = [&](std::uint32_t h) {
      const Point2& p = heading(o, h, a, b);
      auto is = [&](const Point2& q) { return p.x == q.x && p.y == q.y; };
      if (o.edges[h / 2].a.kind == Support::Edge) return is(a.point(a1)) ? 0 : 2;
      return is(b.point(b1)) == b1_left ? 1 : 3;
    };
    const int sectors = (rank(to_u) - rank(to_w) + 4) % 4;
    return sectors == 1 ? Sign::Positive : sectors == 2 ? Sign::Zero : Sign::Negative;
  }
  // Left turn at v  <=>  orient(v, w, u) > 0, with w and u replaced by points in their directions.
  return orient2d(input_point(m, a, b), heading(o, to_w, a, b), heading(o, to_u, a, b));
}

// Ear clipping of a convex polygon whose straight vertices are marked, into `out`.
void clip_convex(std::vector<std::uint32_t> ring, std::vector<std::uint8_t> corner, std::uint32_t face,
                 MetaTriangulation& out) {
  std::size_t corners = 0;
  for (auto c : corner) corners += c;
  if (corners < 3) throw std::logic_error("meta_mesh: face " + std::to_string(face) + " has fewer than 3 corners");
  while (ring.size() > 3) {
    const std::size_t m = ring.size();
    std::size_t ear = m;
    for (std::size_t i = 0; i < m && ear == m; ++i)
      if (corner[i] && (!corner[(i + m - 1) % m] || !corner[(i + 1) % m])) ear = i;
    if (ear == m) ear = 0;  // all corners: any ear will do
    const std::size_t p = (ear + m - 1) % m, q = (ear + 1) % m;
    out.triangles.push_back({ring[p], ring[ear], ring[q]});
    out.face_of.push_back(face);
    corner[p] = corner[q] = 1;  // cutting next to a straight vertex makes it a corner
    ring.erase(ring.begin() + static_cast<std::ptrdiff_t>(ear));
    corner.erase(corner.begin() + static_cast<std::ptrdiff_t>(ear));
  }
  out.triangles.push_back({ring[0], ring[1], ring[2]});
  out.face_of.push_back(face);
}

void clip_polygon(const Overlay& o, const HalfedgeIndex& hx, const std::vector<std::uint32_t>& ring,
                  std::uint32_t face, const TriangulationTopology& a, const TriangulationTopology& b,
                  MetaTriangulation& out) {
  const std::size_t n = ring.size();
  std::vector<std::uint8_t> corner(n);
  for (std::size_t i = 0; i < n; ++i)
    corner[i] = turn(o, hx, ring[(i + n - 1) % n], ring[i], ring[(i + 1) % n], a, b) != Sign::Zero;
  clip_convex(ring, std::move(corner), face, out);
}

}  // namespace

MetaTriangulation triangulate_faces(const Overlay& o, const TriangulationTopology& a, const TriangulationTopology& b) {
  const HalfedgeIndex hx(o);
  MetaTriangulation out;
  out.triangles.reserve(o.face_vertices.size());
  out.face_of.reserve(o.face_vertices.size());
  std::vector<std::uint32_t> ring;
  for (std::uint32_t f = 0; f < o.faces.size(); ++f) {
    const auto cyc = o.cycle(f);
    ring.assign(cyc.begin(), cyc.end());
    clip_polygon(o, hx, ring, f, a, b, out);
  }
  return out;
}

namespace {

double dihedral(const TriangulationTopology& t, std::span<const double> xyz, std::uint32_t e) {
  const std::uint32_t h = t.edge_halfedge(e), g = t.opposite(h);
  if (g == kNone) return 4;  // boundary: never removed
  auto normal = [&](std::uint32_t face) {
    const auto& tri = t.triangulation().triangles[face];
    const double* p[3] = {&xyz[3 * tri[0]], &xyz[3 * tri[1]], &xyz[3 * tri[2]]};
    const double u[3] = {p[1][0] - p[0][0], p[1][1] - p[0][1], p[1][2] - p[0][2]};
    const double v[3] = {p[2][0] - p[0][0], p[2][1] - p[0][1], p[2][2] - p[0][2]};
    std::array<double, 3> n{u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    for (double& c : n) c = len > 0 ? c / len : 0;
    return n;
  };
  const auto n1 = normal(t.face(h)), n2 = normal(t.face(g));
  // atan2 of |n1 x n2| and n1 . n2: accurate for tiny angles, where acos of the dot is not.
  const double cx = n1[1] * n2[2] - n1[2] * n2[1], cy = n1[2] * n2[0] - n1[0] * n2[2], cz = n1[0] * n2[1] - n1[1] * n2[0];
  return std::atan2(std::sqrt(cx * cx + cy * cy + cz * cz), n1[0] * n2[0] + n1[1] * n2[1] + n1[2] * n2[2]);
}

}  // namespace

MetaTriangulation simplify(const Overlay& o, const TriangulationTopology& a, const TriangulationTopology& b,
                           std::span<const double> a_xyz, std::span<const double> b_xyz, double max_dihedral) {
  if (a_xyz.size() != 3 * std::size_t(a.vertices()) || b_xyz.size() != 3 * std::size_t(b.vertices()))
    throw std::invalid_argument("simplify: expected 3 coordinates per input vertex");
  const HalfedgeIndex hx(o);
  std::vector<double> flat_a(a.edges()), flat_b(b.edges());
  for (std::uint32_t e = 0; e < a.edges(); ++e) flat_a[e] = dihedral(a, a_xyz, e);
  for (std::uint32_t e = 0; e < b.edges(); ++e) flat_b[e] = dihedral(b, b_xyz, e);

  // Current polygons (rings of meta-vertices) and which polygon each halfedge bounds.
  std::vector<std::vector<std::uint32_t>> ring(o.faces.size());
  std::vector<std::uint32_t> poly_of(2 * o.edges.size(), kNone), origin(o.faces.size());
  for (std::uint32_t f = 0; f < o.faces.size(); ++f) {
    const auto cyc = o.cycle(f);
    ring[f].assign(cyc.begin(), cyc.end());
    origin[f] = f;
    for (std::size_t i = 0; i < cyc.size(); ++i) poly_of[hx.find(cyc[i], cyc[(i + 1) % cyc.size()])] = f;
  }
  std::vector<std::uint32_t> alias(o.faces.size());
  std::iota(alias.begin(), alias.end(), 0u);
  auto find = [&](std::uint32_t p) {
    while (alias[p] != p) p = alias[p] = alias[alias[p]];
    return p;
  };
  std::vector<std::uint32_t> merged;
  for (std::uint32_t k = 0; k < o.edges.size(); ++k) {
    const MetaEdge& e = o.edges[k];
    const bool removable = (e.a.kind == Support::Edge && e.b.kind == Support::Face && flat_a[e.a.id] <= max_dihedral) ||
                           (e.b.kind == Support::Edge && e.a.kind == Support::Face && flat_b[e.b.id] <= max_dihedral);
    if (!removable || poly_of[2 * k] == kNone || poly_of[2 * k + 1] == kNone) continue;
    const std::uint32_t p = find(poly_of[2 * k]), q = find(poly_of[2 * k + 1]);
    if (p == q) continue;
    // p holds v0 -> v1 and q holds v1 -> v0. The merged cycle runs around p from v1 to the
    // vertex before v0, then around q from v0 to the vertex before v1.
    const auto& rp = ring[p];
    const auto& rq = ring[q];
    const std::size_t ip = std::find(rp.begin(), rp.end(), e.v1) - rp.begin();
    const std::size_t iq = std::find(rq.begin(), rq.end(), e.v0) - rq.begin();
    if (ip == rp.size() || iq == rq.size()) throw std::logic_error("simplify: polygon lost an edge");
    merged.clear();
    for (std::size_t i = 0; i + 1 < rp.size(); ++i) merged.push_back(rp[(ip + i) % rp.size()]);
    for (std::size_t i = 0; i + 1 < rq.size(); ++i) merged.push_back(rq[(iq + i) % rq.size()]);
    // Polygons sharing more than this one edge (a straight run) would fold: not merged.
    std::vector<std::uint32_t> sorted = merged;
    std::sort(sorted.begin(), sorted.end());
    if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) continue;
    // Keep it convex: the turns at v1 (position 0) and v0 (where q's run starts) are the only
    // new ones and must not turn right.
    const std::size_t n = merged.size(), j1 = 0, j0 = rp.size() - 1;
    bool convex = true;
    for (std::size_t j : {j0, j1})
      if (turn(o, hx, merged[(j + n - 1) % n], merged[j], merged[(j + 1) % n], a, b) == Sign::Negative) convex = false;
    if (!convex) continue;
    ring[p] = merged;
    ring[q].clear();
    alias[q] = p;
    origin[p] = std::min(origin[p], origin[q]);
  }
  // Vertices straight between the two polygons on either side of them are dropped from both.
  std::vector<std::uint32_t> uses(o.vertices.size(), 0);
  for (const auto& r : ring)
    for (std::uint32_t v : r) ++uses[v];
  MetaTriangulation out;
  for (std::uint32_t p = 0; p < ring.size(); ++p) {
    if (ring[p].empty()) continue;
    std::vector<std::uint32_t> r = ring[p];
    const std::size_t n = r.size();
    std::vector<std::uint32_t> kept;
    std::vector<std::uint8_t> corner;
    for (std::size_t i = 0; i < n; ++i) {
      const Sign s = turn(o, hx, r[(i + n - 1) % n], r[i], r[(i + 1) % n], a, b);
      // A crossing left straight between just two polygons is straight in both (its four
      // sectors split pi + pi): dropping it from both keeps the mesh conforming. Input vertices
      // are always kept.
      if (s == Sign::Zero && uses[r[i]] == 2 && o.vertices[r[i]].kind == MetaVertexKind::Crossing) continue;
      kept.push_back(r[i]);
      corner.push_back(s != Sign::Zero);
    }
    clip_convex(kept, corner, origin[p], out);
  }
  return out;
}

}  // namespace topomap::exact
