// topomap verify DIR: re-reads what `topomap map` wrote and re-checks it with code paths of its
// own (a PLY reader here, the mesh validator, CGAL's AABB tree), trusting nothing in the report
// but the file names and the counts it claims. Besides the meta-vertices lying on both inputs, it
// checks that the lifted meta-mesh covers each input once (no fold, no reflection, no overlap).
#include "cli/commands.h"
#include "cli/distortion_json.h"
#include "cli/metamesh_ply.h"
#include "cli/sha256.h"
#include "mesh/load_mesh.h"
#include "mesh/topology_report.h"
#include "mesh/validate_soup.h"

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <fstream>
#include <iostream>
#include <sstream>

namespace topomap::cli {
namespace fs = std::filesystem;

namespace {

using Tree = CGAL::AABB_tree<CGAL::AABB_traits<mesh::Kernel, CGAL::AABB_face_graph_triangle_primitive<mesh::Mesh>>>;

double diagonal(const mesh::Mesh& m) {
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  for (auto v : m.vertices())
    for (int i = 0; i < 3; ++i) {
      lo[i] = std::min(lo[i], m.point(v)[i]);
      hi[i] = std::max(hi[i], m.point(v)[i]);
    }
  return std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) + (hi[2] - lo[2]) * (hi[2] - lo[2]));
}

// Largest distance of the points to the surface and whether every surface vertex is one of the
// points (within tol), both relative to the surface's bounding-box diagonal.
std::pair<double, bool> against(const mesh::Mesh& surface, const Tree& tree, double d, const std::vector<exact::Point3>& points,
                                double tol) {
  double worst = 0;
  for (const auto& p : points) worst = std::max(worst, std::sqrt(tree.squared_distance(mesh::Point3(p[0], p[1], p[2]))));
  std::vector<exact::Point3> sorted = points;
  std::sort(sorted.begin(), sorted.end());
  bool all = true;
  for (auto v : surface.vertices()) {
    const auto& q = surface.point(v);
    auto it = std::lower_bound(sorted.begin(), sorted.end(), exact::Point3{q.x() - tol * d, -1e300, -1e300});
    bool found = false;
    for (; it != sorted.end() && (*it)[0] <= q.x() + tol * d && !found; ++it)
      found = std::fabs((*it)[1] - q.y()) <= tol * d && std::fabs((*it)[2] - q.z()) <= tol * d;
    all = all && found;
  }
  return {worst / d, all};
}

// The lifted meta-mesh covers the surface exactly once: every meta-triangle lies inside one
// triangle of the surface (its three corners on that triangle, within tol of the diagonal), keeps
// that triangle's orientation, and the meta-triangles inside each surface triangle add up to its
// area. A fold (two meta-vertices swapped, a corner reflected across its opposite edge, a corner
// shifted into another triangle) breaks one of the three.
struct Cover {
  std::size_t outside = 0, reversed = 0, area_off = 0;
  std::size_t first = 0;  // the first meta-triangle across an edge or turned over
  bool ok() const { return outside == 0 && reversed == 0 && area_off == 0; }
};

Cover covers_once(const mesh::Mesh& surface, const Tree& tree, double d, const std::vector<exact::Point3>& points,
                  const std::vector<std::vector<std::size_t>>& triangles, double tol) {
  using K = mesh::Kernel;
  auto corner = [&](mesh::Face f, int k) {
    auto h = surface.halfedge(f);
    for (int i = 0; i < k; ++i) h = surface.next(h);
    return surface.point(surface.target(h));
  };
  // The surface triangles each point lies on (all within tol: a point on an edge or a vertex lies
  // on every triangle around it, and a surface may have distinct vertices at one position).
  std::vector<std::vector<mesh::Face>> on(points.size());
  std::vector<mesh::Face> near;
  for (std::size_t v = 0; v < points.size(); ++v) {
    const mesh::Point3 p(points[v][0], points[v][1], points[v][2]);
    const double r = tol * d;
    near.clear();
    tree.all_intersected_primitives(K::Iso_cuboid_3(p.x() - r, p.y() - r, p.z() - r, p.x() + r, p.y() + r, p.z() + r),
                                    std::back_inserter(near));
    for (mesh::Face f : near)
      if (std::sqrt(CGAL::squared_distance(p, K::Triangle_3(corner(f, 0), corner(f, 1), corner(f, 2)))) <= r) on[v].push_back(f);
  }
  std::vector<double> covered(surface.number_of_faces(), 0.0);
  Cover c;
  for (const auto& t : triangles) {
    const mesh::Point3 a(points[t[0]][0], points[t[0]][1], points[t[0]][2]), b(points[t[1]][0], points[t[1]][1], points[t[1]][2]),
        q(points[t[2]][0], points[t[2]][1], points[t[2]][2]);
    const K::Vector_3 n = CGAL::cross_product(b - a, q - a);
    // The candidate triangle in which this one has the largest signed area.
    std::optional<mesh::Face> best;
    double best_signed = -1e300;
    for (mesh::Face f : on[t[0]])
      if (std::find(on[t[1]].begin(), on[t[1]].end(), f) != on[t[1]].end() && std::find(on[t[2]].begin(), on[t[2]].end(), f) != on[t[2]].end()) {
        const K::Vector_3 nf = CGAL::cross_product(corner(f, 1) - corner(f, 0), corner(f, 2) - corner(f, 0));
        const double s = (n * nf) / std::sqrt(nf.squared_length());
        if (s > best_signed) best_signed = s, best = f;
      }
    if (!best) {
      if (c.ok()) c.first = &t - triangles.data();
      ++c.outside;
      continue;
    }
    const double edges = std::sqrt((b - a).squared_length()) + std::sqrt((q - a).squared_length());
    if (best_signed < -1e-12 * d * edges) {
      if (c.ok()) c.first = &t - triangles.data();
      ++c.reversed;
    }
    covered[best->idx()] += 0.5 * std::sqrt(n.squared_length());
  }
  for (mesh::Face f : surface.faces()) {
    const double area = std::sqrt(CGAL::squared_area(corner(f, 0), corner(f, 1), corner(f, 2)));
    if (std::fabs(covered[f.idx()] - area) > 1e-6 * area + 1e-14 * d * d) ++c.area_off;
  }
  return c;
}

}  // namespace

int run_verify(const Arguments& args) {
  const fs::path dir = args.positional(0);
  const fs::path report_path = dir / "report.json";
  nlohmann::json report;
  try {
    std::ifstream in(report_path);
    report = nlohmann::json::parse(in);
  } catch (const std::exception&) {
    report_input_error(report_path.string(), "cannot read the report");
    return kExitInvalidInput;
  }
  if (report.value("preview", false)) {
    report_input_error(report_path.string(), "a preview has no meta-mesh to verify");
    return kExitInvalidInput;
  }
  MetaPly ply;
  std::string problem;
  if (!read_metamesh(dir / "metamesh.ply", ply, problem)) {
    report_input_error((dir / "metamesh.ply").string(), problem);
    return kExitInvalidInput;
  }
  bool ok = true;
  auto check = [&](bool pass, const std::string& what) {
    std::cout << (pass ? "  ok    " : "  FAIL  ") << what << '\n';
    ok = ok && pass;
  };
  std::cout << "topomap verify: " << dir.string() << '\n';
  mesh::ValidationOptions vo;
  vo.reject_zero_area = false;
  const mesh::ValidationResult valid = mesh::validate_soup(ply.source, vo);
  check(valid.ok(), "metamesh.ply is a valid oriented manifold mesh" + (valid.ok() ? std::string() : ": " + valid.errors.front().describe()));
  if (!valid.ok()) return kExitInvalidInput;
  const mesh::Mesh meta = mesh::mesh_from_valid_soup(ply.source);
  const mesh::TopologyReport r = mesh::compute_topology_report(meta);
  const long genus = report.at("genus").get<long>();
  const long boundaries = report.value("boundary_loops", 0L);
  if (boundaries == 0)
    check(r.boundary_loops.empty() && r.components == 1 && r.euler_characteristic == 2 - 2 * genus,
          "closed and connected with chi = " + std::to_string(r.euler_characteristic) + " = 2 - 2g for g = " + std::to_string(genus));
  else
    check(static_cast<long>(r.boundary_loops.size()) == boundaries && r.components == 1 && r.euler_characteristic == 2 - 2 * genus - boundaries,
          "connected with " + std::to_string(r.boundary_loops.size()) + " boundary loops and chi = " + std::to_string(r.euler_characteristic) +
              " = 2 - 2g - b for g = " + std::to_string(genus) + ", b = " + std::to_string(boundaries));
  check(report["metamesh"]["vertices"].get<std::size_t>() == r.vertices && report["metamesh"]["faces"].get<std::size_t>() == r.faces,
        "counts as reported");
  const char* sides[2] = {"source", "target"};
  mesh::LoadedMesh in[2];  // the inputs, read once
  double diag[2] = {0, 0};
  for (int i = 0; i < 2; ++i) {
    const std::string file = report[sides[i]].value("absolute_path", report[sides[i]]["path"].get<std::string>());
    in[i] = mesh::load_mesh(file);
    const mesh::LoadedMesh& lm = in[i];
    if (!lm.ok()) {
      check(false, std::string(sides[i]) + " " + file + " readable");
      continue;
    }
    check(sha256_file(file) == report[sides[i]]["sha256"].get<std::string>(), std::string(sides[i]) + " is the file that was mapped");
    Tree tree(faces(lm.mesh).first, faces(lm.mesh).second, lm.mesh);
    tree.accelerate_distance_queries();
    const double d = diag[i] = diagonal(lm.mesh);
    const auto [worst, all] = against(lm.mesh, tree, d, (i == 0 ? ply.source : ply.target).points, 1e-9);
    std::ostringstream w;
    w << worst;
    check(worst <= 1e-9, std::string("every meta-vertex on the ") + sides[i] + " (max distance " + w.str() + " of the diagonal)");
    check(all, std::string("every ") + sides[i] + " vertex is a meta-vertex");
    if (worst <= 1e-9) {
      const Cover c = covers_once(lm.mesh, tree, d, (i == 0 ? ply.source : ply.target).points, ply.source.polygons, 1e-9);
      check(c.ok(), std::string("the meta-mesh covers the ") + sides[i] + " once (" + std::to_string(c.outside) +
                        " meta-triangles across an edge, " + std::to_string(c.reversed) + " turned over, " + std::to_string(c.area_off) +
                        " triangles of the " + sides[i] + " whose area is not covered exactly" +
                        (c.outside + c.reversed ? "; the first bad meta-triangle is face " + std::to_string(c.first) : std::string()) + ")");
    }
  }
  // Feature curves and landmarks name input vertices by their numbers in the files.
  std::map<exact::Point3, std::size_t> meta_at[2];  // meta-vertex at each position, per side
  if (report.contains("feature_curves_list") || report.contains("landmarks")) {
    for (std::size_t v = 0; v < ply.source.points.size(); ++v) {
      meta_at[0].emplace(ply.source.points[v], v);
      meta_at[1].emplace(ply.target.points[v], v);
    }
  }
  auto position_of = [&](int side, std::size_t file_index) -> std::optional<mesh::Point3> {
    const auto& iv = in[side].input_vertex;
    for (std::size_t v = 0; v < iv.size(); ++v)
      if (iv[v] == file_index) return in[side].mesh.point(mesh::Vertex(static_cast<mesh::Mesh::size_type>(v)));
    if (iv.empty() && file_index < in[side].mesh.number_of_vertices())
      return in[side].mesh.point(mesh::Vertex(static_cast<mesh::Mesh::size_type>(file_index)));
    return std::nullopt;
  };
  // Landmarks: each source landmark vertex is a meta-vertex; its target position against the
  // target landmark vertex is the reported error.
  if (report.contains("landmarks") && in[0].ok() && in[1].ok()) {
    std::size_t agree = 0;
    const auto& list = report["landmarks"]["list"];
    for (const auto& l : list) {
      const auto s = position_of(0, l["source_vertex"].get<std::size_t>()), t = position_of(1, l["target_vertex"].get<std::size_t>());
      if (!s || !t || !l["error"].is_number()) continue;
      const auto it = meta_at[0].find({s->x(), s->y(), s->z()});
      if (it == meta_at[0].end()) continue;
      const exact::Point3& q = ply.target.points[it->second];
      const double e = std::sqrt(CGAL::squared_distance(mesh::Point3(q[0], q[1], q[2]), *t)) / diag[1];
      if (std::abs(e - l["error"].get<double>()) <= 1e-9) ++agree;
    }
    check(agree == list.size(), "every landmark's error recomputed from the meta-mesh (" + std::to_string(agree) + " of " +
                                    std::to_string(list.size()) + " agree)");
  }
  // Feature curves: each source curve vertex is a meta-vertex whose target position lies on the
  // target curve (as a polyline of the target file's vertices), and the other way round.
  if (report.contains("feature_curves_list")) {
    if (in[0].ok() && in[1].ok()) {
      std::size_t checked = 0, off = 0;
      for (const auto& f : report["feature_curves_list"]) {
        const std::vector<std::size_t> ids[2] = {f["source_vertices"].get<std::vector<std::size_t>>(), f["target_vertices"].get<std::vector<std::size_t>>()};
        std::vector<mesh::Point3> line[2];
        for (int side = 0; side < 2; ++side)
          for (std::size_t id : ids[side])
            if (auto p = position_of(side, id)) line[side].push_back(*p);
        for (int side = 0; side < 2; ++side) {
          const int other = 1 - side;
          for (const mesh::Point3& p : line[side]) {
            ++checked;
            const auto it = meta_at[side].find({p.x(), p.y(), p.z()});
            if (it == meta_at[side].end()) {
              ++off;
              continue;
            }
            const exact::Point3& q = (other == 0 ? ply.source : ply.target).points[it->second];
            const mesh::Point3 image(q[0], q[1], q[2]);
            double d = line[other].size() == 1 ? std::sqrt(CGAL::squared_distance(image, line[other][0])) : 1e300;
            for (std::size_t k = 0; k + 1 < line[other].size(); ++k)
              d = std::min(d, std::sqrt(CGAL::squared_distance(image, mesh::Kernel::Segment_3(line[other][k], line[other][k + 1]))));
            if (d > 1e-9 * diag[other]) ++off;
          }
        }
      }
      check(off == 0, "every feature curve vertex lands on its partner curve (" + std::to_string(checked) + " vertices, " +
                          std::to_string(off) + " off)");
    }
  }
  if (report.contains("distortion")) {
    std::vector<std::array<std::uint32_t, 3>> triangles;
    for (const auto& f : ply.source.polygons)
      if (f.size() == 3) triangles.push_back({static_cast<std::uint32_t>(f[0]), static_cast<std::uint32_t>(f[1]), static_cast<std::uint32_t>(f[2])});
    auto points = [](const mesh::PolygonSoup& s) {
      std::vector<mesh::Point3> p;
      for (const auto& x : s.points) p.emplace_back(x[0], x[1], x[2]);
      return p;
    };
    std::string what;
    const bool same = triangles.size() == ply.source.polygons.size() &&
                      distortion_agrees(report["distortion"], mesh::measure_distortion(points(ply.source), points(ply.target), triangles), what);
    check(same, "the reported distortion recomputed from the meta-mesh" + (same ? std::string() : ": " + what));
  }
  const bool certified = report["certificate"]["valid"].get<bool>();
  check(certified, "the report's certificate holds");
  std::cout << (ok ? "verified\n" : "NOT verified\n");
  return ok ? kExitOk : kExitInvalidInput;
}

}  // namespace topomap::cli
