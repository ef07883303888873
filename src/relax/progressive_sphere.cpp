#include "relax/progressive_sphere.h"

#include "mesh/build_mesh.h"
#include "mesh/interrupt.h"
#include "relax/sphere_vectors.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <queue>
#include <set>

namespace topomap::relax {
namespace {

using sphere::det3;
using sphere::Vec3;
using sphere::vec;
using Corners = std::array<std::uint32_t, 3>;

// One half-edge collapse u -> v: the two faces on the edge die, u's other faces take v instead.
struct Collapse {
  std::uint32_t u, v;
  std::array<std::uint32_t, 2> dead;
  std::vector<std::uint32_t> changed;
};

class Hierarchy {
 public:
  explicit Hierarchy(const mesh::Mesh& m) : alive_vertices_(m.number_of_vertices()) {
    for (mesh::Vertex v : m.vertices()) p_.push_back(vec(m.point(v)));
    for (mesh::Face f : m.faces()) {
      Corners c{};
      int i = 0;
      for (mesh::Halfedge h : m.halfedges_around_face(m.halfedge(f))) c[static_cast<std::size_t>(i++)] = m.target(h).idx();
      face_.push_back(c);
    }
    face_alive_.assign(face_.size(), 1);
    vertex_alive_.assign(p_.size(), 1);
    faces_of_.resize(p_.size());
    for (std::uint32_t f = 0; f < face_.size(); ++f)
      for (std::uint32_t v : face_[f]) faces_of_[v].push_back(f);
  }

  // Collapses down to the tetrahedron: shortest edges first, each keeping the surface a
  // manifold (the link condition) and, while it can, every face it changes well shaped in space
  // (each level is evened against its own triangles). False when stuck.
  // Stops at `stop` vertices; a vertex `keep` marks is never the one removed.
  bool simplify(std::size_t stop = 4, const std::vector<char>* keep = nullptr) {
    auto kept = [&](std::uint32_t w) { return keep && (*keep)[w]; };
    // quality floors, loosened in turn (the last: topology only)
    for (double floor : {0.25, 0.1, 0.0, -1.0}) {
      for (bool progress = true; progress && alive_vertices_ > stop;) {
        progress = false;
        using Item = std::pair<double, std::pair<std::uint32_t, std::uint32_t>>;
        std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
        for (std::uint32_t f = 0; f < face_.size(); ++f)
          if (face_alive_[f])
            for (std::size_t k = 0; k < 3; ++k) {
              const std::uint32_t a = face_[f][k], b = face_[f][(k + 1) % 3];
              if (a < b) queue.push({(p_[a] - p_[b]).squaredNorm(), {a, b}});
            }
        while (!queue.empty() && alive_vertices_ > stop) {
          mesh::check_interrupt();
          const auto [length, edge] = queue.top();
          queue.pop();
          const auto [a, b] = edge;
          if (!vertex_alive_[a] || !vertex_alive_[b] || (kept(a) && kept(b))) continue;
          // the direction whose new triangles are better shaped
          const double qa = kept(a) ? -3 : collapse_quality(a, b), qb = kept(b) ? -3 : collapse_quality(b, a);
          const auto [u, v] = qa >= qb ? std::pair{a, b} : std::pair{b, a};
          if (!(std::max(qa, qb) >= floor) && floor >= 0) continue;
          if (!(std::max(qa, qb) > -2)) continue;  // not a manifold collapse
          collapse(u, v);
          progress = true;
          for (std::uint32_t w : neighbours(v)) queue.push({(p_[v] - p_[w]).squaredNorm(), {std::min(v, w), std::max(v, w)}});
        }
      }
      if (alive_vertices_ <= stop) return true;
    }
    return false;
  }

  // The live level as a mesh, and per level vertex the vertex of the full mesh it is.
  mesh::BuiltMesh level(std::vector<std::uint32_t>& original) const {
    std::vector<std::uint32_t> index(p_.size(), UINT32_MAX);
    std::vector<mesh::Point3> points;
    original.clear();
    for (std::uint32_t v = 0; v < p_.size(); ++v)
      if (vertex_alive_[v]) {
        index[v] = static_cast<std::uint32_t>(original.size());
        original.push_back(v);
        points.emplace_back(p_[v][0], p_[v][1], p_[v][2]);
      }
    std::vector<std::array<std::uint32_t, 3>> triangles;
    for (std::uint32_t f = 0; f < face_.size(); ++f)
      if (face_alive_[f]) triangles.push_back({index[face_[f][0]], index[face_[f][1]], index[face_[f][2]]});
    return mesh::build_manifold_mesh(points, triangles);
  }

  // The tetrahedron on the sphere, then every collapse undone, `even` run each time the
  // vertex count has grown by a quarter (not on the full mesh: the caller evens that).
  std::optional<std::vector<Vec3>> refine(const EvenSphere& even) {
    x_.assign(p_.size(), Vec3::Zero());
    const std::array<Vec3, 4> tetra{Vec3(1, 1, 1), Vec3(1, -1, -1), Vec3(-1, 1, -1), Vec3(-1, -1, 1)};
    std::vector<std::uint32_t> corners;
    for (std::uint32_t v = 0; v < p_.size(); ++v)
      if (vertex_alive_[v]) {
        if (corners.size() == 4) return std::nullopt;
        x_[v] = tetra[corners.size()].normalized();
        corners.push_back(v);
      }
    if (corners.size() != 4) return std::nullopt;
    if (!(orientation() > 0)) std::swap(x_[corners[0]], x_[corners[1]]);
    if (!(orientation() > 0)) return std::nullopt;
    std::size_t next_level = 8;
    for (auto it = history_.rbegin(); it != history_.rend(); ++it) {
      mesh::check_interrupt();
      if (!split(*it)) return std::nullopt;
      if (alive_vertices_ >= next_level && alive_vertices_ < p_.size()) {
        if (!even_level(even)) return std::nullopt;
        next_level = std::max(next_level + 1, alive_vertices_ * 5 / 4);
      }
    }
    if (!(orientation() > 0)) return std::nullopt;
    return x_;
  }

 private:
  std::vector<std::uint32_t> live_faces(std::uint32_t v) const {
    std::vector<std::uint32_t> out;
    for (std::uint32_t f : faces_of_[v])
      if (face_alive_[f] && std::find(face_[f].begin(), face_[f].end(), v) != face_[f].end()) out.push_back(f);
    return out;
  }
  std::set<std::uint32_t> neighbours(std::uint32_t v) const {
    std::set<std::uint32_t> out;
    for (std::uint32_t f : live_faces(v))
      for (std::uint32_t w : face_[f])
        if (w != v) out.insert(w);
    return out;
  }
  static bool has(const Corners& c, std::uint32_t v) { return std::find(c.begin(), c.end(), v) != c.end(); }

  // The faces u -> v would kill (the two on the edge) and change; false unless the collapse keeps
  // the surface a manifold (two faces on the edge, u and v sharing just their opposite vertices).
  bool plan(std::uint32_t u, std::uint32_t v, Collapse& c) const {
    c = Collapse{u, v, {}, {}};
    int on_edge = 0;
    std::vector<std::uint32_t> opposite;
    for (std::uint32_t f : live_faces(u)) {
      if (has(face_[f], v)) {
        if (on_edge == 2) return false;
        c.dead[static_cast<std::size_t>(on_edge++)] = f;
        for (std::uint32_t w : face_[f])
          if (w != u && w != v) opposite.push_back(w);
      } else {
        c.changed.push_back(f);
      }
    }
    if (on_edge != 2 || opposite.size() != 2 || opposite[0] == opposite[1]) return false;
    const std::set<std::uint32_t> nu = neighbours(u), nv = neighbours(v);
    std::size_t common = 0;
    for (std::uint32_t w : nu) common += nv.count(w);
    return common == 2;
  }

  // The worst shape (4 sqrt 3 area over the sum of squared sides: 1 equilateral, 0 flat) among
  // the faces u -> v changes, -1 when one turns over in space, -3 when the collapse is not allowed.
  double collapse_quality(std::uint32_t u, std::uint32_t v) const {
    Collapse c;
    if (!plan(u, v, c)) return -3;
    double worst = 1;
    for (std::uint32_t f : c.changed) {
      Corners moved = face_[f];
      for (std::uint32_t& w : moved) w = w == u ? v : w;
      const Vec3 before = (p_[face_[f][1]] - p_[face_[f][0]]).cross(p_[face_[f][2]] - p_[face_[f][0]]);
      const Vec3 after = (p_[moved[1]] - p_[moved[0]]).cross(p_[moved[2]] - p_[moved[0]]);
      if (!(after.dot(before) > 0)) return -1;
      const double sides = (p_[moved[1]] - p_[moved[0]]).squaredNorm() + (p_[moved[2]] - p_[moved[1]]).squaredNorm() + (p_[moved[0]] - p_[moved[2]]).squaredNorm();
      worst = std::min(worst, 2 * std::sqrt(3.0) * after.norm() / std::max(1e-300, sides));
    }
    return worst;
  }

  void collapse(std::uint32_t u, std::uint32_t v) {
    Collapse c;
    plan(u, v, c);
    for (std::uint32_t f : c.dead) face_alive_[f] = 0;
    for (std::uint32_t f : c.changed) {
      for (std::uint32_t& w : face_[f]) w = w == u ? v : w;
      faces_of_[v].push_back(f);
    }
    vertex_alive_[u] = 0;
    --alive_vertices_;
    history_.push_back(std::move(c));
  }

  // Least det over the live faces (positive: no triangle turned over).
  double orientation() const {
    double low = std::numeric_limits<double>::infinity();
    for (std::uint32_t f = 0; f < face_.size(); ++f)
      if (face_alive_[f]) low = std::min(low, det3(x_[face_[f][0]], x_[face_[f][1]], x_[face_[f][2]]));
    return low;
  }

  // The normals n of w's faces: w's place y keeps them all positive when y . n > 0 for each.
  std::vector<Vec3> constraints(std::uint32_t w) const {
    std::vector<Vec3> n;
    for (std::uint32_t f : live_faces(w)) {
      const Corners& c = face_[f];
      const std::size_t k = static_cast<std::size_t>(std::find(c.begin(), c.end(), w) - c.begin());
      n.push_back(x_[c[(k + 1) % 3]].cross(x_[c[(k + 2) % 3]]));
    }
    return n;
  }
  static bool inside(const Vec3& y, const std::vector<Vec3>& n) {
    for (const Vec3& m : n)
      if (!(y.dot(m) > 0)) return false;
    return true;
  }

  // w (in its star's kernel now) moved towards its neighbours' mean as far as it stays there.
  void smooth(std::uint32_t w) {
    const std::vector<Vec3> n = constraints(w);
    Vec3 mean = Vec3::Zero();
    for (std::uint32_t q : neighbours(w)) mean += x_[q];
    if (!(mean.norm() > 1e-300)) return;
    const Vec3 from = x_[w], to = mean.normalized();
    // along (1 - s) from + s to every constraint is linear in s: the largest s kept
    double s_max = 1;
    for (const Vec3& m : n) {
      const double c0 = from.dot(m), c1 = to.dot(m);
      if (c1 <= 0 && c0 > c1) s_max = std::min(s_max, 0.5 * c0 / (c0 - c1));
    }
    for (double s = s_max; s > 1e-6; s /= 2) {
      const Vec3 y = ((1 - s) * from + s * to).normalized();
      if (inside(y, n)) {
        x_[w] = y;
        return;
      }
    }
  }

  bool split(const Collapse& c) {
    for (std::uint32_t f : c.dead) face_alive_[f] = 1;
    for (std::uint32_t f : c.changed)
      for (std::uint32_t& w : face_[f]) w = w == c.v ? c.u : w;
    vertex_alive_[c.u] = 1;
    ++alive_vertices_;
    // u starts next to v, inside the wedge its two new faces with v leave: each is positive for
    // y . n > 0 with n tangent at v, so the sum of their unit normals points into both
    const Vec3& xv = x_[c.v];
    Vec3 d = Vec3::Zero();
    for (std::uint32_t f : c.dead) {
      const Corners& k = face_[f];
      const std::size_t i = static_cast<std::size_t>(std::find(k.begin(), k.end(), c.u) - k.begin());
      const Vec3 n = x_[k[(i + 1) % 3]].cross(x_[k[(i + 2) % 3]]);
      if (!(n.norm() > 0)) return false;
      d += n.normalized();
    }
    d -= d.dot(xv) * xv;
    if (!(d.norm() > 1e-12)) return false;
    d.normalize();
    double reach = std::numeric_limits<double>::infinity();
    for (std::uint32_t w : neighbours(c.u))
      if (w != c.v) reach = std::min(reach, (x_[w] - xv).norm());
    const std::vector<Vec3> n = constraints(c.u);
    bool placed = false;
    for (double e = 0.25 * reach; e > 1e-15 && !placed; e /= 2) {
      x_[c.u] = (xv + e * d).normalized();
      placed = inside(x_[c.u], n);
    }
    if (!placed) return false;
    for (std::uint32_t w : {c.u, c.v, c.u}) smooth(w);
    return true;
  }

  bool even_level(const EvenSphere& even) {
    std::vector<std::uint32_t> original;
    const mesh::BuiltMesh at = level(original);
    if (!at.ok()) return false;
    std::vector<Vec3> x;
    for (std::uint32_t v : original) x.push_back(x_[v]);
    even(at.mesh, original, x);
    for (std::size_t i = 0; i < original.size(); ++i) x_[original[i]] = x[i];
    return orientation() > 0;
  }

  std::vector<Vec3> p_, x_;
  std::vector<Corners> face_;
  std::vector<char> face_alive_, vertex_alive_;
  std::vector<std::vector<std::uint32_t>> faces_of_;
  std::vector<Collapse> history_;
  std::size_t alive_vertices_;
};

}  // namespace

std::optional<std::vector<Eigen::Vector3d>> progressive_sphere(const mesh::Mesh& m, const EvenSphere& even) {
  if (m.number_of_vertices() < 4) return std::nullopt;
  Hierarchy h(m);
  if (!h.simplify()) return std::nullopt;
  return h.refine(even);
}

std::optional<CoarseMesh> coarsen(const mesh::Mesh& m, std::size_t vertices, const std::vector<char>& keep) {
  if (m.number_of_vertices() < 4 || keep.size() != m.number_of_vertices()) return std::nullopt;
  Hierarchy h(m);
  h.simplify(std::max<std::size_t>(vertices, 4), &keep);
  CoarseMesh out;
  mesh::BuiltMesh at = h.level(out.original);
  if (!at.ok()) return std::nullopt;
  out.mesh = std::move(at.mesh);
  return out;
}

}  // namespace topomap::relax
