#include "relax/relax_map.h"

#include "relax/local_global.h"

#include "exact/point_locator.h"
#include "mesh/build_mesh.h"
#include "mesh/distortion.h"
#include "topology/cut_mesh.h"
#include "mesh/interrupt.h"

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCholesky>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <tuple>

namespace topomap::relax {
namespace {

using exact::Point2;
using mesh::Face;
using mesh::Halfedge;
using mesh::Mesh;
using mesh::Point3;
using mesh::Vector3;
using mesh::Vertex;

Point2 operator+(Point2 a, Point2 b) { return {a.x + b.x, a.y + b.y}; }
Point2 operator-(Point2 a, Point2 b) { return {a.x - b.x, a.y - b.y}; }
Point2 operator*(double s, Point2 a) { return {s * a.x, s * a.y}; }
double dot(Point2 a, Point2 b) { return a.x * b.x + a.y * b.y; }
double cross(Point2 a, Point2 b) { return a.x * b.y - a.y * b.x; }
double distance(Point2 a, Point2 b) { return std::hypot(a.x - b.x, a.y - b.y); }

// A projective motion of the plane, p -> (A p + t) / (w.p + s), kept as the 3 x 3 matrix acting
// on (x, y, 1). On the flat torus the deck group's motions are translations; on the hyperbolic
// polygon (Klein's model, where geodesics are straight) they are projective maps of the disk, so
// a straight triangle stays straight in every chart.
struct Motion {
  Eigen::Matrix3d m = Eigen::Matrix3d::Identity();
  Point2 operator()(Point2 p) const {
    const Eigen::Vector3d h = m * Eigen::Vector3d(p.x, p.y, 1);
    return {h[0] / h[2], h[1] / h[2]};
  }
  // The derivative at p.
  Eigen::Matrix2d jacobian(Point2 p) const {
    const Eigen::Vector3d h = m * Eigen::Vector3d(p.x, p.y, 1);
    const double f[2] = {h[0] / h[2], h[1] / h[2]};
    Eigen::Matrix2d j;
    for (int r = 0; r < 2; ++r)
      for (int c = 0; c < 2; ++c) j(r, c) = (m(r, c) - f[r] * m(2, c)) / h[2];
    return j;
  }
  Motion inverse() const { return {m.inverse()}; }
  static Motion translation(Point2 t) {
    Motion r;
    r.m(0, 2) = t.x;
    r.m(1, 2) = t.y;
    return r;
  }
};
// a o b
Motion compose(const Motion& a, const Motion& b) { return {a.m * b.m}; }
// m(p), evaluated in long double (near the disk's rim the homogeneous coordinates cancel).
Point2 apply(const Eigen::Matrix<long double, 3, 3>& m, Point2 p) {
  const Eigen::Matrix<long double, 3, 1> h = m * Eigen::Matrix<long double, 3, 1>(p.x, p.y, 1);
  return {static_cast<double>(h[0] / h[2]), static_cast<double>(h[1] / h[2])};
}

// The regular 4g-gon (n sides, angles 2 pi / n) in Klein's model: its circumradius tanh R, with
// cosh R = cot(pi / n) cot(angle / 2).
template <class T>
T klein_radius(std::size_t n) {
  const T c = 1 / std::tan(std::numbers::pi_v<T> / static_cast<T>(n));
  return std::sqrt(1 - 1 / (c * c * c * c));
}

// The isometry pairing side k of the regular polygon (corners at unit radius, as Glued's ideal
// polygon) with its partner side q backwards, on (x, y, 1): the polygon's mirror symmetry taking
// side k onto side q backwards, then the reflection in side q's geodesic, in Klein's coordinates.
template <class T>
Eigen::Matrix<T, 3, 3> hyperbolic_pairing(const param::PolygonDomain& d, std::size_t k) {
  using M3 = Eigen::Matrix<T, 3, 3>;
  using V3 = Eigen::Matrix<T, 3, 1>;
  const std::size_t n = d.sides(), q = d.partner(k);
  const T pi = std::numbers::pi_v<T>, nn = static_cast<T>(n);
  auto angle = [&](std::size_t j) { return -pi / 2 - pi / nn + 2 * pi * static_cast<T>(j % n) / nn; };
  const T klein = klein_radius<T>(n);
  M3 to_klein = M3::Identity(), from_klein = M3::Identity();
  to_klein(0, 0) = to_klein(1, 1) = klein;
  from_klein(0, 0) = from_klein(1, 1) = 1 / klein;
  const T twice = angle(k) + angle(q + 1);
  M3 mirror = M3::Identity();
  mirror.template topLeftCorner<2, 2>() << std::cos(twice), std::sin(twice), std::sin(twice), -std::cos(twice);
  // the Minkowski reflection in the plane through the origin and side q's chord, normal (m, d)
  // for the chord m.x = d
  const T mid = angle(q) + pi / nn, dist = klein * std::cos(pi / nn);
  const V3 normal(std::cos(mid), std::sin(mid), dist), lowered(std::cos(mid), std::sin(mid), -dist);
  const M3 reflect = M3::Identity() - 2 * normal * lowered.transpose() / (1 - dist * dist);
  return from_klein * reflect * to_klein * mirror;
}

// The polygon with its side pairings: the closed surface both maps live on. Genus 1: the unit
// square glued by translations, a flat torus. Genus g >= 2: the regular 4g-gon with angles
// 2 pi / 4g in Klein's model of the hyperbolic plane, glued by the isometries of its Fuchsian
// group: a closed hyperbolic surface with no cone point, so no vertex is singled out.
//
// The group acts on the *ideal* polygon (corners unrounded); the embeddings live on the domain's
// corners rounded to the 2^-20 grid. The two are matched by the map that is affine on each
// triangle (centre, corner k, corner k + 1) of their fans: corners onto corners, each side
// linearly, so side parameters are the same on both.
struct Glued {
  const param::PolygonDomain& dom;  // the rounded polygon of the embeddings
  param::PolygonDomain ideal;       // the polygon the group acts on
  bool hyperbolic = false;
  double klein = 1;                 // ideal coordinates times this are Klein's
  std::vector<Motion> pairing;      // side k onto its partner, parameter t -> 1 - t
  std::vector<Eigen::Matrix<long double, 3, 3>> corner_walk;  // per corner k: the group element taking corner 0 to it
  std::vector<Eigen::Matrix<long double, 3, 3>> pairing_l, pairing_inverse_l;  // pairing k and its inverse, in long double
  Eigen::Matrix3d to_klein = Eigen::Matrix3d::Identity();  // ideal coordinates -> Klein's (genus >= 2)
  std::vector<Eigen::Matrix2d> fan, fan_inverse;  // per sector: ideal -> rounded, and back
  Point2 centre;

  explicit Glued(const param::PolygonDomain& d) : dom(d), ideal(d), hyperbolic(d.genus >= 2) {
    const std::size_t n = d.sides();
    for (std::size_t k = 0; k < n; ++k) centre = centre + (1.0 / static_cast<double>(n)) * d.corner(k);
    if (!hyperbolic) {
      for (std::size_t k = 0; k < n; ++k) pairing.push_back(Motion::translation(d.corner(d.partner(k) + 1) - d.corner(k)));
    } else {
      const double pi = std::numbers::pi, nn = static_cast<double>(n);
      auto angle = [&](std::size_t k) { return -pi / 2 - pi / nn + 2 * pi * static_cast<double>(k % n) / nn; };
      for (std::size_t k = 0; k < n; ++k) ideal.corners[k] = {std::cos(angle(k)), std::sin(angle(k))};
      klein = klein_radius<double>(n);
      to_klein(0, 0) = to_klein(1, 1) = klein;
      for (std::size_t k = 0; k < n; ++k) pairing.push_back({hyperbolic_pairing<double>(d, k)});
    }
    for (std::size_t k = 0; k < n; ++k) {
      Eigen::Matrix2d from, to;
      from << ideal.corner(k).x, ideal.corner(k + 1).x, ideal.corner(k).y, ideal.corner(k + 1).y;
      to << d.corner(k).x - centre.x, d.corner(k + 1).x - centre.x, d.corner(k).y - centre.y, d.corner(k + 1).y - centre.y;
      fan.push_back(to * from.inverse());
      fan_inverse.push_back(fan.back().inverse());
    }
    // corner 0 is the start of side 0; pairing k takes corner k to corner partner(k) + 1 and
    // corner k + 1 to corner partner(k): walk the corners' cycle. The products are formed in
    // long double: a walk of up to 4g - 1 pairings drifts by rounding in double (1.5e-7 at genus
    // 9, where the base's corner copies are checked to 1e-9).
    using Matrix3l = Eigen::Matrix<long double, 3, 3>;
    std::vector<Matrix3l> walk(n, Matrix3l::Identity()), step(n);
    for (std::size_t k = 0; k < n; ++k)
      step[k] = hyperbolic ? hyperbolic_pairing<long double>(d, k) : Matrix3l(pairing[k].m.cast<long double>());
    std::vector<char> reached(n, 0);
    reached[0] = 1;
    for (bool grew = true; grew;) {
      grew = false;
      for (std::size_t k = 0; k < n; ++k) {
        const std::size_t q = d.partner(k);
        const std::pair<std::size_t, std::size_t> steps[2] = {{k, (q + 1) % n}, {(k + 1) % n, q}};
        for (const auto& [from, to] : steps)
          if (reached[from] && !reached[to]) {
            walk[to] = step[k] * walk[from];
            reached[to] = grew = 1;
          }
      }
    }
    corner_walk = std::move(walk);
    pairing_l = step;
    for (const Matrix3l& m : step) pairing_inverse_l.push_back(m.inverse());
  }
  std::size_t sides() const { return ideal.sides(); }
  // Positive inside, in units of length, for side k's line (ideal polygon).
  double inside(std::size_t k, Point2 p) const {
    const Point2 a = ideal.corner(k), e = ideal.corner(k + 1) - a;
    return cross(e, p - a) / std::hypot(e.x, e.y);
  }
  double to_border(Point2 p) const {
    double d = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < sides(); ++k) d = std::min(d, inside(k, p));
    return d;
  }
  // The fan sector holding p (ideal coordinates).
  std::size_t sector(Point2 p) const {
    if (!hyperbolic) return 0;
    const double nn = static_cast<double>(sides()), pi = std::numbers::pi;
    const double a = std::atan2(p.y, p.x) + pi / 2 + pi / nn;  // corner 0's angle is -pi/2 - pi/n
    const long s = static_cast<long>(std::floor(a / (2 * pi / nn)));
    return static_cast<std::size_t>(((s % static_cast<long>(sides())) + static_cast<long>(sides())) % static_cast<long>(sides()));
  }
  // Ideal coordinates onto the rounded domain's, and back; the derivative of the first.
  Point2 to_domain(Point2 p) const {
    if (!hyperbolic) return p;
    const Eigen::Vector2d r = fan[sector(p)] * Eigen::Vector2d(p.x, p.y);
    return {r[0] + centre.x, r[1] + centre.y};
  }
  Eigen::Matrix2d to_domain_jacobian(Point2 p) const { return hyperbolic ? fan[sector(p)] : Eigen::Matrix2d::Identity(); }
  Point2 from_domain(Point2 p) const {
    if (!hyperbolic) return p;
    const Point2 q = p - centre;
    // the sector of the rounded point's angle, or a neighbour (the two fans differ by rounding)
    const std::size_t guess = sector(q), n = sides();
    for (std::size_t s : {guess, (guess + 1) % n, (guess + n - 1) % n}) {
      const Eigen::Vector2d r = fan_inverse[s] * Eigen::Vector2d(q.x, q.y);
      if (sector({r[0], r[1]}) == s) return {r[0], r[1]};
    }
    const Eigen::Vector2d r = fan_inverse[guess] * Eigen::Vector2d(q.x, q.y);
    return {r[0], r[1]};
  }
  // Coordinates in which the triangle around `at` (ideal coordinates) is measured: the plane's
  // own on the torus; on the hyperbolic polygon Klein's, moved by the boost taking `at` to the
  // disk's centre, where Klein's metric is Euclidean to first order.
  Motion measure(Point2 at) const {
    if (!hyperbolic) return Motion{};
    const Eigen::Vector2d v(klein * at.x, klein * at.y);
    const double g = 1 / std::sqrt(1 - v.squaredNorm());
    Eigen::Matrix3d boost;
    boost.topLeftCorner<2, 2>() = Eigen::Matrix2d::Identity() + (v.squaredNorm() > 0 ? (g - 1) / v.squaredNorm() : 0.0) * v * v.transpose();
    boost.topRightCorner<2, 1>() = -g * v;
    boost.bottomLeftCorner<1, 2>() = -g * v.transpose();
    boost(2, 2) = g;
    return {boost * to_klein};
  }
  // The polygon's area in the measure above: the unit square's, or 4 pi (g - 1).
  double area() const { return hyperbolic ? 4 * std::numbers::pi * (dom.genus - 1) : std::abs(cross_sum(ideal.corners)) / 2; }
  static double cross_sum(const std::vector<Point2>& c) {
    double a = 0;
    for (std::size_t i = 0; i < c.size(); ++i) a += cross(c[i], c[(i + 1) % c.size()]);
    return a;
  }
  // The group element g stands for, recomputed from a few side pairings (in long double). A
  // chart composed with the motions of many seam crossings drifts by rounding (measured 3e-8 on
  // a genus-3 map after 80 steps in double), enough for the same tile to be taken for two when
  // the map is cut again. g's tile is the one holding g(centre): walking there from the centre
  // crosses the sides whose pairings make it. Left alone where the walk does not come back to
  // the centre (a tile that meets the polygon at a corner only: the walk passes that corner).
  Eigen::Matrix<long double, 3, 3> snap(const Eigen::Matrix<long double, 3, 3>& g) const {
    if (!hyperbolic) return g;
    const Point2 c = Point2{0, 0}, at = Motion{g.cast<double>()}(c);
    Point2 end;
    Motion w;
    Eigen::Matrix<long double, 3, 3> wl = Eigen::Matrix<long double, 3, 3>::Identity();
    if (!follow(c, at - c, end, w, &wl) || distance(end, c) > 1e-6) return g;
    return wl.inverse();
  }
  // From p (in the polygon) moved by v across the sides it meets: the end point in the polygon
  // and the motion W with W(p + v) = that point (the pairings crossed, in order). The motions
  // keep lines straight, so the rest of the way is the segment to the moved end point.
  // (wl, if given, gets W formed in long double.)
  bool follow(Point2 p, Point2 v, Point2& end, Motion& w, Eigen::Matrix<long double, 3, 3>* wl = nullptr) const {
    w = Motion{};
    Point2 b = p + v;
    std::size_t entered = SIZE_MAX;
    for (int step = 0; step < 32; ++step) {
      double first = 2;
      std::size_t side = SIZE_MAX;
      for (std::size_t k = 0; k < sides(); ++k) {
        if (k == entered) continue;
        const double da = inside(k, p), db = inside(k, b);
        if (db >= 0 || da < db) continue;
        const double lambda = da <= 0 ? 0 : da / (da - db);
        if (lambda < first) {
          first = lambda;
          side = k;
        }
      }
      if (side == SIZE_MAX) {
        end = b;
        return true;
      }
      const Motion& s = pairing[side];
      p = s(p + first * (b - p));
      b = s(b);
      w = compose(s, w);
      if (wl) *wl = pairing_l[side] * *wl;
      entered = ideal.partner(side);
    }
    return false;
  }
};

// Where points of the polygon (ideal coordinates) land on the source surface (unit area).
struct SourceImage {
  exact::PlanarTriangulation planar;
  exact::PointLocator locator;
  std::vector<Point3> xyz;  // per source disk vertex, scaled
  const Glued glued;
  double diagonal = 0;      // of the scaled source's bounding box
  SourceImage(const param::DiskEmbedding& s, double scale) : planar(s.planar()), locator(planar), glued(s.domain) {
    double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
    for (Vertex v : s.sliced.disk.mesh.vertices()) {
      const Point3& p = s.sliced.disk.mesh.point(v);
      xyz.emplace_back(p.x() * scale, p.y() * scale, p.z() * scale);
      for (int i = 0; i < 3; ++i) {
        lo[i] = std::min(lo[i], xyz.back()[i]);
        hi[i] = std::max(hi[i], xyz.back()[i]);
      }
    }
    diagonal = std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) + (hi[2] - lo[2]) * (hi[2] - lo[2]));
  }
  using Jacobian = Eigen::Matrix<double, 3, 2>;
  // The point of the source at polygon point p, and (if asked) the derivative of that point
  // with respect to p in the source triangle found.
  bool at(Point2 ideal_point, Point3& out, Jacobian* derivative = nullptr) const {
    Point2 p = glued.to_domain(ideal_point);
    for (int attempt = 0; attempt < 4; ++attempt) {
      if (const auto l = locator.locate(p)) {
        const auto& t = planar.triangles[l->triangle];
        double x = 0, y = 0, z = 0;
        for (int k = 0; k < 3; ++k) {
          x += l->barycentric[k] * xyz[t[k]].x();
          y += l->barycentric[k] * xyz[t[k]].y();
          z += l->barycentric[k] * xyz[t[k]].z();
        }
        out = Point3(x, y, z);
        if (derivative) {
          const Point2 u0 = planar.points[t[0]], e1 = planar.points[t[1]] - u0, e2 = planar.points[t[2]] - u0;
          Eigen::Matrix2d uv;
          uv << e1.x, e2.x, e1.y, e2.y;
          Jacobian edges;
          const Vector3 f1 = xyz[t[1]] - xyz[t[0]], f2 = xyz[t[2]] - xyz[t[0]];
          edges << f1.x(), f2.x(), f1.y(), f2.y(), f1.z(), f2.z();
          *derivative = edges * uv.inverse() * glued.to_domain_jacobian(ideal_point);
        }
        return true;
      }
      p = p + 1e-12 * (glued.centre - p);  // rounding just outside the border
    }
    return false;
  }
};

// The target while it moves: per vertex a point of the polygon, per face corner the motion
// taking its vertex's point into the face's chart.
struct State {
  std::vector<Point2> p;                   // per surface vertex
  std::vector<Point3> image;               // per surface vertex, on the source (unit area)
  std::vector<std::array<Vertex, 3>> corner_vertex;  // per face, counter-clockwise in its chart
  std::vector<std::array<Motion, 3>> chart;  // per face corner
  // Genus >= 2: the same motions as formed, in long double (chart is their rounding): a chart
  // is a product of the pairings its vertex crossed, entries near 1e4 at genus 9; composed in
  // double over a relaxation's steps it drifted by 6e-6 and the cut along the seams failed.
  // (Empty on the torus, whose charts are translations by lattice vectors, exact in double.)
  std::vector<std::array<Eigen::Matrix<long double, 3, 3>, 3>> chart_l;
  // The chart of face f's corner k as formed.
  Eigen::Matrix<long double, 3, 3> chart_formed(std::size_t f, std::size_t k) const {
    return chart_l.empty() ? Eigen::Matrix<long double, 3, 3>(chart[f][k].m.cast<long double>()) : chart_l[f][k];
  }
  double energy = 0;

  Point2 at(std::size_t f, int i) const {
    const std::size_t k = static_cast<std::size_t>(i);
    return chart[f][k](p[corner_vertex[f][k].idx()]);
  }
};

// --- cutting the relaxed target along the polygon's sides ---------------------------------

// A vertex of a face's piece inside one tile: a corner of the face, or where one of its edges
// crosses a side of the tile.
struct PieceVertex {
  Point2 z;        // in the face's chart
  int corner = -1; // 0..2, or -1 for a crossing
  int edge = -1;   // the face edge (corner edge -> edge + 1) a crossing lies on
  int side = -1;   // the tile side (polygon numbering) a crossing lies on; -2: a tile corner
  int out = -1;    // what carries the edge to the next vertex: 0..2 a face edge, 3 + k tile side k
};
struct Piece {
  Motion tile;  // the tile's motion: chart = tile(polygon)
  std::vector<PieceVertex> vertices;
  Eigen::Matrix<long double, 3, 3> tile_l;  // the tile's motion as formed, in long double
};

double polygon_area(const std::vector<PieceVertex>& v) {
  double a = 0;  // from the first vertex: accurate for a small piece far from the origin
  for (std::size_t i = 1; i + 1 < v.size(); ++i) a += cross(v[i].z - v[0].z, v[i + 1].z - v[0].z);
  return a / 2;
}
double polygon_perimeter(const std::vector<PieceVertex>& v) {
  double l = 0;
  for (std::size_t i = 0; i < v.size(); ++i) l += distance(v[i].z, v[(i + 1) % v.size()].z);
  return l;
}

// The face triangle (chart points x) clipped to tile(P), Sutherland-Hodgman with carriers. The
// tile's corners are placed in long double: near the disk's rim its entries are large and the
// homogeneous coordinates cancel.
std::vector<PieceVertex> clip(const Glued& g, const std::array<Point2, 3>& x, const Eigen::Matrix<long double, 3, 3>& tile) {
  auto place = [&](Point2 p) { return apply(tile, p); };
  std::vector<PieceVertex> poly;
  for (int i = 0; i < 3; ++i) poly.push_back({x[static_cast<std::size_t>(i)], i, -1, -1, i});
  for (std::size_t k = 0; k < g.sides() && !poly.empty(); ++k) {
    const Point2 a = place(g.ideal.corner(k)), e = place(g.ideal.corner(k + 1)) - a;
    const double len = std::hypot(e.x, e.y);
    auto inside = [&](Point2 p) { return cross(e, p - a) / len; };
    std::vector<PieceVertex> out;
    for (std::size_t j = 0; j < poly.size(); ++j) {
      const PieceVertex& u = poly[j];
      const PieceVertex& w = poly[(j + 1) % poly.size()];
      const double du = inside(u.z), dw = inside(w.z);
      if (du >= 0) out.push_back(u);
      if ((du >= 0) != (dw >= 0)) {
        const double lambda = du / (du - dw);
        PieceVertex c;
        c.z = u.z + lambda * (w.z - u.z);
        if (u.out < 3) {
          c.edge = u.out;
          c.side = static_cast<int>(k);
        } else {
          c.side = -2;  // two tile sides meet: a tile corner inside the face
        }
        c.out = du >= 0 ? 3 + static_cast<int>(k) : u.out;
        if (du >= 0) out.back().out = u.out;
        out.push_back(c);
      }
    }
    poly = std::move(out);
  }
  return poly;
}

// Where a point on side k of the polygon lies on the seam: the smaller of k and its partner,
// and the parameter there (t on side k is 1 - t on its partner).
std::pair<std::size_t, double> seam_place(const param::PolygonDomain& dom, std::size_t k, Point2 p) {
  const std::size_t q = dom.partner(k);
  const Point2 a = dom.corner(k), e = dom.corner(k + 1) - a;
  const double s = dot(p - a, e) / dot(e, e);
  return q < k ? std::pair{q, 1 - s} : std::pair{k, s};
}

// The polygon corner nearest p, if p is at one (to rounding).
bool nearest_corner(const param::PolygonDomain& dom, Point2 p, std::size_t& best) {
  best = 0;
  for (std::size_t k = 1; k < dom.sides(); ++k)
    if (distance(p, dom.corner(k)) < distance(p, dom.corner(best))) best = k;
  return distance(p, dom.corner(best)) <= 1e-7;
}

struct Crossing {
  Vertex from, to;       // the target edge, from < to
  double lambda = 0;     // along it from `from`
  std::size_t side = 0;  // the polygon side it lies on, the smaller of the pair
  std::int64_t parameter = 0;  // on that side
};

struct DiskKey {  // one disk copy: a surface vertex and where it sits on the polygon
  std::uint32_t vertex;
  int side;       // -1 interior, else the side it lies on (a corner: the side it starts)
  friend auto operator<=>(const DiskKey&, const DiskKey&) = default;
};

// Triangulates a convex polygon whose vertices may have collinear runs: ears by exact orientation.
bool triangulate_convex(const std::vector<Point2>& p, std::vector<std::array<std::size_t, 3>>& out) {
  std::vector<std::size_t> idx(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) idx[i] = i;
  while (idx.size() > 3) {
    bool clipped = false;
    for (std::size_t i = 0; i < idx.size(); ++i) {
      const std::size_t a = idx[(i + idx.size() - 1) % idx.size()], b = idx[i], c = idx[(i + 1) % idx.size()];
      if (exact::orient2d(p[a], p[b], p[c]) != exact::Sign::Positive) continue;
      out.push_back({a, b, c});
      idx.erase(idx.begin() + static_cast<std::ptrdiff_t>(i));
      clipped = true;
      break;
    }
    if (!clipped) return false;
  }
  if (exact::orient2d(p[idx[0]], p[idx[1]], p[idx[2]]) != exact::Sign::Positive) return false;
  out.push_back({idx[0], idx[1], idx[2]});
  return true;
}

// One mesh moving over the glued polygon. Its energy is measured either against the polygon
// itself (the parameterization's own symmetric Dirichlet energy, chart triangle against the
// mesh's triangle at the polygon's area) or against a source surface (each triangle against the
// triangle its vertices' images span there, both at unit area).
class Relaxation {
 public:
  explicit Relaxation(const param::DiskEmbedding& e)
      : e_(e), glued_(e.domain), surface_(e.sliced.surface), base_(e.sliced.base) {}

  std::string initialize() {
    const Mesh& disk = e_.sliced.disk.mesh;
    const auto& orig = e_.sliced.disk.original_vertex;
    const std::size_t n = surface_.number_of_vertices();
    std::vector<std::uint32_t> home(n, UINT32_MAX);
    for (Vertex d : disk.vertices())
      if (home[orig[d.idx()].idx()] == UINT32_MAX) home[orig[d.idx()].idx()] = d.idx();
    s_.p.resize(n);
    for (std::size_t v = 0; v < n; ++v) {
      if (home[v] == UINT32_MAX) return "a vertex has no disk copy";
      s_.p[v] = glued_.from_domain(e_.uv[home[v]]);
    }
    for (Face f : disk.faces()) {
      std::array<Vertex, 3> cv{};
      std::array<Motion, 3> ch{};
      std::array<Eigen::Matrix<long double, 3, 3>, 3> chl;
      chl.fill(Eigen::Matrix<long double, 3, 3>::Identity());
      int i = 0;
      for (Halfedge h : disk.halfedges_around_face(disk.halfedge(f))) {
        const Vertex d = disk.target(h);
        const Vertex v = orig[d.idx()];
        const std::size_t k = static_cast<std::size_t>(i++);
        cv[k] = v;
        if (d.idx() == home[v.idx()]) continue;
        const param::BoundaryPlace& at = e_.border[home[v.idx()]];
        if (!at.on_border() || !e_.border[d.idx()].on_border()) return "a seam vertex has an interior copy";
        if (v == base_) {
          // a corner copy of the base: the group element between the two corners
          const std::size_t from = static_cast<std::size_t>(at.side), to = static_cast<std::size_t>(e_.border[d.idx()].side);
          chl[k] = glued_.corner_walk[to] * glued_.corner_walk[from].inverse();
        } else {
          chl[k] = glued_.pairing_l[static_cast<std::size_t>(at.side)];
        }
        ch[k] = {chl[k].cast<double>()};
        if (distance(ch[k](s_.p[v.idx()]), glued_.from_domain(e_.uv[d.idx()])) > 1e-9) return "a seam vertex's copies are not paired by their sides";
      }
      s_.corner_vertex.push_back(cv);
      s_.chart.push_back(ch);
      if (glued_.hyperbolic) s_.chart_l.push_back(chl);
    }
    corners_of_.assign(n, {});
    for (std::size_t f = 0; f < s_.corner_vertex.size(); ++f)
      for (int i = 0; i < 3; ++i) corners_of_[s_.corner_vertex[f][static_cast<std::size_t>(i)].idx()].push_back({f, i});
    return aim(nullptr) ? std::string() : "the embedding has a degenerate triangle";
  }

  // Measure against `onto` from now on (nullptr: the polygon itself). False when an image
  // cannot be found or the energy is not finite.
  bool aim(const SourceImage* onto) {
    onto_ = onto;
    velocity_.clear();
    const double area = surface_area(surface_);
    rest_self_ = rest_shapes(surface_, s_.corner_vertex, std::sqrt(glued_.area() / area));
    rest_onto_ = rest_shapes(surface_, s_.corner_vertex, std::sqrt(1.0 / area));
    if (onto) {
      s_.image.resize(s_.p.size());
      for (std::size_t v = 0; v < s_.p.size(); ++v)
        if (!onto->at(s_.p[v], s_.image[v])) return false;
    }
    s_.energy = energy_at(s_.image, nullptr, 0);
    return std::isfinite(s_.energy);
  }

  // Landmarks pulled: per target surface vertex, the point of the source (unit area) its image
  // is pulled towards, at `weight` per squared distance. Takes effect at the next aim.
  void pull(std::vector<std::pair<std::uint32_t, Point3>> landmarks, double weight) {
    landmarks_ = std::move(landmarks);
    landmark_weight_ = weight;
  }
  // The landmarks' mean distance from their goals (unit area), or NaN without any.
  double landmark_distance() const {
    if (landmarks_.empty() || s_.image.empty()) return std::numeric_limits<double>::quiet_NaN();
    double sum = 0;
    for (const auto& [v, goal] : landmarks_) sum += std::sqrt((s_.image[v] - goal).squared_length());
    return sum / static_cast<double>(landmarks_.size());
  }
  // Where vertex v sits on the polygon (ideal coordinates).
  Point2 position(std::uint32_t v) const { return s_.p[v]; }

  double energy() const { return s_.energy; }  // what the steps lower (the map's, plus a little of the polygon's, plus the landmarks' pull)
  // The map's own energy (against the source), without the polygon's share.
  double map_energy() const {
    double e = 0;
    for (std::size_t f = 0; f < s_.corner_vertex.size(); ++f) {
      const auto& c = s_.corner_vertex[f];
      e += rest_onto_.area[f] * face_energy(rest_onto_, f, s_.image[c[0].idx()], s_.image[c[1].idx()], s_.image[c[2].idx()]);
    }
    return e;
  }

  // One local-global step and its line search; false when it could not lower the energy.
  bool step() {
    const std::size_t faces = s_.corner_vertex.size();
    step_.begin(s_.p.size());
    // The energy's local model: each corner's point y (its chart point, or its vertex's image on
    // the source) moves with its vertex as y + M delta; a face's Jacobian J = sum_i y_i g_i^T
    // (3 x 2; its third row zero in the plane) is then linear in the moves, and the local-global
    // weights W of symmetric Dirichlet make the step a reweighted least-squares one with the
    // energy's gradient.
    std::vector<Mat32> M(onto_ ? s_.p.size() : 0);
    if (onto_)
      for (std::size_t v = 0; v < s_.p.size(); ++v) {
        Point3 y;
        if (!onto_->at(s_.p[v], y, &M[v])) return false;
      }
    const double self_area = rest_self_.total_area();
    for (std::size_t f = 0; f < faces; ++f) {
      const auto& cv = s_.corner_vertex[f];
      std::array<Eigen::Vector3d, 3> y;
      std::array<Mat32, 3> dy;
      std::array<Point2, 3> x{};
      for (int i = 0; i < 3; ++i) x[static_cast<std::size_t>(i)] = s_.at(f, i);
      const Motion measure = glued_.measure((1.0 / 3) * (x[0] + x[1] + x[2]));
      for (std::size_t k = 0; k < 3; ++k) {  // in the polygon
        const Point2 z = measure(x[k]);
        y[k] = {z.x, z.y, 0};
        dy[k].setZero();
        dy[k].topRows<2>() = measure.jacobian(x[k]) * s_.chart[f][k].jacobian(s_.p[cv[k].idx()]);
      }
      if (!step_.add(cv, rest_self_, f, y, dy, (onto_ ? kParameterizationWeight : 1.0) / self_area)) return false;
      if (!onto_) continue;
      for (std::size_t k = 0; k < 3; ++k) {  // on the source
        const Point3& q = s_.image[cv[k].idx()];
        y[k] = {q.x(), q.y(), q.z()};
        dy[k] = M[cv[k].idx()];
      }
      if (!step_.add(cv, rest_onto_, f, y, dy, 1.0)) return false;
    }
    if (onto_)
      for (const auto& [v, goal] : landmarks_) {
        const Point3& q = s_.image[v];
        step_.add_anchor(Vertex(v), Eigen::Vector3d(q.x(), q.y(), q.z()), M[v], Eigen::Vector3d(goal.x(), goal.y(), goal.z()), landmark_weight_);
      }
    Eigen::VectorXd solution;
    if (!step_.solve(solution)) return false;
    std::vector<Point2> d(s_.p.size());
    for (std::size_t v = 0; v < s_.p.size(); ++v) d[v] = Point2{solution[2 * v], solution[2 * v + 1]};
    // The map stage of a large mesh carries a share of its last step into the next (heavy-ball
    // momentum), unless that step now points uphill (the model's gradient against it: a restart).
    if (carries_momentum() && velocity_.size() == d.size()) {
      double downhill = 0;
      for (std::size_t v = 0; v < d.size(); ++v) downhill += step_.rhs()[2 * v] * velocity_[v].x + step_.rhs()[2 * v + 1] * velocity_[v].y;
      if (downhill > 0) {
        std::vector<Point2> fast(d.size());
        for (std::size_t v = 0; v < d.size(); ++v) fast[v] = d[v] + kMomentum * velocity_[v];
        if (search(fast)) return true;
      }
    }
    velocity_.clear();
    return search(d);
  }

  // Whether the steps carry momentum (relax/local_global.h, kMomentum): the map stage's, when
  // they are truncated solves.
  bool carries_momentum() const { return onto_ && LocalGlobalStep::truncated(s_.p.size()); }

  // The line search along d: the largest step before a triangle flips in its chart, then
  // halved until the energy goes down. False when no step lowers it.
  bool search(const std::vector<Point2>& d) {
    double alpha = std::min(1.0, 0.8 * flip_bound(d));
    for (int halvings = 0; halvings < 20; ++halvings, alpha /= 2) {
      std::vector<Point2> p = s_.p;
      std::vector<Point3> image = s_.image;
      std::vector<Motion> moved(s_.p.size());
      bool ok = true;
      for (std::size_t v = 0; v < s_.p.size() && ok; ++v) {
        ok = glued_.follow(s_.p[v], alpha * d[v], p[v], moved[v]) && (!onto_ || onto_->at(p[v], image[v]));
      }
      if (!ok) continue;
      const double e = energy_at(image, &d, alpha);
      if (!(e < s_.energy)) continue;
      for (std::size_t v = 0; v < s_.p.size(); ++v) {
        if (moved[v].m == Eigen::Matrix3d::Identity()) continue;
        if (s_.chart_l.empty()) {  // the torus: translations
          for (const auto& [f, i] : corners_of_[v]) {
            Motion& chart = s_.chart[f][static_cast<std::size_t>(i)];
            chart = compose(chart, moved[v].inverse());
          }
          continue;
        }
        // the same walk again, its product formed in long double
        Eigen::Matrix<long double, 3, 3> w = Eigen::Matrix<long double, 3, 3>::Identity();
        Point2 end;
        Motion again;
        glued_.follow(s_.p[v], alpha * d[v], end, again, &w);
        const Eigen::Matrix<long double, 3, 3> back = w.inverse();
        for (const auto& [f, i] : corners_of_[v]) {
          const std::size_t k = static_cast<std::size_t>(i);
          s_.chart_l[f][k] = glued_.snap(Eigen::Matrix<long double, 3, 3>(s_.chart_l[f][k] * back));
          s_.chart[f][k] = {s_.chart_l[f][k].cast<double>()};
        }
      }
      velocity_.resize(carries_momentum() ? d.size() : 0);
      for (std::size_t v = 0; v < velocity_.size(); ++v) {
        const Eigen::Vector2d m = moved[v].jacobian(s_.p[v] + alpha * d[v]) * Eigen::Vector2d(alpha * d[v].x, alpha * d[v].y);
        velocity_[v] = {m[0], m[1]};
      }
      s_.p = std::move(p);
      s_.image = std::move(image);
      s_.energy = e;
      return true;
    }
    return false;
  }

  // Genus 1: the logarithm of the parameterization's area factor (surface area over chart
  // area, both at unit total) on an n x n grid of the unit square: an intrinsic picture of the
  // surface on its flat torus, for matching two of them up to an automorphism.
  std::vector<double> area_field(int n) const {
    std::vector<double> sum(static_cast<std::size_t>(n * n), 0), weight(sum.size(), 0);
    double total = 0, all = 0;
    for (std::size_t f = 0; f < s_.corner_vertex.size(); ++f) {
      std::array<Point2, 3> x{};
      for (int i = 0; i < 3; ++i) x[static_cast<std::size_t>(i)] = s_.at(f, i);
      const double chart = cross(x[1] - x[0], x[2] - x[0]) / 2;
      if (!(chart > 0)) continue;
      const Point2 c = (1.0 / 3) * (x[0] + x[1] + x[2]);
      const int i = static_cast<int>(std::floor((c.x - std::floor(c.x)) * n)) % n, j = static_cast<int>(std::floor((c.y - std::floor(c.y)) * n)) % n;
      const double value = std::log(rest_onto_.area[f] / chart);
      sum[static_cast<std::size_t>(j * n + i)] += chart * value;
      weight[static_cast<std::size_t>(j * n + i)] += chart;
      total += chart * value;
      all += chart;
    }
    for (std::size_t k = 0; k < sum.size(); ++k) sum[k] = weight[k] > 0 ? sum[k] / weight[k] : total / all;
    return sum;
  }

  State state() const { return s_; }
  void set_state(State s) {
    s_ = std::move(s);
    velocity_.clear();
  }

  // The flat metric that best fits the surface over the polygon: the area-weighted mean of the
  // metric each chart triangle carries (its map to space, pulled back), at determinant 1.
  Eigen::Matrix2d flat_metric() const {
    Eigen::Matrix2d g = Eigen::Matrix2d::Zero();
    for (std::size_t f = 0; f < s_.corner_vertex.size(); ++f) {
      const auto& c = s_.corner_vertex[f];
      std::array<Point2, 3> x{};
      for (int i = 0; i < 3; ++i) x[static_cast<std::size_t>(i)] = s_.at(f, i);
      Eigen::Matrix2d X;
      X << x[1].x - x[0].x, x[2].x - x[0].x, x[1].y - x[0].y, x[2].y - x[0].y;
      const Vector3 e1 = surface_.point(c[1]) - surface_.point(c[0]), e2 = surface_.point(c[2]) - surface_.point(c[0]);
      Eigen::Matrix<double, 3, 2> E;
      E << e1.x(), e2.x(), e1.y(), e2.y(), e1.z(), e2.z();
      const Eigen::Matrix<double, 3, 2> B = E * X.inverse();
      g += std::abs(X.determinant()) * (B.transpose() * B);
    }
    return g / std::sqrt(g.determinant());
  }

  // Genus 1: composes the map to the flat torus with the linear automorphism x -> A x (A integral,
  // det 1) of R^2 / Z^2, which changes the homotopy class by A and nothing else.
  // (and then by the translation `shift`)
  void apply_linear(const std::array<long, 4>& a, Point2 shift = {}) {
    velocity_.clear();
    auto lin = [&](Point2 x) { return Point2{static_cast<double>(a[0]) * x.x + static_cast<double>(a[1]) * x.y, static_cast<double>(a[2]) * x.x + static_cast<double>(a[3]) * x.y}; };
    std::vector<Point2> lattice(s_.p.size());
    for (std::size_t v = 0; v < s_.p.size(); ++v) {
      const Point2 q = lin(s_.p[v]) + shift;
      lattice[v] = {std::floor(q.x), std::floor(q.y)};
      s_.p[v] = q - lattice[v];
    }
    for (std::size_t f = 0; f < s_.chart.size(); ++f)
      for (std::size_t k = 0; k < 3; ++k) {
        Motion& t = s_.chart[f][k];
        const Point2 moved = lin({t.m(0, 2), t.m(1, 2)}) + lattice[s_.corner_vertex[f][k].idx()];
        t.m(0, 2) = moved.x;
        t.m(1, 2) = moved.y;
      }
  }

  // Moves each vertex lying closer to a side than `fraction` of its shortest chart edge to
  // that distance (when none of its triangles turns over), so that the cut along the sides
  // leaves no sliver whose shape the rounding of the seam's side parameters would spoil.
  void keep_off_seams(double fraction) {
    velocity_.clear();
    std::vector<double> shortest(s_.p.size(), std::numeric_limits<double>::infinity());
    for (std::size_t f = 0; f < s_.corner_vertex.size(); ++f)
      for (int i = 0; i < 3; ++i) {
        const double l = distance(s_.at(f, i), s_.at(f, (i + 1) % 3));
        for (int j : {i, (i + 1) % 3}) {
          const std::size_t v = s_.corner_vertex[f][static_cast<std::size_t>(j)].idx();
          shortest[v] = std::min(shortest[v], l);
        }
      }
    for (std::size_t v = 0; v < s_.p.size(); ++v) {
      const double want = fraction * shortest[v];
      Point2 q = s_.p[v];
      for (std::size_t k = 0; k < glued_.sides(); ++k) {
        const double d = glued_.inside(k, q);
        if (d >= want) continue;
        const Point2 e = glued_.ideal.corner(k + 1) - glued_.ideal.corner(k);
        const double len = std::hypot(e.x, e.y);
        q = q + ((want - d) / len) * Point2{-e.y, e.x};
      }
      if (q.x == s_.p[v].x && q.y == s_.p[v].y) continue;
      bool turns = glued_.to_border(q) < 0.5 * want;
      for (const auto& [f, i] : corners_of_[v]) {
        std::array<Point2, 3> x{};
        for (int j = 0; j < 3; ++j) x[static_cast<std::size_t>(j)] = j == i ? s_.chart[f][static_cast<std::size_t>(i)](q) : s_.at(f, j);
        turns = turns || !(cross(x[1] - x[0], x[2] - x[0]) > 0);
      }
      if (!turns) s_.p[v] = q;
    }
  }

  // The mesh cut along the polygon's sides, embedded and certified.
  std::optional<param::DiskEmbedding> cut(std::string& problem, std::size_t& crossings) const;

  // The cut (above) after keep_off_seams, with wider margins where it fails: a vertex a
  // thousandth of its shortest edge from a side can still have two edges cross that side
  // closer together than the side parameters' 2^-30 grid tells apart (measured on the elephant
  // onto its 16-times refinement, genus 3: crossings 2.4e-10 apart). The moves stay below a
  // twentieth of an edge and turn no triangle over; the positions keep the last margin tried.
  std::optional<param::DiskEmbedding> cut_off_seams(std::string& problem, std::size_t& crossings) {
    std::optional<param::DiskEmbedding> out;
    for (double fraction : {1e-3, 1e-2, 5e-2}) {
      keep_off_seams(fraction);
      problem.clear();
      out = cut(problem, crossings);
      if (out) break;
    }
    return out;
  }

 private:
  // The energy with the vertices moved by alpha * d (d null: where they are): against a source
  // from their images `image` there, in the polygon from the current charts at the points moved
  // by alpha * d (wrapping does not change a chart).
  double energy_at(const std::vector<Point3>& image, const std::vector<Point2>* d, double alpha) const {
    double self = 0, onto = 0;
    for (std::size_t f = 0; f < s_.corner_vertex.size(); ++f) {
      const auto& c = s_.corner_vertex[f];
      if (onto_) onto += rest_onto_.area[f] * face_energy(rest_onto_, f, image[c[0].idx()], image[c[1].idx()], image[c[2].idx()]);
      std::array<Point2, 3> x{};
      for (int i = 0; i < 3; ++i) {
        const std::size_t k = static_cast<std::size_t>(i), v = c[k].idx();
        x[k] = d ? s_.chart[f][k](s_.p[v] + alpha * (*d)[v]) : s_.at(f, i);
      }
      // a chart triangle turned over has no finite energy
      if (!(cross(x[1] - x[0], x[2] - x[0]) > 0)) return std::numeric_limits<double>::infinity();
      const Motion measure = glued_.measure((1.0 / 3) * (x[0] + x[1] + x[2]));
      std::array<Point3, 3> y;
      for (std::size_t k = 0; k < 3; ++k) {
        const Point2 z = measure(x[k]);
        y[k] = Point3(z.x, z.y, 0);
      }
      self += rest_self_.area[f] * face_energy(rest_self_, f, y[0], y[1], y[2]);
    }
    const double polygon = rest_self_.total_area();
    if (!onto_) return self / polygon;
    double pulled = 0;
    for (const auto& [v, goal] : landmarks_) pulled += landmark_weight_ * (image[v] - goal).squared_length();
    return onto + kParameterizationWeight * self / polygon + pulled;
  }

  double flip_bound(const std::vector<Point2>& d) const {
    double alpha = std::numeric_limits<double>::infinity();
    for (std::size_t f = 0; f < s_.corner_vertex.size(); ++f) {
      std::array<Point2, 3> x{}, dx{};
      for (int i = 0; i < 3; ++i) {
        const std::size_t k = static_cast<std::size_t>(i);
        x[k] = s_.at(f, i);
        const std::size_t v = s_.corner_vertex[f][k].idx();
        const Eigen::Vector2d m = s_.chart[f][k].jacobian(s_.p[v]) * Eigen::Vector2d(d[v].x, d[v].y);
        dx[k] = {m[0], m[1]};  // to first order: the energy's check of every chart triangle decides
      }
      auto vec = [](Point2 p) { return Eigen::Vector2d(p.x, p.y); };
      alpha = std::min(alpha, first_flip(vec(x[1] - x[0]), vec(x[2] - x[0]), vec(dx[1] - dx[0]), vec(dx[2] - dx[0])));
    }
    return alpha;
  }

  const param::DiskEmbedding& e_;
  Glued glued_;
  const Mesh& surface_;
  Vertex base_;
  const SourceImage* onto_ = nullptr;
  State s_;
  RestShapes rest_self_, rest_onto_;
  std::vector<std::vector<std::pair<std::size_t, int>>> corners_of_;
  LocalGlobalStep step_;
  std::vector<std::pair<std::uint32_t, Point3>> landmarks_;
  double landmark_weight_ = 0;
  std::vector<Point2> velocity_;  // the last step's moves, in the charts they ended in
};

// Clipped points this close to a face corner are that corner (polygon coordinates).
constexpr double kCornerSnap = 1e-11;
// How far apart two tiles' copies of their common side may lie (polygon coordinates).
constexpr double kSideDrift = 1e-7;

std::optional<param::DiskEmbedding> Relaxation::cut(std::string& problem, std::size_t& crossing_count) const {
  const std::size_t n = surface_.number_of_vertices(), faces = s_.corner_vertex.size();
  const param::PolygonDomain& dom = e_.domain;
  auto fail = [&](const std::string& why) -> std::optional<param::DiskEmbedding> {
    problem = why;
    return std::nullopt;
  };
  for (std::size_t v = 0; v < n; ++v)
    if (!(glued_.to_border(s_.p[v]) > 1e-10))
      return fail("a relaxed vertex lies on a seam");

  // 1. Each face clipped to the tiles it meets in its chart.
  std::vector<std::vector<Piece>> pieces(faces);
  for (std::size_t f = 0; f < faces; ++f) {
    std::array<Point2, 3> x{};
    for (int i = 0; i < 3; ++i) x[static_cast<std::size_t>(i)] = s_.at(f, i);
    const double area = cross(x[1] - x[0], x[2] - x[0]) / 2;
    // A tile is known by where it puts the face: the face's centroid in that tile's copy of the
    // polygon. Two tiles are one when those places agree to kSameTile: a tile can be reached
    // both ways round a face's corner, and the two products of up to 2g pairings (entries near
    // 1e4 at genus 9) agree to their rounding only. Distinct tiles put the face near distinct
    // corners or sides, at least 2 sin(pi / 4g) apart (0.098 at genus 16). The products are
    // formed in long double: in double, at genus 9, the two ways differed by 2e-5 there and
    // neighbouring tiles' copies of their common side by 1e-8.
    constexpr double kSameTile = 1e-3;
    using Matrix3l = Eigen::Matrix<long double, 3, 3>;
    const Point2 centroid = (1.0 / 3) * (x[0] + x[1] + x[2]);
    std::vector<Matrix3l> tiles;
    std::vector<Point2> placed;  // per tile, the centroid's preimage
    auto add_tile = [&](const Matrix3l& t) {
      const Point2 here = Motion{t.cast<double>()}.inverse()(centroid);
      for (const Point2& q : placed)
        if (distance(q, here) < kSameTile) return false;
      tiles.push_back(t);
      placed.push_back(here);
      return true;
    };
    for (int i = 0; i < 3; ++i)
      add_tile(s_.chart_formed(f, static_cast<std::size_t>(i)));
    bool covered = false;
    for (std::size_t round = 0; round < glued_.sides() && !covered; ++round) {
      std::vector<Piece> found;
      double sum = 0, perimeter = 0;
      for (const Matrix3l& tl : tiles) {
        const Motion t{tl.cast<double>()};
        std::vector<PieceVertex> poly = clip(glued_, x, tl);
        // Points within rounding of a face corner are that corner.
        std::vector<PieceVertex> clean;
        for (PieceVertex pv : poly) {
          for (int i = 0; i < 3; ++i)
            if (pv.corner < 0 && distance(pv.z, x[static_cast<std::size_t>(i)]) < kCornerSnap) {
              pv.corner = i;
              pv.z = x[static_cast<std::size_t>(i)];
            }
          if (!clean.empty() && clean.back().corner >= 0 && clean.back().corner == pv.corner) {
            clean.back().out = pv.out;  // the later copy's edge leaves the merged point
            continue;
          }
          clean.push_back(pv);
        }
        while (clean.size() > 1 && clean.front().corner >= 0 && clean.front().corner == clean.back().corner) clean.pop_back();
        if (clean.size() < 3 || polygon_area(clean) <= 1e-14 * area) continue;
        sum += polygon_area(clean);
        perimeter += polygon_perimeter(clean);
        found.push_back({t, std::move(clean), tl});
      }
      // Every tile across a side from a piece is added until none is new: a tile meeting the
      // face in a sliver (a sector of a polygon corner near one of its edges) is a piece too,
      // whose crossings the triangle across that edge sees.
      bool grew = false;
      for (const Piece& pc : found)
        for (const PieceVertex& pv : pc.vertices)
          if (pv.out >= 3) grew = add_tile(pc.tile_l * glued_.pairing_inverse_l[static_cast<std::size_t>(pv.out - 3)]) || grew;
      if (grew) continue;
      // The tiles' sides agree to rounding only (at high genus neighbouring tiles' copies of
      // their common side are apart by their products' rounding), and points within
      // kCornerSnap of a corner were moved onto it: each changes a piece's area by up to that
      // distance times its perimeter, which on a sliver is more than any fraction of its area.
      if (std::abs(sum - area) <= 1e-6 * area + kSideDrift * perimeter) {
        pieces[f] = std::move(found);
        covered = true;
        break;
      }
      return fail(sum > area ? "tiles overlap inside a target triangle" : "a target triangle is not covered by the tiles it meets");
    }
    if (!covered) return fail("a target triangle meets too many tiles");
  }

  // On the torus the corners' point lies inside one target triangle: it becomes a vertex there,
  // the refined target's base.
  std::size_t corner_face = SIZE_MAX;
  Point2 corner_at;
  // 2. Crossings: where a face edge meets a side, the same on both faces of that edge.
  struct Seen {
    double lambda;
    std::size_t side;  // smaller of the pair
    double s;          // parameter on that side
  };
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::vector<std::vector<Seen>>> on_edge;  // per face of the edge
  std::map<std::pair<std::size_t, int>, std::size_t> face_edge_slot;  // (face, edge) -> index into on_edge list
  for (std::size_t f = 0; f < faces; ++f) {
    std::array<std::vector<Seen>, 3> per_edge;
    std::array<Point2, 3> x{};
    for (int i = 0; i < 3; ++i) x[static_cast<std::size_t>(i)] = s_.at(f, i);
    for (const Piece& pc : pieces[f]) {
      const Eigen::Matrix<long double, 3, 3> back_l = pc.tile_l.inverse();
      auto back = [&](Point2 z) { return apply(back_l, z); };
      for (const PieceVertex& pv : pc.vertices) {
        if (pv.corner >= 0) continue;
        if (pv.side == -2) {
          if (corner_face != SIZE_MAX && (corner_face != f || distance(corner_at, pv.z) > 1e-9))
            return fail("the polygon's corners meet more than one target triangle");
          corner_face = f;
          corner_at = pv.z;
          continue;
        }
        const auto [side, s] = seam_place(glued_.ideal, static_cast<std::size_t>(pv.side), back(pv.z));
        const std::size_t e0 = static_cast<std::size_t>(pv.edge), e1 = (e0 + 1) % 3;
        const Point2 ex = x[e1] - x[e0];
        double lambda = dot(pv.z - x[e0], ex) / dot(ex, ex);
        const Vertex u = s_.corner_vertex[f][e0], w = s_.corner_vertex[f][e1];
        if (w < u) lambda = 1 - lambda;
        per_edge[e0].push_back({lambda, side, s});
      }
    }
    for (int e = 0; e < 3; ++e) {
      auto& list = per_edge[static_cast<std::size_t>(e)];
      std::sort(list.begin(), list.end(), [](const Seen& a, const Seen& b) { return a.lambda < b.lambda; });
      std::vector<Seen> distinct;  // each crossing is seen from the pieces on both of its sides
      for (const Seen& sn : list) {
        // (the same point of the same seam; near a corner two seams' crossings may be close)
        if (!distinct.empty() && std::abs(distinct.back().lambda - sn.lambda) < 1e-5 && distinct.back().side == sn.side &&
            std::abs(distinct.back().s - sn.s) < 1e-6)
          continue;
        distinct.push_back(sn);
      }
      const Vertex u = s_.corner_vertex[f][static_cast<std::size_t>(e)], w = s_.corner_vertex[f][static_cast<std::size_t>((e + 1) % 3)];
      const std::pair<std::uint32_t, std::uint32_t> key{std::min(u.idx(), w.idx()), std::max(u.idx(), w.idx())};
      auto& slot = on_edge[key];
      face_edge_slot[{f, e}] = slot.size();
      slot.push_back(std::move(distinct));
    }
  }
  // Crossing ids per edge.
  std::vector<Crossing> crossings;
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::size_t> first_crossing;
  for (const auto& [edge, seen] : on_edge) {
    if (seen.size() != 2) return fail("a target edge is not shared by two triangles (" + std::to_string(seen.size()) + " for " + std::to_string(edge.first) + "-" + std::to_string(edge.second) + ")");
    if (seen[0].size() != seen[1].size()) return fail("the two triangles of an edge see different seam crossings");
    first_crossing[edge] = crossings.size();
    for (std::size_t i = 0; i < seen[0].size(); ++i) {
      const Seen &a = seen[0][i], &b = seen[1][i];
      // (the side and its parameter are the same from both; the place along the edge is each
      // chart's own where the charts differ by a projective motion, and in the same order)
      if (a.side != b.side || std::abs(a.s - b.s) > 1e-6) return fail("the two triangles of an edge see different seam crossings");
      Crossing c;
      c.from = Vertex(edge.first);
      c.to = Vertex(edge.second);
      c.lambda = (a.lambda + b.lambda) / 2;
      if (!(c.lambda > 1e-9 && c.lambda < 1 - 1e-9)) return fail("a seam passes through a target vertex");
      c.side = a.side;
      const double s = (a.s + b.s) / 2;
      c.parameter = std::llround(s * static_cast<double>(param::kParameterOne));
      if (c.parameter <= 0 || c.parameter >= param::kParameterOne) return fail("a seam crossing lies at a polygon corner");
      crossings.push_back(c);
    }
  }
  crossing_count = crossings.size();
  const std::uint32_t new_base = static_cast<std::uint32_t>(n + crossings.size());
  if (corner_face == SIZE_MAX) return fail("the polygon's corners lie in no target triangle's interior");

  // 3. Pieces triangulated in the polygon: surface triangles and their disk copies.
  std::vector<Point3> points;
  std::vector<topology::InputLocation> location = e_.sliced.input_location;
  for (Vertex v : surface_.vertices()) points.push_back(surface_.point(v));
  for (const Crossing& c : crossings) {
    const Point3 &a = surface_.point(c.from), &b = surface_.point(c.to);
    points.emplace_back(a.x() + c.lambda * (b.x() - a.x()), a.y() + c.lambda * (b.y() - a.y()), a.z() + c.lambda * (b.z() - a.z()));
    std::map<std::size_t, double> w;
    for (const auto& [x, share] : e_.sliced.input_location[c.from.idx()]) w[x.idx()] += (1 - c.lambda) * share;
    for (const auto& [x, share] : e_.sliced.input_location[c.to.idx()]) w[x.idx()] += c.lambda * share;
    topology::InputLocation l;
    for (const auto& [x, share] : w) l.emplace_back(Vertex(static_cast<Mesh::size_type>(x)), share);
    location.push_back(std::move(l));
  }
  {
    std::array<Point2, 3> x{};
    for (int i = 0; i < 3; ++i) x[static_cast<std::size_t>(i)] = s_.at(corner_face, i);
    const double area = cross(x[1] - x[0], x[2] - x[0]);
    const std::array<double, 3> b{cross(x[1] - corner_at, x[2] - corner_at) / area, cross(x[2] - corner_at, x[0] - corner_at) / area,
                                  cross(x[0] - corner_at, x[1] - corner_at) / area};
    double px = 0, py = 0, pz = 0;
    std::map<std::size_t, double> w;
    for (std::size_t k = 0; k < 3; ++k) {
      const Vertex v = s_.corner_vertex[corner_face][k];
      px += b[k] * surface_.point(v).x();
      py += b[k] * surface_.point(v).y();
      pz += b[k] * surface_.point(v).z();
      for (const auto& [y, share] : e_.sliced.input_location[v.idx()]) w[y.idx()] += b[k] * share;
    }
    points.emplace_back(px, py, pz);
    topology::InputLocation l;
    for (const auto& [y, share] : w) l.emplace_back(Vertex(static_cast<Mesh::size_type>(y)), share);
    location.push_back(std::move(l));
  }
  std::vector<std::array<std::uint32_t, 3>> triangles;
  std::vector<std::array<DiskKey, 3>> triangle_keys;
  std::map<DiskKey, Point2> key_position;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> seam_edges;
  for (std::size_t f = 0; f < faces; ++f) {
    for (const Piece& pc : pieces[f]) {
      const Eigen::Matrix<long double, 3, 3> back_l = pc.tile_l.inverse();
      auto back = [&](Point2 z) { return apply(back_l, z); };
      std::vector<Point2> uv;
      std::vector<DiskKey> keys;
      std::vector<char> seam_next;  // the edge to the next vertex runs along a side
      for (const PieceVertex& pv : pc.vertices) {
        DiskKey key{};
        Point2 at;
        if (pv.side == -2) {
          std::size_t m = 0;
          if (!nearest_corner(glued_.ideal, back(pv.z), m)) return fail("a tile corner is not at a polygon corner");
          key.vertex = new_base;
          key.side = static_cast<int>(m);
          at = dom.corner(m);
        } else if (pv.corner >= 0) {
          const Vertex v = s_.corner_vertex[f][static_cast<std::size_t>(pv.corner)];
          key.vertex = v.idx();
          key.side = -1;
          at = glued_.to_domain(s_.p[v.idx()]);
          if (distance(back(pv.z), s_.p[v.idx()]) > 1e-7) return fail("a target vertex is cut from its own tile");
        } else {
          const std::size_t e0 = static_cast<std::size_t>(pv.edge);
          const Vertex u = s_.corner_vertex[f][e0], w = s_.corner_vertex[f][(e0 + 1) % 3];
          const std::pair<std::uint32_t, std::uint32_t> ends{std::min(u.idx(), w.idx()), std::max(u.idx(), w.idx())};
          const std::size_t slot = face_edge_slot.at({f, pv.edge});
          const auto& seen = on_edge.at({ends.first, ends.second})[slot];
          const std::size_t k = static_cast<std::size_t>(pv.side);
          const auto [seam, s] = seam_place(glued_.ideal, k, back(pv.z));
          std::size_t index = SIZE_MAX;
          for (std::size_t i = 0; i < seen.size(); ++i)
            if (std::abs(seen[i].s - s) < 1e-6 && seen[i].side == seam) index = i;
          if (index == SIZE_MAX) return fail("a seam crossing lost its place");
          const Crossing& c = crossings[first_crossing.at({ends.first, ends.second}) + index];
          key.vertex = static_cast<std::uint32_t>(n + first_crossing.at({ends.first, ends.second}) + index);
          key.side = static_cast<int>(k);
          at = dom.side_point(k, k == c.side ? c.parameter : param::kParameterOne - c.parameter);
        }
        if (!keys.empty() && keys.back() == key) {
          seam_next.back() = pv.out >= 3;
          continue;
        }
        keys.push_back(key);
        uv.push_back(at);
        seam_next.push_back(pv.out >= 3);
      }
      if (keys.size() > 1 && keys.front() == keys.back()) {
        keys.pop_back();
        uv.pop_back();
        seam_next.pop_back();
      }
      for (std::size_t i = 0; i < keys.size(); ++i)
        if (seam_next[i]) seam_edges.emplace_back(keys[i].vertex, keys[(i + 1) % keys.size()].vertex);
      std::vector<std::array<std::size_t, 3>> tri;
      if (keys.size() < 3 || !triangulate_convex(uv, tri)) return fail("a piece of a target triangle cannot be triangulated");
      for (std::size_t i = 0; i < keys.size(); ++i) {
        const auto [it, fresh] = key_position.emplace(keys[i], uv[i]);
        if (!fresh && (it->second.x != uv[i].x || it->second.y != uv[i].y)) return fail("a disk vertex has two positions");
      }
      for (const auto& t : tri) {
        triangles.push_back({keys[t[0]].vertex, keys[t[1]].vertex, keys[t[2]].vertex});
        triangle_keys.push_back({keys[t[0]], keys[t[1]], keys[t[2]]});
      }
    }
  }

  // 4. The refined surface, cut along the seams.
  mesh::BuiltMesh built = mesh::build_manifold_mesh(points, triangles);
  if (!built.ok()) return fail("the refined target is not a surface: " + built.problem);
  param::SlicedSurface sliced;
  sliced.surface = std::move(built.mesh);
  const Mesh& rs = sliced.surface;
  std::vector<char> cut(rs.number_of_edges(), 0);
  for (const auto& [a, b] : seam_edges) {
    const Halfedge h = rs.halfedge(Vertex(a), Vertex(b));
    if (h == Mesh::null_halfedge()) return fail("a seam edge is missing from the refined target");
    cut[rs.edge(h).idx()] = 1;
  }
  sliced.disk = topology::cut_along_edges(rs, cut);
  const Mesh& disk = sliced.disk.mesh;
  if (disk.number_of_faces() != triangles.size()) return fail("cutting the refined target lost faces");
  std::vector<Point2> uv(disk.number_of_vertices());
  std::vector<int> key_side(disk.number_of_vertices(), -3);
  for (std::size_t f = 0; f < triangles.size(); ++f)
    for (Halfedge h : disk.halfedges_around_face(disk.halfedge(Face(static_cast<Mesh::size_type>(f))))) {
      const Vertex d = disk.target(h);
      const std::uint32_t v = sliced.disk.original_vertex[d.idx()].idx();
      const DiskKey* key = nullptr;
      for (const DiskKey& k : triangle_keys[f])
        if (k.vertex == v) key = &k;
      if (!key) return fail("a cut face lost a corner");
      const Point2 at = key_position.at(*key);
      if (key_side[d.idx()] != -3 && (key_side[d.idx()] != key->side || uv[d.idx()].x != at.x || uv[d.idx()].y != at.y))
        return fail("the cut does not separate the seam's two sides");
      key_side[d.idx()] = key->side;
      uv[d.idx()] = at;
    }
  // The sides, counter-clockwise from corner 0: their disk vertices by parameter.
  sliced.sides.resize(dom.sides());
  std::vector<std::vector<std::pair<std::int64_t, Vertex>>> along(dom.sides());
  std::vector<Vertex> corner_copy(dom.sides(), Mesh::null_vertex());
  for (Vertex d : disk.vertices()) {
    const int side = key_side[d.idx()];
    if (side == -3) return fail("a disk vertex belongs to no face");
    if (side < 0) continue;
    const std::uint32_t v = sliced.disk.original_vertex[d.idx()].idx();
    const std::size_t k = static_cast<std::size_t>(side);
    if (v == new_base) {
      if (corner_copy[k] != Mesh::null_vertex()) return fail("a polygon corner has two copies of the base");
      corner_copy[k] = d;
      along[k].emplace_back(0, d);
      continue;
    }
    const Crossing& c = crossings[v - n];
    along[k].emplace_back(k == c.side ? c.parameter : param::kParameterOne - c.parameter, d);
  }
  for (std::size_t k = 0; k < dom.sides(); ++k) {
    if (corner_copy[k] == Mesh::null_vertex() || corner_copy[(k + 1) % dom.sides()] == Mesh::null_vertex())
      return fail("a polygon corner has no copy of the base");
    std::sort(along[k].begin(), along[k].end());
    param::DiskSide& side = sliced.sides[k];
    side.letter = dom.letters[k];
    side.loop = static_cast<std::size_t>(std::abs(side.letter) - 1);
    side.forward = side.letter > 0;
    for (const auto& [t, d] : along[k]) {
      side.vertices.push_back(d);
      side.parameters.push_back(t);
    }
    side.vertices.push_back(corner_copy[(k + 1) % dom.sides()]);
    side.parameters.push_back(param::kParameterOne);
  }
  sliced.loops.resize(dom.sides() / 2);
  for (const param::DiskSide& side : sliced.sides) {
    if (!side.forward) continue;
    topology::Loop loop;
    for (std::size_t i = 0; i + 1 < side.vertices.size(); ++i) {
      const Halfedge h = rs.halfedge(sliced.disk.original_vertex[side.vertices[i].idx()], sliced.disk.original_vertex[side.vertices[i + 1].idx()]);
      if (h == Mesh::null_halfedge()) return fail("a seam is not an edge path of the refined target");
      loop.push_back(h);
    }
    sliced.loops[side.loop] = std::move(loop);
  }
  sliced.input_location = std::move(location);
  sliced.base = Vertex(new_base);
  sliced.split_chords = e_.sliced.split_chords;
  sliced.word = e_.sliced.word;

  param::DiskEmbedding e;
  e.sliced = std::move(sliced);
  e.domain = dom;
  e.uv = std::move(uv);
  e.border = param::border_places(e.sliced);
  e.report = e_.report;
  e.certificate = exact::certify_embedding(e.planar(), dom.corners, param::boundary_constraints(e.sliced));
  if (!e.certificate.valid()) return fail("the relaxed target's embedding failed its certificate: " + e.certificate.describe());
  return e;
}

}  // namespace

namespace {

int iterate(Relaxation& r, const RelaxOptions& options) {
  int done = 0;
  while (done < options.max_iterations) {
    mesh::check_interrupt();
    const double before = r.energy();
    if (!r.step()) break;
    ++done;
    if (before - r.energy() < options.tolerance * before) break;
  }
  return done;
}

double scale_to_unit_area(const param::DiskEmbedding& e) { return 1 / std::sqrt(surface_area(e.sliced.surface)); }

// The landmarks as the relaxation pulls them: per target surface vertex, its partner's point on
// the source (scaled by `scale`, as the source's image). False when a landmark is not a vertex of
// both surfaces (a vertex the slicing does not keep, which cannot happen for input vertices).
bool resolve_landmarks(const std::vector<Landmark>& landmarks, const param::DiskEmbedding& source, const param::DiskEmbedding& target,
                       double scale, std::vector<std::pair<std::uint32_t, Point3>>& out) {
  out.clear();
  for (const Landmark& l : landmarks) {
    const std::optional<Vertex> s = vertex_of_input(source.sliced.input_location, l.source);
    const std::optional<Vertex> t = vertex_of_input(target.sliced.input_location, l.target);
    if (!s || !t) return false;
    const Point3& p = source.sliced.surface.point(*s);
    out.emplace_back(t->idx(), Point3(p.x() * scale, p.y() * scale, p.z() * scale));
  }
  return true;
}

// A source landmark's place on the polygon: one of its disk copies' (ideal coordinates).
Point2 polygon_place(const param::DiskEmbedding& e, const Glued& glued, Vertex input) {
  const std::optional<Vertex> s = vertex_of_input(e.sliced.input_location, input);
  for (Vertex d : e.sliced.disk.mesh.vertices())
    if (s && e.sliced.disk.original_vertex[d.idx()] == *s) return glued.from_domain(e.uv[d.idx()]);
  return {};
}

// Genus 1: the translation c of the flat torus that takes the target's landmark places, moved by
// x -> A x, nearest their partners' (least squares of the wrapped differences: a grid, then two
// refinements), and that fit's mean squared residual.
std::pair<Point2, double> landmark_shift(const std::vector<Point2>& source, const std::vector<Point2>& target, const std::array<long, 4>& a) {
  auto wrap = [](double x) { return x - std::round(x); };
  std::vector<Point2> moved;
  for (const Point2& x : target)
    moved.push_back({static_cast<double>(a[0]) * x.x + static_cast<double>(a[1]) * x.y, static_cast<double>(a[2]) * x.x + static_cast<double>(a[3]) * x.y});
  auto cost = [&](Point2 c) {
    double sum = 0;
    for (std::size_t i = 0; i < source.size(); ++i) {
      const double dx = wrap(source[i].x - moved[i].x - c.x), dy = wrap(source[i].y - moved[i].y - c.y);
      sum += dx * dx + dy * dy;
    }
    return sum / static_cast<double>(std::max<std::size_t>(1, source.size()));
  };
  constexpr int kGrid = 32;
  Point2 best{};
  double least = std::numeric_limits<double>::infinity();
  for (int i = 0; i < kGrid; ++i)
    for (int j = 0; j < kGrid; ++j) {
      const Point2 c{static_cast<double>(i) / kGrid, static_cast<double>(j) / kGrid};
      if (const double e = cost(c); e < least) {
        least = e;
        best = c;
      }
    }
  for (int round = 0; round < 2; ++round) {
    Point2 mean{};
    for (std::size_t i = 0; i < source.size(); ++i)
      mean = mean + (1.0 / static_cast<double>(source.size())) * Point2{wrap(source[i].x - moved[i].x - best.x), wrap(source[i].y - moved[i].y - best.y)};
    const Point2 c = best + mean;
    if (const double e = cost(c); e < least) {
      least = e;
      best = c;
    }
  }
  return {Point2{best.x - std::floor(best.x), best.y - std::floor(best.y)}, least};
}

}  // namespace

std::optional<Vertex> vertex_of_input(const std::vector<topology::InputLocation>& location, Vertex input) {
  for (std::size_t v = 0; v < location.size(); ++v)
    if (location[v].size() == 1 && location[v][0].first == input && location[v][0].second == 1.0) return Vertex(static_cast<Mesh::size_type>(v));
  return std::nullopt;
}

MapMeasure measure_map(const param::DiskEmbedding& source, const param::DiskEmbedding& target, const std::vector<Landmark>& landmarks) {
  MapMeasure out;
  const double scale = scale_to_unit_area(source);
  const SourceImage image(source, scale);
  Relaxation r(target);
  if (!r.initialize().empty() || !r.aim(&image)) return out;
  out.energy = r.map_energy();
  std::vector<std::pair<std::uint32_t, Point3>> pulled;
  if (!landmarks.empty() && resolve_landmarks(landmarks, source, target, scale, pulled)) {
    r.pull(std::move(pulled), 0);
    out.landmark_error = r.landmark_distance() / image.diagonal;
  }
  return out;
}

double map_energy(const param::DiskEmbedding& source, const param::DiskEmbedding& target) { return measure_map(source, target, {}).energy; }

double symmetric_energy(const param::DiskEmbedding& source, const param::DiskEmbedding& target) {
  return (map_energy(source, target) + map_energy(target, source)) / 2;
}

std::optional<RelaxedMap> relax_map(const param::DiskEmbedding& source, const param::DiskEmbedding& target, const RelaxOptions& options,
                                    RelaxReport& report) {
  const auto t0 = std::chrono::steady_clock::now();
  auto done = [&](std::optional<RelaxedMap> m) {
    report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    report.relaxed = m.has_value();
    return m;
  };
  // The raw map's energy: the target's embedding against the source's, as they are.
  const SourceImage raw_source(source, scale_to_unit_area(source));
  {
    Relaxation raw(target);
    report.status = raw.initialize();
    if (report.status.empty() && !raw.aim(&raw_source)) report.status = "the raw map collapses a target triangle on the source";
    if (!report.status.empty()) return done(std::nullopt);
    report.energy_before = report.energy_after = raw.map_energy();
    std::vector<std::pair<std::uint32_t, Point3>> pulled;
    if (!options.landmarks.empty() && resolve_landmarks(options.landmarks, source, target, scale_to_unit_area(source), pulled)) {
      raw.pull(std::move(pulled), 0);
      report.landmark_error = raw.landmark_distance() / raw_source.diagonal;
    }
  }
  const double raw_landmark_error = report.landmark_error;
  // 1. The source's own parameterization made as even as the glued polygon allows, so that
  //    its triangles in the polygon look like its triangles in space.
  std::optional<param::DiskEmbedding> even_source;
  Eigen::Matrix2d source_metric = Eigen::Matrix2d::Identity();
  std::vector<double> source_field(32 * 32, 0.0);
  Relaxation s(source);  // (kept: it moves again in stage 4)
  const bool source_moves = s.initialize().empty();
  if (source_moves) {
    report.source_iterations = iterate(s, options);
    if (source.domain.genus == 1) {
      source_metric = s.flat_metric();
      s.aim(nullptr);  // (the rest shapes at unit area for the field)
      source_field = s.area_field(32);
    }
    std::string why;
    if (report.source_iterations > 0) {
      even_source = s.cut_off_seams(why, report.source_seam_crossings);
    }
    report.source_relaxed = even_source.has_value();
    if (!even_source) report.source_status = why.empty() ? "no lower energy" : why;
  }
  const param::DiskEmbedding& src = even_source ? *even_source : source;
  // 2. The target: first the same against the polygon (a good start), then against the source.
  Relaxation t(target);
  report.status = t.initialize();
  if (!report.status.empty()) return done(std::nullopt);
  report.target_iterations = iterate(t, options);
  const SourceImage image(src, scale_to_unit_area(src));
  // Landmarks: pulled during the map's relaxation; on the torus they also place the target.
  std::vector<std::pair<std::uint32_t, Point3>> pulled;
  const bool landmarks = !options.landmarks.empty() && resolve_landmarks(options.landmarks, src, target, scale_to_unit_area(src), pulled);
  std::vector<Point2> source_places, target_places;
  if (landmarks) {
    for (std::size_t i = 0; i < pulled.size(); ++i) {
      source_places.push_back(polygon_place(src, image.glued, options.landmarks[i].source));
      target_places.push_back(t.position(pulled[i].first));
    }
    t.pull(pulled, kLandmarkPull / (image.diagonal * image.diagonal));
  }
  // 3. The map, in the class asked for. On the torus, the class is a linear automorphism of the
  //    flat torus applied to the target first: the one given, or each of the candidates whose
  //    flat metrics match best, relaxed in turn, the least energy kept.
  std::vector<std::array<long, 4>> classes{options.torus_class};
  std::vector<Point2> shifts{Point2{}};
  if (options.choose_torus_class && target.domain.genus == 1) {
    // Shortlist by the flat metrics, then place each by matching the area fields over every
    // translation of a grid; the best matches are relaxed.
    const Eigen::Matrix2d gs = source_metric, gt = t.flat_metric();
    const Eigen::Matrix2d gt_inv = gt.inverse();
    std::vector<std::pair<double, std::array<long, 4>>> ranked;
    constexpr long kReach = 3;
    for (long a = -kReach; a <= kReach; ++a)
      for (long b = -kReach; b <= kReach; ++b)
        for (long c = -kReach; c <= kReach; ++c)
          for (long d = -kReach; d <= kReach; ++d) {
            if (a * d - b * c != 1) continue;
            Eigen::Matrix2d A;
            A << static_cast<double>(a), static_cast<double>(b), static_cast<double>(c), static_cast<double>(d);
            // symmetric Dirichlet of the linear map between the two flat tori
            ranked.emplace_back((gt_inv * A.transpose() * gs * A).trace() / 2, std::array<long, 4>{a, b, c, d});
          }
    std::sort(ranked.begin(), ranked.end());
    constexpr int kGrid = 32;
    const std::vector<double> ft = t.area_field(kGrid);
    struct Placed {
      double mismatch, estimate;
      std::array<long, 4> a;
      Point2 shift;
    };
    // (with landmarks, each class is placed by them and ranked by their fit instead)
    std::vector<Placed> placed;
    for (std::size_t r = 0; r < ranked.size() && r < 8; ++r) {
      const auto& a = ranked[r].second;
      const long ia[4] = {a[3], -a[1], -a[2], a[0]};  // A^-1
      Placed best{std::numeric_limits<double>::infinity(), ranked[r].first, a, {}};
      for (int ci = 0; ci < kGrid; ++ci)
        for (int cj = 0; cj < kGrid; ++cj) {
          double cost = 0;
          for (int yj = 0; yj < kGrid; ++yj)
            for (int yi = 0; yi < kGrid; ++yi) {
              // the target cell that x -> A x + c sends onto source cell y
              const long u = yi - ci, v = yj - cj;
              const long zi = ((ia[0] * u + ia[1] * v) % kGrid + kGrid) % kGrid, zj = ((ia[2] * u + ia[3] * v) % kGrid + kGrid) % kGrid;
              const double d = source_field[static_cast<std::size_t>(yj * kGrid + yi)] - ft[static_cast<std::size_t>(zj * kGrid + zi)];
              cost += d * d;
            }
          if (cost < best.mismatch) best = {cost, ranked[r].first, a, Point2{static_cast<double>(ci) / kGrid, static_cast<double>(cj) / kGrid}};
        }
      if (landmarks) std::tie(best.shift, best.mismatch) = landmark_shift(source_places, target_places, a);
      placed.push_back(best);
    }
    std::sort(placed.begin(), placed.end(), [](const Placed& x, const Placed& y) { return x.mismatch < y.mismatch; });
    classes.clear();
    shifts.clear();
    for (std::size_t i = 0; i < placed.size() && classes.size() < static_cast<std::size_t>(options.class_candidates); ++i) {
      classes.push_back(placed[i].a);
      shifts.push_back(placed[i].shift);
      report.candidates.push_back({placed[i].a, placed[i].estimate, std::numeric_limits<double>::quiet_NaN(), 0});
    }
  } else if (options.torus_class != std::array<long, 4>{1, 0, 0, 1}) {
    report.candidates.push_back({options.torus_class, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN(), 0});
  }
  if (landmarks && target.domain.genus == 1 && !options.choose_torus_class) shifts[0] = landmark_shift(source_places, target_places, classes[0]).first;
  // Several candidates are compared after a few iterations each; the best then goes on.
  const State evened = t.state();
  RelaxOptions trial = options;
  if (classes.size() > 1) trial.max_iterations = std::min(options.max_iterations, options.trial_iterations);
  struct Trial {
    State state;
    std::size_t index;
    int steps;
  };
  std::vector<Trial> trials;
  std::vector<std::pair<double, double>> scores;  // (landmark error, energy)
  for (std::size_t i = 0; i < classes.size(); ++i) {
    t.set_state(evened);
    if (classes[i] != std::array<long, 4>{1, 0, 0, 1} || shifts[i].x != 0 || shifts[i].y != 0) t.apply_linear(classes[i], shifts[i]);
    if (!t.aim(&image)) continue;
    const int steps = iterate(t, trial);
    const double error = t.landmark_distance() / image.diagonal;
    if (i < report.candidates.size()) {
      report.candidates[i].energy = t.map_energy();
      report.candidates[i].iterations = steps;
      report.candidates[i].landmark_error = error;
    }
    trials.push_back({t.state(), i, steps});
    scores.emplace_back(error, t.map_energy());
  }
  if (trials.empty()) {
    report.status = "a target vertex cannot be placed on the source";
    return done(std::nullopt);
  }
  if (classes.size() > 1) {
    // The trials that come close (within kCloseTrials of the best trial's energy, at most
    // kFullCandidates, the chosen trial among them) are relaxed in full, then chosen among: a
    // few trial steps can rank a start that converges slowly below one that does not.
    constexpr double kCloseTrials = 1.05;
    constexpr std::size_t kFullCandidates = 3;
    const std::size_t first = choose_candidate(scores);
    std::vector<std::size_t> order(trials.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return scores[a].second < scores[b].second; });
    std::vector<std::size_t> full{first};
    for (std::size_t i : order)
      if (full.size() < kFullCandidates && i != first && scores[i].second <= kCloseTrials * scores[order[0]].second) full.push_back(i);
    std::vector<std::pair<double, double>> finals;
    for (std::size_t i : full) {
      t.set_state(std::move(trials[i].state));
      trials[i].steps += iterate(t, options);
      trials[i].state = t.state();
      finals.emplace_back(t.landmark_distance() / image.diagonal, t.map_energy());
      if (trials[i].index < report.candidates.size()) {
        report.candidates[trials[i].index].energy = t.map_energy();
        report.candidates[trials[i].index].iterations = trials[i].steps;
        report.candidates[trials[i].index].landmark_error = finals.back().first;
      }
    }
    Trial& chosen = trials[full[choose_candidate(finals)]];
    report.iterations = chosen.steps;
    report.torus_class = classes[chosen.index];
    t.set_state(std::move(chosen.state));
    report.energy_after = t.map_energy();
  } else {
    report.iterations = trials[0].steps;
    report.torus_class = classes[trials[0].index];
    t.set_state(std::move(trials[0].state));
    report.energy_after = t.map_energy();
  }
  const bool class_changed = report.torus_class != std::array<long, 4>{1, 0, 0, 1};
  report.landmark_error = t.landmark_distance() / image.diagonal;
  // The raw map stays unless the relaxed one is clearly better (or is the only one in the class):
  // lower in energy, or (landmarks given) clearly nearer them.
  const bool nearer = landmarks && report.landmark_error < raw_landmark_error - kLandmarkTolerance;
  if (!class_changed && !nearer && !(report.energy_after < (1 - 1e-4) * report.energy_before)) {
    report.landmark_error = raw_landmark_error;
    report.status = "relaxing did not lower the energy";
    return done(std::nullopt);
  }
  std::optional<param::DiskEmbedding> cut = t.cut_off_seams(report.status, report.seam_crossings);
  if (!cut) {
    report.landmark_error = raw_landmark_error;
    return done(std::nullopt);
  }
  RelaxedMap out{even_source ? std::move(*even_source) : source, std::move(*cut), std::nullopt};
  // 4. The source relaxed against the relaxed target: the same map seen from the other side,
  //    its energy measured on the source's triangles (each against the triangle its vertices'
  //    images span on the target). The target's triangles alone see the map only at the target's
  //    vertices; between them the source's parameterization bends it, which its own triangles
  //    see. Kept when the two sides' mean energy goes down.
  const double both_before = symmetric_energy(out.source, out.target);
  report.energy_symmetric_before = report.energy_symmetric_after = both_before;
  if (!options.move_source_back) {
    report.back_status = "not asked";
  } else if (!source_moves) {
    report.back_status = "the source's relaxation could not start";
  } else {
    Relaxation& back = s;  // where the source's evening left it (one cut of the source, not two)
    const SourceImage onto(out.target, scale_to_unit_area(out.target));
    if (back.aim(&onto)) {
      std::vector<Landmark> swapped;
      for (const Landmark& l : options.landmarks) swapped.push_back({l.target, l.source});
      std::vector<std::pair<std::uint32_t, Point3>> back_pulled;
      if (landmarks && resolve_landmarks(swapped, out.target, source, scale_to_unit_area(out.target), back_pulled)) {
        back.pull(std::move(back_pulled), kLandmarkPull / (onto.diagonal * onto.diagonal));
        back.aim(&onto);
      }
      report.back_iterations = iterate(back, options);
      std::string why;
      std::size_t crossings = 0;
      std::optional<param::DiskEmbedding> moved;
      if (report.back_iterations > 0) {
        moved = back.cut_off_seams(why, crossings);
      }
      const double both_after = moved ? symmetric_energy(*moved, out.target) : both_before;
      if (report.back_iterations == 0) report.back_status = "no lower energy";
      else if (!moved) report.back_status = why;
      else if (!(both_after < both_before)) report.back_status = "both sides' energy at the vertices did not go down";
      else {
        out.unmoved_source = std::move(out.source);
        out.source = std::move(*moved);
        report.energy_symmetric_after = both_after;
        report.source_moved = true;
      }
    } else {
      report.back_status = "the source could not be placed on the relaxed target";
    }
  }
  return done(std::move(out));
}

}  // namespace topomap::relax
