#include "support/planar_fixtures.h"

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>

namespace topomap::fixtures {
namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_2<std::uint32_t, K>;
using Tds = CGAL::Triangulation_data_structure_2<Vb>;
using DT = CGAL::Delaunay_triangulation_2<K, Tds>;

PlanarTriangulation lattice_grid(const std::vector<double>& xs, const std::vector<double>& ys, bool flip) {
  PlanarTriangulation t;
  const auto nx = static_cast<std::uint32_t>(xs.size()), ny = static_cast<std::uint32_t>(ys.size());
  for (double y : ys)
    for (double x : xs) t.points.push_back({x, y});
  auto id = [&](std::uint32_t i, std::uint32_t j) { return j * nx + i; };
  for (std::uint32_t j = 0; j + 1 < ny; ++j)
    for (std::uint32_t i = 0; i + 1 < nx; ++i) {
      const std::uint32_t a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      if (!flip) {
        t.triangles.push_back({a, b, c});
        t.triangles.push_back({a, c, d});
      } else {
        t.triangles.push_back({a, b, d});
        t.triangles.push_back({b, c, d});
      }
    }
  return t;
}

std::vector<double> steps(int n, double lo, double hi) {
  std::vector<double> v;
  for (int i = 0; i <= n; ++i) v.push_back(i == n ? hi : lo + (hi - lo) * i / n);
  return v;
}
}  // namespace

PlanarTriangulation grid(int nx, int ny, double x0, double y0, double x1, double y1, bool flip) {
  return lattice_grid(steps(nx, x0, x1), steps(ny, y0, y1), flip);
}

PlanarTriangulation half_shifted_grid(int n, bool both_axes) {
  std::vector<double> shifted{0};
  for (int i = 0; i < n; ++i) shifted.push_back((i + 0.5) / n);
  shifted.push_back(1);
  return lattice_grid(shifted, both_axes ? shifted : steps(n, 0, 1), false);
}

PlanarTriangulation delaunay(const std::vector<Point2>& points) {
  DT dt;
  std::vector<std::pair<K::Point_2, std::uint32_t>> pts;
  for (std::uint32_t i = 0; i < points.size(); ++i) pts.emplace_back(K::Point_2(points[i].x, points[i].y), i);
  dt.insert(pts.begin(), pts.end());
  PlanarTriangulation t;
  std::vector<std::uint32_t> index(points.size(), exact::kNone);
  for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v) {
    index[v->info()] = static_cast<std::uint32_t>(t.points.size());
    t.points.push_back(points[v->info()]);
  }
  for (auto f = dt.finite_faces_begin(); f != dt.finite_faces_end(); ++f)
    t.triangles.push_back({index[f->vertex(0)->info()], index[f->vertex(1)->info()], index[f->vertex(2)->info()]});
  return t;
}

std::vector<Point2> random_square_points(std::uint32_t seed, int interior, int boundary, int lattice) {
  std::mt19937 rng(seed);
  auto coord = [&](bool open) {
    if (lattice > 0) {
      std::uniform_int_distribution<int> d(open ? 1 : 0, open ? lattice - 1 : lattice);
      return static_cast<double>(d(rng)) / lattice;
    }
    std::uniform_real_distribution<double> d(0, 1);
    double x;
    do x = d(rng);
    while (open && (x <= 0 || x >= 1));
    return x;
  };
  std::set<std::pair<double, double>> seen{{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  std::vector<Point2> p{{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  auto add = [&](double x, double y) {
    if (seen.insert({x, y}).second) p.push_back({x, y});
  };
  for (int i = 0; i < boundary; ++i) {
    const double t = coord(true);
    switch (i % 4) {
      case 0: add(t, 0); break;
      case 1: add(1, t); break;
      case 2: add(t, 1); break;
      default: add(0, t); break;
    }
  }
  for (int i = 0; i < interior; ++i) add(coord(true), coord(true));
  return p;
}

std::vector<Point2> random_octagon_points(std::uint32_t seed, int interior, int boundary) {
  const Point2 c[8] = {{1, 0}, {3, 0}, {4, 1}, {4, 3}, {3, 4}, {1, 4}, {0, 3}, {0, 1}};
  std::mt19937 rng(seed);
  std::vector<Point2> p(c, c + 8);
  std::set<std::pair<double, double>> seen;
  for (const Point2& q : p) seen.insert({q.x, q.y});
  std::uniform_int_distribution<int> side(0, 7), num(1, 1023);
  for (int i = 0; i < boundary; ++i) {
    const int s = side(rng);
    const double t = num(rng) / 1024.0;  // dyadic: c0 + t (c1 - c0) is exact for these corners
    const Point2 &a = c[s], &b = c[(s + 1) % 8];
    const Point2 q{a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)};
    if (seen.insert({q.x, q.y}).second) p.push_back(q);
  }
  std::uniform_real_distribution<double> u(0, 4);
  while (interior > 0) {
    const Point2 q{u(rng), u(rng)};
    // strictly inside: |x-2| + |y-2| < 3 and inside the square (0,4)^2 (excluding its boundary)
    if (std::abs(q.x - 2) + std::abs(q.y - 2) < 3 && q.x > 0 && q.x < 4 && q.y > 0 && q.y < 4 &&
        seen.insert({q.x, q.y}).second) {
      p.push_back(q);
      --interior;
    }
  }
  return p;
}

PlanarTriangulation perturb_interior(const PlanarTriangulation& t, std::uint32_t seed, double amount) {
  const exact::TriangulationTopology topo(t);
  PlanarTriangulation out = t;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-amount, amount);
  std::vector<std::vector<std::uint32_t>> around(t.points.size());
  for (std::uint32_t f = 0; f < t.triangles.size(); ++f)
    for (std::uint32_t v : t.triangles[f]) around[v].push_back(f);
  for (std::uint32_t v = 0; v < t.points.size(); ++v) {
    if (topo.on_boundary(v)) continue;
    const Point2 old = out.points[v];
    out.points[v] = {old.x + u(rng), old.y + u(rng)};
    for (std::uint32_t f : around[v]) {
      const auto& tri = out.triangles[f];
      if (exact::orient2d(out.points[tri[0]], out.points[tri[1]], out.points[tri[2]]) != exact::Sign::Positive) {
        out.points[v] = old;
        break;
      }
    }
  }
  return out;
}

PlanarTriangulation scaled(const PlanarTriangulation& t, int exponent) {
  PlanarTriangulation out = t;
  for (Point2& p : out.points) p = {std::ldexp(p.x, exponent), std::ldexp(p.y, exponent)};
  return out;
}

PlanarTriangulation snapped(const std::vector<Point2>& points, int bits) {
  std::set<std::pair<double, double>> seen;
  std::vector<Point2> s;
  for (const Point2& p : points) {
    const Point2 q{std::ldexp(std::round(std::ldexp(p.x, bits)), -bits), std::ldexp(std::round(std::ldexp(p.y, bits)), -bits)};
    if (seen.insert({q.x, q.y}).second) s.push_back(q);
  }
  return delaunay(s);
}

PlanarTriangulation corner_fan(int k, bool from_far_corner) {
  PlanarTriangulation t;
  t.points.push_back(from_far_corner ? Point2{1, 1} : Point2{0, 0});
  // The two sides not touching the apex, walked counter-clockwise around the apex.
  std::vector<Point2> rim;
  if (!from_far_corner) {
    rim.push_back({1, 0});
    for (int i = 1; i <= k; ++i) rim.push_back({1, double(i) / (k + 1)});
    rim.push_back({1, 1});
    for (int i = k; i >= 1; --i) rim.push_back({double(i) / (k + 1), 1});
    rim.push_back({0, 1});
  } else {
    rim.push_back({0, 1});
    for (int i = k; i >= 1; --i) rim.push_back({0, double(i) / (k + 1)});
    rim.push_back({0, 0});
    for (int i = 1; i <= k; ++i) rim.push_back({double(i) / (k + 1), 0});
    rim.push_back({1, 0});
  }
  for (const Point2& p : rim) t.points.push_back(p);
  for (std::uint32_t i = 1; i + 1 < t.points.size(); ++i) t.triangles.push_back({0, i, i + 1});
  return t;
}

}  // namespace topomap::fixtures
