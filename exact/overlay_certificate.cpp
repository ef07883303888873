// Checks of an Overlay that use only its output and the inputs, never the walk that built it:
// exact positions, comparison of two overlays up to numbering, and the certificate.
#include "exact/overlay.h"

#include <algorithm>
#include <map>
#include <set>
#include <sstream>
#include <tuple>
#include <unordered_map>

namespace topomap::exact {
namespace {

RationalPoint2 rational(const Point2& p) { return {to_rational(p.x), to_rational(p.y)}; }

std::string describe(const MetaVertex& v) {
  std::ostringstream s;
  s << name(v.kind) << "(" << v.a << ", " << v.b << ")";
  return s.str();
}

// Everything about an overlay that does not depend on how its elements are numbered.
struct Canonical {
  std::set<MetaVertex> vertices;
  std::map<std::pair<MetaVertex, MetaVertex>, std::tuple<Support, Support, int, int>> edges;
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::vector<MetaVertex>> faces;  // cycle from its least vertex
};

Canonical canonical(const Overlay& o) {
  Canonical c;
  for (const MetaVertex& v : o.vertices) c.vertices.insert(v);
  for (const MetaEdge& e : o.edges) {
    auto a = o.vertices[e.v0], b = o.vertices[e.v1];
    const bool swap = b < a;
    if (swap) std::swap(a, b);
    // Directions along supporting edges, relative to the canonical vertex order (-1: face support).
    const int fa = e.a.kind == Support::Edge ? (e.a_forward != swap) : -1;
    const int fb = e.b.kind == Support::Edge ? (e.b_forward != swap) : -1;
    c.edges[{a, b}] = {e.a, e.b, fa, fb};
  }
  for (std::size_t fi = 0; fi < o.faces.size(); ++fi) {
    const MetaFace& f = o.faces[fi];
    std::vector<MetaVertex> cyc;
    for (std::uint32_t v : o.cycle(fi)) cyc.push_back(o.vertices[v]);
    std::rotate(cyc.begin(), std::min_element(cyc.begin(), cyc.end()), cyc.end());
    c.faces[{f.a_face, f.b_face}] = std::move(cyc);
  }
  return c;
}

}  // namespace

RationalPoint2 exact_position(const Overlay& o, std::uint32_t v, const TriangulationTopology& a,
                              const TriangulationTopology& b) {
  const MetaVertex& m = o.vertices[v];
  switch (m.kind) {
    case MetaVertexKind::Both:
    case MetaVertexKind::AVertexInBFace:
    case MetaVertexKind::AVertexOnBEdge: return rational(a.point(m.a));
    case MetaVertexKind::BVertexInAFace:
    case MetaVertexKind::BVertexOnAEdge: return rational(b.point(m.b));
    case MetaVertexKind::Crossing: break;
  }
  const auto [i0, i1] = a.edge_vertices(m.a);
  const auto [j0, j1] = b.edge_vertices(m.b);
  const RationalPoint2 a0 = rational(a.point(i0)), a1 = rational(a.point(i1));
  const RationalPoint2 b0 = rational(b.point(j0)), b1 = rational(b.point(j1));
  const Rational d0 = twice_signed_area(b0, b1, a0), d1 = twice_signed_area(b0, b1, a1);
  const Rational s = d0 / (d0 - d1);
  RationalPoint2 p{a0.x + s * (a1.x - a0.x), a0.y + s * (a1.y - a0.y)};
  p.x.canonicalize();
  p.y.canonicalize();
  return p;
}

std::string compare_overlays(const Overlay& x, const Overlay& y) {
  const Canonical cx = canonical(x), cy = canonical(y);
  std::ostringstream why;
  if (cx.vertices.size() != x.vertices.size() || cy.vertices.size() != y.vertices.size())
    return "an overlay has two meta-vertices with the same provenance";
  for (const MetaVertex& v : cx.vertices)
    if (!cy.vertices.count(v)) return "meta-vertex " + describe(v) + " only in the first";
  for (const MetaVertex& v : cy.vertices)
    if (!cx.vertices.count(v)) return "meta-vertex " + describe(v) + " only in the second";
  if (cx.edges.size() != cy.edges.size())
    return "edge counts differ: " + std::to_string(cx.edges.size()) + " vs " + std::to_string(cy.edges.size());
  for (const auto& [k, s] : cx.edges) {
    auto it = cy.edges.find(k);
    if (it == cy.edges.end()) return "edge " + describe(k.first) + " - " + describe(k.second) + " only in the first";
    if (it->second != s) return "edge " + describe(k.first) + " - " + describe(k.second) + " has other supports";
  }
  if (cx.faces.size() != cy.faces.size())
    return "face counts differ: " + std::to_string(cx.faces.size()) + " vs " + std::to_string(cy.faces.size());
  for (const auto& [k, cyc] : cx.faces) {
    auto it = cy.faces.find(k);
    const std::string f = "face (A " + std::to_string(k.first) + ", B " + std::to_string(k.second) + ")";
    if (it == cy.faces.end()) return f + " only in the first";
    if (it->second != cyc) return f + " has another boundary";
  }
  return "";
}

OverlayCertificate certify_overlay(const Overlay& o, const PlanarTriangulation& a, const PlanarTriangulation& b) {
  OverlayCertificate c;
  const TriangulationTopology ta(a), tb(b);
  c.euler_characteristic = static_cast<long>(o.vertices.size()) - static_cast<long>(o.edges.size()) +
                           static_cast<long>(o.faces.size());
  auto fail = [&](const std::string& why) {
    if (c.problem.empty()) c.problem = why;
  };
  if (c.euler_characteristic != 1) fail("V - E + F = " + std::to_string(c.euler_characteristic) + ", not 1");

  // Faces lie in their (A, B) triangle pair: each boundary edge is carried by that A triangle
  // (its interior or one of its edges), and likewise for B; pairs are unique.
  std::unordered_map<std::uint64_t, std::uint32_t> edge_of;
  for (std::uint32_t i = 0; i < o.edges.size(); ++i)
    edge_of[std::uint64_t(std::min(o.edges[i].v0, o.edges[i].v1)) << 32 | std::max(o.edges[i].v0, o.edges[i].v1)] = i;
  auto carried = [](const TriangulationTopology& t, const Support& s, std::uint32_t face) {
    if (s.kind == Support::Face) return s.id == face;
    for (int i = 0; i < 3; ++i)
      if (t.edge(3 * face + i) == s.id) return true;
    return false;
  };
  c.faces_in_one_a_and_one_b_face = true;
  std::set<std::pair<std::uint32_t, std::uint32_t>> pairs;
  for (std::size_t f = 0; f < o.faces.size() && c.faces_in_one_a_and_one_b_face; ++f) {
    const MetaFace& mf = o.faces[f];
    const auto cyc = o.cycle(f);
    if (mf.a_face >= ta.triangles() || mf.b_face >= tb.triangles() || cyc.size() < 3 ||
        !pairs.insert({mf.a_face, mf.b_face}).second) {
      c.faces_in_one_a_and_one_b_face = false;
      fail("face " + std::to_string(f) + " has an invalid or repeated (A, B) pair");
      break;
    }
    for (std::size_t i = 0; i < cyc.size(); ++i) {
      const std::uint32_t u = cyc[i], v = cyc[(i + 1) % cyc.size()];
      auto it = edge_of.find(std::uint64_t(std::min(u, v)) << 32 | std::max(u, v));
      if (it == edge_of.end() || !carried(ta, o.edges[it->second].a, mf.a_face) ||
          !carried(tb, o.edges[it->second].b, mf.b_face)) {
        c.faces_in_one_a_and_one_b_face = false;
        fail("face " + std::to_string(f) + " has a side not inside its A and B triangles");
        break;
      }
    }
  }

  // Exact areas: every face convex and counter-clockwise; per A triangle, per B triangle and in
  // total the face areas add up to the triangles' areas exactly.
  std::vector<RationalPoint2> pos(o.vertices.size());
  for (std::uint32_t v = 0; v < o.vertices.size(); ++v) pos[v] = exact_position(o, v, ta, tb);
  std::vector<Rational> sum_a(ta.triangles()), sum_b(tb.triangles());
  c.faces_convex = true;
  for (std::size_t f = 0; f < o.faces.size(); ++f) {
    const MetaFace& mf = o.faces[f];
    Rational area2 = 0;
    const auto cyc = o.cycle(f);
    const std::size_t n = cyc.size();
    for (std::size_t i = 0; i < n; ++i) {
      const RationalPoint2 &p = pos[cyc[i]], &q = pos[cyc[(i + 1) % n]], &r = pos[cyc[(i + 2) % n]];
      area2 += p.x * q.y - q.x * p.y;
      if (orient2d(p, q, r) == Sign::Negative) c.faces_convex = false;
    }
    if (sgn(area2) <= 0) c.faces_convex = false;
    if (!c.faces_convex) {
      fail("face " + std::to_string(f) + " is not convex and counter-clockwise");
      break;
    }
    if (mf.a_face < sum_a.size()) sum_a[mf.a_face] += area2;
    if (mf.b_face < sum_b.size()) sum_b[mf.b_face] += area2;
  }
  c.areas_sum_exactly = c.faces_convex;
  auto check_sums = [&](const PlanarTriangulation& t, const std::vector<Rational>& sums, const char* which) {
    Rational total = 0;
    for (std::size_t f = 0; f < t.triangles.size() && c.areas_sum_exactly; ++f) {
      const auto& tri = t.triangles[f];
      const Rational want = twice_signed_area(rational(t.points[tri[0]]), rational(t.points[tri[1]]), rational(t.points[tri[2]]));
      total += want;
      if (sums[f] != want) {
        c.areas_sum_exactly = false;
        fail(std::string("the faces inside ") + which + " triangle " + std::to_string(f) + " do not cover it exactly");
      }
    }
    return total;
  };
  const Rational area_a = check_sums(a, sum_a, "A"), area_b = check_sums(b, sum_b, "B");
  if (c.areas_sum_exactly && area_a != area_b) {
    c.areas_sum_exactly = false;
    fail("A and B do not cover the same area");
  }
  return c;
}

}  // namespace topomap::exact
