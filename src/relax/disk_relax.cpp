#include "relax/disk_relax.h"

#include "relax/local_global.h"

#include "exact/point_locator.h"
#include "mesh/interrupt.h"

#include <Eigen/Dense>

#include <chrono>
#include <cmath>
#include <limits>

namespace topomap::relax {
namespace {

// The evening stages stop when an iteration gains less than this share of the energy.
constexpr double kEveningTolerance = 1e-2;

using mesh::Face;
using mesh::Halfedge;
using mesh::Mesh;
using mesh::Vertex;
using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;

double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

// Where points of the polygon land on the source surface (unit area).
class DiskImage {
 public:
  DiskImage(const param::DiskEmbedding& s, double scale) : planar_(s.planar()), locator_(planar_) {
    for (Vertex v : s.sliced.disk.mesh.vertices()) {
      const mesh::Point3& p = s.sliced.disk.mesh.point(v);
      xyz_.emplace_back(p.x() * scale, p.y() * scale, p.z() * scale);
    }
    for (const exact::Point2& c : s.domain.corners) centre_ += Vec2(c.x, c.y) / static_cast<double>(s.domain.sides());
  }
  // The source point at polygon point p and, if asked, its derivative with respect to p.
  bool at(Vec2 p, Vec3& out, Mat32* derivative = nullptr) const {
    for (int attempt = 0; attempt < 4; ++attempt, p += 1e-12 * (centre_ - p)) {  // (rounding just outside the border)
      const auto l = locator_.locate({p.x(), p.y()});
      if (!l) continue;
      const auto& t = planar_.triangles[l->triangle];
      out = l->barycentric[0] * xyz_[t[0]] + l->barycentric[1] * xyz_[t[1]] + l->barycentric[2] * xyz_[t[2]];
      if (derivative) {
        const exact::Point2 &a = planar_.points[t[0]], &b = planar_.points[t[1]], &c = planar_.points[t[2]];
        Eigen::Matrix2d uv;
        uv << b.x - a.x, c.x - a.x, b.y - a.y, c.y - a.y;
        Mat32 edges;
        edges << xyz_[t[1]] - xyz_[t[0]], xyz_[t[2]] - xyz_[t[0]];
        *derivative = edges * uv.inverse();
      }
      return true;
    }
    return false;
  }

 private:
  exact::PlanarTriangulation planar_;
  exact::PointLocator locator_;
  std::vector<Vec3> xyz_;
  Vec2 centre_ = Vec2::Zero();
};

// How a target surface vertex may move.
enum class Kind { Fixed, Free, Sliding };

// The target disk while it moves. Unknowns per surface vertex: a move in the plane (free), a
// change of side parameter in the first (sliding), none (fixed).
class DiskMotion {
 public:
  explicit DiskMotion(const param::DiskEmbedding& e) : e_(e), dom_(e.domain) {}

  // False (with why) when the disk's copies do not match the sides as they should.
  std::string initialize() {
    const Mesh& disk = e_.sliced.disk.mesh;
    const auto& orig = e_.sliced.disk.original_vertex;
    const std::size_t n = e_.sliced.surface.number_of_vertices();
    kind_.assign(n, Kind::Free);
    home_.assign(n, UINT32_MAX);
    p_.assign(n, Vec2::Zero());
    t_.assign(n, 0);
    for (Vertex d : disk.vertices()) {
      const std::uint32_t v = orig[d.idx()].idx();
      if (home_[v] == UINT32_MAX) home_[v] = d.idx();
    }
    for (std::size_t v = 0; v < n; ++v)
      if (home_[v] == UINT32_MAX) return "a target vertex has no disk copy";
    // Each vertex: free when inside, fixed at a corner, sliding when every copy lies on its
    // home side or that side's partner at the paired parameter.
    for (Vertex d : disk.vertices()) {
      const std::uint32_t v = orig[d.idx()].idx();
      const param::BoundaryPlace& at = e_.border[d.idx()];
      const param::BoundaryPlace& home = e_.border[home_[v]];
      if (at.on_border() != home.on_border()) return "a seam vertex has an interior copy";
      if (!at.on_border()) continue;
      if (kind_[v] == Kind::Free) kind_[v] = Kind::Sliding;
      const bool same = at.side == home.side && at.parameter == home.parameter;
      const bool paired = static_cast<std::size_t>(at.side) == dom_.partner(static_cast<std::size_t>(home.side)) &&
                          at.parameter == param::kParameterOne - home.parameter;
      if (at.parameter == 0 || !(same || paired)) kind_[v] = Kind::Fixed;
    }
    for (std::size_t v = 0; v < n; ++v) {
      const std::uint32_t d = home_[v];
      p_[v] = {e_.uv[d].x, e_.uv[d].y};
      if (kind_[v] == Kind::Sliding) t_[v] = static_cast<double>(e_.border[d].parameter) / static_cast<double>(param::kParameterOne);
    }
    for (Face f : disk.faces()) {
      std::array<Vertex, 3> cv{};
      std::array<std::uint32_t, 3> cd{};
      int i = 0;
      for (Halfedge h : disk.halfedges_around_face(disk.halfedge(f))) {
        cd[static_cast<std::size_t>(i)] = disk.target(h).idx();
        cv[static_cast<std::size_t>(i++)] = orig[disk.target(h).idx()];
      }
      corner_vertex_.push_back(cv);
      corner_copy_.push_back(cd);
    }
    return {};
  }

  std::size_t vertices() const { return kind_.size(); }
  const std::vector<std::array<Vertex, 3>>& corners() const { return corner_vertex_; }
  std::uint32_t home(std::size_t v) const { return home_[v]; }

  // Disk vertex d's position, its vertex moved by alpha * move (2 per surface vertex).
  Vec2 at(std::uint32_t d, const Eigen::VectorXd* move = nullptr, double alpha = 0) const {
    const std::size_t v = e_.sliced.disk.original_vertex[d].idx();
    switch (kind_[v]) {
      case Kind::Fixed: return {e_.uv[d].x, e_.uv[d].y};
      case Kind::Free: return move ? Vec2(p_[v] + alpha * move->segment<2>(static_cast<Eigen::Index>(2 * v))) : p_[v];
      case Kind::Sliding: break;
    }
    const double t = move ? t_[v] + alpha * (*move)[static_cast<Eigen::Index>(2 * v)] : t_[v];
    const auto [k, reversed] = side_of(d);
    return corner(k) + (reversed ? 1 - t : t) * (corner(k + 1) - corner(k));
  }
  // Its derivative with respect to its vertex's unknowns.
  Eigen::Matrix2d derivative(std::uint32_t d) const {
    const std::size_t v = e_.sliced.disk.original_vertex[d].idx();
    Eigen::Matrix2d D = Eigen::Matrix2d::Zero();
    if (kind_[v] == Kind::Free) D.setIdentity();
    if (kind_[v] == Kind::Sliding) {
      const auto [k, reversed] = side_of(d);
      D.col(0) = (reversed ? -1.0 : 1.0) * (corner(k + 1) - corner(k));
    }
    return D;
  }
  // Moves every vertex by alpha * move; false when a sliding vertex would leave its side.
  bool advance(const Eigen::VectorXd& move, double alpha) {
    for (std::size_t v = 0; v < kind_.size(); ++v) {
      const double t = t_[v] + alpha * move[static_cast<Eigen::Index>(2 * v)];
      if (kind_[v] == Kind::Sliding && !(t > 0 && t < 1)) return false;
    }
    for (std::size_t v = 0; v < kind_.size(); ++v) {
      const auto i = static_cast<Eigen::Index>(2 * v);
      if (kind_[v] == Kind::Free) p_[v] += alpha * move.segment<2>(i);
      if (kind_[v] == Kind::Sliding) t_[v] += alpha * move[i];
    }
    return true;
  }

  // The target embedding with the vertices where they are now: sliding ones at the nearest
  // dyadic parameter, then certified. nullopt (with why) when two rounded parameters collide.
  std::optional<param::DiskEmbedding> embedding(std::string& problem) const {
    param::DiskEmbedding out = e_;
    const Mesh& disk = out.sliced.disk.mesh;
    const auto& orig = out.sliced.disk.original_vertex;
    std::vector<std::int64_t> parameter(disk.number_of_vertices(), -1);
    for (Vertex d : disk.vertices()) {
      const std::size_t v = orig[d.idx()].idx();
      if (kind_[v] == Kind::Free) out.uv[d.idx()] = {p_[v].x(), p_[v].y()};
      if (kind_[v] != Kind::Sliding) continue;
      const std::int64_t j = std::clamp<std::int64_t>(std::llround(t_[v] * static_cast<double>(param::kParameterOne)), 1, param::kParameterOne - 1);
      const auto [k, reversed] = side_of(d.idx());
      parameter[d.idx()] = reversed ? param::kParameterOne - j : j;
      out.uv[d.idx()] = dom_.side_point(k, parameter[d.idx()]);
    }
    for (param::DiskSide& side : out.sliced.sides)
      for (std::size_t i = 1; i + 1 < side.vertices.size(); ++i) {
        if (parameter[side.vertices[i].idx()] >= 0) side.parameters[i] = parameter[side.vertices[i].idx()];
        if (side.parameters[i] <= side.parameters[i - 1]) {
          problem = "two side vertices slid onto one side parameter";
          return std::nullopt;
        }
      }
    out.border = param::border_places(out.sliced);
    out.certificate = exact::certify_embedding(out.planar(), dom_.corners, param::boundary_constraints(out.sliced));
    if (!out.certificate.valid()) {
      problem = "the relaxed target's embedding failed its certificate: " + out.certificate.describe();
      return std::nullopt;
    }
    return out;
  }

  // The largest alpha before a disk triangle turns over when its vertices move by alpha * move.
  double flip_bound(const Eigen::VectorXd& move) const {
    double alpha = std::numeric_limits<double>::infinity();
    for (const auto& cd : corner_copy_) {
      std::array<Vec2, 3> x, dx;
      for (std::size_t k = 0; k < 3; ++k) {
        x[k] = at(cd[k]);
        const std::size_t v = e_.sliced.disk.original_vertex[cd[k]].idx();
        dx[k] = derivative(cd[k]) * move.segment<2>(static_cast<Eigen::Index>(2 * v));
      }
      alpha = std::min(alpha, first_flip(x[1] - x[0], x[2] - x[0], dx[1] - dx[0], dx[2] - dx[0]));
    }
    return alpha;
  }

  const std::vector<std::array<std::uint32_t, 3>>& copies() const { return corner_copy_; }

 private:
  Vec2 corner(std::size_t k) const {
    const exact::Point2& c = dom_.corner(k);
    return {c.x, c.y};
  }
  // The side disk vertex d lies on, and whether its parameter runs against its vertex's home one.
  std::pair<std::size_t, bool> side_of(std::uint32_t d) const {
    const std::size_t v = e_.sliced.disk.original_vertex[d].idx();
    const auto k = static_cast<std::size_t>(e_.border[d].side);
    return {k, k != static_cast<std::size_t>(e_.border[home_[v]].side)};
  }

  const param::DiskEmbedding& e_;
  const param::PolygonDomain& dom_;
  std::vector<Kind> kind_;
  std::vector<std::uint32_t> home_;  // per surface vertex: its first disk copy
  std::vector<Vec2> p_;              // free vertices' positions
  std::vector<double> t_;            // sliding vertices' parameters on their home side
  std::vector<std::array<Vertex, 3>> corner_vertex_;  // per face, its surface vertices
  std::vector<std::array<std::uint32_t, 3>> corner_copy_;  // per face, its disk vertices
};

// One disk moving on its polygon. Its energy is measured either against the polygon itself
// (the parameterization's own symmetric Dirichlet, disk triangle against the mesh triangle at
// the polygon's area) or against a source surface (the map's: each triangle against the one its
// vertices' images span there, both at unit area, plus a small share of its own).
class DiskRelaxation {
 public:
  DiskRelaxation(const param::DiskEmbedding& e, const DiskImage* onto) : image_(onto), motion_(e), target_(e) {}

  std::string initialize() {
    if (std::string why = motion_.initialize(); !why.empty()) return why;
    const Mesh& surface = target_.sliced.surface;
    const double area = surface_area(surface);
    const double polygon = target_.domain.twice_area().get_d() / 2;
    rest_self_ = rest_shapes(surface, motion_.corners(), std::sqrt(polygon / area));
    rest_onto_ = rest_shapes(surface, motion_.corners(), std::sqrt(1 / area));
    images_.resize(image_ ? motion_.vertices() : 0);
    if (!images_at(nullptr, 0, images_)) return "a target vertex lies outside the source's polygon";
    energy_ = energy_at(images_, nullptr, 0);
    return std::isfinite(energy_) ? std::string() : "the target's embedding has a degenerate triangle";
  }
  double energy() const { return energy_; }  // what the steps lower
  // The map's own energy (against the source), without the parameterization's share.
  double map_energy() const {
    double e = 0;
    const auto& corners = motion_.corners();
    for (std::size_t f = 0; f < corners.size() && image_; ++f) e += map_term(f, images_);
    return e;
  }

  bool step() {
    const std::size_t n = motion_.vertices();
    std::vector<Mat32> M(image_ ? n : 0);
    for (std::size_t v = 0; v < M.size(); ++v) {
      Vec3 y;
      Mat32 J;
      if (!image_->at(motion_.at(motion_.home(v)), y, &J)) return false;
      M[v] = J * motion_.derivative(motion_.home(v));
    }
    step_.begin(n);
    const auto& corners = motion_.corners();
    const double self_weight = (image_ ? kParameterizationWeight : 1.0) / rest_self_.total_area();
    for (std::size_t f = 0; f < corners.size(); ++f) {
      const auto& cv = corners[f];
      std::array<Vec3, 3> y;
      std::array<Mat32, 3> dy;
      for (std::size_t k = 0; k < 3; ++k) {
        const std::uint32_t d = motion_.copies()[f][k];
        y[k] << motion_.at(d), 0;
        dy[k].setZero();
        dy[k].topRows<2>() = motion_.derivative(d);
      }
      if (!step_.add(cv, rest_self_, f, y, dy, self_weight)) return false;
      if (!image_) continue;
      for (std::size_t k = 0; k < 3; ++k) {
        y[k] = images_[cv[k].idx()];
        dy[k] = M[cv[k].idx()];
      }
      if (!step_.add(cv, rest_onto_, f, y, dy, 1.0)) return false;
    }
    Eigen::VectorXd move;
    if (!step_.solve(move)) return false;
    double alpha = std::min(1.0, 0.8 * motion_.flip_bound(move));
    std::vector<Vec3> images(images_.size());
    for (int halvings = 0; halvings < 20; ++halvings, alpha /= 2) {
      if (!images_at(&move, alpha, images)) continue;
      const double e = energy_at(images, &move, alpha);
      if (!(e < energy_)) continue;
      if (!motion_.advance(move, alpha)) continue;
      images_.swap(images);
      energy_ = e;
      return true;
    }
    return false;
  }

  std::optional<param::DiskEmbedding> embedding(std::string& problem) const { return motion_.embedding(problem); }

 private:
  static mesh::Point3 point(const Vec3& y) { return {y.x(), y.y(), y.z()}; }
  // Face f's term of the map's energy.
  double map_term(std::size_t f, const std::vector<Vec3>& images) const {
    const auto& c = motion_.corners()[f];
    return rest_onto_.area[f] * face_energy(rest_onto_, f, point(images[c[0].idx()]), point(images[c[1].idx()]), point(images[c[2].idx()]));
  }
  bool images_at(const Eigen::VectorXd* move, double alpha, std::vector<Vec3>& out) const {
    for (std::size_t v = 0; v < out.size(); ++v)
      if (!image_->at(motion_.at(motion_.home(v), move, alpha), out[v])) return false;
    return true;
  }
  // Infinite when a disk triangle turns over or a sliding vertex leaves its side.
  double energy_at(const std::vector<Vec3>& images, const Eigen::VectorXd* move, double alpha) const {
    double onto = 0, self = 0;
    for (std::size_t f = 0; f < motion_.corners().size(); ++f) {
      std::array<Vec2, 3> x;
      for (std::size_t k = 0; k < 3; ++k) x[k] = motion_.at(motion_.copies()[f][k], move, alpha);
      if (!(cross(x[1] - x[0], x[2] - x[0]) > 0)) return std::numeric_limits<double>::infinity();
      if (image_) onto += map_term(f, images);
      self += rest_self_.area[f] * face_energy(rest_self_, f, mesh::Point3(x[0].x(), x[0].y(), 0), mesh::Point3(x[1].x(), x[1].y(), 0),
                                               mesh::Point3(x[2].x(), x[2].y(), 0));
    }
    return image_ ? onto + kParameterizationWeight * self / rest_self_.total_area() : self / rest_self_.total_area();
  }

  const DiskImage* image_;  // null: the parameterization's own energy
  DiskMotion motion_;
  const param::DiskEmbedding& target_;
  double energy_ = 0;
  RestShapes rest_self_, rest_onto_;
  std::vector<Vec3> images_;
  LocalGlobalStep step_;
};

// The map's energy with the disk e where it is over `onto`: NaN when it cannot be measured.
double map_energy_on(const DiskImage& onto, const param::DiskEmbedding& e) {
  DiskRelaxation r(e, &onto);
  return r.initialize().empty() ? r.map_energy() : std::numeric_limits<double>::quiet_NaN();
}

// Relaxes one disk (against `onto`, or its own parameterization) until an iteration lowers the
// energy by less than the tolerance; the certified result, or nullopt with why.
std::optional<param::DiskEmbedding> relax_disk(const param::DiskEmbedding& e, const DiskImage* onto, const RelaxOptions& options, int& iterations,
                                               double& before, double& after, std::string& why) {
  DiskRelaxation r(e, onto);
  iterations = 0;
  if (why = r.initialize(); !why.empty()) return std::nullopt;
  auto measured = [&] { return onto ? r.map_energy() : r.energy(); };
  before = measured();
  while (iterations < options.max_iterations) {
    mesh::check_interrupt();
    const double last = r.energy();
    if (!r.step()) break;
    ++iterations;
    if (last - r.energy() < options.tolerance * last) break;
  }
  after = measured();
  if (iterations == 0 || !(after < before)) {
    why = "no step lowered the energy";
    return std::nullopt;
  }
  return r.embedding(why);
}

}  // namespace

std::optional<RelaxedMap> relax_disk_map(const param::DiskEmbedding& source, const param::DiskEmbedding& target, const RelaxOptions& options,
                                         RelaxReport& report) {
  const auto t0 = std::chrono::steady_clock::now();
  auto done = [&](std::optional<RelaxedMap> m, std::string status) {
    report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    report.relaxed = m.has_value();
    report.status = std::move(status);
    return m;
  };
  if (source.domain.corners.size() != target.domain.corners.size() || source.sliced.word != target.sliced.word)
    return done(std::nullopt, "not relaxed: the two disks lie on different polygons");
  // 1. Each parameterization evened out on its own (the raw ones crowd the surface into the
  //    polygon's corners, where the map's chords would not see how it bends). A few steps do
  //    that; evening further makes the parameterizations no more alike (measured on cow ->
  //    bull with eight curves: meta-mesh energy 18 after about 15 steps each, 23 when run to
  //    the map stage's tolerance, in twice the time).
  double before = 0, after = 0;
  std::string why;
  RelaxOptions evening = options;
  evening.tolerance = kEveningTolerance;
  std::optional<param::DiskEmbedding> s = relax_disk(source, nullptr, evening, report.source_iterations, before, after, why);
  report.source_relaxed = s.has_value();
  report.source_status = s ? std::string() : why;
  const param::DiskEmbedding& from = s ? *s : source;
  std::optional<param::DiskEmbedding> t = relax_disk(target, nullptr, evening, report.target_iterations, before, after, why);
  const param::DiskEmbedding& start = t ? *t : target;
  // 2. The map: the target over the source.
  const double scale = 1 / std::sqrt(surface_area(source.sliced.surface));
  const double raw = map_energy_on(DiskImage(source, scale), target);
  const DiskImage image(from, scale);
  std::optional<param::DiskEmbedding> m = relax_disk(start, &image, options, report.iterations, before, after, why);
  report.energy_before = std::isfinite(raw) ? raw : before;
  report.energy_after = m ? after : report.energy_before;
  if (!m) return done(std::nullopt, "not relaxed: " + why);
  if (!(after < report.energy_before)) return done(std::nullopt, "not relaxed: relaxing did not lower the energy of the raw map");
  return done(RelaxedMap{s ? std::move(*s) : source, std::move(*m), std::nullopt}, {});
}

}  // namespace topomap::relax
