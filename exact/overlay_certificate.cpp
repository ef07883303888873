// Checks of an Overlay that use only its output and the inputs, never the walk that built it:
// exact positions, comparison of two overlays up to numbering, and the certificate.
#include "exact/overlay.h"

#include <CGAL/Interval_nt.h>

#include <algorithm>
#include <cmath>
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
  // Meta-edges by vertex (compressed rows: each vertex's neighbours and the edge to each), so a
  // face side is looked up among a handful of entries instead of in a hash table.
  std::vector<std::uint32_t> row(o.vertices.size() + 1, 0);
  for (const MetaEdge& e : o.edges) {
    if (e.v0 >= o.vertices.size() || e.v1 >= o.vertices.size()) continue;  // reported by the topology checks
    ++row[e.v0 + 1];
    ++row[e.v1 + 1];
  }
  for (std::size_t v = 0; v < o.vertices.size(); ++v) row[v + 1] += row[v];
  std::vector<std::pair<std::uint32_t, std::uint32_t>> around(row.back());  // (neighbour, edge)
  {
    std::vector<std::uint32_t> fill(row.begin(), row.end() - 1);
    for (std::uint32_t i = 0; i < o.edges.size(); ++i) {
      const MetaEdge& e = o.edges[i];
      if (e.v0 >= o.vertices.size() || e.v1 >= o.vertices.size()) continue;
      around[fill[e.v0]++] = {e.v1, i};
      around[fill[e.v1]++] = {e.v0, i};
    }
  }
  // The edge joining u and v (the last one listed, as a map keyed by the pair would keep), or kNone.
  auto edge_between = [&](std::uint32_t u, std::uint32_t v) {
    std::uint32_t found = kNone;
    if (u >= o.vertices.size() || v >= o.vertices.size()) return found;
    for (std::uint32_t k = row[u]; k < row[u + 1]; ++k)
      if (around[k].first == v) found = std::max(found == kNone ? 0u : found, around[k].second);
    return found;
  };
  auto carried = [](const TriangulationTopology& t, const Support& s, std::uint32_t face) {
    if (s.kind == Support::Face) return s.id == face;
    for (int i = 0; i < 3; ++i)
      if (t.edge(3 * face + i) == s.id) return true;
    return false;
  };
  c.faces_in_one_a_and_one_b_face = true;
  // (A, B) pairs are unique: sorted with their face numbers, a repeat sits next to its twin.
  std::vector<std::tuple<std::uint32_t, std::uint32_t, std::uint32_t>> pairs;
  pairs.reserve(o.faces.size());
  for (std::uint32_t f = 0; f < o.faces.size(); ++f) pairs.emplace_back(o.faces[f].a_face, o.faces[f].b_face, f);
  std::sort(pairs.begin(), pairs.end());
  std::vector<char> repeated(o.faces.size(), 0);
  for (std::size_t k = 1; k < pairs.size(); ++k)
    if (std::get<0>(pairs[k]) == std::get<0>(pairs[k - 1]) && std::get<1>(pairs[k]) == std::get<1>(pairs[k - 1]))
      repeated[std::max(std::get<2>(pairs[k]), std::get<2>(pairs[k - 1]))] = 1;  // the later face, as an insertion would find
  for (std::size_t f = 0; f < o.faces.size() && c.faces_in_one_a_and_one_b_face; ++f) {
    const MetaFace& mf = o.faces[f];
    const auto cyc = o.cycle(f);
    if (mf.a_face >= ta.triangles() || mf.b_face >= tb.triangles() || cyc.size() < 3 || repeated[f]) {
      c.faces_in_one_a_and_one_b_face = false;
      fail("face " + std::to_string(f) + " has an invalid or repeated (A, B) pair");
      break;
    }
    for (std::size_t i = 0; i < cyc.size(); ++i) {
      const std::uint32_t u = cyc[i], v = cyc[(i + 1) % cyc.size()];
      const std::uint32_t e = edge_between(u, v);
      if (e == kNone || !carried(ta, o.edges[e].a, mf.a_face) || !carried(tb, o.edges[e].b, mf.b_face)) {
        c.faces_in_one_a_and_one_b_face = false;
        fail("face " + std::to_string(f) + " has a side not inside its A and B triangles");
        break;
      }
    }
  }

  // Exact areas: every face convex and counter-clockwise; per A triangle, per B triangle and in
  // total the face areas add up to the triangles' areas exactly.
  //
  // Orientation is decided in homogeneous integer coordinates (inputs scaled to integers by one
  // power of two; a crossing of A edge p0p1 with B edge q0q1 is (d0 p1 - d1 p0) / (d0 - d1) with
  // d = orient(q0, q1, p)), so no rational is ever normalized. The area sums are proved exactly
  // rather than summed: over the faces inside one triangle, sum cross(u, v) over their directed
  // edges; every edge inside the triangle appears once in each direction and cancels exactly,
  // and what remains must be, along each of the triangle's edges, one path of meta-edges from
  // its first to its last vertex through points on that edge's line, whose cross products
  // telescope exactly to the edge's own. The sum is then the triangle's twice-area, exactly.
  int scale = 0;
  bool any = false;
  for (const PlanarTriangulation* t : {&a, &b})
    for (const Point2& p : t->points)
      for (double x : {p.x, p.y})
        if (x != 0) {
          int e;
          std::frexp(x, &e);
          scale = any ? std::min(scale, e - 53) : e - 53;
          any = true;
        }
  auto integer = [&](double x) {
    mpz_class z;
    if (x == 0) return z;
    int e;
    const double m = std::frexp(x, &e);
    z = mpz_class(std::ldexp(m, 53));
    mpz_mul_2exp(z.get_mpz_t(), z.get_mpz_t(), static_cast<mp_bitcnt_t>(e - 53 - scale));
    return z;
  };
  struct H {
    mpz_class x, y, w;
  };
  auto input = [&](const Point2& p) { return H{integer(p.x), integer(p.y), 1}; };
  auto orient_h = [](const H& p, const H& q, const H& r) {
    const mpz_class det = p.x * (q.y * r.w - r.y * q.w) - p.y * (q.x * r.w - r.x * q.w) + p.w * (q.x * r.y - r.x * q.y);
    return sgn(det);  // all w > 0
  };
  // Exact homogeneous positions, computed only where the interval filter below cannot decide.
  std::vector<H> pos(o.vertices.size());
  std::vector<char> have(o.vertices.size(), 0);
  bool parallel = false;
  auto exact_of = [&](std::uint32_t v) -> const H& {
    if (have[v]) return pos[v];
    have[v] = 1;
    const MetaVertex& m = o.vertices[v];
    if (m.kind != MetaVertexKind::Crossing) return pos[v] = input(input_point(m, ta, tb));
    const auto& ea = ta.edge_vertices(m.a);
    const auto& eb = tb.edge_vertices(m.b);
    const H p0 = input(ta.point(ea[0])), p1 = input(ta.point(ea[1])), q0 = input(tb.point(eb[0])), q1 = input(tb.point(eb[1]));
    const mpz_class d0 = (q1.x - q0.x) * (p0.y - q0.y) - (q1.y - q0.y) * (p0.x - q0.x);
    const mpz_class d1 = (q1.x - q0.x) * (p1.y - q0.y) - (q1.y - q0.y) * (p1.x - q0.x);
    H h{d0 * p1.x - d1 * p0.x, d0 * p1.y - d1 * p0.y, d0 - d1};
    if (sgn(h.w) == 0) {
      parallel = true;
      h.w = 1;  // reported below; any value keeps the arithmetic defined
    }
    if (sgn(h.w) < 0) h = H{-h.x, -h.y, -h.w};
    return pos[v] = std::move(h);
  };
  c.faces_convex = true;
  {
    // The same formulas in interval arithmetic on the doubles decide almost every orientation;
    // an interval containing 0 (or a crossing whose w may vanish) goes to the exact integers.
    CGAL::Protect_FPU_rounding<true> rounding;
    using I = CGAL::Interval_nt<false>;
    struct HI {
      I x, y, w;
      bool known;
    };
    std::vector<HI> ipos(o.vertices.size());
    for (std::uint32_t v = 0; v < o.vertices.size(); ++v) {
      const MetaVertex& m = o.vertices[v];
      if (m.kind != MetaVertexKind::Crossing) {
        const Point2& p = input_point(m, ta, tb);
        ipos[v] = {I(p.x), I(p.y), I(1), true};
        continue;
      }
      const auto& ea = ta.edge_vertices(m.a);
      const auto& eb = tb.edge_vertices(m.b);
      const Point2 &p0 = ta.point(ea[0]), &p1 = ta.point(ea[1]), &q0 = tb.point(eb[0]), &q1 = tb.point(eb[1]);
      const I d0 = (I(q1.x) - q0.x) * (I(p0.y) - q0.y) - (I(q1.y) - q0.y) * (I(p0.x) - q0.x);
      const I d1 = (I(q1.x) - q0.x) * (I(p1.y) - q0.y) - (I(q1.y) - q0.y) * (I(p1.x) - q0.x);
      HI h{d0 * p1.x - d1 * p0.x, d0 * p1.y - d1 * p0.y, d0 - d1, true};
      if (h.w.sup() < 0) h = {-h.x, -h.y, -h.w, true};
      else if (!(h.w.inf() > 0)) h.known = false;
      ipos[v] = h;
    }
    auto orient = [&](std::uint32_t a, std::uint32_t b, std::uint32_t d) {
      const HI &p = ipos[a], &q = ipos[b], &r = ipos[d];
      if (p.known && q.known && r.known) {
        const I det = p.x * (q.y * r.w - r.y * q.w) - p.y * (q.x * r.w - r.x * q.w) + p.w * (q.x * r.y - r.x * q.y);
        if (det.inf() > 0) return 1;
        if (det.sup() < 0) return -1;
      }
      return orient_h(exact_of(a), exact_of(b), exact_of(d));
    };
    for (std::size_t f = 0; f < o.faces.size() && c.faces_convex; ++f) {
      const auto cyc = o.cycle(f);
      const std::size_t n = cyc.size();
      bool strict = false;
      for (std::size_t i = 0; i < n; ++i) {
        const int s = orient(cyc[i], cyc[(i + 1) % n], cyc[(i + 2) % n]);
        if (s < 0) c.faces_convex = false;
        strict = strict || s > 0;
      }
      // Left turns only, one strictly: a ccw convex polygon (turning number 1: it is the
      // boundary of a face of a planar subdivision, checked above to lie in one triangle pair).
      if (!strict) c.faces_convex = false;
      if (!c.faces_convex) fail("face " + std::to_string(f) + " is not convex and counter-clockwise");
    }
  }
  if (parallel) {
    c.faces_convex = false;
    fail("a crossing of parallel edges");
  }
  c.areas_sum_exactly = c.faces_convex;
  // The meta-vertex that is each input vertex.
  auto vertex_of = [&](bool of_a) {
    std::vector<std::uint32_t> at((of_a ? ta : tb).vertices(), kNone);
    for (std::uint32_t v = 0; v < o.vertices.size(); ++v) {
      const MetaVertex& m = o.vertices[v];
      using K = MetaVertexKind;
      if (m.kind == K::Both || m.kind == (of_a ? K::AVertexInBFace : K::BVertexInAFace) || m.kind == (of_a ? K::AVertexOnBEdge : K::BVertexOnAEdge))
        at[of_a ? m.a : m.b] = v;
    }
    return at;
  };
  auto prove = [&](bool of_a) {
    const TriangulationTopology& t = of_a ? ta : tb;
    const TriangulationTopology& other = of_a ? tb : ta;
    const std::vector<std::uint32_t> at = vertex_of(of_a);
    std::vector<std::vector<std::uint32_t>> faces_in(t.triangles());
    for (std::uint32_t f = 0; f < o.faces.size(); ++f) {
      const std::uint32_t in = of_a ? o.faces[f].a_face : o.faces[f].b_face;
      if (in >= t.triangles()) {
        c.areas_sum_exactly = false;
        fail("face " + std::to_string(f) + " names no triangle");
        return Rational(0);
      }
      faces_in[in].push_back(f);
    }
    // A point on the line of input edge e: a crossing with e, or a vertex of the other input
    // lying exactly on e.
    auto on_edge = [&](std::uint32_t v, std::uint32_t e) {
      const MetaVertex& m = o.vertices[v];
      using K = MetaVertexKind;
      if (m.kind == K::Crossing) return (of_a ? m.a : m.b) == e;
      if (m.kind != (of_a ? K::BVertexOnAEdge : K::AVertexOnBEdge) || (of_a ? m.a : m.b) != e) return false;
      const auto& ev = t.edge_vertices(e);
      return orient2d(t.point(ev[0]), t.point(ev[1]), other.point(of_a ? m.b : m.a)) == Sign::Zero;
    };
    std::vector<std::pair<std::uint64_t, int>> directed;   // (smaller << 32 | larger, +1 / -1)
    std::vector<std::pair<std::uint32_t, std::uint32_t>> pieces;  // what remains, u -> v, sorted by u
    for (std::uint32_t tri = 0; tri < t.triangles(); ++tri) {
      directed.clear();
      for (std::uint32_t f : faces_in[tri]) {
        const auto cyc = o.cycle(f);
        for (std::size_t i = 0; i < cyc.size(); ++i) {
          const std::uint32_t u = cyc[i], v = cyc[(i + 1) % cyc.size()];
          directed.push_back(u < v ? std::pair{std::uint64_t(u) << 32 | v, 1} : std::pair{std::uint64_t(v) << 32 | u, -1});
        }
      }
      std::sort(directed.begin(), directed.end());
      pieces.clear();
      bool ok = true;
      for (std::size_t k = 0; k < directed.size();) {
        std::size_t e = k;
        int count = 0;
        while (e < directed.size() && directed[e].first == directed[k].first) count += directed[e++].second;
        const std::uint32_t lo = static_cast<std::uint32_t>(directed[k].first >> 32), hi = static_cast<std::uint32_t>(directed[k].first);
        if (count == 1) pieces.push_back({lo, hi});
        else if (count == -1) pieces.push_back({hi, lo});
        else if (count != 0) ok = false;
        k = e;
      }
      std::sort(pieces.begin(), pieces.end());
      for (std::size_t k = 1; k < pieces.size(); ++k)
        if (pieces[k].first == pieces[k - 1].first) ok = false;  // two pieces leave one vertex
      auto next_of = [&](std::uint32_t u) -> std::uint32_t {
        const auto it = std::lower_bound(pieces.begin(), pieces.end(), std::pair<std::uint32_t, std::uint32_t>{u, 0});
        return it != pieces.end() && it->first == u ? it->second : kNone;
      };
      // Along each edge of the triangle, counter-clockwise: one path from its start to its end.
      std::size_t used = 0;
      for (int i = 0; i < 3 && ok; ++i) {
        const std::uint32_t h = 3 * tri + static_cast<std::uint32_t>(i), e = t.edge(h);
        std::uint32_t v = at[t.source(h)];
        const std::uint32_t end = at[t.target(h)];
        if (v == kNone || end == kNone) {
          ok = false;
          break;
        }
        for (std::size_t steps = 0; v != end && ok; ++steps) {
          const std::uint32_t w = next_of(v);
          if (w == kNone || steps > pieces.size()) {
            ok = false;
            break;
          }
          v = w;
          ++used;
          if (v != end && !on_edge(v, e)) ok = false;
        }
      }
      if (!ok || used != pieces.size()) {
        c.areas_sum_exactly = false;
        fail(std::string("the faces inside ") + (of_a ? "A" : "B") + " triangle " + std::to_string(tri) + " do not cover it exactly");
        return Rational(0);
      }
    }
    Rational total = 0;
    for (std::uint32_t tri = 0; tri < t.triangles(); ++tri)
      total += twice_signed_area(rational(t.point(t.source(3 * tri))), rational(t.point(t.source(3 * tri + 1))),
                                 rational(t.point(t.source(3 * tri + 2))));
    return total;
  };
  if (c.areas_sum_exactly) {
    const Rational area_a = prove(true);
    const Rational area_b = c.areas_sum_exactly ? prove(false) : Rational(0);
    if (c.areas_sum_exactly && area_a != area_b) {
      c.areas_sum_exactly = false;
      fail("A and B do not cover the same area");
    }
  }
  return c;
}

}  // namespace topomap::exact
