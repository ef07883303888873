#include "relax/sphere_map.h"

#include "mesh/build_mesh.h"
#include "relax/local_global.h"
#include "relax/progressive_sphere.h"
#include "relax/sphere_vectors.h"
#include "topology/cut_mesh.h"
#include "mesh/interrupt.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <queue>
#include <random>
#include <stdexcept>

namespace topomap::relax {
namespace {

using mesh::Face;
using mesh::Halfedge;
using mesh::Mesh;
using mesh::Point3;
using mesh::Vertex;
using Location = topology::InputLocation;
using sphere::det3;
using sphere::point;
using sphere::Vec3;
using sphere::vec;

std::vector<std::array<Vertex, 3>> face_corners(const Mesh& m) {
  std::vector<std::array<Vertex, 3>> c(m.number_of_faces());
  for (Face f : m.faces()) {
    int i = 0;
    for (Halfedge h : m.halfedges_around_face(m.halfedge(f))) c[f.idx()][static_cast<std::size_t>(i++)] = m.target(h);
  }
  return c;
}

// An orthonormal basis of the tangent plane at x (unit).
Mat32 tangent_basis(const Vec3& x) {
  const Vec3 a = std::abs(x[0]) < 0.8 ? Vec3(1, 0, 0) : Vec3(0, 1, 0);
  const Vec3 t1 = (a - a.dot(x) * x).normalized(), t2 = x.cross(t1);
  Mat32 b;
  b.col(0) = t1;
  b.col(1) = t2;
  return b;
}

// --- farthest-point samples (the poles tried) ---------------------------------------------------

// Edge-graph distances from `from`.
std::vector<double> distances(const Mesh& m, const std::vector<Vertex>& from) {
  std::vector<double> distance(m.number_of_vertices(), std::numeric_limits<double>::infinity());
  using Item = std::pair<double, std::uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  for (Vertex v : from) {
    distance[v.idx()] = 0;
    queue.push({0, v.idx()});
  }
  while (!queue.empty()) {
    const auto [d, u] = queue.top();
    queue.pop();
    if (d > distance[u]) continue;
    for (Vertex w : m.vertices_around_target(m.halfedge(Vertex(u)))) {
      const double nd = d + std::sqrt(CGAL::squared_distance(m.point(Vertex(u)), m.point(w)));
      if (nd < distance[w.idx()]) {
        distance[w.idx()] = nd;
        queue.push({nd, w.idx()});
      }
    }
  }
  return distance;
}

Vertex farthest(const std::vector<double>& distance) {
  std::size_t best = 0;
  for (std::size_t v = 0; v < distance.size(); ++v)
    if (std::isfinite(distance[v]) && distance[v] > distance[best]) best = v;
  return Vertex(static_cast<Mesh::size_type>(best));
}

// --- the flat tetrahedron: a regular hexagon whose corners alternate between one apex (three
// copies) and the three other corners, folded along its long diagonals -------------------------

struct Net {
  std::array<exact::Point2, 6> corner;
  std::array<Vec3, 6> tetra;               // per hexagon corner, its tetrahedron corner (unit)
  std::array<std::array<int, 3>, 4> face;  // hexagon corners of each triangle, counter-clockwise

  // `apex[k]`: corner k is a copy of the apex; the others are the three remaining corners, in
  // counter-clockwise order. `turn` places the tetrahedron.
  Net(const std::vector<exact::Point2>& hexagon, const std::array<bool, 6>& is_apex, const Eigen::Matrix3d& turn)  {
    std::vector<int> rim;
    int f = 0;
    for (int k = 0; k < 6; ++k) {
      corner[static_cast<std::size_t>(k)] = hexagon[static_cast<std::size_t>(k)];
      if (!is_apex[static_cast<std::size_t>(k)]) rim.push_back(k);
    }
    if (rim.size() != 3) throw std::logic_error("sphere: the hexagon does not alternate");
    const double r = std::sqrt(8.0) / 3;
    for (int i = 0; i < 3; ++i) {
      // clockwise seen from the apex, so the far face reads counter-clockwise from outside
      const double a = -2 * std::numbers::pi * i / 3;
      tetra[static_cast<std::size_t>(rim[static_cast<std::size_t>(i)])] = turn * Vec3(r * std::cos(a), r * std::sin(a), -1.0 / 3);
    }
    for (int k = 0; k < 6; ++k)
      if (is_apex[static_cast<std::size_t>(k)]) {
        tetra[static_cast<std::size_t>(k)] = turn * Vec3(0, 0, 1);
        face[static_cast<std::size_t>(f++)] = {(k + 5) % 6, k, (k + 1) % 6};
      }
    face[3] = {rim[0], rim[1], rim[2]};
  }

  const Vec3& t(int k) const { return tetra[static_cast<std::size_t>(k)]; }
  const exact::Point2& c(int k) const { return corner[static_cast<std::size_t>(k)]; }

  // Which face's cone holds direction p (-1 when none, to rounding).
  int region(const Vec3& p) const {
    for (int i = 0; i < 4; ++i) {
      const auto& f = face[static_cast<std::size_t>(i)];
      if (det3(t(f[0]), t(f[1]), p) >= 0 && det3(t(f[1]), t(f[2]), p) >= 0 && det3(t(f[2]), t(f[0]), p) >= 0) return i;
    }
    return -1;
  }

  // Direction p (in face i's cone) onto the hexagon: central projection onto the face, then affinely.
  exact::Point2 to_hexagon(int i, const Vec3& p) const {
    const auto& f = face[static_cast<std::size_t>(i)];
    Vec3 n(det3(p, t(f[1]), t(f[2])), det3(t(f[0]), p, t(f[2])), det3(t(f[0]), t(f[1]), p));
    n /= n.sum();
    return {n[0] * c(f[0]).x + n[1] * c(f[1]).x + n[2] * c(f[2]).x, n[0] * c(f[0]).y + n[1] * c(f[1]).y + n[2] * c(f[2]).y};
  }
};

// --- 1. a bijective embedding on the sphere ---------------------------------------------------

struct Spherical {
  std::vector<Vec3> x;           // per vertex of the mesh, unit
  double spread = 0;             // area-weighted mean |log| of sphere area over surface area (both at unit total)
};

// A few triangles can come out turned over on the sphere (slivers where the map's scale
// changes fast). Greedy repair: a vertex of a turned triangle moves towards the mean of its
// neighbours (Tutte's point, on the sphere) when that turns fewer of its own triangles over,
// and never otherwise; sweeps until none is left or nothing improves.
std::size_t untangle(const Mesh& m, std::vector<Vec3>& x) {
  std::vector<std::vector<std::array<Vertex, 3>>> star(m.number_of_vertices());
  for (const auto& c : face_corners(m))
    for (Vertex v : c) star[v.idx()].push_back(c);
  // a vertex's star: triangles turned over, and the smallest determinant (to be raised)
  auto quality = [&](Vertex v) {
    std::size_t bad = 0;
    double low = std::numeric_limits<double>::infinity();
    for (const auto& c : star[v.idx()]) {
      const double d = det3(x[c[0].idx()], x[c[1].idx()], x[c[2].idx()]);
      bad += d > 0 ? 0 : 1;
      low = std::min(low, d);
    }
    return std::pair<std::size_t, double>(bad, low);
  };
  auto better = [](const std::pair<std::size_t, double>& a, const std::pair<std::size_t, double>& b) {
    return a.first < b.first || (a.first == b.first && a.second > b.second);
  };
  std::mt19937 random(7);  // fixed: the same repair every run
  std::uniform_real_distribution<double> uniform(0, 1);
  std::size_t left = 0;
  for (int sweep = 0; sweep < 100; ++sweep) {
    std::vector<char> bad(m.number_of_vertices(), 0);
    left = 0;
    for (const auto& c : face_corners(m))
      if (!(det3(x[c[0].idx()], x[c[1].idx()], x[c[2].idx()]) > 0)) {
        ++left;
        for (Vertex v : c) {
          bad[v.idx()] = 1;
          for (Vertex w : m.vertices_around_target(m.halfedge(v))) bad[w.idx()] = 1;
        }
      }
    if (left == 0) return 0;
    bool moved = false;
    for (Vertex v : m.vertices()) {
      if (!bad[v.idx()]) continue;
      Vec3 sum = Vec3::Zero();
      std::vector<Vec3> ring;
      for (Vertex w : m.vertices_around_target(m.halfedge(v))) {
        sum += x[w.idx()];
        ring.push_back(x[w.idx()]);
      }
      if (!(sum.norm() > 1e-300)) continue;
      const Vec3 mean = sum.normalized(), old = x[v.idx()];
      // candidates: towards the neighbours' mean, and between the mean and each neighbour
      std::vector<Vec3> tries{mean, (old + mean).normalized(), (3 * old + mean).normalized()};
      for (const Vec3& w : ring) {
        tries.push_back((mean + w).normalized());
        tries.push_back((3 * mean + w).normalized());
      }
      // and points of the ring's hull at random (the star's kernel, where it has one, is in it)
      for (int k = 0; k < 48; ++k) {
        Vec3 p = Vec3::Zero();
        for (const Vec3& w : ring) p += -std::log(std::max(1e-12, uniform(random))) * w;
        tries.push_back(p.normalized());
      }
      auto best = quality(v);
      Vec3 best_at = old;
      for (const Vec3& t : tries) {
        x[v.idx()] = t;
        const auto q = quality(v);
        if (better(q, best)) {
          best = q;
          best_at = t;
        }
      }
      x[v.idx()] = best_at;
      moved = moved || best_at != old;
    }
    if (!moved) break;
  }
  return left;
}

// How strongly the weights follow the area ratio: exp(clamp(gain * log ratio)) per round.
struct Reweighting {
  double gain, clamp;
  int rounds;
};

// Inverse stereographic projection of the plane, scaled so that half the points land on each
// hemisphere.
std::vector<Vec3> stereographic(const std::vector<exact::Point2>& uv) {
  std::vector<double> radius;
  for (const exact::Point2& p : uv) radius.push_back(std::hypot(p.x, p.y));
  std::nth_element(radius.begin(), radius.begin() + static_cast<std::ptrdiff_t>(radius.size() / 2), radius.end());
  const double scale = 1 / std::max(1e-300, radius[radius.size() / 2]);
  std::vector<Vec3> x;
  x.reserve(uv.size());
  for (const exact::Point2& p : uv) {
    const double u = scale * p.x, v = scale * p.y, r2 = u * u + v * v;
    x.push_back(Vec3(2 * u, 2 * v, r2 - 1) / (1 + r2));
  }
  return x;
}

// The mesh without the star of `pole`, mapped into the unit disk with its rim on the circle
// (positive weights, reweighted as below), then onto the sphere by inverse stereographic
// projection (smooth and conformal, so small triangles stay positive), the pole at the top.
std::optional<Spherical> stereographic_sphere(const Mesh& m, Vertex pole, param::Weights weights, const Reweighting& reweighting) {
  std::vector<std::uint32_t> index(m.number_of_vertices(), UINT32_MAX);
  std::vector<Vertex> original;
  std::vector<Point3> points;
  for (Vertex v : m.vertices())
    if (v != pole) {
      index[v.idx()] = static_cast<std::uint32_t>(original.size());
      original.push_back(v);
      points.push_back(m.point(v));
    }
  std::vector<std::array<std::uint32_t, 3>> triangles;
  for (const auto& c : face_corners(m))
    if (c[0] != pole && c[1] != pole && c[2] != pole) triangles.push_back({index[c[0].idx()], index[c[1].idx()], index[c[2].idx()]});
  mesh::BuiltMesh disk = mesh::build_manifold_mesh(points, triangles);
  if (!disk.ok()) return std::nullopt;
  // the rim: the pole's neighbours, in the order the disk's border runs
  std::vector<Vertex> rim;
  Halfedge start = Mesh::null_halfedge();
  for (Halfedge h : disk.mesh.halfedges())
    if (disk.mesh.is_border(h)) {
      start = h;
      break;
    }
  if (start == Mesh::null_halfedge()) return std::nullopt;
  for (Halfedge h = start;;) {
    rim.push_back(disk.mesh.target(h));
    h = disk.mesh.next(h);
    if (h == start) break;
    if (rim.size() > disk.mesh.number_of_vertices()) return std::nullopt;
  }
  std::vector<char> fixed(disk.mesh.number_of_vertices(), 0);
  std::vector<exact::Point2> border(disk.mesh.number_of_vertices());
  // border halfedges run clockwise round the disk: the rim goes on the circle that way
  for (std::size_t i = 0; i < rim.size(); ++i) {
    const double a = -2 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(rim.size());
    fixed[rim[i].idx()] = 1;
    border[rim[i].idx()] = {std::cos(a), std::sin(a)};
  }
  // Positive weights per edge (cotangent weights kept above a small share of their mean, or
  // uniform), so each solve is an embedding in the plane (Floater). Conformal maps still crowd
  // protrusions into tiny areas on the sphere, which the sphere's relaxation cannot undo in
  // double precision; so the weights are reweighted a few times by the area each edge's
  // triangles get on the sphere against their area on the surface (stretch minimization in
  // the manner of Yoshizawa, Belyaev and Seidel 2004): a crowded edge's weight drops, and its
  // region opens up. Every solve is still an embedding.
  const Mesh& d = disk.mesh;
  std::vector<std::uint32_t> unknown(d.number_of_vertices(), UINT32_MAX);
  std::uint32_t count = 0;
  for (Vertex v : d.vertices())
    if (!fixed[v.idx()]) unknown[v.idx()] = count++;
  std::map<std::pair<std::uint32_t, std::uint32_t>, double> w;
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::vector<std::uint32_t>> faces_of;
  const auto dc = face_corners(d);
  double sum = 0;
  for (std::size_t f = 0; f < dc.size(); ++f) {
    const auto& c = dc[f];
    for (std::size_t k = 0; k < 3; ++k) {
      const Vertex o = c[k], a = c[(k + 1) % 3], b = c[(k + 2) % 3];
      const mesh::Vector3 u = d.point(a) - d.point(o), v = d.point(b) - d.point(o);
      const double cot = weights == param::Weights::Uniform ? 1.0 : (u * v) / std::max(1e-300, std::sqrt(CGAL::cross_product(u, v).squared_length()));
      const std::pair<std::uint32_t, std::uint32_t> e{std::min(a.idx(), b.idx()), std::max(a.idx(), b.idx())};
      w[e] += cot / 2;
      faces_of[e].push_back(static_cast<std::uint32_t>(f));
      sum += std::abs(cot) / 2;
    }
  }
  const double floor = 0.05 * sum / static_cast<double>(w.size());
  for (auto& [e, we] : w) we = std::max(we, floor);
  std::vector<double> surface(dc.size());
  double surface_total = 0;
  for (std::size_t f = 0; f < dc.size(); ++f) {
    surface[f] = std::sqrt(CGAL::cross_product(d.point(dc[f][1]) - d.point(dc[f][0]), d.point(dc[f][2]) - d.point(dc[f][0])).squared_length());
    surface_total += surface[f];
  }
  std::vector<exact::Point2> uv;
  std::vector<Vec3> best_sphere;
  double best_spread = std::numeric_limits<double>::infinity();
  for (int round = 0; round < reweighting.rounds; ++round) {
    std::vector<Eigen::Triplet<double>> t;
    Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(count, 2);
    for (const auto& [e, x] : w) {
      const std::uint32_t a = e.first, b = e.second;
      for (auto [p, q] : {std::pair{a, b}, std::pair{b, a}}) {
        if (unknown[p] == UINT32_MAX) continue;
        t.emplace_back(static_cast<int>(unknown[p]), static_cast<int>(unknown[p]), x);
        if (unknown[q] != UINT32_MAX) t.emplace_back(static_cast<int>(unknown[p]), static_cast<int>(unknown[q]), -x);
        else {
          rhs(unknown[p], 0) += x * border[q].x;
          rhs(unknown[p], 1) += x * border[q].y;
        }
      }
    }
    Eigen::SparseMatrix<double> A(count, count);
    A.setFromTriplets(t.begin(), t.end());
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(A);
    if (ldlt.info() != Eigen::Success) return std::nullopt;
    Eigen::MatrixXd xy = ldlt.solve(rhs);
    // crowded regions need more accuracy than one solve leaves: iterative refinement
    for (int k = 0; k < 3; ++k) xy += ldlt.solve(rhs - A * xy);
    uv = border;
    for (Vertex v : d.vertices())
      if (unknown[v.idx()] != UINT32_MAX) uv[v.idx()] = {xy(unknown[v.idx()], 0), xy(unknown[v.idx()], 1)};
    std::vector<Vec3> on_sphere = stereographic(uv);
    std::vector<double> ratio(dc.size());
    double sphere_total = 0;
    for (std::size_t f = 0; f < dc.size(); ++f) {
      ratio[f] = ((on_sphere[dc[f][1].idx()] - on_sphere[dc[f][0].idx()]).cross(on_sphere[dc[f][2].idx()] - on_sphere[dc[f][0].idx()])).norm();
      sphere_total += ratio[f];
    }
    // What the rounds lower: the triangles crowded beyond what double precision resolves on
    // the sphere, then the area-weighted mean |log| of the area ratio.
    double spread = 0;
    std::size_t crowded = 0;
    for (std::size_t f = 0; f < dc.size(); ++f) {
      ratio[f] = std::max(1e-300, (ratio[f] / sphere_total) / (surface[f] / surface_total));
      spread += surface[f] / surface_total * std::abs(std::log(ratio[f]));
      crowded += ratio[f] < 1e-9 ? 1 : 0;
    }
    spread += static_cast<double>(crowded);
    if (spread < best_spread) {
      best_spread = spread;
      best_sphere = std::move(on_sphere);
    }
    for (auto& [e, x] : w) {
      double log_ratio = 0;
      for (std::uint32_t f : faces_of[e]) log_ratio += std::log(ratio[f]) / static_cast<double>(faces_of[e].size());
      x *= std::exp(std::clamp(reweighting.gain * log_ratio, -reweighting.clamp, reweighting.clamp));
    }
  }
  if (best_sphere.empty()) return std::nullopt;
  Spherical s;
  s.spread = best_spread;
  s.x.assign(m.number_of_vertices(), Vec3(0, 0, 1));
  for (std::size_t i = 0; i < original.size(); ++i) s.x[original[i].idx()] = best_sphere[i];
  // seen from outside the projection reverses the plane's orientation: mirror if it did
  double total = 0;
  for (const auto& c : face_corners(m)) total += det3(s.x[c[0].idx()], s.x[c[1].idx()], s.x[c[2].idx()]);
  if (total < 0)
    for (Vec3& p : s.x) p[1] = -p[1];
  return s;
}

std::optional<Spherical> stereographic_sphere(const Mesh& m) {
  // Poles tried: the vertex of highest degree, then farthest-point samples.
  std::vector<Vertex> poles{*m.vertices().begin()};
  for (Vertex v : m.vertices())
    if (m.degree(v) > m.degree(poles[0])) poles[0] = v;
  while (poles.size() < 6) poles.push_back(farthest(distances(m, poles)));
  // Each pole with cotangent weights, then uniform ones, reweighted mildly first (a conformal
  // map keeps triangles' shapes), then hard (long protrusions stay crowded otherwise); the
  // least spread of those that untangle completely at the first strength where one does.
  const std::array<Reweighting, 3> strengths{{{1.0, 1.5, 24}, {1.0, 3.0, 80}, {1.5, 6.0, 80}}};
  std::optional<Spherical> best;
  for (const Reweighting& strength : strengths) {
    for (int pass = 0; pass < 2 * static_cast<int>(poles.size()); ++pass) {
      const Vertex pole = poles[static_cast<std::size_t>(pass) % poles.size()];
      std::optional<Spherical> s;
      try {
        s = stereographic_sphere(m, pole, pass < static_cast<int>(poles.size()) ? param::Weights::Cotangent : param::Weights::Uniform, strength);
      } catch (const std::exception&) {
        continue;
      }
      if (!s) continue;
      if (untangle(m, s->x) == 0 && (!best || s->spread < best->spread)) best = std::move(s);
    }
    if (best) break;
  }
  return best;
}

// --- where sphere points land on the source --------------------------------------------------

class SourceSphere {
 public:
  SourceSphere(const Mesh& m, const std::vector<Vec3>& x, double scale) : corners_(face_corners(m)), x_(x) {
    for (Vertex v : m.vertices()) p_.push_back(scale * vec(m.point(v)));
    // across each face's edge k (corner k -> k + 1): the face on the other side
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> by_edge;
    for (std::size_t f = 0; f < corners_.size(); ++f)
      for (std::size_t k = 0; k < 3; ++k) by_edge[{corners_[f][k].idx(), corners_[f][(k + 1) % 3].idx()}] = static_cast<std::uint32_t>(f);
    across_.resize(corners_.size());
    for (std::size_t f = 0; f < corners_.size(); ++f)
      for (std::size_t k = 0; k < 3; ++k) across_[f][k] = by_edge.at({corners_[f][(k + 1) % 3].idx(), corners_[f][k].idx()});
    // a coarse grid of directions (cube map), each cell naming a face near it, to start walks from
    grid_.assign(6 * kGrid * kGrid, UINT32_MAX);
    for (std::size_t f = 0; f < corners_.size(); ++f) {
      const Vec3 c = x_[corners_[f][0].idx()] + x_[corners_[f][1].idx()] + x_[corners_[f][2].idx()];
      grid_[cell(c)] = static_cast<std::uint32_t>(f);
    }
  }

  // The face whose cone holds y, walking from `face` (UINT32_MAX: from the grid), and the
  // barycentric weights of y's central projection onto it.
  bool locate(const Vec3& y, std::uint32_t& face, Vec3& bary) const {
    if (face == UINT32_MAX || face >= corners_.size()) face = grid_[cell(y)];
    if (face == UINT32_MAX) face = 0;
    for (std::size_t steps = 0; steps < 4 * corners_.size() + 16; ++steps) {
      const auto& c = corners_[face];
      const Vec3 &a = x_[c[0].idx()], &b = x_[c[1].idx()], &q = x_[c[2].idx()];
      const std::array<double, 3> s{det3(a, b, y), det3(b, q, y), det3(q, a, y)};
      const std::size_t worst = static_cast<std::size_t>(std::min_element(s.begin(), s.end()) - s.begin());
      if (s[worst] >= 0) {
        bary = Vec3(s[1], s[2], s[0]) / (s[0] + s[1] + s[2]);
        return std::isfinite(bary[0]);
      }
      // across the edge y is most clearly beyond, but not always (a walk can circle)
      const std::size_t k = (steps % 7 == 6) ? (worst + 1 + (s[(worst + 1) % 3] < 0 ? 0 : 1)) % 3 : worst;
      face = across_[face][s[k] < 0 ? k : worst];
    }
    // the walk circled (or y sits on an edge or a vertex, where rounding leaves every face a
    // little negative): the face y is least outside of
    double best = -std::numeric_limits<double>::infinity();
    for (std::size_t f = 0; f < corners_.size(); ++f) {
      const auto& c = corners_[f];
      const Vec3 &a = x_[c[0].idx()], &b = x_[c[1].idx()], &q = x_[c[2].idx()];
      const std::array<double, 3> s{det3(a, b, y), det3(b, q, y), det3(q, a, y)};
      const double low = std::min({s[0], s[1], s[2]});
      if (low <= best) continue;
      best = low;
      face = static_cast<std::uint32_t>(f);
      const Vec3 w = Vec3(std::max(0.0, s[1]), std::max(0.0, s[2]), std::max(0.0, s[0]));
      bary = w / w.sum();
    }
    return best > -1e-12 && std::isfinite(bary[0]);
  }

  // The source point at sphere point y and (if asked) its derivative in y.
  bool at(const Vec3& y, std::uint32_t& hint, Vec3& out, Eigen::Matrix3d* derivative = nullptr) const {
    Vec3 b = Vec3::Zero();
    if (!locate(y, hint, b)) return false;
    const auto& c = corners_[hint];
    out = b[0] * p_[c[0].idx()] + b[1] * p_[c[1].idx()] + b[2] * p_[c[2].idx()];
    if (derivative) {
      const Vec3 &a = x_[c[0].idx()], &bb = x_[c[1].idx()], &q = x_[c[2].idx()];
      const std::array<Vec3, 3> grad{bb.cross(q), q.cross(a), a.cross(bb)};
      const Vec3 weights(y.dot(grad[0]), y.dot(grad[1]), y.dot(grad[2]));
      const double sum = weights.sum();
      const Vec3 gsum = grad[0] + grad[1] + grad[2];
      derivative->setZero();
      for (std::size_t k = 0; k < 3; ++k)
        *derivative += p_[c[k].idx()] * ((grad[k] * sum - weights[static_cast<Eigen::Index>(k)] * gsum) / (sum * sum)).transpose();
    }
    return true;
  }

 private:
  static constexpr std::size_t kGrid = 24;
  static std::size_t cell(const Vec3& d) {
    int axis = 0;
    for (int i = 1; i < 3; ++i)
      if (std::abs(d[i]) > std::abs(d[axis])) axis = i;
    const double m = std::abs(d[axis]);
    const double u = d[(axis + 1) % 3] / m, v = d[(axis + 2) % 3] / m;
    auto idx = [](double t) { return std::min(kGrid - 1, static_cast<std::size_t>(std::max(0.0, (t + 1) / 2 * kGrid))); };
    return ((static_cast<std::size_t>(axis) * 2 + (d[axis] < 0 ? 1 : 0)) * kGrid + idx(u)) * kGrid + idx(v);
  }
  std::vector<std::array<Vertex, 3>> corners_;
  std::vector<Vec3> x_, p_;
  std::vector<std::array<std::uint32_t, 3>> across_;
  std::vector<std::uint32_t> grid_;
};

// --- 2 and 4. one mesh moving on the sphere --------------------------------------------------


class SphereMover {
 public:
  SphereMover(const Mesh& m, std::vector<Vec3> x) : corners_(face_corners(m)), x_(std::move(x)) {
    const double area = surface_area(m);
    self_ = rest_shapes(m, corners_, std::sqrt(4 * std::numbers::pi / area));
    onto_rest_ = rest_shapes(m, corners_, std::sqrt(1 / area));
    self_total_ = self_.total_area();
    hint_.assign(x_.size(), UINT32_MAX);
  }

  // Measure against `onto` from now on (nullptr: the sphere itself). False when an image
  // cannot be found; the energy may be infinite (a triangle too thin for double precision).
  bool aim(const SourceSphere* onto) {
    onto_ = onto;
    image_.resize(x_.size());
    if (onto_ && !images(x_, image_, hint_)) return false;
    energy_ = energy_at(x_, image_);
    return true;
  }

  double energy() const { return energy_; }
  double map_energy() const {
    double e = 0;
    for (std::size_t f = 0; f < corners_.size(); ++f) e += onto_rest_.area[f] * face_energy(onto_rest_, f, corner(image_, f, 0), corner(image_, f, 1), corner(image_, f, 2));
    return e;
  }
  const std::vector<Vec3>& positions() const { return x_; }
  std::size_t turned() const {
    std::size_t bad = 0;
    for (const auto& c : corners_) bad += det3(x_[c[0].idx()], x_[c[1].idx()], x_[c[2].idx()]) > 0 ? 0 : 1;
    return bad;
  }
  // The rotation taking this mesh's sphere onto the source's: images are located at frame * x.
  // The positions themselves are not turned (rounding them could turn a tiny triangle over).
  void turn(const Eigen::Matrix3d& r) {
    frame_ = r;
    hint_.assign(x_.size(), UINT32_MAX);
  }
  const Eigen::Matrix3d& frame() const { return frame_; }

  // Pins: each target vertex pulled by weight |x - goal|^2 onto its goal (a point of the source's
  // sphere, in the source's frame) while the map is measured (aim at a source).
  void pin(std::vector<std::pair<std::uint32_t, Vec3>> pins, double weight) {
    pins_ = std::move(pins);
    pin_weight_ = weight;
    if (onto_) energy_ = energy_at(x_, image_);
  }
  // The largest angle between a pinned vertex's image and its goal.
  double pin_residual() const {
    double worst = 0;
    for (const auto& [v, goal] : pins_) worst = std::max(worst, std::atan2((frame_ * x_[v]).cross(goal).norm(), (frame_ * x_[v]).dot(goal)));
    return worst;
  }
  // The pins held where they are now (their goals moved to their present images).
  void hold_pins() {
    for (auto& [v, goal] : pins_) goal = frame_ * x_[v];
    if (onto_) energy_ = energy_at(x_, image_);
  }

  // Every vertex moved by one smooth field on the sphere that takes each pinned vertex to
  // `goals[i]` (in the source's frame): a Gaussian of the angle (width `width`) interpolating the
  // pins' exponential-map offsets, applied through the exponential map, scaled down until no
  // triangle turns over. Returns the share of the way done (0 when nothing could move).
  double drag(const std::vector<Vec3>& goals, double width) {
    const std::size_t k = pins_.size();
    auto angle = [](const Vec3& a, const Vec3& b) { return std::atan2(a.cross(b).norm(), a.dot(b)); };
    auto log_map = [&](const Vec3& x, const Vec3& y) {  // the tangent vector at x pointing to y, of length their angle
      const Vec3 t = y - y.dot(x) * x;
      const double n = t.norm();
      return n > 0 ? Vec3(angle(x, y) / n * t) : Vec3(Vec3::Zero());
    };
    Eigen::MatrixXd kernel(k, k), offsets(k, 3);
    for (std::size_t i = 0; i < k; ++i) {
      const Vec3& a = x_[pins_[i].first];
      offsets.row(static_cast<Eigen::Index>(i)) = log_map(a, frame_.transpose() * goals[i]).transpose();
      for (std::size_t j = 0; j < k; ++j)
        kernel(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = std::exp(-std::pow(angle(a, x_[pins_[j].first]) / width, 2));
    }
    const Eigen::MatrixXd weights = kernel.ldlt().solve(offsets);
    std::vector<Vec3> field(x_.size());
    for (std::size_t v = 0; v < x_.size(); ++v) {
      Vec3 d = Vec3::Zero();
      for (std::size_t i = 0; i < k; ++i)
        d += std::exp(-std::pow(angle(x_[v], x_[pins_[i].first]) / width, 2)) * weights.row(static_cast<Eigen::Index>(i)).transpose();
      field[v] = d - d.dot(x_[v]) * x_[v];
    }
    for (std::size_t i = 0; i < k; ++i) field[pins_[i].first] = offsets.row(static_cast<Eigen::Index>(i)).transpose();
    for (double share = std::min(1.0, 0.9 * turn_bound(field)); share > 1e-6; share /= 2) {
      std::vector<Vec3> x(x_.size());
      for (std::size_t v = 0; v < x_.size(); ++v) {
        const double n = share * field[v].norm();
        x[v] = n > 0 ? Vec3(std::cos(n) * x_[v] + std::sin(n) / field[v].norm() * field[v]) : x_[v];
        if (share == 1.0 && n > 0) x[v].normalize();
      }
      bool turned = false;
      for (const auto& c : corners_) turned = turned || !(det3(x[c[0].idx()], x[c[1].idx()], x[c[2].idx()]) > 0);
      if (turned) continue;
      std::vector<Vec3> image(x.size());
      std::vector<std::uint32_t> hint = hint_;
      if (onto_ && !images(x, image, hint)) continue;
      x_ = std::move(x);
      image_ = std::move(image);
      hint_ = std::move(hint);
      energy_ = energy_at(x_, image_);
      return share;
    }
    return 0;
  }

  // Each pinned vertex put exactly onto its goal (seen in this mesh's frame); false, nothing
  // changed, when that would turn one of its triangles over or an image cannot be found.
  bool snap_pins() {
    std::vector<Vec3> x = x_;
    for (const auto& [v, goal] : pins_) x[v] = (frame_.transpose() * goal).normalized();
    for (const auto& c : corners_)
      if (!(det3(x[c[0].idx()], x[c[1].idx()], x[c[2].idx()]) > 0)) return false;
    std::vector<Vec3> image(x.size());
    std::vector<std::uint32_t> hint = hint_;
    if (onto_ && !images(x, image, hint)) return false;
    const double e = energy_at(x, image);
    if (!std::isfinite(e)) return false;
    x_ = std::move(x);
    image_ = std::move(image);
    hint_ = std::move(hint);
    energy_ = e;
    return true;
  }

  // Capped map energy of some target faces (a cheap look at a rotation).
  double sampled_energy(const Eigen::Matrix3d& r, const std::vector<std::size_t>& faces, std::vector<std::uint32_t>& hint) const {
    double sum = 0, weight = 0;
    for (std::size_t f : faces) {
      std::array<Point3, 3> y;
      bool ok = true;
      for (std::size_t k = 0; k < 3 && ok; ++k) {
        Vec3 q = Vec3::Zero();
        const std::uint32_t v = corners_[f][k].idx();
        ok = onto_->at(r * frame_ * x_[v], hint[v], q);
        y[k] = point(q);
      }
      const double e = ok ? face_energy(onto_rest_, f, y[0], y[1], y[2]) : kCap;
      sum += onto_rest_.area[f] * std::min(kCap, std::isfinite(e) ? e : kCap);
      weight += onto_rest_.area[f];
    }
    return sum / weight;
  }
  std::size_t faces() const { return corners_.size(); }

  // Evening only: where a step cannot lower the energy (a vertex just placed beside another
  // leaves thin triangles the step's direction runs into), each vertex of the worst stars in
  // turn tries places towards its neighbours and their mean, keeping the best that lowers its
  // star's energy without turning a triangle over. False when nothing got better.
  bool polish() {
    if (onto_) return false;
    if (star_.empty()) {
      star_.resize(x_.size());
      for (std::size_t f = 0; f < corners_.size(); ++f)
        for (Vertex v : corners_[f]) star_[v.idx()].push_back(static_cast<std::uint32_t>(f));
    }
    auto star_energy = [&](std::size_t v) {
      double e = 0;
      for (std::uint32_t f : star_[v]) {
        const auto& c = corners_[f];
        if (!(det3(x_[c[0].idx()], x_[c[1].idx()], x_[c[2].idx()]) > 0)) return std::numeric_limits<double>::infinity();
        e += self_.area[f] * self_energy(x_, f);
      }
      return e;
    };
    std::vector<std::pair<double, std::size_t>> worst;
    for (std::size_t v = 0; v < x_.size(); ++v) {
      double mean = star_energy(v), area = 0;
      for (std::uint32_t f : star_[v]) area += self_.area[f];
      worst.emplace_back(-mean / std::max(1e-300, area), v);
    }
    std::sort(worst.begin(), worst.end());
    worst.resize(std::max<std::size_t>(1, worst.size() / 10));
    bool better = false;
    for (const auto& [key, v] : worst) {
      const Vec3 old = x_[v];
      double best = star_energy(v);
      Vec3 best_at = old, mean = Vec3::Zero();
      // the ring's vertices once each (every one is in two star faces), then their mean
      std::vector<std::uint32_t> seen;
      std::vector<Vec3> ring;
      for (std::uint32_t f : star_[v])
        for (Vertex w : corners_[f])
          if (w.idx() != v) {
            mean += x_[w.idx()];
            if (std::find(seen.begin(), seen.end(), w.idx()) != seen.end()) continue;
            seen.push_back(w.idx());
            ring.push_back(x_[w.idx()]);
          }
      ring.push_back(mean.normalized());
      for (const Vec3& w : ring)
        for (double share : {0.5, 0.25, 0.1, 0.03}) {
          x_[v] = ((1 - share) * old + share * w).normalized();
          const double e = star_energy(v);
          if (e < best) {
            best = e;
            best_at = x_[v];
          }
        }
      x_[v] = best_at;
      better = better || best_at != old;
    }
    energy_ = energy_at(x_, image_);
    return better;
  }

  bool step() {
    const std::size_t n = x_.size();
    step_.begin(n);
    std::vector<Mat32> basis(n);
    for (std::size_t v = 0; v < n; ++v) basis[v] = tangent_basis(x_[v]);
    std::vector<Mat32> image_basis(onto_ ? n : 0);
    if (onto_)
      for (std::size_t v = 0; v < n; ++v) {
        Vec3 q;
        Eigen::Matrix3d d;
        if (!onto_->at(frame_ * x_[v], hint_[v], q, &d)) return false;
        image_basis[v] = d * frame_ * basis[v];
      }
    for (std::size_t f = 0; f < corners_.size(); ++f) {
      const auto& cv = corners_[f];
      std::array<Eigen::Vector3d, 3> y;
      std::array<Mat32, 3> dy;
      // the triangle seen from the centre on the plane tangent at its centroid (gnomonic):
      // it flattens to a segment exactly when it turns over on the sphere, a barrier the chord
      // triangle lacks (a long thin triangle can lie flat along a great circle)
      const Vec3 c = (x_[cv[0].idx()] + x_[cv[1].idx()] + x_[cv[2].idx()]).normalized();
      for (std::size_t k = 0; k < 3; ++k) {
        const Vec3& p = x_[cv[k].idx()];
        const double h = p.dot(c);
        y[k] = p / h;
        dy[k] = ((Eigen::Matrix3d::Identity() - p * c.transpose() / h) / h) * basis[cv[k].idx()];
      }
      if (!step_.add(cv, self_, f, y, dy, (onto_ ? kParameterizationWeight : 1.0) / self_total_)) return false;
      if (!onto_) continue;
      for (std::size_t k = 0; k < 3; ++k) {
        y[k] = image_[cv[k].idx()];
        dy[k] = image_basis[cv[k].idx()];
      }
      if (!step_.add(cv, onto_rest_, f, y, dy, 1.0)) return false;
    }
    if (onto_)
      for (const auto& [v, goal] : pins_) step_.add_anchor(Vertex(v), x_[v], basis[v], frame_.transpose() * goal, pin_weight_);
    Eigen::VectorXd solution;
    if (!step_.solve(solution)) return false;
    std::vector<Vec3> d(n);
    for (std::size_t v = 0; v < n; ++v) d[v] = basis[v] * solution.segment<2>(static_cast<Eigen::Index>(2 * v));
    double alpha = std::min(1.0, 0.8 * turn_bound(d));
    for (int halvings = 0; halvings < 20; ++halvings, alpha /= 2) {
      std::vector<Vec3> x(n);
      for (std::size_t v = 0; v < n; ++v) x[v] = (x_[v] + alpha * d[v]).normalized();
      std::vector<Vec3> image(n);
      std::vector<std::uint32_t> hint = hint_;
      if (onto_ && !images(x, image, hint)) continue;
      const double e = energy_at(x, image);
      if (!(e < energy_)) continue;
      x_ = std::move(x);
      image_ = std::move(image);
      hint_ = std::move(hint);
      energy_ = e;
      return true;
    }
    return false;
  }

 private:
  static constexpr double kCap = 50;
  static Point3 corner(const std::vector<Vec3>& at, const std::array<Vertex, 3>& c, std::size_t k) { return point(at[c[k].idx()]); }
  Point3 corner(const std::vector<Vec3>& at, std::size_t f, std::size_t k) const { return corner(at, corners_[f], k); }

  // Face f's own energy: its rest triangle onto its gnomonic image at its centroid.
  double self_energy(const std::vector<Vec3>& x, std::size_t f) const {
    const auto& c = corners_[f];
    const Vec3 centre = (x[c[0].idx()] + x[c[1].idx()] + x[c[2].idx()]).normalized();
    std::array<Point3, 3> y;
    for (std::size_t k = 0; k < 3; ++k) y[k] = point(x[c[k].idx()] / x[c[k].idx()].dot(centre));
    return face_energy(self_, f, y[0], y[1], y[2]);
  }

  bool images(const std::vector<Vec3>& x, std::vector<Vec3>& image, std::vector<std::uint32_t>& hint) const {
    for (std::size_t v = 0; v < x.size(); ++v)
      if (!onto_->at(frame_ * x[v], hint[v], image[v])) return false;
    return true;
  }

  double energy_at(const std::vector<Vec3>& x, const std::vector<Vec3>& image) const {
    double self = 0, onto = 0;
    for (std::size_t f = 0; f < corners_.size(); ++f) {
      const auto& c = corners_[f];
      if (!(det3(x[c[0].idx()], x[c[1].idx()], x[c[2].idx()]) > 0)) return std::numeric_limits<double>::infinity();
      self += self_.area[f] * self_energy(x, f);
      if (onto_) onto += onto_rest_.area[f] * face_energy(onto_rest_, f, corner(image, c, 0), corner(image, c, 1), corner(image, c, 2));
    }
    if (!onto_) return self / self_total_;
    double pull = 0;
    for (const auto& [v, goal] : pins_) pull += (x[v] - frame_.transpose() * goal).squaredNorm();
    return onto + kParameterizationWeight * self / self_total_ + pin_weight_ * pull;
  }

  // The largest step before a triangle turns over on the sphere: det(x + t d) is a cubic in t
  // (normalizing scales each corner by a positive factor, which keeps the sign); its first
  // positive root, found by sampling and bisection.
  double turn_bound(const std::vector<Vec3>& d) const {
    double bound = std::numeric_limits<double>::infinity();
    for (const auto& c : corners_) {
      const Vec3 &a0 = x_[c[0].idx()], &a1 = x_[c[1].idx()], &a2 = x_[c[2].idx()];
      const Vec3 &b0 = d[c[0].idx()], &b1 = d[c[1].idx()], &b2 = d[c[2].idx()];
      const double k0 = det3(a0, a1, a2), k1 = det3(b0, a1, a2) + det3(a0, b1, a2) + det3(a0, a1, b2),
                   k2 = det3(a0, b1, b2) + det3(b0, a1, b2) + det3(b0, b1, a2), k3 = det3(b0, b1, b2);
      auto at = [&](double t) { return k0 + t * (k1 + t * (k2 + t * k3)); };
      constexpr int kSamples = 16;
      double lo = 0;
      for (int i = 1; i <= kSamples; ++i) {
        const double t = 2.0 * i / kSamples;
        if (at(t) > 0) {
          lo = t;
          continue;
        }
        double hi = t;
        for (int it = 0; it < 30; ++it) {
          const double mid = (lo + hi) / 2;
          (at(mid) > 0 ? lo : hi) = mid;
        }
        bound = std::min(bound, lo);
        break;
      }
    }
    return bound;
  }

  std::vector<std::array<Vertex, 3>> corners_;
  std::vector<Vec3> x_, image_;
  std::vector<std::uint32_t> hint_;
  RestShapes self_, onto_rest_;
  double self_total_ = 1;
  const SourceSphere* onto_ = nullptr;
  double energy_ = 0;
  std::vector<std::pair<std::uint32_t, Vec3>> pins_;
  double pin_weight_ = 0;
  Eigen::Matrix3d frame_ = Eigen::Matrix3d::Identity();
  LocalGlobalStep step_;
  std::vector<std::vector<std::uint32_t>> star_;  // faces per vertex (polish)
};

// Steps until one fails or three in a row lower the energy by less than `tolerance` of it (a
// step held short by a triangle about to turn over is not yet the minimum).
int iterate(SphereMover& r, int max_iterations, double tolerance) {
  int done = 0;
  for (int small = 0; done < max_iterations && small < 3;) {
    mesh::check_interrupt();
    const double before = r.energy();
    if (!r.step() && !r.polish()) break;
    ++done;
    small = before - r.energy() < tolerance * before ? small + 1 : 0;
  }
  return done;
}

// Local-global steps per level of the coarse-to-fine embedding (the finest is evened by the caller).
constexpr int kLevelIterations = 30;

// Coarse to fine first, evened at every level (no crowding, and a few times faster than trying
// poles); stereographic projection where a vertex finds no place (not seen on a valid mesh).
Spherical initial_sphere(const Mesh& m, int side) {
  const EvenSphere even = [](const Mesh& level, const std::vector<std::uint32_t>&, std::vector<Vec3>& x) {
    SphereMover mover(level, x);
    mover.aim(nullptr);
    iterate(mover, kLevelIterations, 1e-4);
    x = mover.positions();
  };
  if (std::optional<std::vector<Vec3>> x = progressive_sphere(m, even)) return Spherical{std::move(*x), 0};
  if (std::optional<Spherical> s = stereographic_sphere(m)) return std::move(*s);
  throw SphereError(std::string("sphere: no embedding of the ") + (side == 0 ? "source" : "target") +
                           " on the sphere without a triangle turned over (neither built up coarse to fine nor projected)", side);
}

// --- 3. rotations ------------------------------------------------------------------------------

Eigen::Matrix3d axis_angle(const Vec3& axis, double angle) { return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix(); }

// Rotations covering SO(3): where the pole goes (Fibonacci points) times turns about it.
std::vector<Eigen::Matrix3d> rotation_cover(int poles, int turns) {
  std::vector<Eigen::Matrix3d> out;
  const double golden = std::numbers::pi * (3 - std::sqrt(5.0));
  for (int i = 0; i < poles; ++i) {
    const double z = 1 - 2 * (i + 0.5) / poles, r = std::sqrt(1 - z * z);
    const Vec3 pole(r * std::cos(golden * i), r * std::sin(golden * i), z);
    const Vec3 axis = Vec3(0, 0, 1).cross(pole);
    const Eigen::Matrix3d to = axis.norm() < 1e-12 ? Eigen::Matrix3d::Identity() : axis_angle(axis, std::acos(std::clamp(pole[2], -1.0, 1.0)));
    for (int k = 0; k < turns; ++k) out.push_back(axis_angle(pole, 2 * std::numbers::pi * k / turns) * to);
  }
  return out;
}

double rotation_angle(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return std::acos(std::clamp(((a.transpose() * b).trace() - 1) / 2, -1.0, 1.0));
}

// --- 5. cutting along a tetrahedron ----------------------------------------------------------

// The tetrahedron: corner 0 the apex, 1..3 the others; its edges' planes through the centre.
struct Tetrahedron {
  std::array<Vec3, 4> corner;
  std::array<std::array<int, 2>, 6> edge{{{0, 1}, {0, 2}, {0, 3}, {1, 2}, {2, 3}, {3, 1}}};  // 0..2: the seams
  int edge_of(int a, int b) const {
    for (int e = 0; e < 6; ++e)
      if ((edge[static_cast<std::size_t>(e)][0] == a && edge[static_cast<std::size_t>(e)][1] == b) ||
          (edge[static_cast<std::size_t>(e)][0] == b && edge[static_cast<std::size_t>(e)][1] == a))
        return e;
    return -1;
  }
  // The corner two edges share (-1 when none).
  int shared(int e, int f) const {
    for (int a : edge[static_cast<std::size_t>(e)])
      for (int b : edge[static_cast<std::size_t>(f)])
        if (a == b) return a;
    return -1;
  }
};

// A vertex of a face's piece: a face corner, where a face edge crosses a tetrahedron edge's
// plane, or a tetrahedron corner inside the face.
struct Key {
  int kind = 0;  // 0 corner, 1 crossing, 2 cone
  std::uint32_t a = 0, b = 0;  // corner: a; crossing: the edge a < b; cone: a = tetrahedron corner
  int plane = -1;              // crossing: the tetrahedron edge
  auto tie() const { return std::tie(kind, a, b, plane); }
  bool operator<(const Key& o) const { return tie() < o.tie(); }
  bool operator==(const Key& o) const { return tie() == o.tie(); }
};

class TetrahedronCut {
 public:
  // m is an input mesh: its vertices are their own input locations.
  TetrahedronCut(const Mesh& m, const std::vector<Vec3>& x, const Eigen::Matrix3d& turn)
      : m_(m), x_(x), corners_(face_corners(m)), dom_(param::word_domain({1, -1, 2, -2, 3, -3})),
        net_(dom_.corners, {true, false, true, false, true, false}, turn) {
    // net corners: 0, 2, 4 the apex; 1, 3, 5 tetrahedron corners 1, 2, 3
    tet_.corner = {net_.t(0), net_.t(1), net_.t(3), net_.t(5)};
    for (int e = 0; e < 6; ++e) normal_[static_cast<std::size_t>(e)] = tet_.corner[static_cast<std::size_t>(tet_.edge[static_cast<std::size_t>(e)][0])].cross(tet_.corner[static_cast<std::size_t>(tet_.edge[static_cast<std::size_t>(e)][1])]);
    // each net face's tetrahedron corners and its planes (oriented so the face is on the positive side)
    for (int i = 0; i < 4; ++i) {
      const auto& f = net_.face[static_cast<std::size_t>(i)];
      for (int k = 0; k < 3; ++k) region_corner_[static_cast<std::size_t>(i)][static_cast<std::size_t>(k)] = tetra_corner_of(f[static_cast<std::size_t>(k)]);
    }
  }

  // Vertex v (of the input mesh, off the seams) goes exactly to `at` on the hexagon instead of
  // its own central projection (a pinned point: its partner's place, a rounding away).
  void prescribe(std::uint32_t v, const exact::Point2& at) { prescribed_[v] = at; }

  std::optional<param::DiskEmbedding> run(std::string& problem) {
    auto fail = [&](const std::string& why) {
      problem = why;
      return std::nullopt;
    };
    // Nothing may sit on or next to the tetrahedron's planes, corners or crossings.
    for (const Vec3& p : x_)
      for (const Vec3& n : normal_)
        if (std::abs(n.dot(p)) < 1e-9) return fail("a vertex lies on a cut plane");
    std::vector<std::array<std::uint32_t, 3>> triangles;
    std::vector<int> triangle_region;
    for (std::size_t f = 0; f < corners_.size(); ++f)
      for (int r = 0; r < 4; ++r) {
        std::vector<Key> piece;
        if (!clip(f, r, piece)) return fail("a piece of a triangle is degenerate");
        if (piece.size() < 3) continue;
        std::vector<std::uint32_t> ids;
        for (const Key& k : piece) ids.push_back(id_of(k, f));
        for (std::size_t i = 1; i + 1 < ids.size(); ++i) {
          triangles.push_back({ids[0], ids[i], ids[i + 1]});
          triangle_region.push_back(r);
        }
      }
    if (!problem_.empty()) return fail(problem_);
    mesh::BuiltMesh built = mesh::build_manifold_mesh(points_, triangles);
    if (!built.ok()) return fail("the refined surface is not a surface: " + built.problem);
    param::SlicedSurface sliced;
    sliced.surface = std::move(built.mesh);
    const Mesh& rs = sliced.surface;
    std::vector<char> cut(rs.number_of_edges(), 0);
    for (Mesh::Edge_index e : rs.edges()) {
      const std::uint32_t a = rs.vertex(e, 0).idx(), b = rs.vertex(e, 1).idx();
      for (int s = 0; s < 3; ++s) cut[e.idx()] = cut[e.idx()] || (key_on_plane(keys_[a], s) && key_on_plane(keys_[b], s));
    }
    sliced.disk = topology::cut_along_edges(rs, cut);
    const Mesh& disk = sliced.disk.mesh;
    if (disk.number_of_faces() != triangles.size()) return fail("the cut lost faces");
    std::vector<exact::Point2> uv(disk.number_of_vertices());
    std::vector<int> region(disk.number_of_vertices(), -1);
    for (Face f : disk.faces())
      for (Vertex d : disk.vertices_around_face(disk.halfedge(f))) region[d.idx()] = triangle_region[f.idx()];
    std::vector<std::vector<std::pair<std::int64_t, Vertex>>> along(6);
    std::array<Vertex, 6> corner_copy;
    corner_copy.fill(Mesh::null_vertex());
    for (Vertex d : disk.vertices()) {
      const int r = region[d.idx()];
      if (r < 0) return fail("a disk vertex belongs to no face");
      const std::uint32_t v = sliced.disk.original_vertex[d.idx()].idx();
      const Key& key = keys_[v];
      const Vec3 p = sphere_[v];
      if (key.kind == 2) {  // a tetrahedron corner: a polygon corner
        const int t = static_cast<int>(key.a);
        int k = -1;
        for (int i = 0; i < 3; ++i) {
          const int hc = net_.face[static_cast<std::size_t>(r)][static_cast<std::size_t>(i)];
          if (tetra_corner_of(hc) == t) k = hc;
        }
        if (k < 0 || corner_copy[static_cast<std::size_t>(k)] != Mesh::null_vertex()) return fail("a polygon corner has no single copy");
        corner_copy[static_cast<std::size_t>(k)] = d;
        uv[d.idx()] = dom_.corners[static_cast<std::size_t>(k)];
        along[static_cast<std::size_t>(k)].emplace_back(0, d);
        continue;
      }
      if (key.kind == 1 && key.plane < 3 && disk.is_border(d)) {  // on a seam
        const int side = seam_side(r, key.plane);
        if (side < 0) return fail("a seam vertex lies off its face");
        const std::int64_t j = side % 2 == 0 ? parameter_[v] : param::kParameterOne - parameter_[v];
        uv[d.idx()] = dom_.side_point(static_cast<std::size_t>(side), j);
        along[static_cast<std::size_t>(side)].emplace_back(j, d);
        continue;
      }
      if (disk.is_border(d)) return fail("a vertex off the seams is on the border");
      const auto given = prescribed_.find(v);
      uv[d.idx()] = given != prescribed_.end() ? given->second : net_.to_hexagon(r, p);
    }
    sliced.sides.resize(6);
    for (std::size_t k = 0; k < 6; ++k) {
      if (corner_copy[k] == Mesh::null_vertex()) return fail("a polygon corner has no copy");
      std::sort(along[k].begin(), along[k].end());
      param::DiskSide& side = sliced.sides[k];
      side.letter = dom_.letters[k];
      side.loop = static_cast<std::size_t>(std::abs(side.letter) - 1);
      side.forward = side.letter > 0;
      for (const auto& [t, d] : along[k]) {
        if (!side.parameters.empty() && side.parameters.back() >= t) return fail("two seam vertices share a side parameter");
        side.vertices.push_back(d);
        side.parameters.push_back(t);
      }
      side.vertices.push_back(corner_copy[(k + 1) % 6]);
      side.parameters.push_back(param::kParameterOne);
    }
    sliced.loops.resize(3);
    for (const param::DiskSide& side : sliced.sides) {
      if (!side.forward) continue;
      topology::Loop loop;
      for (std::size_t i = 0; i + 1 < side.vertices.size(); ++i) {
        const Halfedge h = rs.halfedge(sliced.disk.original_vertex[side.vertices[i].idx()], sliced.disk.original_vertex[side.vertices[i + 1].idx()]);
        if (h == Mesh::null_halfedge()) return fail("a seam is not an edge path");
        loop.push_back(h);
      }
      sliced.loops[side.loop] = std::move(loop);
    }
    sliced.input_location = std::move(refined_location_);
    sliced.base = sliced.disk.original_vertex[corner_copy[0].idx()];
    sliced.word = dom_.letters;
    param::DiskEmbedding e;
    e.sliced = std::move(sliced);
    e.domain = dom_;
    e.uv = std::move(uv);
    e.border = param::border_places(e.sliced);
    e.certificate = exact::certify_embedding(e.planar(), dom_.corners, param::boundary_constraints(e.sliced));
    if (!e.certificate.valid()) return fail("the cut embedding failed its certificate: " + e.certificate.describe());
    return e;
  }

 private:
  int tetra_corner_of(int hexagon_corner) const { return hexagon_corner % 2 == 0 ? 0 : (hexagon_corner + 1) / 2; }
  // The hexagon side a seam (tetrahedron edge 0..2, apex to corner s + 1) has in face r.
  int seam_side(int r, int seam) const {
    const auto& f = net_.face[static_cast<std::size_t>(r)];
    for (int i = 0; i < 3; ++i) {
      const int a = f[static_cast<std::size_t>(i)], b = f[static_cast<std::size_t>((i + 1) % 3)];
      if ((b - a + 6) % 6 != 1) continue;  // a long diagonal: a fold
      if (tet_.edge_of(tetra_corner_of(a), tetra_corner_of(b)) == seam) return a;
    }
    return -1;
  }

  // Whether a key lies on a tetrahedron edge's plane by construction.
  bool key_on_plane(const Key& k, int plane) const {
    if (k.kind == 1) return k.plane == plane;
    if (k.kind == 2) {
      const auto& e = tet_.edge[static_cast<std::size_t>(plane)];
      return e[0] == static_cast<int>(k.a) || e[1] == static_cast<int>(k.a);
    }
    return false;
  }
  // Whether a key lies on the face edge u w.
  static bool on_edge(const Key& k, std::uint32_t u, std::uint32_t w) {
    if (k.kind == 0) return k.a == u || k.a == w;
    if (k.kind == 1) return k.a == std::min(u, w) && k.b == std::max(u, w);
    return false;
  }

  // The crossing's parameter along u -> w (u < w) on plane `plane`.
  double crossing_t(std::uint32_t u, std::uint32_t w, int plane) const {
    const Vec3& n = normal_[static_cast<std::size_t>(plane)];
    const double su = n.dot(x_[u]), sw = n.dot(x_[w]);
    return su / (su - sw);
  }
  // A key's point in face f's chord plane (corner, crossing, or a tetrahedron corner's ray there).
  Vec3 chord_point(const Key& k, std::size_t f) const {
    if (k.kind == 0) return x_[k.a];
    if (k.kind == 1) {
      const double t = crossing_t(k.a, k.b, k.plane);
      return (1 - t) * x_[k.a] + t * x_[k.b];
    }
    const auto& c = corners_[f];
    const Vec3 &a = x_[c[0].idx()], &b = x_[c[1].idx()], &q = x_[c[2].idx()];
    const Vec3 n = (b - a).cross(q - a);
    const Vec3& t = tet_.corner[k.a];
    return t * (n.dot(a) / n.dot(t));
  }

  // Sutherland-Hodgman of face f's chord triangle against face r's three planes, with keys.
  bool clip(std::size_t f, int r, std::vector<Key>& piece) const {
    const auto& c = corners_[f];
    piece.clear();
    for (std::size_t k = 0; k < 3; ++k) piece.push_back({0, c[k].idx(), 0, -1});
    const auto& rc = region_corner_[static_cast<std::size_t>(r)];
    for (int i = 0; i < 3 && !piece.empty(); ++i) {
      const int a = rc[static_cast<std::size_t>(i)], b = rc[static_cast<std::size_t>((i + 1) % 3)];
      const int plane = tet_.edge_of(a, b);
      const double sign = tet_.edge[static_cast<std::size_t>(plane)][0] == a ? 1.0 : -1.0;  // face r on the positive side
      const Vec3 n = sign * normal_[static_cast<std::size_t>(plane)];
      std::vector<int> side(piece.size());
      for (std::size_t j = 0; j < piece.size(); ++j) {
        if (key_on_plane(piece[j], plane)) {
          side[j] = 0;
          continue;
        }
        const double s = n.dot(chord_point(piece[j], f));
        if (std::abs(s) < 1e-12) return false;
        side[j] = s > 0 ? 1 : -1;
      }
      std::vector<Key> out;
      for (std::size_t j = 0; j < piece.size(); ++j) {
        const std::size_t next = (j + 1) % piece.size();
        if (side[j] >= 0) out.push_back(piece[j]);
        if (side[j] * side[next] >= 0) continue;
        // where segment j -> next meets the plane: on a face edge, a crossing; on an earlier
        // plane, the tetrahedron corner the two planes share
        const Key &p = piece[j], &q = piece[next];
        bool placed = false;
        for (std::size_t e = 0; e < 3 && !placed; ++e) {
          const std::uint32_t u = c[e].idx(), w = c[(e + 1) % 3].idx();
          if (on_edge(p, u, w) && on_edge(q, u, w)) {
            out.push_back({1, std::min(u, w), std::max(u, w), plane});
            placed = true;
          }
        }
        for (int m = 0; m < 6 && !placed; ++m)
          if (m != plane && key_on_plane(p, m) && key_on_plane(q, m)) {
            const int t = tet_.shared(m, plane);
            if (t < 0) return false;
            out.push_back({2, static_cast<std::uint32_t>(t), 0, -1});
            placed = true;
          }
        if (!placed) return false;
      }
      piece = std::move(out);
    }
    // a piece with a repeated key is degenerate
    for (std::size_t j = 0; j < piece.size(); ++j)
      if (piece[j] == piece[(j + 1) % piece.size()]) return false;
    return true;
  }

  std::uint32_t id_of(const Key& k, std::size_t f) {
    if (keys_.empty()) {
      for (Vertex v : m_.vertices()) {
        keys_.push_back({0, v.idx(), 0, -1});
        points_.push_back(m_.point(v));
        sphere_.push_back(x_[v.idx()]);
        parameter_.push_back(0);
        refined_location_.push_back({{v, 1.0}});
      }
    }
    if (k.kind == 0) return k.a;
    const auto it = index_.find(k);
    if (it != index_.end()) return it->second;
    const std::uint32_t id = static_cast<std::uint32_t>(points_.size());
    index_[k] = id;
    keys_.push_back(k);
    Location loc;
    auto add = [&](std::uint32_t v, double w) { loc.emplace_back(Vertex(v), w); };
    if (k.kind == 1) {
      const double t = crossing_t(k.a, k.b, k.plane);
      if (!(t > 1e-9 && t < 1 - 1e-9)) problem_ = "a crossing lies at a vertex";
      const Point3 &pa = m_.point(Vertex(k.a)), &pb = m_.point(Vertex(k.b));
      points_.push_back(Point3((1 - t) * pa.x() + t * pb.x(), (1 - t) * pa.y() + t * pb.y(), (1 - t) * pa.z() + t * pb.z()));
      add(k.a, 1 - t);
      add(k.b, t);
      sphere_.push_back(((1 - t) * x_[k.a] + t * x_[k.b]).normalized());
      std::int64_t j = 0;
      if (k.plane < 3) {  // a seam: its parameter from the apex
        const Vec3 p = sphere_.back();
        const double from_apex = p.cross(tet_.corner[0]).norm(), to_tip = p.cross(tet_.corner[static_cast<std::size_t>(k.plane + 1)]).norm();
        j = std::llround(from_apex / (from_apex + to_tip) * static_cast<double>(param::kParameterOne));
        if (j <= 0 || j >= param::kParameterOne) problem_ = "a seam crossing lies at a corner";
      }
      parameter_.push_back(j);
    } else {
      const auto& c = corners_[f];
      const Vec3& t = tet_.corner[k.a];
      Vec3 b(det3(t, x_[c[1].idx()], x_[c[2].idx()]), det3(x_[c[0].idx()], t, x_[c[2].idx()]), det3(x_[c[0].idx()], x_[c[1].idx()], t));
      b /= b.sum();
      if (b.minCoeff() < 1e-7) problem_ = "a tetrahedron corner lies next to an edge";
      double px = 0, py = 0, pz = 0;
      for (std::size_t i = 0; i < 3; ++i) {
        const Point3& q = m_.point(c[i]);
        px += b[static_cast<Eigen::Index>(i)] * q.x();
        py += b[static_cast<Eigen::Index>(i)] * q.y();
        pz += b[static_cast<Eigen::Index>(i)] * q.z();
        add(c[i].idx(), b[static_cast<Eigen::Index>(i)]);
      }
      points_.push_back(Point3(px, py, pz));
      sphere_.push_back(t);
      parameter_.push_back(0);
    }
    std::sort(loc.begin(), loc.end());  // by input vertex (its corners are distinct)
    refined_location_.push_back(std::move(loc));
    return id;
  }

  const Mesh& m_;
  const std::vector<Vec3>& x_;
  std::vector<std::array<Vertex, 3>> corners_;
  param::PolygonDomain dom_;
  Net net_;
  Tetrahedron tet_;
  std::array<Vec3, 6> normal_;
  std::array<std::array<int, 3>, 4> region_corner_;
  std::map<Key, std::uint32_t> index_;
  std::vector<Key> keys_;
  std::vector<Point3> points_;
  std::vector<Vec3> sphere_;
  std::vector<std::int64_t> parameter_;
  std::vector<Location> refined_location_;
  std::map<std::uint32_t, exact::Point2> prescribed_;
  std::string problem_;
};

// A rotation from a fixed sequence (the same every run): the k-th tetrahedron tried.
Eigen::Matrix3d tetrahedron_turn(std::size_t k) {
  const double a = 0.7 + 1.3 * static_cast<double>(k), b = 0.3 + 2.1 * static_cast<double>(k), c = 1.1 + 0.9 * static_cast<double>(k);
  return axis_angle(Vec3(1, 0, 0), a) * axis_angle(Vec3(0, 1, 0), b) * axis_angle(Vec3(0, 0, 1), c);
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The pull on pinned points while the candidate rotations are relaxed briefly (the map energy is
// about 1 at unit area; a pin a hundredth of a radian off costs 1e-4 of it); drags then take them
// the rest of the way.
constexpr double kPinWeight = 1.0;
// Pins held in place while the map relaxes around them.
constexpr double kHoldWeight = 1e4;
// Relaxation steps between two drags of the pins (the full relaxation follows once they are there).
constexpr int kIterationsPerDrag = 6;

// The rotations the map starts from, with their sampled energies, best first (at most `count`,
// pairwise more than 0.6 rad apart). No pins: a cover of SO(3), judged on sampled target faces,
// the best refined by small turns. One pin: the turns about it that put it onto its partner.
// More: the least-squares fit of the pins (Kabsch), refined by small turns judged by energy
// plus the pins' misfit.
std::vector<std::pair<double, Eigen::Matrix3d>> rotations(const SphereMover& mt, const std::vector<std::pair<std::uint32_t, Vec3>>& goals,
                                                          int count) {
  std::vector<std::size_t> sample;
  const std::size_t stride = std::max<std::size_t>(1, mt.faces() / 1500);
  for (std::size_t f = 0; f < mt.faces(); f += stride) sample.push_back(f);
  std::vector<std::uint32_t> hint(mt.positions().size(), UINT32_MAX);
  auto misfit = [&](const Eigen::Matrix3d& r) {
    double sum = 0;
    for (const auto& [v, goal] : goals) sum += (r * mt.positions()[v] - goal).squaredNorm();
    return sum;
  };
  auto score = [&](const Eigen::Matrix3d& r) {
    std::fill(hint.begin(), hint.end(), UINT32_MAX);
    return mt.sampled_energy(r, sample, hint) + (goals.size() >= 2 ? 10 * misfit(r) : 0.0);
  };
  std::vector<std::pair<double, Eigen::Matrix3d>> scored;
  if (goals.empty()) {
    for (const Eigen::Matrix3d& r : rotation_cover(60, 16)) scored.emplace_back(score(r), r);
  } else if (goals.size() == 1) {
    const Vec3 &a = mt.positions()[goals[0].first], &b = goals[0].second;
    const Eigen::Matrix3d onto = Eigen::Quaterniond::FromTwoVectors(a, b).toRotationMatrix();
    for (int k = 0; k < 64; ++k) {
      const Eigen::Matrix3d r = axis_angle(b, 2 * std::numbers::pi * k / 64) * onto;
      scored.emplace_back(score(r), r);
    }
  } else {
    Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
    for (const auto& [v, goal] : goals) h += mt.positions()[v] * goal.transpose();
    Eigen::JacobiSVD<Eigen::Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d flip = Eigen::Matrix3d::Identity();
    flip(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1 : 1;
    const Eigen::Matrix3d r = svd.matrixV() * flip * svd.matrixU().transpose();
    scored.emplace_back(score(r), r);
  }
  std::sort(scored.begin(), scored.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<std::pair<double, Eigen::Matrix3d>> candidates;
  for (const auto& [e, r] : scored) {
    bool distinct = true;
    for (const auto& c : candidates) distinct = distinct && rotation_angle(c.second, r) > 0.6;
    if (distinct) candidates.emplace_back(e, r);
    if (candidates.size() == static_cast<std::size_t>(std::max(1, count))) break;
  }
  // the axes turned about: all three, or (one pin) only the pin's own, which keeps it in place
  std::vector<Vec3> axes{Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ()};
  if (goals.size() == 1) axes = {goals[0].second};
  for (auto& [e, r] : candidates)
    for (double step = 0.12; step > 0.01; step /= 2)
      for (bool better = true; better;) {
        better = false;
        for (const Vec3& axis : axes)
          for (double sign : {-1.0, 1.0}) {
            const Eigen::Matrix3d q = axis_angle(axis, sign * step) * r;
            const double eq = score(q);
            if (eq < e) {
              e = eq;
              r = q;
              better = true;
            }
          }
      }
  return candidates;
}

// The inverse map's energy: each source triangle against the triangle its corners' images on the
// target span (both at unit area), area weighted, each capped at kInverseCap. It sees what the
// map's own energy (target triangles against their corners' images) cannot: a protrusion of the
// source swallowed inside one target triangle. Infinite when an image cannot be found.
constexpr double kInverseCap = 1e3;
double inverse_energy(const Mesh& source, const std::vector<Vec3>& xs, const Mesh& target, const SphereMover& mt) {
  std::vector<Vec3> xt;  // in the source's frame (only to locate points)
  for (const Vec3& x : mt.positions()) xt.push_back(mt.frame() * x);
  const SourceSphere on_target(target, xt, 1 / std::sqrt(surface_area(target)));
  const std::vector<std::array<Vertex, 3>> corners = face_corners(source);
  const RestShapes rest = rest_shapes(source, corners, std::sqrt(1 / surface_area(source)));
  std::vector<Point3> y(xs.size());
  std::uint32_t hint = UINT32_MAX;
  for (std::size_t v = 0; v < xs.size(); ++v) {
    Vec3 q = Vec3::Zero();
    if (!on_target.at(xs[v], hint, q)) return std::numeric_limits<double>::infinity();
    y[v] = point(q);
  }
  double sum = 0, weight = 0;
  for (std::size_t f = 0; f < corners.size(); ++f) {
    const double e = face_energy(rest, f, y[corners[f][0].idx()], y[corners[f][1].idx()], y[corners[f][2].idx()]);
    sum += rest.area[f] * std::min(kInverseCap, std::isfinite(e) ? e : kInverseCap);
    weight += rest.area[f];
  }
  return sum / weight;
}

// The level at which the target's coarse-to-fine embedding stops evening itself out and becomes
// a map onto the source: its rotation chosen there, every finer level relaxed as a map.
constexpr std::size_t kMapLevelVertices = 1000;

// The target built up coarse to fine as a map onto the source (in the manner of Praun and Hoppe
// 2003): below kMapLevelVertices each level is evened on its own; at the first level above, the
// rotation is chosen (candidates relaxed briefly, the least map energy kept); from then on every
// level is relaxed against the source, so the map's large moves (a leg, a head) are made while
// they involve few vertices. The pins / landmarks pull the level vertices that are already there.
// nullopt when the target is too small for it, or an image cannot be found: the caller then turns
// the target's own evened sphere into place instead.
std::optional<SphereMover> map_coarse_to_fine(const Mesh& target, const SourceSphere& image, const std::vector<std::pair<std::uint32_t, Vec3>>& goals,
                                              double pull, const SphereOptions& options, SphereReport& report) {
  if (target.number_of_vertices() <= kMapLevelVertices * 5 / 4) return std::nullopt;
  std::optional<Eigen::Matrix3d> frame;
  bool failed = false;
  int iterations = 0;
  const EvenSphere even = [&](const Mesh& level, const std::vector<std::uint32_t>& original, std::vector<Vec3>& x) {
    SphereMover mover(level, x);
    auto evened = [&] {
      mover.aim(nullptr);
      iterate(mover, kLevelIterations, 1e-4);
      x = mover.positions();
    };
    if (failed || (!frame && level.number_of_vertices() < kMapLevelVertices)) return evened();
    std::vector<std::uint32_t> at(target.number_of_vertices(), UINT32_MAX);
    for (std::size_t i = 0; i < original.size(); ++i) at[original[i]] = static_cast<std::uint32_t>(i);
    std::vector<std::pair<std::uint32_t, Vec3>> level_goals;
    for (const auto& [v, goal] : goals)
      if (at[v] != UINT32_MAX) level_goals.emplace_back(at[v], goal);
    if (!frame) {
      evened();
      if (!mover.aim(&image)) {
        failed = true;
        return;
      }
      std::optional<SphereMover> pick;
      for (const auto& [e, r] : rotations(mover, {}, options.rotation_candidates)) {
        SphereMover trial = mover;
        trial.turn(r);
        trial.pin(level_goals, pull);
        if (!trial.aim(&image)) continue;
        iterations += iterate(trial, kLevelIterations, options.tolerance);
        if (!pick || trial.map_energy() < pick->map_energy()) pick = std::move(trial);
      }
      if (!pick) {
        failed = true;
        return;
      }
      frame = pick->frame();
      x = pick->positions();
      return;
    }
    mover.turn(*frame);
    mover.pin(level_goals, pull);
    if (!mover.aim(&image)) {
      failed = true;
      return evened();
    }
    iterations += iterate(mover, kLevelIterations, options.tolerance);
    x = mover.positions();
  };
  std::optional<std::vector<Vec3>> x = progressive_sphere(target, even);
  if (!x || failed || !frame) return std::nullopt;
  SphereMover mt(target, std::move(*x));
  mt.turn(*frame);
  mt.pin(goals, pull);
  if (!mt.aim(&image)) return std::nullopt;
  report.energy_before = mt.map_energy();
  report.iterations = iterations;
  return mt;
}

}  // namespace

SphereMap map_spheres(const mesh::Mesh& source, const mesh::Mesh& target, const SphereOptions& options, SphereReport& report) {
  const auto t0 = std::chrono::steady_clock::now();
  SphereMover ms(source, initial_sphere(source, 0).x);
  ms.aim(nullptr);
  report.source_iterations = iterate(ms, options.max_iterations, options.tolerance);
  const SourceSphere image(source, ms.positions(), 1 / std::sqrt(surface_area(source)));

  // Pinned points: target vertex, and its partner's place on the source's sphere.
  std::vector<std::pair<std::uint32_t, Vec3>> goals;
  for (const auto& [sv, tv] : options.pins) {
    if (sv.idx() >= source.number_of_vertices() || tv.idx() >= target.number_of_vertices())
      throw std::invalid_argument("sphere: a pinned vertex is not a vertex of its mesh");
    goals.emplace_back(tv.idx(), ms.positions()[sv.idx()]);
  }
  // Landmarks: the same goals, pulled softly (a hundredth of the sphere's diameter off costs
  // 1e-3, as on the polygon), never dragged or put there.
  std::vector<std::pair<std::uint32_t, Vec3>> soft;
  if (options.pins.empty())
    for (const Landmark& l : options.landmarks) {
      if (l.source.idx() >= source.number_of_vertices() || l.target.idx() >= target.number_of_vertices())
        throw std::invalid_argument("sphere: a landmark is not a vertex of its mesh");
      soft.emplace_back(l.target.idx(), ms.positions()[l.source.idx()]);
    }
  const double pull = goals.empty() ? kLandmarkPull / 4 : kPinWeight;
  // Two starts: the target's own evened sphere turned into place (the rotation candidates
  // relaxed briefly, the best kept) and, relaxing, the target built up coarse to fine as a map
  // onto the source (given as many full-level steps), judged below. The first is the better
  // where both spheres even out alike, the second where they sit in different minima (a leg of
  // one where the other has a flank).
  std::optional<SphereMover> best, coarse;
  int coarse_iterations = 0;
  double coarse_before = 0;
  {
    SphereMover mt(target, initial_sphere(target, 1).x);
    mt.aim(nullptr);
    report.target_iterations = iterate(mt, options.max_iterations, options.tolerance);
    if (!mt.aim(&image)) throw std::runtime_error("sphere: the target's images cannot be found on the source");
    const std::vector<std::pair<double, Eigen::Matrix3d>> candidates = rotations(mt, goals.empty() ? soft : goals, options.rotation_candidates);
    double best_energy = std::numeric_limits<double>::infinity();
    for (const auto& [e, r] : candidates) {
      SphereMover trial = mt;
      trial.turn(r);
      trial.pin(goals.empty() ? soft : goals, pull);
      if (!trial.aim(&image)) continue;
      const double before = trial.map_energy();
      int done = options.relax ? iterate(trial, options.trial_iterations, options.tolerance) : 0;
      if (trial.map_energy() < best_energy) {
        best_energy = trial.map_energy();
        report.energy_before = before;
        report.iterations = done;
        best = std::move(trial);
      }
    }
  }
  if (options.relax) {
    SphereReport c;
    coarse = map_coarse_to_fine(target, image, goals.empty() ? soft : goals, pull, options, c);
    if (coarse) {
      coarse_iterations = c.iterations + iterate(*coarse, options.trial_iterations, options.tolerance);
      coarse_before = c.energy_before;
    }
  }
  if (!best && !coarse) throw std::runtime_error("sphere: no rotation gave the target images on the source");
  // Pinned points still away from their partners: dragged there by smooth fields on the sphere
  // (no triangle turning over), the map relaxed between drags with the pins held; after the full
  // relaxation (which holds them only nearly) dragged back, then put there exactly.
  std::vector<Vec3> places;
  for (const auto& g : goals) places.push_back(g.second);
  double width = 1.0;  // radians; the pins' nearest pair apart at most
  for (std::size_t i = 0; i < goals.size(); ++i)
    for (std::size_t j = 0; j < i; ++j) width = std::min(width, 0.6 * std::atan2(places[i].cross(places[j]).norm(), places[i].dot(places[j])));
  auto drag_pins = [&](SphereMover& m, int relaxing, int& iterations, int& rounds) {
    for (int round = 0; !goals.empty() && round < 40 && m.pin_residual() > 1e-12; ++round, ++rounds) {
      m.pin(goals, kHoldWeight);
      if (m.drag(places, width) == 0) break;
      m.hold_pins();
      if (options.relax && relaxing > 0) iterations += iterate(m, relaxing, options.tolerance);
    }
    m.pin(goals, kHoldWeight);
  };
  auto finish = [&](SphereMover& m, int& iterations, int& rounds) {
    if (!goals.empty()) drag_pins(m, kIterationsPerDrag, iterations, rounds);
    if (options.relax) iterations += iterate(m, options.max_iterations, options.tolerance);
    if (!goals.empty()) drag_pins(m, 0, iterations, rounds);
  };
  // Both starts relaxed to the end when their energies are this close (which is the lower after
  // a few steps does not tell which ends lower); else the lower one alone.
  constexpr double kCloseStarts = 0.05;
  // Judged both ways: the map's energy and its inverse's (which sees what the first cannot).
  auto judged = [&](const SphereMover& m) { return (m.map_energy() + inverse_energy(source, ms.positions(), target, m)) / 2; };
  if (best && coarse) {
    const double e_own = judged(*best), e_coarse = judged(*coarse);
    report.start_energies.own = e_own;
    report.start_energies.coarse_to_fine = e_coarse;
    if (std::abs(e_own - e_coarse) <= kCloseStarts * std::min(e_own, e_coarse)) {
      int rounds = 0;
      finish(*coarse, coarse_iterations, rounds);
      finish(*best, report.iterations, report.pin_rounds);
      report.start_energies.both_relaxed = true;
      if (judged(*coarse) < judged(*best)) {
        best = std::move(coarse);
        report.iterations = coarse_iterations;
        report.energy_before = coarse_before;
        report.pin_rounds = rounds;
        report.start = "coarse to fine";
      }
    } else {
      if (e_coarse < e_own) {
        best = std::move(coarse);
        report.iterations = coarse_iterations;
        report.energy_before = coarse_before;
        report.start = "coarse to fine";
      }
      finish(*best, report.iterations, report.pin_rounds);
    }
  } else {
    if (!best) {
      best = std::move(coarse);
      report.iterations = coarse_iterations;
      report.energy_before = coarse_before;
      report.start = "coarse to fine";
    }
    finish(*best, report.iterations, report.pin_rounds);
  }
  report.pin_residual = goals.empty() ? 0 : best->pin_residual();
  if (!goals.empty() && !best->snap_pins())
    throw std::runtime_error("sphere: a point feature cannot be put onto its partner without a triangle turning over (" +
                             std::to_string(report.pin_residual) + " rad away after relaxing)");
  report.energy_after = best->map_energy();
  report.relaxed = options.relax;
  if (best->turned()) throw std::runtime_error("sphere: a target triangle turned over while relaxing");

  // Cut both along one tetrahedron, turned until both cuts certify.
  std::string why;
  for (std::size_t k = 0; k < 12; ++k) {
    TetrahedronCut cs(source, ms.positions(), tetrahedron_turn(k));
    std::optional<param::DiskEmbedding> es = cs.run(why);
    if (!es) continue;
    // the target's tetrahedron is the source's seen in the target's frame
    TetrahedronCut ct(target, best->positions(), best->frame().transpose() * tetrahedron_turn(k));
    // a pinned target vertex goes exactly where its partner went (they agree to rounding)
    if (!options.pins.empty()) {
      std::map<std::uint32_t, exact::Point2> at;
      for (Vertex d : es->sliced.disk.mesh.vertices()) at.emplace(es->sliced.disk.original_vertex[d.idx()].idx(), es->uv[d.idx()]);
      for (const auto& [sv, tv] : options.pins) ct.prescribe(tv.idx(), at.at(sv.idx()));
    }
    std::optional<param::DiskEmbedding> et = ct.run(why);
    if (!et) continue;
    report.seconds = seconds_since(t0);
    return SphereMap{std::move(*es), std::move(*et)};
  }
  throw std::runtime_error("sphere: no tetrahedron cut both embeddings into certified disks (last: " + why + ")");
}

std::vector<std::array<double, 3>> sphere_embedding(const mesh::Mesh& m) {
  std::vector<std::array<double, 3>> out;
  for (const Vec3& x : initial_sphere(m, 0).x) out.push_back({x[0], x[1], x[2]});
  return out;
}

}  // namespace topomap::relax
