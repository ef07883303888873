#include "map/shape_alignment.h"

#include "map/base_search.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <unordered_map>

namespace topomap::map {
namespace {

using mesh::Halfedge;
using mesh::Mesh;
using mesh::Point3;
using mesh::Vertex;

Eigen::Vector3d vec(const Point3& p) { return {p.x(), p.y(), p.z()}; }
Point3 point(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

Eigen::Matrix3d matrix(const std::array<double, 9>& r) {
  Eigen::Matrix3d m;
  m << r[0], r[1], r[2], r[3], r[4], r[5], r[6], r[7], r[8];
  return m;
}
std::array<double, 9> array(const Eigen::Matrix3d& m) {
  return {m(0, 0), m(0, 1), m(0, 2), m(1, 0), m(1, 1), m(1, 2), m(2, 0), m(2, 1), m(2, 2)};
}

// Nearest vertex queries on a uniform grid of cells (about two vertices per cell).
class NearestVertex {
 public:
  explicit NearestVertex(const Mesh& m) {
    for (Vertex v : m.vertices()) points_.push_back(vec(m.point(v)));
    lo_ = hi_ = points_.empty() ? Eigen::Vector3d::Zero() : points_[0];
    for (const auto& p : points_) {
      lo_ = lo_.cwiseMin(p);
      hi_ = hi_.cwiseMax(p);
    }
    const Eigen::Vector3d extent = (hi_ - lo_).cwiseMax(1e-12);
    const double volume = extent.prod();
    cell_ = std::max(std::cbrt(2 * volume / static_cast<double>(std::max<std::size_t>(1, points_.size()))), extent.maxCoeff() / 512);
    for (int k = 0; k < 3; ++k) n_[k] = std::max(1, static_cast<int>(std::ceil(extent[k] / cell_)));
    cells_.assign(static_cast<std::size_t>(n_[0]) * n_[1] * n_[2], {});
    for (std::size_t i = 0; i < points_.size(); ++i) cells_[index(cell_of(points_[i]))].push_back(static_cast<std::uint32_t>(i));
  }

  // The nearest vertex to p and its squared distance.
  std::pair<std::uint32_t, double> query(const Eigen::Vector3d& p) const {
    const std::array<int, 3> c = cell_of(p);
    std::pair<std::uint32_t, double> best{0, std::numeric_limits<double>::infinity()};
    const int most = std::max({n_[0], n_[1], n_[2]});
    for (int r = 0; r <= most; ++r) {
      for (int i = c[0] - r; i <= c[0] + r; ++i)
        for (int j = c[1] - r; j <= c[1] + r; ++j)
          for (int k = c[2] - r; k <= c[2] + r; ++k) {
            if (std::max({std::abs(i - c[0]), std::abs(j - c[1]), std::abs(k - c[2])}) != r) continue;  // the shell only
            if (i < 0 || j < 0 || k < 0 || i >= n_[0] || j >= n_[1] || k >= n_[2]) continue;
            for (std::uint32_t v : cells_[index({i, j, k})]) {
              const double d = (points_[v] - p).squaredNorm();
              if (d < best.second) best = {v, d};
            }
          }
      // Every point outside the shells searched so far is farther than r cells from p's cell.
      const double reach = r * cell_;
      if (best.second <= reach * reach) break;
    }
    return best;
  }

 private:
  std::array<int, 3> cell_of(const Eigen::Vector3d& p) const {
    std::array<int, 3> c{};
    for (int k = 0; k < 3; ++k) c[k] = std::clamp(static_cast<int>(std::floor((p[k] - lo_[k]) / cell_)), 0, n_[k] - 1);
    return c;
  }
  std::size_t index(const std::array<int, 3>& c) const {
    return (static_cast<std::size_t>(c[2]) * n_[1] + c[1]) * n_[0] + c[0];
  }
  std::vector<Eigen::Vector3d> points_;
  Eigen::Vector3d lo_, hi_;
  double cell_ = 1;
  std::array<int, 3> n_{1, 1, 1};
  std::vector<std::vector<std::uint32_t>> cells_;
};

struct Moments {
  Eigen::Vector3d centre;
  Eigen::Matrix3d axes;  // columns: principal axes, largest moment first, det +1
  double area;
  std::vector<double> weight;
};
Moments moments(const Mesh& m) {
  Moments out;
  out.weight = vertex_areas(m, out.area);
  out.centre.setZero();
  for (Vertex v : m.vertices()) out.centre += out.weight[v.idx()] * vec(m.point(v));
  out.centre /= out.area;
  Eigen::Matrix3d c = Eigen::Matrix3d::Zero();
  for (Vertex v : m.vertices()) {
    const Eigen::Vector3d d = vec(m.point(v)) - out.centre;
    c += out.weight[v.idx()] * d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(c);
  for (int k = 0; k < 3; ++k) out.axes.col(k) = eig.eigenvectors().col(2 - k);
  if (out.axes.determinant() < 0) out.axes.col(2) *= -1;
  return out;
}

}  // namespace

Point3 RigidMotion::apply(const Point3& x) const {
  return point(scale * (matrix(rotation) * (vec(x) - vec(target_centre))) + vec(source_centre));
}
Point3 RigidMotion::inverse(const Point3& x) const {
  return point(matrix(rotation).transpose() * (vec(x) - vec(source_centre)) / scale + vec(target_centre));
}

std::vector<RigidMotion> rigid_alignments(const Mesh& source, const Mesh& target) {
  const Moments ms = moments(source), mt = moments(target);
  if (!(ms.area > 0) || !(mt.area > 0)) return {};
  const NearestVertex near(source);
  const double scale = std::sqrt(ms.area / mt.area);
  std::vector<RigidMotion> out;
  // The four proper matchings of the axes (each flipping two axes or none).
  const int flips[4][3] = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
  for (const auto& flip : flips) {
    Eigen::Matrix3d sa = ms.axes;
    for (int k = 0; k < 3; ++k) sa.col(k) *= flip[k];
    Eigen::Matrix3d r = sa * mt.axes.transpose();
    Eigen::Vector3d t = ms.centre;  // x -> scale r (x - ct) + t
    double residual = 0;
    for (int iteration = 0;; ++iteration) {
      // Moved target vertices against their nearest source vertices; weighted Kabsch.
      Eigen::Vector3d mean_moved = Eigen::Vector3d::Zero(), mean_near = Eigen::Vector3d::Zero();
      std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> pairs;
      pairs.reserve(target.number_of_vertices());
      double sum = 0, total = 0;
      for (Vertex v : target.vertices()) {
        const double w = mt.weight[v.idx()];
        const Eigen::Vector3d y = scale * (r * (vec(target.point(v)) - mt.centre));
        const auto [nv, d2] = near.query(y + t);
        const Eigen::Vector3d z = vec(source.point(Vertex(nv)));
        pairs.emplace_back(y, z);
        mean_moved += w * y;
        mean_near += w * z;
        sum += w * d2;
        total += w;
      }
      const double now = std::sqrt(sum / total) / std::sqrt(ms.area);
      const bool settled = iteration > 0 && std::abs(residual - now) <= 1e-4 * residual;
      residual = now;
      if (settled || iteration == 40) break;  // the residual measured is the motion's own
      mean_moved /= total;
      mean_near /= total;
      Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
      std::size_t i = 0;
      for (Vertex v : target.vertices()) {
        const auto& [y, z] = pairs[i++];
        h += mt.weight[v.idx()] * (z - mean_near) * (y - mean_moved).transpose();
      }
      Eigen::JacobiSVD<Eigen::Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
      Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
      if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0) d(2, 2) = -1;
      const Eigen::Matrix3d turn = svd.matrixU() * d * svd.matrixV().transpose();
      r = turn * r;
      t = mean_near - turn * mean_moved;
    }
    RigidMotion m;
    m.rotation = array(r);
    m.source_centre = point(t);
    m.target_centre = point(mt.centre);
    m.scale = scale;
    m.residual = residual;
    out.push_back(m);
  }
  std::stable_sort(out.begin(), out.end(), [](const RigidMotion& a, const RigidMotion& b) { return a.residual < b.residual; });
  return out;
}

CarriedBasis carry_basis(const Mesh& from, const std::vector<topology::Loop>& loops, const Point3& base_point, const Mesh& target,
                         const RigidMotion& motion) {
  const NearestVertex near(target);
  auto nearest = [&](const Point3& p) { return Vertex(near.query(vec(motion.inverse(p))).first); };
  auto length = [&](Vertex a, Vertex b) { return std::sqrt(CGAL::squared_distance(target.point(a), target.point(b))); };
  // The shortest edge path from a to b (Dijkstra, stopping at b), as halfedges.
  auto path = [&](Vertex a, Vertex b) {
    std::unordered_map<std::uint32_t, std::pair<double, Halfedge>> seen;  // distance, halfedge in
    using Item = std::pair<double, std::uint32_t>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
    seen[a.idx()] = {0, Mesh::null_halfedge()};
    queue.push({0, a.idx()});
    while (!queue.empty()) {
      const auto [d, u] = queue.top();
      queue.pop();
      if (d > seen[u].first) continue;
      if (u == b.idx()) break;
      for (Halfedge in : target.halfedges_around_target(target.halfedge(Vertex(u)))) {
        const Halfedge h = target.opposite(in);  // from u
        const Vertex w = target.target(h);
        const double dw = d + length(Vertex(u), w);
        auto it = seen.find(w.idx());
        if (it == seen.end() || dw < it->second.first) {
          seen[w.idx()] = {dw, h};
          queue.push({dw, w.idx()});
        }
      }
    }
    std::vector<Halfedge> out;
    for (Vertex v = b; v != a;) {
      const Halfedge h = seen.at(v.idx()).second;
      out.push_back(h);
      v = target.source(h);
    }
    std::reverse(out.begin(), out.end());
    return out;
  };
  CarriedBasis out;
  out.base = nearest(base_point);
  for (const topology::Loop& loop : loops) {
    std::vector<Vertex> stops;
    for (Halfedge h : loop) {
      const Vertex v = nearest(from.point(from.source(h)));
      if (stops.empty() || stops.back() != v) stops.push_back(v);
    }
    while (stops.size() > 1 && stops.back() == stops.front()) stops.pop_back();
    topology::Loop walk;
    if (stops.size() > 1)
      for (std::size_t i = 0; i < stops.size(); ++i) {
        const auto piece = path(stops[i], stops[(i + 1) % stops.size()]);
        walk.insert(walk.end(), piece.begin(), piece.end());
      }
    out.loops.push_back(std::move(walk));
  }
  return out;
}

}  // namespace topomap::map
