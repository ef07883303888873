#include "exact/embedding_certificate.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace topomap::exact {
namespace {

// The directed-edge structure of a triangle list: opposite halfedge or kNone, duplicates found.
struct Halfedges {
  std::vector<std::uint32_t> opposite;
  bool duplicate = false;
};

Halfedges halfedges_of(const PlanarTriangulation& t) {
  // One sort by undirected edge (smaller, larger vertex; direction in the low bit): the uses of
  // an edge become neighbours, two opposite ones pair up, anything else is a defect.
  const std::size_t n = 3 * t.triangles.size();
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keys(n);
  for (std::size_t h = 0; h < n; ++h) {
    const std::uint64_t u = t.triangles[h / 3][h % 3], v = t.triangles[h / 3][(h % 3 + 1) % 3];
    keys[h] = {(std::min(u, v) << 33) | (std::max(u, v) << 1) | (u > v ? 1 : 0), static_cast<std::uint32_t>(h)};
  }
  std::sort(keys.begin(), keys.end());
  Halfedges out;
  out.opposite.assign(n, kNone);
  for (std::size_t k = 0; k < n;) {
    std::size_t e = k + 1;
    while (e < n && keys[e].first >> 1 == keys[k].first >> 1) ++e;
    if (e - k == 2 && keys[k].first != keys[k + 1].first) {
      out.opposite[keys[k].second] = keys[k + 1].second;
      out.opposite[keys[k + 1].second] = keys[k].second;
    } else if (e - k >= 2) {
      out.duplicate = true;  // one direction twice, or an edge of more than two triangles
    }
    k = e;
  }
  return out;
}

// Exact twice-area sum on a common binary scale: every coordinate is an integer times 2^scale.
Rational twice_area_sum(const PlanarTriangulation& t) {
  int scale = 0;
  bool any = false;
  for (const Point2& p : t.points)
    for (double c : {p.x, p.y})
      if (c != 0) {
        int e;
        std::frexp(c, &e);
        scale = any ? std::min(scale, e - 53) : e - 53;
        any = true;
      }
  if (!any) return 0;
  auto integer = [&](double c) {
    if (c == 0) return mpz_class(0);
    int e;
    const double m = std::frexp(c, &e);
    mpz_class z(std::ldexp(m, 53));  // exact: a 53-bit integer
    mpz_mul_2exp(z.get_mpz_t(), z.get_mpz_t(), static_cast<mp_bitcnt_t>(e - 53 - scale));
    return z;
  };
  std::vector<mpz_class> x(t.points.size()), y(t.points.size());
  for (std::size_t v = 0; v < t.points.size(); ++v) {
    x[v] = integer(t.points[v].x);
    y[v] = integer(t.points[v].y);
  }
  mpz_class sum = 0, dx1, dy1, dx2, dy2, a, b;
  for (const auto& tri : t.triangles) {
    dx1 = x[tri[1]] - x[tri[0]];
    dy1 = y[tri[1]] - y[tri[0]];
    dx2 = x[tri[2]] - x[tri[0]];
    dy2 = y[tri[2]] - y[tri[0]];
    a = dx1 * dy2;
    b = dy1 * dx2;
    sum += a;
    sum -= b;
  }
  Rational r(sum);
  const int shift = -2 * scale;
  if (shift >= 0) mpq_div_2exp(r.get_mpq_t(), r.get_mpq_t(), static_cast<mp_bitcnt_t>(shift));
  else mpq_mul_2exp(r.get_mpq_t(), r.get_mpq_t(), static_cast<mp_bitcnt_t>(-shift));
  return r;
}

std::string check_disk(const PlanarTriangulation& t, const Halfedges& he, const std::vector<BoundaryConstraint>& boundary) {
  const std::size_t nv = t.points.size(), nh = he.opposite.size();
  if (he.duplicate) return "an edge is used twice in one direction or by more than two triangles";
  std::vector<std::uint32_t> out_degree(nv, 0), boundary_out(nv, kNone);
  std::size_t boundary_halfedges = 0;
  for (std::size_t h = 0; h < nh; ++h) {
    const std::uint32_t u = t.triangles[h / 3][h % 3];
    ++out_degree[u];
    if (he.opposite[h] == kNone) {
      ++boundary_halfedges;
      if (boundary_out[u] != kNone) return "vertex " + std::to_string(u) + " is on the boundary twice";
      boundary_out[u] = static_cast<std::uint32_t>(h);
    }
  }
  for (std::size_t v = 0; v < nv; ++v)
    if (out_degree[v] == 0) return "vertex " + std::to_string(v) + " is in no triangle";
  // One fan per vertex: rotate counter-clockwise (opposite of prev) from the boundary halfedge,
  // or from any halfedge of an interior vertex, and count.
  std::vector<std::uint32_t> any_out(nv, kNone);
  for (std::size_t h = 0; h < nh; ++h) any_out[t.triangles[h / 3][h % 3]] = static_cast<std::uint32_t>(h);
  for (std::size_t v = 0; v < nv; ++v) {
    const std::uint32_t start = boundary_out[v] != kNone ? boundary_out[v] : any_out[v];
    std::uint32_t count = 0;
    for (std::uint32_t h = start;;) {
      ++count;
      const std::uint32_t prev = h - h % 3 + (h % 3 + 2) % 3;
      h = he.opposite[prev];
      if (h == kNone || h == start || count > out_degree[v]) break;
    }
    if (count != out_degree[v]) return "the triangles at vertex " + std::to_string(v) + " do not form one fan";
  }
  // The boundary: one cycle, the one given.
  if (boundary.empty() || boundary.size() != boundary_halfedges) return "the boundary has " + std::to_string(boundary_halfedges) +
                                                                       " edges, the constraints name " + std::to_string(boundary.size());
  std::uint32_t v = boundary[0].vertex;
  for (std::size_t k = 0; k < boundary.size(); ++k) {
    if (v >= nv || v != boundary[k].vertex || boundary_out[v] == kNone)
      return "the boundary cycle does not pass the constrained vertices in order (position " + std::to_string(k) + ")";
    const std::uint32_t h = boundary_out[v];
    v = t.triangles[h / 3][(h % 3 + 1) % 3];
  }
  if (v != boundary[0].vertex) return "the boundary is not one cycle";
  const long euler = static_cast<long>(nv) - static_cast<long>((nh + boundary_halfedges) / 2) + static_cast<long>(t.triangles.size());
  if (euler != 1) return "Euler characteristic " + std::to_string(euler) + ", not 1";
  return "";
}

}  // namespace

std::vector<std::uint32_t> non_positive_triangles(const PlanarTriangulation& t) {
  std::vector<std::uint32_t> bad;
  for (std::size_t f = 0; f < t.triangles.size(); ++f) {
    const auto& tri = t.triangles[f];
    if (orient2d(t.points[tri[0]], t.points[tri[1]], t.points[tri[2]]) != Sign::Positive) bad.push_back(static_cast<std::uint32_t>(f));
  }
  return bad;
}

EmbeddingCertificate certify_embedding(const PlanarTriangulation& t, const std::vector<Point2>& polygon,
                                       const std::vector<BoundaryConstraint>& boundary) {
  EmbeddingCertificate c;
  c.vertices = t.points.size();
  c.triangles = t.triangles.size();
  for (const auto& tri : t.triangles)
    for (std::uint32_t v : tri)
      if (v >= t.points.size()) {
        c.combinatorial_problem = "a triangle names vertex " + std::to_string(v) + " of " + std::to_string(t.points.size());
        return c;
      }
  const Halfedges he = halfedges_of(t);
  c.combinatorial_problem = check_disk(t, he, boundary);
  c.disk = c.combinatorial_problem.empty();
  for (std::size_t f = 0; f < t.triangles.size(); ++f) {
    const auto& tri = t.triangles[f];
    const Sign s = orient2d(t.points[tri[0]], t.points[tri[1]], t.points[tri[2]]);
    if (s == Sign::Positive) continue;
    (s == Sign::Zero ? c.degenerate : c.flipped)++;
    if (c.bad_triangles.size() < 100) c.bad_triangles.push_back(static_cast<std::uint32_t>(f));
  }
  const std::size_t n = polygon.size();
  for (std::size_t k = 0; k < boundary.size(); ++k) {
    const BoundaryConstraint& b = boundary[k];
    if (b.side >= n || b.vertex >= t.points.size() || b.t < 0 || b.t >= 1) {
      ++c.off_polygon;
      continue;
    }
    const Point2 &p = polygon[b.side], &q = polygon[(b.side + 1) % n], &x = t.points[b.vertex];
    const Rational px = to_rational(p.x), py = to_rational(p.y);
    const Rational ex = px + b.t * (to_rational(q.x) - px), ey = py + b.t * (to_rational(q.y) - py);
    if (ex != to_rational(x.x) || ey != to_rational(x.y) || orient2d(p, q, x) != Sign::Zero) ++c.off_polygon;
    if (k == 0) {
      if (b.side != 0 || b.t != 0) ++c.boundary_order;
      continue;
    }
    const BoundaryConstraint& a = boundary[k - 1];
    const bool along = b.side == a.side && b.t > a.t;
    const bool turn = b.side == a.side + 1 && b.t == 0;
    if (!along && !turn) ++c.boundary_order;
  }
  if (!boundary.empty() && boundary.back().side + 1 != n) ++c.boundary_order;
  c.twice_area_sum = twice_area_sum(t);
  c.twice_polygon_area = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const Point2 &p = polygon[k], &q = polygon[(k + 1) % n];
    c.twice_polygon_area += to_rational(p.x) * to_rational(q.y) - to_rational(p.y) * to_rational(q.x);
  }
  c.area_matches = c.twice_area_sum == c.twice_polygon_area;
  return c;
}

std::string EmbeddingCertificate::describe() const {
  std::ostringstream o;
  if (valid()) {
    o << "injective: " << triangles << " triangles strictly counter-clockwise, boundary exactly on the polygon, areas sum exactly";
    return o.str();
  }
  o << "not certified:";
  if (!disk) o << " not a disk (" << combinatorial_problem << ");";
  if (flipped) o << " " << flipped << " flipped triangles;";
  if (degenerate) o << " " << degenerate << " zero-area triangles;";
  if (off_polygon) o << " " << off_polygon << " boundary vertices off their side point;";
  if (boundary_order) o << " " << boundary_order << " breaks in the boundary order;";
  if (!area_matches) o << " areas sum to " << twice_area_sum.get_d() / 2 << ", polygon " << twice_polygon_area.get_d() / 2 << ";";
  std::string s = o.str();
  s.pop_back();
  return s;
}

}  // namespace topomap::exact
