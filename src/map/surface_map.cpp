#include "map/surface_map.h"

#include "map/base_search.h"
#include "map/shape_alignment.h"

#include "mesh/build_mesh.h"

#include "exact/meta_mesh.h"
#include "mesh/load_mesh.h"
#include "mesh/topology_report.h"
#include "mesh/triangle_indices.h"
#include "topology/homology.h"
#include "mesh/interrupt.h"

#include <gmpxx.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>

namespace topomap::map {
namespace {

using mesh::Halfedge;
using mesh::Mesh;
using mesh::Vertex;
using topology::Loop;

std::vector<mesh::Point3> points_of(const Mesh& m) {
  std::vector<mesh::Point3> p;
  p.reserve(m.number_of_vertices());
  for (Vertex v : m.vertices()) p.push_back(m.point(v));
  return p;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

Loop reversed(const Mesh& m, const Loop& l) {
  Loop r;
  for (auto it = l.rbegin(); it != l.rend(); ++it) r.push_back(m.opposite(*it));
  return r;
}

// --- exact integer/rational matrices (2g x 2g, small) ---
using QMatrix = std::vector<std::vector<mpq_class>>;

QMatrix to_q(const Matrix& a) {
  QMatrix q(a.size(), std::vector<mpq_class>(a.empty() ? 0 : a[0].size()));
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < a[i].size(); ++j) q[i][j] = a[i][j];
  return q;
}

QMatrix multiply(const QMatrix& a, const QMatrix& b) {
  QMatrix c(a.size(), std::vector<mpq_class>(b[0].size(), 0));
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t k = 0; k < b.size(); ++k)
      for (std::size_t j = 0; j < b[0].size(); ++j) c[i][j] += a[i][k] * b[k][j];
  return c;
}

QMatrix inverse(QMatrix a) {
  const std::size_t n = a.size();
  QMatrix inv(n, std::vector<mpq_class>(n, 0));
  for (std::size_t i = 0; i < n; ++i) inv[i][i] = 1;
  for (std::size_t c = 0; c < n; ++c) {
    std::size_t p = c;
    while (p < n && a[p][c] == 0) ++p;
    if (p == n) throw std::logic_error("surface_map: singular class matrix");
    std::swap(a[p], a[c]);
    std::swap(inv[p], inv[c]);
    const mpq_class d = a[c][c];
    for (std::size_t j = 0; j < n; ++j) {
      a[c][j] /= d;
      inv[c][j] /= d;
    }
    for (std::size_t r = 0; r < n; ++r)
      if (r != c && a[r][c] != 0) {
        const mpq_class f = a[r][c];
        for (std::size_t j = 0; j < n; ++j) {
          a[r][j] -= f * a[c][j];
          inv[r][j] -= f * inv[c][j];
        }
      }
  }
  return inv;
}

std::optional<Matrix> as_integer(const QMatrix& q) {
  Matrix m(q.size(), std::vector<long>(q.empty() ? 0 : q[0].size()));
  for (std::size_t i = 0; i < q.size(); ++i)
    for (std::size_t j = 0; j < q[i].size(); ++j) {
      if (q[i][j].get_den() != 1) return std::nullopt;
      m[i][j] = q[i][j].get_num().get_si();
    }
  return m;
}

Matrix to_integer(const QMatrix& q) {
  std::optional<Matrix> m = as_integer(q);
  if (!m) throw std::logic_error("surface_map: a homology matrix is not integral");
  return *m;
}

// Rows of the classes in the rotated order, with the signs of reversed loops.
Matrix rotate_classes(const Matrix& c, int k) {
  const std::size_t n = c.size();
  auto neg = [](std::vector<long> v) {
    for (long& x : v) x = -x;
    return v;
  };
  if (n == 2) {
    switch (k) {
      case 0: return c;
      case 1: return {c[1], neg(c[0])};
      case 2: return {neg(c[0]), neg(c[1])};
      default: return {neg(c[1]), c[0]};
    }
  }
  const std::size_t g = n / 2;
  Matrix r;
  for (std::size_t i = 0; i < g; ++i) {
    const std::size_t from = (i + static_cast<std::size_t>(k)) % g;
    r.push_back(c[2 * from]);
    r.push_back(c[2 * from + 1]);
  }
  return r;
}

void check_rotation(int genus, int k) {
  const int limit = genus == 1 ? 4 : genus;
  if (k < 0 || k >= limit)
    throw std::invalid_argument("--rotate " + std::to_string(k) + " is out of range: 0.." + std::to_string(limit - 1) + " for genus " +
                                std::to_string(genus));
}

// The halfedges of `to` (the sliced surface) along each halfedge of a loop on `from` (the basis
// mesh): the same vertex pair, or the chain of vertices `to` added on that edge (chord
// midpoints, seam crossings of a relaxed map), which lie on its segment in increasing order.
Loop loop_on_surface(const Mesh& from, const Mesh& to, const Loop& l) {
  Loop out;
  for (Halfedge h : l) {
    const Vertex u = from.source(h), w = from.target(h);
    const mesh::Point3 &pu = from.point(u), &pw = from.point(w);
    const mesh::Vector3 e = pw - pu;
    const double len2 = e.squared_length();
    Vertex at = u;
    double t_at = 0;
    while (at != w) {
      Halfedge next = Mesh::null_halfedge();
      double t_next = 2;
      for (Halfedge in : to.halfedges_around_target(to.halfedge(at))) {
        const Halfedge g = to.opposite(in);  // at -> x
        const Vertex x = to.target(g);
        if (x == w) {
          if (t_next > 1) next = g, t_next = 1;
          continue;
        }
        if (x.idx() < from.number_of_vertices()) continue;
        const mesh::Vector3 d = to.point(x) - pu;
        const double t = (d * e) / len2;
        const double off = (d - t * e).squared_length();
        if (t > t_at + 1e-12 && t < t_next && off <= 1e-18 * len2) next = g, t_next = t;
      }
      if (next == Mesh::null_halfedge()) throw std::logic_error("surface_map: a loop edge is missing from the sliced surface");
      out.push_back(next);
      at = to.target(next);
      t_at = t_next;
    }
  }
  return out;
}

// Whether a meta-vertex is a vertex of input A (of_a) or B: kind Both, or that input's vertex
// inside a face or on an edge of the other.
bool is_vertex_of(const exact::MetaVertex& mv, bool of_a) {
  using K = exact::MetaVertexKind;
  return mv.kind == K::Both || mv.kind == (of_a ? K::AVertexInBFace : K::BVertexInAFace) ||
         mv.kind == (of_a ? K::AVertexOnBEdge : K::BVertexOnAEdge);
}

// The meta-vertex that is each vertex of input A (of_a) or B.
std::vector<std::uint32_t> meta_vertex_of_inputs(const exact::Overlay& o, bool of_a, std::size_t inputs) {
  std::vector<std::uint32_t> at(inputs, UINT32_MAX);
  for (std::uint32_t v = 0; v < o.vertices.size(); ++v)
    if (is_vertex_of(o.vertices[v], of_a)) at[of_a ? o.vertices[v].a : o.vertices[v].b] = v;
  return at;
}

// The disk vertex of each surface halfedge's source, in the face of that halfedge (faces keep
// their numbers from the surface to the disk).
std::vector<std::uint32_t> disk_path(const param::DiskEmbedding& e, const Loop& l) {
  const Mesh& s = e.sliced.surface;
  const Mesh& d = e.sliced.disk.mesh;
  std::vector<std::uint32_t> path;  // pairs (p, q) of disk vertices per halfedge
  for (Halfedge h : l) {
    const mesh::Face f(s.face(h).idx());
    std::uint32_t p = UINT32_MAX, q = UINT32_MAX;
    for (Halfedge g : d.halfedges_around_face(d.halfedge(f))) {
      if (e.sliced.disk.original_vertex[d.source(g).idx()] == s.source(h) && e.sliced.disk.original_vertex[d.target(g).idx()] == s.target(h)) {
        p = d.source(g).idx();
        q = d.target(g).idx();
      }
    }
    if (p == UINT32_MAX) throw std::logic_error("surface_map: a surface halfedge has no disk copy");
    path.push_back(p);
    path.push_back(q);
  }
  return path;
}

}  // namespace

std::vector<Loop> rotate_loops(const Mesh& m, const std::vector<Loop>& loops, int k) {
  const int genus = static_cast<int>(loops.size() / 2);
  check_rotation(genus, k);
  if (genus == 1) {
    const Loop &a = loops[0], &b = loops[1];
    switch (k) {
      case 0: return loops;
      case 1: return {b, reversed(m, a)};
      case 2: return {reversed(m, a), reversed(m, b)};
      default: return {reversed(m, b), a};
    }
  }
  std::vector<Loop> r;
  for (int i = 0; i < genus; ++i) {
    const int from = (i + k) % genus;
    r.push_back(loops[2 * from]);
    r.push_back(loops[2 * from + 1]);
  }
  return r;
}

bool is_symplectic(const Matrix& f) {
  const std::size_t n = f.size();
  if (n == 0 || n % 2 != 0) return false;
  for (const auto& row : f) {
    if (row.size() != n) return false;
    for (long e : row)
      if (e > kMaxSymplecticEntry || e < -kMaxSymplecticEntry) return false;
  }
  auto j = [](std::size_t r, std::size_t c) -> long {
    if (r % 2 == 0 && c == r + 1) return 1;
    if (r % 2 == 1 && c + 1 == r) return -1;
    return 0;
  };
  for (std::size_t r = 0; r < n; ++r)
    for (std::size_t c = 0; c < n; ++c) {
      long v = 0;  // entries of at most 2^20: no product or sum overflows
      for (std::size_t x = 0; x < n; ++x)
        for (std::size_t y = 0; y < n; ++y) v += f[r][x] * j(x, y) * f[c][y];
      if (v != j(r, c)) return false;
    }
  return true;
}

Vertex default_base(const Mesh& m) {
  Vertex best(0);
  for (Vertex v : m.vertices())
    if (m.degree(v) > m.degree(best)) best = v;
  return best;
}

topology::BasisSet default_bases(const Mesh& m, std::size_t count) {
  topology::BasisOptions o;
  o.count = count;
  mesh::check_interrupt();
  topology::BasisSet set = topology::canonical_bases(m, default_base(m), o);
  mesh::check_interrupt();
  return set;
}

Matrix predicted_homology(const topology::BasisSet& ss, const topology::BasisSet& ts, std::size_t i, std::size_t j, int k) {
  // f* = S0 Si^-1 R T0^-1 (rows: classes in generator coordinates; R: target basis j rotated).
  const QMatrix s0 = to_q(ss.bases.at(0).classes), si = to_q(ss.bases.at(i).classes);
  const QMatrix r = to_q(rotate_classes(ts.bases.at(j).classes, k));
  const QMatrix t0i = inverse(to_q(ts.bases.at(0).classes));
  return to_integer(multiply(multiply(multiply(s0, inverse(si)), r), t0i));
}

Matrix in_frame_bases(const Matrix& f, const Matrix& s0, const Matrix& si, const Matrix& tj, const Matrix& t0) {
  return to_integer(multiply(multiply(multiply(multiply(to_q(s0), inverse(to_q(si))), to_q(f)), to_q(tj)), inverse(to_q(t0))));
}

topology::InputLocation source_input_location(const SurfaceMap& m, Vertex v) {
  const Mesh& sd = m.source.sliced.disk.mesh;
  topology::InputLocation out;
  std::size_t k = 0;
  for (Vertex d : sd.vertices_around_face(sd.halfedge(mesh::Face(m.meta.source_face[v.idx()])))) {
    const double w = m.meta.source_bary[v.idx()][k++];
    for (const auto& [input, share] : m.source.sliced.input_location[m.source.sliced.disk.original_vertex[d.idx()].idx()]) out.emplace_back(input, w * share);
  }
  return out;
}

SurfaceMap map_in_class(const Mesh& source, const Mesh& target, MapOptions options, const Matrix& wanted) {
  if (wanted.size() == 2 && options.relax != MapOptions::Relax::Never && !options.preview) {
    // f* = A^-T with the default bases, so A = F^-T.
    options.relaxation.torus_class = {wanted[1][1], -wanted[1][0], -wanted[0][1], wanted[0][0]};
    SurfaceMap m = map_surfaces(source, target, options);
    if (!m.relaxation.relaxed) throw std::invalid_argument("--homology: the map in that class could not be relaxed (" + m.relaxation.status + ")");
    return m;
  }
  const topology::BasisSet ss = default_bases(source, kHomologySearchBases), ts = default_bases(target, kHomologySearchBases);
  const std::optional<Choice> choice = realize_homology(ss, ts, wanted);
  if (!choice)
    throw std::invalid_argument("--homology cannot be realized within the search (" + std::to_string(kHomologySearchBases) +
                                " bases per mesh, every rotation)");
  options.source_basis = choice->source_basis;
  options.target_basis = choice->target_basis;
  options.rotate = choice->rotate;
  SurfaceMap m = map_surfaces(ss, ts, options);
  measure_landmarks(m, options.relaxation.landmarks);
  return m;
}

std::optional<Choice> realize_homology(const topology::BasisSet& ss, const topology::BasisSet& ts, const Matrix& wanted) {
  const int genus = static_cast<int>(ss.bases.at(0).loops.size() / 2);
  const int rotations = genus == 1 ? 4 : genus;
  for (std::size_t sum = 0; sum < ss.bases.size() + ts.bases.size(); ++sum)
    for (std::size_t i = 0; i < ss.bases.size() && i <= sum; ++i) {
      const std::size_t j = sum - i;
      if (j >= ts.bases.size()) continue;
      for (int k = 0; k < rotations; ++k)
        if (predicted_homology(ss, ts, i, j, k) == wanted) return Choice{i, j, k};
    }
  return std::nullopt;
}

bool overlay_and_glue(SurfaceMap& out, GluedOverlay& g, std::size_t boundaries) {
  const int genus = out.genus;
  // 3. Exact overlay of the two embeddings.
  mesh::check_interrupt();
  auto t0 = std::chrono::steady_clock::now();
  g.pa = out.source.planar();
  g.pb = out.target.planar();
  g.ta = std::make_unique<exact::TriangulationTopology>(g.pa);
  g.tb = std::make_unique<exact::TriangulationTopology>(g.pb);
  const exact::PlanarTriangulation &pa = g.pa, &pb = g.pb;
  const exact::TriangulationTopology &ta = *g.ta, &tb = *g.tb;
  out.overlay = exact::overlay(pa, pb);
  const exact::OverlayCertificate oc = exact::certify_overlay(out.overlay, pa, pb);
  out.certificate.overlay_valid = oc.valid();
  if (!oc.valid()) out.certificate.problem = "overlay: " + oc.problem;
  out.timings.overlay = seconds_since(t0);

  // 4. Meta-mesh: triangulate, lift, glue the partner sides.
  mesh::check_interrupt();
  t0 = std::chrono::steady_clock::now();
  const exact::MetaTriangulation tri = exact::triangulate_faces(out.overlay, ta, tb);
  const std::vector<exact::MetaVertexLocation> at = exact::locate_meta_vertices(out.overlay, ta, tb);
  auto xyz = [](const Mesh& m) {
    std::vector<double> v;
    for (Vertex x : m.vertices())
      for (int i = 0; i < 3; ++i) v.push_back(m.point(x)[i]);
    return v;
  };
  const std::vector<double> src = exact::interpolate(at, true, pa, xyz(out.source.sliced.disk.mesh), 3);
  const std::vector<double> dst = exact::interpolate(at, false, pb, xyz(out.target.sliced.disk.mesh), 3);
  const std::size_t nm = out.overlay.vertices.size();
  // Border key of a meta-vertex: (side, j) of the input vertex it is, glued with (partner, 1 - j).
  auto border_key = [&](std::uint32_t v) -> std::int64_t {
    const exact::MetaVertex& mv = out.overlay.vertices[v];
    const param::BoundaryPlace* p = nullptr;
    if (is_vertex_of(mv, true) && out.source.border[mv.a].on_border()) p = &out.source.border[mv.a];
    else if (is_vertex_of(mv, false) && out.target.border[mv.b].on_border()) p = &out.target.border[mv.b];
    if (!p) return -1;
    const param::PolygonDomain& dom = out.source.domain;
    const std::int64_t corners_from = static_cast<std::int64_t>(dom.sides()) * param::kParameterOne;
    if (p->parameter == 0) return 1 + corners_from + static_cast<std::int64_t>(dom.corner_class[static_cast<std::size_t>(p->side)]);
    const std::int64_t here = static_cast<std::int64_t>(p->side) * param::kParameterOne + p->parameter;
    const std::size_t partner = dom.partner(static_cast<std::size_t>(p->side));
    if (partner == param::PolygonDomain::kNoPartner) return 1 + here;  // on a boundary of the surface
    const std::int64_t there = static_cast<std::int64_t>(partner) * param::kParameterOne + (param::kParameterOne - p->parameter);
    return 1 + std::min(here, there);
  };
  out.meta.glued_from.assign(nm, UINT32_MAX);
  std::map<std::int64_t, std::uint32_t> glued;
  std::vector<std::uint32_t> representative;
  for (std::uint32_t v = 0; v < nm; ++v) {
    const std::int64_t key = border_key(v);
    if (key >= 0) {
      const auto [it, fresh] = glued.emplace(key, static_cast<std::uint32_t>(representative.size()));
      if (fresh) representative.push_back(v);
      out.meta.glued_from[v] = it->second;
    } else {
      out.meta.glued_from[v] = static_cast<std::uint32_t>(representative.size());
      representative.push_back(v);
    }
  }
  {
    std::vector<mesh::Point3> points;
    points.reserve(representative.size());
    for (std::uint32_t r : representative) points.emplace_back(src[3 * r], src[3 * r + 1], src[3 * r + 2]);
    std::vector<std::array<std::uint32_t, 3>> triangles;
    triangles.reserve(tri.triangles.size());
    for (const auto& t : tri.triangles)
      triangles.push_back({out.meta.glued_from[t[0]], out.meta.glued_from[t[1]], out.meta.glued_from[t[2]]});
    mesh::BuiltMesh built = mesh::build_manifold_mesh(points, triangles);
    if (!built.ok()) {
      out.certificate.problem = "meta-mesh: " + built.problem;
      out.timings.metamesh = seconds_since(t0);
      return false;
    }
    out.meta.mesh = std::move(built.mesh);
  }
  const mesh::TopologyReport rm = mesh::compute_topology_report(out.meta.mesh);
  out.certificate.metamesh_manifold = rm.boundary_loops.size() == boundaries && rm.components == 1 && rm.genus == genus &&
                                      rm.euler_characteristic == 2 - 2 * genus - static_cast<long>(boundaries);
  if (!out.certificate.metamesh_manifold)
    out.certificate.problem = "meta-mesh: not a connected surface of genus " + std::to_string(genus) + " with " + std::to_string(boundaries) + " boundary loops";
  for (std::uint32_t r : representative) {
    out.meta.target_position.emplace_back(dst[3 * r], dst[3 * r + 1], dst[3 * r + 2]);
    out.meta.kind.push_back(out.overlay.vertices[r].kind);
    out.meta.source_face.push_back(at[r].a_face);
    out.meta.source_bary.push_back(at[r].a_bary);
  }
  // Every surface vertex is one meta-vertex: all its disk copies glue to the same one.
  g.meta_of_a = meta_vertex_of_inputs(out.overlay, true, out.source.uv.size());
  g.meta_of_b = meta_vertex_of_inputs(out.overlay, false, out.target.uv.size());
  const std::vector<std::uint32_t> &meta_of_a = g.meta_of_a, &meta_of_b = g.meta_of_b;
  auto vertex_map = [&](const param::DiskEmbedding& e, bool of_a) {
    std::vector<Vertex> m(e.sliced.surface.number_of_vertices(), Mesh::null_vertex());
    const std::vector<std::uint32_t>& meta_of_disk = of_a ? meta_of_a : meta_of_b;
    bool ok = true;
    for (std::size_t d = 0; d < meta_of_disk.size(); ++d) {
      if (meta_of_disk[d] == UINT32_MAX) {
        ok = false;
        continue;
      }
      const Vertex glued_vertex(out.meta.glued_from[meta_of_disk[d]]);
      Vertex& slot = m[e.sliced.disk.original_vertex[d].idx()];
      if (slot == Mesh::null_vertex()) slot = glued_vertex;
      else if (slot != glued_vertex) ok = false;
    }
    for (Vertex v : m) ok = ok && v != Mesh::null_vertex();
    return std::pair{m, ok};
  };
  auto [sv, sok] = vertex_map(out.source, true);
  auto [tv, tok] = vertex_map(out.target, false);
  out.meta.source_vertex_at = std::move(sv);
  out.meta.target_vertex_at = std::move(tv);
  out.certificate.contains_every_vertex = sok && tok;
  out.distortion = mesh::measure_distortion(points_of(out.meta.mesh), out.meta.target_position, mesh::triangle_indices(out.meta.mesh));
  if (!out.certificate.contains_every_vertex && out.certificate.problem.empty())
    out.certificate.problem = "meta-mesh: a surface vertex is missing or split";
  out.timings.metamesh = seconds_since(t0);
  return out.certificate.overlay_valid && out.certificate.metamesh_manifold && out.certificate.contains_every_vertex;
}


namespace {
// --homotopy auto for g >= 2: the target's base searched for (map/base_search.h).
SurfaceMap map_searching_bases(const Mesh& source, const Mesh& target, const topology::BasisSet& ss, const topology::BasisSet& ts,
                               const MapOptions& options);
// The target's loops from options.target_base; f* in the default bases' coordinates.
SurfaceMap map_from_target_base(const Mesh& target, const topology::BasisSet& ss, const topology::BasisSet& ts, const MapOptions& options);

// Genus 0: both meshes on the sphere, the map relaxed there, cut along one tetrahedron onto a
// hexagon and overlaid as any other pair. H1 is trivial: f* is the empty matrix, and the
// meta-mesh certified as genus 0 is what makes that so.
SurfaceMap map_genus_zero(const Mesh& source, const Mesh& target, const MapOptions& options) {
  if (options.rotate != 0) throw std::invalid_argument("--rotate has no meaning for genus 0");
  SurfaceMap out;
  out.genus = 0;
  relax::SphereOptions so;
  so.relax = options.relax != MapOptions::Relax::Never;
  so.max_iterations = options.relaxation.max_iterations;
  so.tolerance = options.relaxation.tolerance;
  so.pins = options.pins;
  so.landmarks = options.relaxation.landmarks;
  relax::SphereReport report;
  relax::SphereMap sm = relax::map_spheres(source, target, so, report);
  out.source = std::move(sm.source);
  out.target = std::move(sm.target);
  out.source_input = out.source.sliced.input_location;
  out.target_input = out.target.sliced.input_location;
  out.certificate.source_embedding_injective = out.source.certificate.valid();
  out.certificate.target_embedding_injective = out.target.certificate.valid();
  out.timings.relax = report.seconds;
  relax::RelaxReport& r = out.relaxation;
  r.relaxed = report.relaxed;
  r.status = report.relaxed ? "" : "not asked (--no-relax)";
  r.energy_before = report.energy_before;
  r.energy_after = report.energy_after;
  r.source_iterations = report.source_iterations;
  r.target_iterations = report.target_iterations;
  r.iterations = report.iterations;
  r.source_relaxed = true;  // both embeddings are evened out in either mode
  r.source_status = "evened";
  r.seconds = report.seconds;
  out.sphere = report;
  if (options.preview) return out;
  GluedOverlay glued;
  if (!overlay_and_glue(out, glued, 0)) return out;
  out.certificate.homology_matches_prediction = out.certificate.metamesh_manifold;
  return out;
}
}  // namespace

SurfaceMap map_surfaces(const Mesh& source, const Mesh& target, const MapOptions& options) {
  const mesh::TopologyReport rs = mesh::compute_topology_report(source), rt = mesh::compute_topology_report(target);
  if (!rs.boundary_loops.empty() || !rt.boundary_loops.empty())
    throw std::invalid_argument("surfaces with boundary are mapped through their features");
  if (rs.genus != rt.genus)
    throw std::invalid_argument("genus differs: source " + std::to_string(rs.genus) + ", target " + std::to_string(rt.genus));
  if (rs.genus == 0) return map_genus_zero(source, target, options);
  check_rotation(static_cast<int>(rs.genus), options.rotate);
  const auto t0 = std::chrono::steady_clock::now();
  const topology::BasisSet ss = default_bases(source, options.source_basis + 1);
  const topology::BasisSet ts = default_bases(target, options.target_basis + 1);
  const double bases = seconds_since(t0);
  SurfaceMap out = options.homotopy_auto && rs.genus >= 2 && !options.preview ? map_searching_bases(source, target, ss, ts, options)
                   : options.target_base && !options.homotopy_auto && *options.target_base != default_base(target)
                       ? map_from_target_base(target, ss, ts, options)
                       : map_surfaces(ss, ts, options);
  out.timings.bases += bases;
  measure_landmarks(out, options.relaxation.landmarks);
  return out;
}

double SurfaceMap::landmark_mean() const {
  if (landmark_error.empty()) return std::numeric_limits<double>::quiet_NaN();
  double sum = 0;
  for (double e : landmark_error) sum += e;
  return sum / static_cast<double>(landmark_error.size());
}

void measure_landmarks(SurfaceMap& m, const std::vector<relax::Landmark>& landmarks) {
  m.landmark_error.clear();
  if (landmarks.empty() || m.meta.mesh.number_of_vertices() == 0) return;
  const Mesh& target = m.target.sliced.surface;
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  for (Vertex v : target.vertices())
    for (int i = 0; i < 3; ++i) {
      lo[i] = std::min(lo[i], target.point(v)[i]);
      hi[i] = std::max(hi[i], target.point(v)[i]);
    }
  const double diagonal = std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) + (hi[2] - lo[2]) * (hi[2] - lo[2]));
  for (const relax::Landmark& l : landmarks) {
    const std::optional<Vertex> s = relax::vertex_of_input(m.source_input, l.source), t = relax::vertex_of_input(m.target_input, l.target);
    if (!s || !t || s->idx() >= m.meta.source_vertex_at.size()) {
      m.landmark_error.push_back(std::numeric_limits<double>::quiet_NaN());
      continue;
    }
    const mesh::Point3& image = m.meta.target_position[m.meta.source_vertex_at[s->idx()].idx()];
    m.landmark_error.push_back(std::sqrt(CGAL::squared_distance(image, target.point(*t))) / diagonal);
  }
}

namespace {

struct RawEmbeddings {
  param::DiskEmbedding source, target;
};

// Stages 2 and 2b: both embeddings, tau, the relaxation and the predicted f*. When `raw` is
// given and the map was relaxed in the raw map's class, the raw embeddings are kept there; when
// `unmoved` is given and the relaxation moved the source against the relaxed target, the source
// before that is kept there.
SurfaceMap embed_and_relax(const topology::BasisSet& ss, const topology::BasisSet& ts, const MapOptions& options,
                           std::optional<RawEmbeddings>* raw = nullptr, std::optional<param::DiskEmbedding>* unmoved = nullptr) {
  SurfaceMap out;
  out.genus = static_cast<int>(ss.bases.at(0).loops.size() / 2);
  if (static_cast<int>(ts.bases.at(0).loops.size() / 2) != out.genus) throw std::invalid_argument("genus differs");
  out.rotate = options.rotate;
  out.source_basis = options.source_basis;
  out.target_basis = options.target_basis;
  check_rotation(out.genus, options.rotate);
  if (options.source_basis >= ss.bases.size() || options.target_basis >= ts.bases.size())
    throw std::invalid_argument("map_surfaces: the bases asked for were not computed");
  auto t0 = std::chrono::steady_clock::now();

  // 2. Embeddings; tau relabels the target's loops.
  t0 = std::chrono::steady_clock::now();
  out.source = param::embed_side(0, param::slice_along_basis(ss, options.source_basis), options.embed);
  const std::vector<Loop> rotated = rotate_loops(ts.mesh, ts.bases[options.target_basis].loops, options.rotate);
  out.target = param::embed_side(1, param::slice_along_loops(ts.mesh, ts.input_location, ts.base, rotated), options.embed);
  out.certificate.source_embedding_injective = out.source.certificate.valid();
  out.certificate.target_embedding_injective = out.target.certificate.valid();
  out.timings.embeddings = seconds_since(t0);
  const bool relax = !options.preview && options.relax == MapOptions::Relax::Always;
  if (relax) {
    t0 = std::chrono::steady_clock::now();
    if (std::optional<relax::RelaxedMap> relaxed = relax::relax_map(out.source, out.target, options.relaxation, out.relaxation)) {
      if (raw && out.relaxation.torus_class == std::array<long, 4>{1, 0, 0, 1}) *raw = RawEmbeddings{std::move(out.source), std::move(out.target)};
      if (unmoved && relaxed->unmoved_source) *unmoved = std::move(relaxed->unmoved_source);
      out.source = std::move(relaxed->source);
      out.target = std::move(relaxed->target);
      out.certificate.source_embedding_injective = out.source.certificate.valid();
      out.certificate.target_embedding_injective = out.target.certificate.valid();
    }
    out.timings.relax = seconds_since(t0);
  } else {
    out.relaxation.status = options.preview ? "not relaxed: preview" : "not relaxed: --no-relax";
    if (!options.preview) out.relaxation.energy_before = out.relaxation.energy_after = relax::map_energy(out.source, out.target);
  }
  out.source_input = out.source.sliced.input_location;
  out.target_input = out.target.sliced.input_location;

  out.predicted = predicted_homology(ss, ts, options.source_basis, options.target_basis, options.rotate);
  if (out.relaxation.relaxed && out.relaxation.torus_class != std::array<long, 4>{1, 0, 0, 1}) {
    // The target was composed with x -> A x on the flat torus: in the polygon's side
    // coordinates (source basis i) classes go c -> c A^-T, so f* = S0 Si^-1 A^-T Si S0^-1 f*_raw.
    const auto& a = out.relaxation.torus_class;
    const QMatrix a_inv_t = to_q(Matrix{{a[3], -a[2]}, {-a[1], a[0]}});
    const QMatrix s0 = to_q(ss.bases.at(0).classes), si = to_q(ss.bases.at(options.source_basis).classes);
    out.predicted = to_integer(multiply(multiply(multiply(multiply(s0, inverse(si)), a_inv_t), multiply(si, inverse(s0))), to_q(out.predicted)));
  }
  return out;
}

// The energy a candidate class is judged by: the relaxed map's, or the raw map's when it stayed.
double candidate_energy(const SurfaceMap& m) {
  return m.relaxation.relaxed ? m.relaxation.energy_after : m.relaxation.energy_before;
}

}  // namespace

SurfaceMap map_surfaces(const topology::BasisSet& ss, const topology::BasisSet& ts, const MapOptions& options) {
  const int genus = static_cast<int>(ss.bases.at(0).loops.size() / 2);
  SurfaceMap out;
  std::optional<RawEmbeddings> raw;
  std::optional<param::DiskEmbedding> unmoved;
  if (options.homotopy_auto && genus >= 2) {
    // Every rotation of the default bases (relaxed if asked); the least energy kept (landmarks
    // first, when given).
    std::vector<ClassCandidate> tried;
    std::vector<SurfaceMap> maps;
    std::vector<std::pair<double, double>> scores;
    for (int k = 0; k < genus; ++k) {
      MapOptions o = options;
      o.rotate = k;
      SurfaceMap m = embed_and_relax(ss, ts, o);
      tried.push_back({m.predicted, candidate_energy(m), m.relaxation.relaxed});
      tried.back().landmark_error = m.relaxation.landmark_error;
      scores.emplace_back(m.relaxation.landmark_error, candidate_energy(m));
      maps.push_back(std::move(m));
    }
    out = std::move(maps[relax::choose_candidate(scores)]);
    out.candidates = std::move(tried);
  } else {
    MapOptions o = options;
    if (options.homotopy_auto && genus == 1) o.relaxation.choose_torus_class = true;
    out = embed_and_relax(ss, ts, o, options.preview ? nullptr : &raw, options.preview ? nullptr : &unmoved);
    for (const relax::RelaxReport::Candidate& c : out.relaxation.candidates) {
      const auto& a = c.torus_class;
      out.candidates.push_back({Matrix{{a[3], -a[2]}, {-a[1], a[0]}}, c.energy, true});
      out.candidates.back().landmark_error = c.landmark_error;
    }
  }
  if (options.preview) return out;

  {
    GluedOverlay glued_overlay;
    if (overlay_and_glue(out, glued_overlay, 0)) measure_homology(out, glued_overlay, ss, ts);
  }
  // The relaxation lowers its own energies, which see the map at the vertices only. The maps
  // of the same class it passed through are measured on their meta-meshes too, and the lowest
  // distortion stays (landmarks first, when given; a certified map before one that is not):
  // the relaxed map without its last stage (the source moved against the relaxed target), then
  // the raw map.
  auto measured = [&](param::DiskEmbedding source, param::DiskEmbedding target) {
    SurfaceMap alt;
    alt.genus = out.genus;
    alt.rotate = out.rotate;
    alt.source_basis = out.source_basis;
    alt.target_basis = out.target_basis;
    alt.source = std::move(source);
    alt.target = std::move(target);
    alt.source_input = alt.source.sliced.input_location;
    alt.target_input = alt.target.sliced.input_location;
    alt.predicted = out.predicted;
    alt.certificate.source_embedding_injective = alt.source.certificate.valid();
    alt.certificate.target_embedding_injective = alt.target.certificate.valid();
    alt.timings = out.timings;
    alt.relaxation = out.relaxation;
    alt.candidates = out.candidates;
    GluedOverlay glued_overlay;
    if (overlay_and_glue(alt, glued_overlay, 0)) measure_homology(alt, glued_overlay, ss, ts);
    return alt;
  };
  // Keeps alt instead of out when it measures better (the status then says why); both
  // overlays' times are counted either way.
  auto keep_better = [&](SurfaceMap alt, const std::string& what, const std::string& rival) -> std::optional<std::string> {
    const double current = out.distortion.symmetric_dirichlet.mean, other = alt.distortion.symmetric_dirichlet.mean;
    measure_landmarks(out, options.relaxation.landmarks);
    measure_landmarks(alt, options.relaxation.landmarks);
    const bool wins = relax::choose_candidate({{out.landmark_mean(), current}, {alt.landmark_mean(), other}}) == 1 || other == current;
    const bool keep = alt.certificate.valid() && (!out.certificate.valid() || wins);
    SurfaceMap& kept = keep ? alt : out;
    const SurfaceMap& dropped = keep ? out : alt;
    kept.timings.overlay += dropped.timings.overlay;
    kept.timings.metamesh += dropped.timings.metamesh;
    kept.timings.homology += dropped.timings.homology;
    if (!keep) return std::nullopt;
    std::string why;
    if (!out.certificate.valid())
      why = what + " kept: " + rival + " failed its certificate (" + out.certificate.problem + ")";
    else if (other < current)
      why = what + " kept: its measured symmetric Dirichlet energy (" + std::to_string(other) + ") is below " + rival + "'s (" + std::to_string(current) + ")";
    else if (other == current)
      why = what + " kept: its measured symmetric Dirichlet energy equals " + rival + "'s (" + std::to_string(current) + ")";
    else  // the landmarks decided (relax::choose_candidate)
      why = what + " kept: nearer the landmarks (mean " + std::to_string(alt.landmark_mean()) + " of the diagonal against " + rival + "'s " +
            std::to_string(out.landmark_mean()) + "), though its measured symmetric Dirichlet energy (" + std::to_string(other) + ") is above " +
            rival + "'s (" + std::to_string(current) + ")";
    out = std::move(alt);
    return why;
  };
  if (unmoved) {
    param::DiskEmbedding target = out.target;
    SurfaceMap before_back = measured(std::move(*unmoved), std::move(target));
    unmoved.reset();
    if (std::optional<std::string> why = keep_better(std::move(before_back), "the map before the source moved back", "the map after")) {
      out.relaxation.source_moved = false;
      out.relaxation.energy_symmetric_after = out.relaxation.energy_symmetric_before;
      out.relaxation.back_status = *why;
    }
  }
  if (raw) {
    RawEmbeddings r = std::move(*raw);
    raw.reset();
    if (std::optional<std::string> why = keep_better(measured(std::move(r.source), std::move(r.target)), "raw", "the relaxed map")) {
      out.relaxation.relaxed = false;
      out.relaxation.status = *why;
    }
  }
  return out;
}

void measure_homology(SurfaceMap& out, const GluedOverlay& glued_overlay, const topology::BasisSet& ss, const topology::BasisSet& ts) {
  const exact::TriangulationTopology &ta = *glued_overlay.ta, &tb = *glued_overlay.tb;
  const std::vector<std::uint32_t> &meta_of_a = glued_overlay.meta_of_a, &meta_of_b = glued_overlay.meta_of_b;

  // 5. f* measured on the meta-mesh: the source's own tree-cotree generator loops (not the
  //    loops the map was built from) and target basis 0, as meta-edge walks.
  const auto t0 = std::chrono::steady_clock::now();
  const Mesh& mm = out.meta.mesh;
  // Meta-vertices along each input edge, in order: from the supports of the meta-edges.
  auto edges_by_support = [&](bool of_a) {
    std::vector<std::vector<std::uint32_t>> by(of_a ? ta.edges() : tb.edges());
    for (std::uint32_t k = 0; k < out.overlay.edges.size(); ++k) {
      const exact::Support& sup = of_a ? out.overlay.edges[k].a : out.overlay.edges[k].b;
      if (sup.kind == exact::Support::Edge) by[sup.id].push_back(k);
    }
    return by;
  };
  const std::vector<std::vector<std::uint32_t>> a_edges = edges_by_support(true), b_edges = edges_by_support(false);
  auto meta_walk = [&](const param::DiskEmbedding& e, const exact::TriangulationTopology& topo, bool of_a, const Loop& surface_loop) {
    const std::vector<std::vector<std::uint32_t>>& by_support = of_a ? a_edges : b_edges;
    const std::vector<std::uint32_t>& meta_of_disk = of_a ? meta_of_a : meta_of_b;
    const std::vector<std::uint32_t> path = disk_path(e, surface_loop);
    Loop walk;
    for (std::size_t i = 0; i < path.size(); i += 2) {
      const std::uint32_t p = path[i], q = path[i + 1];
      // Find the edge id of (p, q) in the topology: the outgoing halfedge of p towards q.
      std::uint32_t edge = exact::kNone;
      for (std::uint32_t h = topo.first_out(p); h != exact::kNone;) {
        if (topo.target(h) == q) {
          edge = topo.edge(h);
          break;
        }
        h = topo.ccw_out(h);
        if (h == topo.first_out(p)) break;
      }
      if (edge == exact::kNone) throw std::logic_error("surface_map: a disk edge is missing");
      // Walk the meta-edges carried by that edge from p's meta-vertex to q's.
      std::map<std::uint32_t, std::vector<std::uint32_t>> next;
      for (std::uint32_t k : by_support[edge]) {
        const exact::MetaEdge& me = out.overlay.edges[k];
        next[me.v0].push_back(me.v1);
        next[me.v1].push_back(me.v0);
      }
      std::uint32_t at_v = meta_of_disk[p], prev = UINT32_MAX;
      while (at_v != meta_of_disk[q]) {
        const auto& n = next.at(at_v);
        const std::uint32_t go = n[0] != prev ? n[0] : n.at(1);
        const Halfedge h = mm.halfedge(Vertex(out.meta.glued_from[at_v]), Vertex(out.meta.glued_from[go]));
        if (h == Mesh::null_halfedge()) throw std::logic_error("surface_map: a meta-edge is missing from the meta-mesh");
        walk.push_back(h);
        prev = at_v;
        at_v = go;
      }
    }
    return walk;
  };
  std::vector<Loop> src_loops, dst_loops;
  const topology::TreeCotree tc = topology::tree_cotree(ss.mesh, ss.base);
  const topology::HomologyCoordinates hc(ss.mesh, tc);
  for (mesh::Edge e : tc.generators)
    src_loops.push_back(meta_walk(out.source, ta, true, loop_on_surface(ss.mesh, out.source.sliced.surface, topology::generator_loop(ss.mesh, tc, e))));
  for (const Loop& l : ts.bases[0].loops)
    dst_loops.push_back(meta_walk(out.target, tb, false, loop_on_surface(ts.mesh, out.target.sliced.surface, l)));
  const std::size_t n = dst_loops.size();
  if (src_loops.size() != n) throw std::logic_error("surface_map: the generator loops are not 2g");
  QMatrix measured(n, std::vector<mpq_class>(n, 0));  // rows: generator loops in target basis 0 coordinates
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; j += 2) {
      measured[i][j] = topology::algebraic_intersection(mm, src_loops[i], dst_loops[j + 1]);
      measured[i][j + 1] = -topology::algebraic_intersection(mm, src_loops[i], dst_loops[j]);
    }
  // Source basis 0 in the generators' coordinates (generator i has class e_i): F = C0 M.
  Matrix c0;
  for (const Loop& l : ss.bases[0].loops) c0.push_back(hc.of(l));
  out.computed = to_integer(multiply(to_q(c0), measured));
  out.certificate.homology_matches_prediction = out.computed == out.predicted;
  if (!out.certificate.homology_matches_prediction && out.certificate.problem.empty())
    out.certificate.problem = "the induced map on homology measured on the meta-mesh differs from the prediction";
  out.timings.homology = seconds_since(t0);
}


namespace {

// Right-multiplies an f* by q (coordinates of one target basis to another's).
Matrix in_coordinates(const Matrix& f, const QMatrix& q) { return f.empty() ? f : to_integer(multiply(to_q(f), q)); }

// The default bases' homology coordinates of the target, and bases from other base vertices
// with the change of coordinates to the default ones.
struct DefaultCoordinates {
  topology::TreeCotree tc;
  topology::HomologyCoordinates hc;
  QMatrix inverse;  // of the default basis 0's classes
  DefaultCoordinates(const Mesh& target, const topology::BasisSet& ts)
      : tc(topology::tree_cotree(target, default_base(target))), hc(target, tc), inverse(map::inverse(to_q(ts.bases.at(0).classes))) {}
};
struct Rebased {
  topology::BasisSet set;
  QMatrix to_default;  // f* in this set's basis 0 coordinates, times this: in the default ones
};
Rebased rebase(const Mesh& target, Vertex v, const topology::BasisOptions& o, const DefaultCoordinates& d) {
  Rebased r{topology::canonical_bases(target, v, o), {}};
  const Matrix q = to_integer(multiply(to_q(classes_on_input(target, d.hc, r.set, 0)), d.inverse));
  if (!is_symplectic(q)) throw std::logic_error("map: a basis from another base is not a symplectic change of the default one");
  r.to_default = to_q(q);
  return r;
}

SurfaceMap map_from_target_base(const Mesh& target, const topology::BasisSet& ss, const topology::BasisSet& ts, const MapOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  const DefaultCoordinates d(target, ts);
  topology::BasisOptions o;
  o.count = options.target_basis + 1;
  const Rebased r = rebase(target, *options.target_base, o, d);
  const double bases = seconds_since(t0);
  SurfaceMap m = map_surfaces(ss, r.set, options);
  m.predicted = in_coordinates(m.predicted, r.to_default);
  m.computed = in_coordinates(m.computed, r.to_default);
  for (ClassCandidate& c : m.candidates) c.homology = in_coordinates(c.homology, r.to_default);
  m.target_base = options.target_base->idx();
  m.timings.bases += bases;
  return m;
}

SurfaceMap map_searching_bases(const Mesh& source, const Mesh& target, const topology::BasisSet& ss, const topology::BasisSet& ts,
                               const MapOptions& options) {
  const int genus = static_cast<int>(ss.bases.at(0).loops.size() / 2);
  const auto t0 = std::chrono::steady_clock::now();
  // The default bases' coordinates, in which every class is reported.
  const Vertex home = default_base(target);
  const DefaultCoordinates d(target, ts);
  // One canonical basis per base (two were tried: on the symmetric double torus no second basis
  // came closer, and the search took twice as long). The default base's is `ts` itself.
  constexpr std::size_t kBaseCandidates = 12;
  struct Based {
    Rebased r;
    Vertex base;
    bool carried_by_pose;  // routed in the classes the pose carries across
  };
  std::vector<Based> sets{{{ts, multiply(to_q(ts.bases.at(0).classes), d.inverse)}, home, false}};  // the identity
  auto add_base = [&](Vertex v, const topology::BasisOptions& o) {
    try {
      sets.push_back({rebase(target, v, o, d), v, !o.preferred_classes.empty()});
    } catch (const std::exception&) {
      // a base the basis search cannot start from is skipped (canonical_bases still refuses a
      // few with a logic_error: "the cut along the loops is not one disk")
    }
  };
  // The classes the shapes' rigid correspondence gives (map/shape_alignment.h): the source's
  // loops carried across by each principal-axis motion nearly as good as the best, kept when
  // their classes are a symplectic basis, routed from the image of the source's base.
  const std::vector<RigidMotion> motions = rigid_alignments(source, target);
  const topology::Arrangement arrangement = topology::arrangement_at_base(ss.mesh, ss.base, ss.bases.at(0).loops);
  for (const RigidMotion& motion : motions) {
    if (motion.residual > 1.5 * motions.front().residual) break;
    CarriedBasis carried = carry_basis(ss.mesh, ss.bases.at(0).loops, ss.mesh.point(ss.base), target, motion);
    std::vector<std::vector<long>> classes;
    for (const Loop& l : carried.loops) classes.push_back(d.hc.of(l));
    const std::optional<Matrix> q = as_integer(multiply(to_q(classes), d.inverse));
    if (!q || !is_symplectic(*q)) continue;
    topology::BasisOptions o;
    o.preferred_classes = std::move(carried.loops);
    o.preferred_arrangement = arrangement;
    add_base(carried.base, o);
  }
  for (Vertex v : matching_bases(source, default_base(source), target, kBaseCandidates))
    if (v != home) add_base(v, topology::BasisOptions{});
  // Every base with every rotation, judged by its raw map's energy.
  struct Tried {
    std::size_t set;
    int rotate;
    double energy;
    double landmark_error;  // the raw map's (NaN without landmarks)
  };
  const std::vector<relax::Landmark>& landmarks = options.relaxation.landmarks;
  std::vector<Tried> tried;
  const param::DiskEmbedding src = param::embed_side(0, param::slice_along_basis(ss, 0), options.embed);
  for (std::size_t s = 0; s < sets.size(); ++s)
    for (int k = 0; k < genus; ++k) {
      const topology::BasisSet& set = sets[s].r.set;
      const std::vector<Loop> rotated = rotate_loops(set.mesh, set.bases[0].loops, k);
      relax::MapMeasure e;
      try {
        e = relax::measure_map(src, param::embed_disk(param::slice_along_loops(set.mesh, set.input_location, set.base, rotated), options.embed),
                               landmarks);
      } catch (const std::exception&) {
        continue;  // a basis whose disk cannot be embedded (e.g. a face too flat to weigh) is no candidate
      }
      tried.push_back({s, k, std::isfinite(e.energy) ? e.energy : std::numeric_limits<double>::infinity(), e.landmark_error});
    }
  std::stable_sort(tried.begin(), tried.end(), [](const Tried& a, const Tried& b) { return a.energy < b.energy; });
  const double searched = seconds_since(t0);
  std::vector<ClassCandidate> listed;
  for (const Tried& t : tried)
    listed.push_back({in_coordinates(predicted_homology(ss, sets[t.set].r.set, 0, 0, t.rotate), sets[t.set].r.to_default), t.energy, false,
                      static_cast<std::uint32_t>(sets[t.set].base.idx()), t.rotate, sets[t.set].carried_by_pose, t.landmark_error});
  // The best mapped in full. When it does not stand out (half the energy of the best of another
  // class), that one and the default bases' map are mapped too, so that auto never ends below a
  // plain map. The least distortion measured on the meta-mesh is kept.
  // With landmarks, the raw map nearest them is mapped too (nearest outright: raw maps are
  // rough, their errors a few percent apart decide nothing), and the map kept is the one nearest
  // them on its meta-mesh, energy deciding between near ties (relax/landmarks.h).
  std::size_t rival = 1;
  while (rival < listed.size() && listed[rival].homology == listed[0].homology) ++rival;
  const bool stands_out = rival >= listed.size() || tried[0].energy < 0.5 * tried[rival].energy;
  std::size_t nearest = 0;
  if (!landmarks.empty() && !tried.empty()) {
    double least = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < tried.size(); ++i)
      if (std::isfinite(tried[i].energy) && tried[i].landmark_error < least) {
        least = tried[i].landmark_error;
        nearest = i;
      }
  }
  SurfaceMap out;
  bool have = false;
  for (std::size_t i = 0; i < tried.size(); ++i) {
    const Tried& t = tried[i];
    if (!(i == 0 || i == nearest || (!stands_out && (i == rival || (t.set == 0 && t.rotate == 0))))) continue;
    MapOptions o = options;
    o.homotopy_auto = false;
    o.rotate = t.rotate;
    SurfaceMap m = map_surfaces(ss, sets[t.set].r.set, o);
    m.predicted = in_coordinates(m.predicted, sets[t.set].r.to_default);
    m.computed = in_coordinates(m.computed, sets[t.set].r.to_default);
    m.target_base = listed[i].target_base;
    listed[i].energy = candidate_energy(m);
    listed[i].relaxed = m.relaxation.relaxed;
    measure_landmarks(m, landmarks);
    listed[i].landmark_error = m.landmark_mean();
    bool better = !have || (m.certificate.valid() && !out.certificate.valid());
    if (have && m.certificate.valid() && out.certificate.valid())
      better = relax::choose_candidate({{out.landmark_mean(), out.distortion.symmetric_dirichlet.mean},
                                        {m.landmark_mean(), m.distortion.symmetric_dirichlet.mean}}) == 1;
    if (better) out = std::move(m);
    have = true;
  }
  out.candidates = std::move(listed);
  out.timings.bases += searched;
  return out;
}

}  // namespace

}  // namespace topomap::map
