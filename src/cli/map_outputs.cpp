#include "cli/map_outputs.h"

#include "cli/commands.h"
#include "cli/distortion_json.h"
#include "cli/sha256.h"
#include "exact/point_locator.h"
#include "mesh/topology_report.h"
#include "mesh/triangle_indices.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

namespace topomap::cli {
namespace fs = std::filesystem;

namespace {

using Rgb = std::array<int, 3>;

// The correspondence colour coding: a smooth colour of the position on the source surface
// (normalized to the source's bounding box), so corresponding regions share a colour.
struct Coding {
  std::array<double, 3> lo{}, hi{};
  explicit Coding(const mesh::Mesh& m) {
    lo = {1e300, 1e300, 1e300};
    hi = {-1e300, -1e300, -1e300};
    for (auto v : m.vertices())
      for (int i = 0; i < 3; ++i) {
        lo[i] = std::min(lo[i], m.point(v)[i]);
        hi[i] = std::max(hi[i], m.point(v)[i]);
      }
  }
  Rgb smooth(const mesh::Point3& p) const {
    Rgb c{};
    for (int i = 0; i < 3; ++i) c[i] = static_cast<int>(std::lround(30 + 225 * (p[i] - lo[i]) / std::max(hi[i] - lo[i], 1e-300)));
    return c;
  }
  // A checkerboard texture on the source (8 cells across the largest extent): what `transfer`
  // carries to the target.
  Rgb checker(const mesh::Point3& p) const {
    double extent = 0;
    for (int i = 0; i < 3; ++i) extent = std::max(extent, hi[i] - lo[i]);
    long parity = 0;
    for (int i = 0; i < 3; ++i) parity += static_cast<long>(std::floor(8 * (p[i] - lo[i]) / extent));
    return parity % 2 == 0 ? Rgb{240, 240, 240} : Rgb{200, 40, 40};
  }
};

struct PlyVertex {
  mesh::Point3 p;
  const mesh::Point3* second = nullptr;
  Rgb rgb{};
};

bool write_ply(const fs::path& path, const std::vector<PlyVertex>& v, const std::vector<std::array<std::uint32_t, 3>>& faces, bool second) {
  std::ofstream o(path);
  o.precision(std::numeric_limits<double>::max_digits10);
  o << "ply\nformat ascii 1.0\ncomment topomap map\nelement vertex " << v.size()
    << "\nproperty double x\nproperty double y\nproperty double z\n";
  if (second) o << "property double x2\nproperty double y2\nproperty double z2\n";
  o << "property uchar red\nproperty uchar green\nproperty uchar blue\nelement face " << faces.size()
    << "\nproperty list uchar int vertex_indices\nend_header\n";
  for (const PlyVertex& x : v) {
    o << x.p.x() << ' ' << x.p.y() << ' ' << x.p.z();
    if (second) o << ' ' << x.second->x() << ' ' << x.second->y() << ' ' << x.second->z();
    o << ' ' << x.rgb[0] << ' ' << x.rgb[1] << ' ' << x.rgb[2] << '\n';
  }
  for (const auto& f : faces) o << "3 " << f[0] << ' ' << f[1] << ' ' << f[2] << '\n';
  return static_cast<bool>(o);
}

std::string morph_name(double t) {
  std::ostringstream s;
  s << "morph_" << t << ".ply";
  return s.str();
}

// cuts.json: the polygon, each side's cut graph as 3-D polylines on its surface and its cut disk
// in the polygon; metamesh_domain.bin: per meta-vertex (metamesh.ply's order) its place in the
// polygon, little-endian float32 pairs (one copy for vertices on the cut). What `topomap view`
// draws in its fundamental-domain panel. Nothing for maps made on the sphere (no polygon).
bool write_domain(const fs::path& dir, const map::SurfaceMap& m) {
  using nlohmann::json;
  const param::PolygonDomain& d = m.source.domain;
  if (d.corners.empty() || m.source.uv.empty() || m.target.uv.empty()) return true;
  json corners = json::array();
  for (const exact::Point2& c : d.corners) corners.push_back({c.x, c.y});
  auto side = [&](const param::DiskEmbedding& e, bool basis) {
    const mesh::Mesh& s = e.sliced.surface;
    json cuts = json::array();
    for (std::size_t k = 0; k < e.sliced.loops.size(); ++k) {
      const topology::Loop& loop = e.sliced.loops[k];
      if (loop.empty()) continue;
      std::vector<double> points;
      auto add = [&](mesh::Vertex v) {
        for (int i = 0; i < 3; ++i) points.push_back(s.point(v)[i]);
      };
      add(s.source(loop.front()));
      for (mesh::Halfedge h : loop) add(s.target(h));
      const std::string label = basis ? std::string(k % 2 == 0 ? "a" : "b") + std::to_string(k / 2 + 1) : "cut " + std::to_string(k + 1);
      cuts.push_back({{"label", label}, {"points", points}});
    }
    std::vector<double> uv;
    for (const exact::Point2& p : e.uv) {
      uv.push_back(p.x);
      uv.push_back(p.y);
    }
    std::vector<std::uint32_t> triangles;
    for (const auto& t : mesh::triangle_indices(e.sliced.disk.mesh)) triangles.insert(triangles.end(), t.begin(), t.end());
    return json{{"cuts", cuts}, {"uv", uv}, {"triangles", triangles}};
  };
  const bool basis = m.genus >= 1 && d.boundaries == 0 && d.sides() == static_cast<std::size_t>(4 * m.genus);
  const json j = {{"genus", m.genus}, {"corners", corners}, {"letters", d.letters}, {"source", side(m.source, basis)}, {"target", side(m.target, basis)}};
  std::ofstream out(dir / "cuts.json");
  out << j.dump() << '\n';
  bool ok = static_cast<bool>(out);
  if (!m.meta.source_face.empty()) {
    const mesh::Mesh& sd = m.source.sliced.disk.mesh;
    std::vector<float> place;
    place.reserve(2 * m.meta.source_face.size());
    for (std::size_t v = 0; v < m.meta.source_face.size(); ++v) {
      double u = 0, w = 0;
      std::size_t k = 0;
      for (mesh::Vertex c : sd.vertices_around_face(sd.halfedge(mesh::Face(m.meta.source_face[v])))) {
        u += m.meta.source_bary[v][k] * m.source.uv[c.idx()].x;
        w += m.meta.source_bary[v][k++] * m.source.uv[c.idx()].y;
      }
      place.push_back(static_cast<float>(u));
      place.push_back(static_cast<float>(w));
    }
    std::ofstream bin(dir / "metamesh_domain.bin", std::ios::binary);
    bin.write(reinterpret_cast<const char*>(place.data()), static_cast<std::streamsize>(place.size() * sizeof(float)));
    ok = ok && static_cast<bool>(bin);
  }
  return ok;
}

}  // namespace

nlohmann::json certificate_json(const MapRun& run) {
  const map::MapCertificate& c = run.map->certificate;
  nlohmann::json j = {{"source_embedding_injective", c.source_embedding_injective},
                      {"target_embedding_injective", c.target_embedding_injective},
                      {"overlay_valid", c.overlay_valid},
                      {run.boundaries == 0 ? "metamesh_closed_manifold" : "metamesh_manifold_with_boundary", c.metamesh_manifold},
                      {"contains_every_vertex", c.contains_every_vertex},
                      {"homology_matches_request", c.homology_matches_prediction && (!*run.wanted || run.map->predicted == **run.wanted)},
                      {"valid", c.valid()},
                      {"problem", c.problem}};
  if (run.features) j["features_aligned"] = c.features_aligned;
  return j;
}

nlohmann::json timings_json(const map::MapTimings& t, double total) {
  return {{"features", t.features}, {"bases", t.bases}, {"embeddings", t.embeddings}, {"relax", t.relax},
          {"overlay", t.overlay}, {"metamesh", t.metamesh}, {"homology", t.homology}, {"total", total}};
}

std::vector<std::string> map_output_names(const std::vector<double>& morphs) {
  std::vector<std::string> names = {"report.json", "metamesh.ply", "source_colored.ply", "target_colored.ply", "transfer.ply", "correspondence.csv", "cuts.json", "metamesh_domain.bin"};
  for (double t : morphs) names.push_back(morph_name(t));
  return names;
}

bool write_map_outputs(const fs::path& dir, const MapRun& run, const std::vector<double>& morphs) {
  const map::SurfaceMap& m = *run.map;
  const features::FeatureMap* fm = run.features;
  const map::MapOptions& options = *run.options;
  const std::optional<map::Matrix>& wanted = *run.wanted;
  const std::string* files = run.files;
  const std::string& target_file = files[1];
  const mesh::LoadedMesh* meshes[2] = {run.meshes[0], run.meshes[1]};
  const long g0 = run.genus, g1 = run.genus;
  const std::size_t boundaries[2] = {run.boundaries, run.boundaries};
  const double total = run.seconds;
  using nlohmann::json;
  json j;
  auto describe = [&](int i, const mesh::Mesh& surface) {
    return json{{"path", files[i]}, {"absolute_path", fs::absolute(files[i]).string()}, {"sha256", sha256_file(files[i])}, {"vertices", meshes[i]->mesh.number_of_vertices()},
                {"faces", meshes[i]->mesh.number_of_faces()}, {"genus", i == 0 ? g0 : g1}, {"surface_vertices", surface.number_of_vertices()}};
  };
  j["source"] = describe(0, m.source.sliced.surface);
  j["target"] = describe(1, m.target.sliced.surface);
  j["genus"] = m.genus;
  j["rotate"] = m.rotate;
  j["source_basis"] = m.source_basis;
  j["target_basis"] = m.target_basis;
  j["homology_matrix"] = m.predicted;
  j["homology_matrix_measured"] = m.computed;
  if (wanted) j["homology_requested"] = *wanted;
  j["preview"] = options.preview;
  const map::MapCertificate& c = m.certificate;
  j["certificate"] = certificate_json(run);
  j["boundary_loops"] = boundaries[0];
  {
    json h;
    h["mode"] = options.homotopy_auto ? "auto" : wanted ? "requested" : "bases and rotation";
    // (a vertex of the target as numbered in its file)
    auto target_vertex_number = [&](std::uint32_t v) { return meshes[1]->input_vertex.empty() ? v : static_cast<std::uint32_t>(meshes[1]->input_vertex[v]); };
    if (m.target_base != map::ClassCandidate::kDefaultBase) h["target_base"] = target_vertex_number(m.target_base);
    json list = json::array();
    std::size_t chosen = 0;
    for (std::size_t i = 0; i < m.candidates.size(); ++i) {
      const map::ClassCandidate& cc = m.candidates[i];
      json c = {{"homology_matrix", cc.homology}, {"energy", std::isfinite(cc.energy) ? json(cc.energy) : json(nullptr)}, {"relaxed", cc.relaxed}};
      if (std::isfinite(cc.landmark_error)) c["landmark_error"] = cc.landmark_error;
      if (cc.target_base != map::ClassCandidate::kDefaultBase) {
        c["target_base"] = target_vertex_number(cc.target_base);  // map it again: --target-base V --rotate K
        c["rotate"] = cc.rotate;
        if (cc.carried) c["carried_by_pose"] = true;  // ... unless carried: then only --homotopy auto
      }
      list.push_back(std::move(c));
      if (cc.homology == m.predicted && cc.target_base == m.target_base) chosen = i;
    }
    h["candidates"] = list;
    if (!m.candidates.empty()) h["chosen"] = chosen;
    j["homotopy"] = h;
  }
  {
    const relax::RelaxReport& rr = m.relaxation;
    const bool cut_tree = fm && !fm->on_sphere();  // relaxed in its cut disk (relax/disk_relax.h)
    std::string status = rr.relaxed ? std::string("relaxed") : rr.status;
    if (cut_tree && options.relax == map::MapOptions::Relax::Never) status = "not asked (--no-relax): the paper's cut tree";
    else if (cut_tree && !fm->sphere_status.empty())
      status += " (the sphere map with the points pinned failed: " + fm->sphere_status + "; the cut tree was used)";
    j["relaxation"] = {{"requested", options.relax == map::MapOptions::Relax::Always},
                       {"relaxed", rr.relaxed},
                       {"status", status},
                       {"energy_raw", std::isfinite(rr.energy_before) ? json(rr.energy_before) : json(nullptr)},
                       {"energy_relaxed", rr.relaxed ? json(rr.energy_after) : json(nullptr)},
                       {"source_evened", rr.source_relaxed},
                       {"source_status", rr.source_relaxed ? std::string("evened") : rr.source_status},
                       {"iterations", {{"source", rr.source_iterations}, {"target", rr.target_iterations}, {"map", rr.iterations}, {"back", rr.back_iterations}}},
                       {"seam_crossings", {{"source", rr.source_seam_crossings}, {"target", rr.seam_crossings}}},
                       {"torus_class", rr.torus_class},
                       {"seconds", rr.seconds}};
    if (rr.relaxed && rr.energy_symmetric_before > 0)  // (genus >= 1 on its polygon: relax_map stage 4)
      j["relaxation"]["back"] = {{"source_moved", rr.source_moved},
                                 {"status", rr.source_moved ? std::string("moved") : rr.back_status},
                                 {"energy_symmetric", {{"before", rr.energy_symmetric_before}, {"after", rr.energy_symmetric_after}}}};
    if (m.sphere && rr.relaxed) {
      auto e = [](double x) { return std::isfinite(x) ? json(x) : json(nullptr); };
      j["relaxation"]["sphere_start"] = {{"chosen", m.sphere->start},
                                         {"energies", {{"own sphere", e(m.sphere->start_energies.own)},
                                                       {"coarse to fine", e(m.sphere->start_energies.coarse_to_fine)}}},
                                         {"both_relaxed", m.sphere->start_energies.both_relaxed}};
    }
  }
  if (!options.relaxation.landmarks.empty()) {
    // Per landmark: where the map sends its source vertex, against its target vertex, over the
    // target's bounding-box diagonal (measured on the meta-mesh).
    const auto& landmarks = options.relaxation.landmarks;
    auto file_number = [&](int side, mesh::Vertex v) { return meshes[side]->input_vertex.empty() ? v.idx() : meshes[side]->input_vertex[v.idx()]; };
    json list = json::array();
    double worst = 0;
    for (std::size_t i = 0; i < landmarks.size(); ++i) {
      const double e = i < m.landmark_error.size() ? m.landmark_error[i] : std::numeric_limits<double>::quiet_NaN();
      list.push_back({{"name", i < run.landmark_names.size() ? run.landmark_names[i] : std::string()},
                      {"source_vertex", file_number(0, landmarks[i].source)},
                      {"target_vertex", file_number(1, landmarks[i].target)},
                      {"error", std::isfinite(e) ? json(e) : json(nullptr)}});
      if (std::isfinite(e)) worst = std::max(worst, e);
    }
    const double mean = m.landmark_mean();
    json l = {{"count", landmarks.size()},
              {"error_mean", std::isfinite(mean) ? json(mean) : json(nullptr)},
              {"error_max", m.landmark_error.empty() ? json(nullptr) : json(worst)},
              {"list", list}};
    if (!run.landmark_file.empty()) {  // (given as a file, not as arrays from Python)
      l["path"] = run.landmark_file;
      l["sha256"] = sha256_file(run.landmark_file);
    }
    j["landmarks"] = l;
  }
  if (!run.feature_file.empty())
    j["features_file"] = {{"path", run.feature_file}, {"absolute_path", fs::absolute(run.feature_file).string()}, {"sha256", sha256_file(run.feature_file)}};
  if (fm) {
    const features::FeatureAlignment& fa = fm->features;
    j["features"] = fa.curves + fa.points;
    j["feature_curves"] = fa.curves;
    j["point_features"] = fa.points;
    j["genus_after_features"] = fa.expected_doubled_genus;
    j["genus_after_features_measured"] = {{"source", fa.doubled_genus_source ? json(*fa.doubled_genus_source) : json(nullptr)},
                                          {"target", fa.doubled_genus_target ? json(*fa.doubled_genus_target) : json(nullptr)}};
    j["tethers"] = {{"count", fa.tethers}, {"source_edges", fa.source_tether_edges}, {"target_edges", fa.target_tether_edges},
                    {"guided", fa.tethers_guided}};
    if (!fa.guide_status.empty() || fa.guide_seconds > 0) {
      j["tethers"]["guide"] = {{"seconds", fa.guide_seconds}, {"vertices", {fa.guide_vertices[0], fa.guide_vertices[1]}}, {"energy", fa.guide_energy},
                               {"unguided_tethers", fa.unguided_tethers}};
      if (!fa.guide_status.empty()) j["tethers"]["guide"]["status"] = fa.guide_status;
    }
    if (fa.tether_energies.size() == 2) {
      auto e = [](double x) { return std::isfinite(x) ? json(x) : json(nullptr); };
      j["tethers"]["energies"] = {{"unguided", e(fa.tether_energies[0])}, {"guided", e(fa.tether_energies[1])}};
    }
    j["polygon_sides"] = fa.word.size();
    j["refinements"] = fa.refinements;  // midpoint subdivisions of both meshes (genus >= 1) so that loops, tether and features pass each other
    json list = json::array();
    for (std::size_t i = 0; i < fm->source_curves.size(); ++i) {
      auto file_indices = [&](int side, const features::FeatureCurve& fc) {
        std::vector<std::size_t> v;
        for (mesh::Vertex x : fc.vertices) v.push_back(meshes[side]->input_vertex.empty() ? x.idx() : meshes[side]->input_vertex[x.idx()]);
        if (fc.closed) v.push_back(v.front());  // as in the feature file: a closed curve ends where it starts
        return v;
      };
      list.push_back({{"name", fm->source_curves[i].name},
                      {"source_vertices", file_indices(0, fm->source_curves[i])},
                      {"target_vertices", file_indices(1, fm->target_curves[i])},
                      {"closed", fm->source_curves[i].closed},
                      {"aligned", i < fa.aligned.size() ? json(static_cast<bool>(fa.aligned[i])) : json(nullptr)}});
    }
    j["feature_curves_list"] = list;
    json rims = json::array();
    for (bool a : fa.boundaries_aligned) rims.push_back(a);
    j["boundaries_aligned"] = rims;  // per boundary loop, in the file's "boundaries" order
    if (fa.boundary_start) {
      // a disc without features: the target boundary vertex (as numbered in its file) the map starts from, and each start tried
      const std::uint32_t v = fa.boundary_start->idx();
      j["boundary_start"] = {{"target_vertex", meshes[1]->input_vertex.empty() ? v : meshes[1]->input_vertex[v]}, {"energies", fa.start_energies}};
    }
  }
  j["timings_s"] = timings_json(m.timings, total);
  const Coding coding(m.source.sliced.surface);
  bool ok = true;
  if (!options.preview && c.metamesh_manifold && c.contains_every_vertex) {
    const mesh::Mesh& mm = m.meta.mesh;
    const auto faces = mesh::triangle_indices(mm);
    std::vector<PlyVertex> v;
    for (auto x : mm.vertices()) v.push_back({mm.point(x), &m.meta.target_position[x.idx()], coding.smooth(mm.point(x))});
    const mesh::TopologyReport r = mesh::compute_topology_report(mm);
    j["metamesh"] = {{"vertices", r.vertices}, {"edges", r.edges}, {"faces", r.faces}, {"euler_characteristic", r.euler_characteristic},
                     {"ratio_to_inputs", static_cast<double>(r.vertices) /
                                             static_cast<double>(meshes[0]->mesh.number_of_vertices() + meshes[1]->mesh.number_of_vertices())}};
    j["distortion"] = distortion_json(m.distortion);
    ok = ok && write_ply(dir / "metamesh.ply", v, faces, true);
    for (double t : morphs) {
      std::vector<PlyVertex> w = v;
      for (auto x : mm.vertices()) {
        const mesh::Point3 &a = mm.point(x), &b = m.meta.target_position[x.idx()];
        w[x.idx()].p = mesh::Point3((1 - t) * a.x() + t * b.x(), (1 - t) * a.y() + t * b.y(), (1 - t) * a.z() + t * b.z());
      }
      ok = ok && write_ply(dir / morph_name(t), w, faces, false);
    }
    // The inputs coloured by the coding; the target through the map (each target vertex is a
    // meta-vertex, whose source position gives its colour), and the source's checkerboard
    // carried to the target.
    auto coloured = [&](const mesh::Mesh& s, const std::vector<mesh::Vertex>& at, bool target, bool checker) {
      std::vector<PlyVertex> out;
      for (auto x : s.vertices()) {
        const mesh::Point3& on_source = target ? mm.point(at[x.idx()]) : s.point(x);
        out.push_back({s.point(x), nullptr, checker ? coding.checker(on_source) : coding.smooth(on_source)});
      }
      return out;
    };
    // The input meshes: their vertices are the first ones of the (subdivided) surfaces.
    const mesh::Mesh& ss = meshes[0]->mesh;
    const mesh::Mesh& ts = meshes[1]->mesh;
    ok = ok && write_ply(dir / "source_colored.ply", coloured(ss, m.meta.source_vertex_at, false, false), mesh::triangle_indices(ss), false);
    ok = ok && write_ply(dir / "target_colored.ply", coloured(ts, m.meta.target_vertex_at, true, false), mesh::triangle_indices(ts), false);
    // transfer.ply: the source file's own vertex colours when it has them, interpolated at each
    // target vertex's place on the source; else the source's checkerboard.
    std::vector<PlyVertex> transfer = coloured(ts, m.meta.target_vertex_at, true, true);
    const std::vector<mesh::Rgb>& colors = meshes[0]->vertex_colors;
    if (!colors.empty()) {
      for (auto x : ts.vertices()) {
        double rgb[3] = {0, 0, 0};
        for (const auto& [input, w] : map::source_input_location(m, m.meta.target_vertex_at[x.idx()]))
          for (int i = 0; i < 3; ++i) rgb[i] += w * colors[input.idx()][i];
        for (int i = 0; i < 3; ++i) transfer[x.idx()].rgb[i] = static_cast<int>(std::clamp(std::lround(rgb[i]), 0L, 255L));
      }
    }
    j["transfer"] = colors.empty() ? "source checkerboard (the source file has no vertex colours)" : "source vertex colours";
    ok = ok && write_ply(dir / "transfer.ply", transfer, mesh::triangle_indices(ts), false);
    ok = ok && write_domain(dir, m);
  }
  if (options.preview) {
    // The quick look (the paper's section 4): each target vertex located in the source's
    // embedding, its position on the source giving its colour; no meta-mesh.
    const exact::PlanarTriangulation source_planar = m.source.planar();
    const exact::PointLocator locator(source_planar);
    const mesh::Mesh& sd = m.source.sliced.disk.mesh;
    const mesh::Mesh& ts = meshes[1]->mesh;
    std::vector<std::uint32_t> copy(m.target.sliced.surface.number_of_vertices(), UINT32_MAX);
    for (std::uint32_t d = 0; d < m.target.uv.size(); ++d) {
      const std::uint32_t v = m.target.sliced.disk.original_vertex[d].idx();
      if (copy[v] == UINT32_MAX) copy[v] = d;
    }
    std::ofstream csv(dir / "correspondence.csv");
    csv.precision(std::numeric_limits<double>::max_digits10);
    csv << "target_vertex,source_surface_face,b0,b1,b2,x,y,z\n";
    std::vector<PlyVertex> tv;
    std::size_t located = 0;
    for (auto x : ts.vertices()) {
      const auto at = locator.locate(m.target.uv[copy[x.idx()]]);
      mesh::Point3 on_source = ts.point(x);
      if (at) {
        ++located;
        const auto& tri = source_planar.triangles[at->triangle];
        double p[3] = {0, 0, 0};
        for (int k = 0; k < 3; ++k)
          for (int i = 0; i < 3; ++i) p[i] += at->barycentric[k] * sd.point(mesh::Vertex(tri[k]))[i];
        on_source = mesh::Point3(p[0], p[1], p[2]);
        csv << x.idx() << ',' << at->triangle << ',' << at->barycentric[0] << ',' << at->barycentric[1] << ',' << at->barycentric[2] << ','
            << p[0] << ',' << p[1] << ',' << p[2] << '\n';
      }
      tv.push_back({ts.point(x), nullptr, coding.smooth(on_source)});
    }
    std::vector<PlyVertex> sv;
    for (auto x : meshes[0]->mesh.vertices()) sv.push_back({meshes[0]->mesh.point(x), nullptr, coding.smooth(meshes[0]->mesh.point(x))});
    ok = ok && static_cast<bool>(csv) && write_ply(dir / "target_colored.ply", tv, mesh::triangle_indices(ts), false) &&
         write_ply(dir / "source_colored.ply", sv, mesh::triangle_indices(meshes[0]->mesh), false);
    j["correspondence"] = {{"target_vertices", ts.number_of_vertices()}, {"located", located}};
    if (located != ts.number_of_vertices()) {
      report_input_error(target_file, "preview: " + std::to_string(ts.number_of_vertices() - located) + " target vertices fall outside the source's domain");
      ok = false;
    }
  }
  {
    std::ofstream r(dir / "report.json");
    r << j.dump(1) << '\n';
    ok = ok && static_cast<bool>(r);
  }
  if (!ok) report_input_error(dir.string(), "cannot write the outputs");
  return ok;
}

}  // namespace topomap::cli
