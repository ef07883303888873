#include "cli/closed_input.h"
#include "cli/commands.h"
#include "cli/sha256.h"
#include "mesh/triangle_indices.h"
#include "mesh/write_mesh.h"
#include "param/disk_embedding.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>

namespace topomap::cli {
namespace fs = std::filesystem;

namespace {

std::string letter_name(int letter) {
  const int i = std::abs(letter) - 1;
  return std::string(i % 2 == 0 ? "a" : "b") + std::to_string(i / 2 + 1) + (letter < 0 ? "^-1" : "");
}

std::string rational_string(const exact::Rational& q) { return q.get_str(); }

bool write_disk_obj(const fs::path& path, const param::DiskEmbedding& e) {
  std::ofstream o(path);
  o.precision(std::numeric_limits<double>::max_digits10);
  const mesh::Mesh& d = e.sliced.disk.mesh;
  o << "# topomap param: the surface cut along a canonical basis, with its coordinates in the 4g-gon\n";
  for (auto v : d.vertices()) o << "v " << d.point(v).x() << ' ' << d.point(v).y() << ' ' << d.point(v).z() << '\n';
  for (const auto& p : e.uv) o << "vt " << p.x << ' ' << p.y << '\n';
  for (const auto& t : mesh::triangle_indices(d))
    o << "f " << t[0] + 1 << '/' << t[0] + 1 << ' ' << t[1] + 1 << '/' << t[1] + 1 << ' ' << t[2] + 1 << '/' << t[2] + 1 << '\n';
  return static_cast<bool>(o);
}

bool write_uv_off(const fs::path& path, const param::DiskEmbedding& e) {
  std::ofstream o(path);
  o.precision(std::numeric_limits<double>::max_digits10);
  const auto faces = mesh::triangle_indices(e.sliced.disk.mesh);
  o << "OFF\n" << e.uv.size() << ' ' << faces.size() << " 0\n";
  for (const auto& p : e.uv) o << p.x << ' ' << p.y << " 0\n";
  for (const auto& t : faces) o << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
  return static_cast<bool>(o);
}

// The polygon with its sides coloured by loop (a curve and its inverse alike) and the embedded
// triangulation, like the paper's Figure 4.
bool write_svg(const fs::path& path, const param::DiskEmbedding& e, std::size_t max_edges) {
  std::ofstream o(path);
  const double size = 800, margin = 40;
  double lo_x = 1e300, lo_y = 1e300, hi_x = -1e300, hi_y = -1e300;
  for (const auto& c : e.domain.corners) {
    lo_x = std::min(lo_x, c.x), hi_x = std::max(hi_x, c.x);
    lo_y = std::min(lo_y, c.y), hi_y = std::max(hi_y, c.y);
  }
  const double scale = (size - 2 * margin) / std::max(hi_x - lo_x, hi_y - lo_y);
  auto px = [&](const exact::Point2& p) {
    std::ostringstream s;
    s.precision(7);
    s << margin + (p.x - lo_x) * scale << ',' << size - margin - (p.y - lo_y) * scale;
    return s.str();
  };
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << size << "\" height=\"" << size << "\" viewBox=\"0 0 " << size << ' '
    << size << "\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  const mesh::Mesh& d = e.sliced.disk.mesh;
  if (d.number_of_edges() <= max_edges) {
    o << "<path fill=\"none\" stroke=\"#888\" stroke-width=\"0.3\" d=\"";
    for (auto edge : d.edges())
      if (!d.is_border(edge)) o << 'M' << px(e.uv[d.vertex(edge, 0).idx()]) << 'L' << px(e.uv[d.vertex(edge, 1).idx()]);
    o << "\"/>\n";
  } else {
    o << "<!-- " << d.number_of_edges() << " edges: interior edges omitted (over " << max_edges << ") -->\n";
  }
  const char* palette[] = {"#e6194b", "#3cb44b", "#4363d8", "#f58231", "#911eb4", "#42d4f4", "#f032e6", "#9a6324",
                           "#469990", "#800000", "#808000", "#000075"};
  for (std::size_t k = 0; k < e.sliced.sides.size(); ++k) {
    const param::DiskSide& s = e.sliced.sides[k];
    o << "<polyline fill=\"none\" stroke-width=\"3\" stroke=\"" << palette[s.loop % 12] << "\" points=\"";
    for (auto v : s.vertices) o << px(e.uv[v.idx()]) << ' ';
    o << "\"/>\n";
    const exact::Point2 a = e.domain.corner(k), b = e.domain.corner(k + 1);
    const exact::Point2 mid{0.5 * (a.x + b.x), 0.5 * (a.y + b.y)};
    const exact::Point2 out{mid.x + 0.06 * (mid.x - 0.5 * (lo_x + hi_x)), mid.y + 0.06 * (mid.y - 0.5 * (lo_y + hi_y))};
    std::istringstream at(px(out));
    double x, y;
    char comma;
    at >> x >> comma >> y;
    o << "<text x=\"" << x << "\" y=\"" << y << "\" font-family=\"sans-serif\" font-size=\"16\" text-anchor=\"middle\" fill=\""
      << palette[s.loop % 12] << "\">" << letter_name(s.letter) << "</text>\n";
  }
  o << "</svg>\n";
  return static_cast<bool>(o);
}

nlohmann::json domain_json(const std::string& file, const param::DiskEmbedding& e, std::size_t basis_index, double seconds) {
  using nlohmann::json;
  json j;
  j["input"] = file;
  j["input_sha256"] = sha256_file(file);
  j["genus"] = e.domain.genus;
  j["basis_index"] = basis_index;
  j["base_vertex"] = e.sliced.base.idx();
  json corners = json::array();
  for (const auto& c : e.domain.corners) {
    corners.push_back({{"x", c.x}, {"y", c.y}, {"exact", {rational_string(exact::to_rational(c.x)), rational_string(exact::to_rational(c.y))}}});
  }
  j["polygon"] = corners;
  j["parameter_denominator"] = "2^" + std::to_string(param::kParameterBits);
  json sides = json::array();
  for (std::size_t k = 0; k < e.sliced.sides.size(); ++k) {
    const param::DiskSide& s = e.sliced.sides[k];
    json vs = json::array(), ps = json::array();
    for (auto v : s.vertices) vs.push_back(v.idx());
    for (auto p : s.parameters) ps.push_back(p);
    sides.push_back({{"side", k},
                     {"letter", letter_name(s.letter)},
                     {"loop", s.loop},
                     {"partner", e.domain.partner(k)},
                     {"disk_vertices", vs},
                     {"parameters", ps}});
  }
  j["sides"] = sides;
  json surface = json::array();
  for (auto v : e.sliced.disk.original_vertex) surface.push_back(v.idx());
  j["disk_to_surface_vertex"] = surface;
  const exact::EmbeddingCertificate& c = e.certificate;
  j["certificate"] = {{"valid", c.valid()},
                      {"summary", c.describe()},
                      {"triangles", c.triangles},
                      {"flipped", c.flipped},
                      {"degenerate", c.degenerate},
                      {"boundary_off_polygon", c.off_polygon},
                      {"boundary_order_breaks", c.boundary_order},
                      {"disk", c.disk},
                      {"area_matches", c.area_matches},
                      {"twice_area", rational_string(c.twice_area_sum)},
                      {"twice_polygon_area", rational_string(c.twice_polygon_area)}};
  const param::EmbeddingReport& r = e.report;
  j["solve"] = {{"weights", param::to_string(r.weights)},
                {"solver", param::to_string(r.solver)},
                {"solver_fallback", r.solver_fallback},
                {"free_vertices", r.free_vertices},
                {"negative_weights", r.negative_weights},
                {"split_chords", e.sliced.split_chords},
                {"failed_before_refinement", r.failed_before_refinement},
                {"refinement_steps", r.refinement_steps},
                {"failed_after_refinement", r.failed_after_refinement},
                {"precise_solves", r.precise_solves},
                {"precise_vertices", r.precise_vertices},
                {"uniform_vertices", r.uniform_vertices},
                {"seconds",
                 {{"assembly", r.timings.assembly},
                  {"factorization", r.timings.factorization},
                  {"solve", r.timings.solve},
                  {"repair", r.refinement_seconds},
                  {"certificate", r.certificate_seconds},
                  {"total", seconds}}}};
  return j;
}

}  // namespace

bool write_param_outputs(const std::filesystem::path& dir, const std::string& file, const param::DiskEmbedding& e,
                         std::size_t basis_index, double seconds) {
  bool ok = write_disk_obj(dir / "disk.obj", e) && write_uv_off(dir / "disk_uv.off", e) &&
            mesh::write_mesh(dir / "surface.off", e.sliced.surface) && write_svg(dir / "domain.svg", e, 300000);
  if (ok) {
    std::ofstream j(dir / "domain.json");
    j << domain_json(file, e, basis_index, seconds).dump(1) << '\n';
    ok = static_cast<bool>(j);
  }
  if (!ok) report_input_error(dir.string(), "cannot write the outputs");
  return ok;
}

int run_param(const Arguments& args) {
  input_options().largest_component = args.flag("--largest-component");
  std::size_t index = 0;
  if (auto b = args.value("--basis-index"); b && !parse_size(*b, index))
    throw UsageError("--basis-index expects a non-negative integer, got '" + *b + "'");
  if (index >= topology::kMaxBases)
    throw UsageError("--basis-index " + std::to_string(index) + ": bases are enumerated up to index " + std::to_string(topology::kMaxBases - 1));
  param::EmbedOptions options;
  if (auto w = args.value("--weights"); w && !param::parse_weights(*w, options.harmonic.weights))
    throw UsageError("--weights expects mean-value, cotan or uniform, got '" + *w + "'");
  if (auto s = args.value("--solver")) {
    if (*s == "cholmod") options.harmonic.solver = param::LinearSolver::Cholmod;
    else if (*s == "ldlt") options.harmonic.solver = param::LinearSolver::SimplicialLDLT;
    else if (*s == "auto") options.harmonic.solver = param::LinearSolver::Automatic;
    else throw UsageError("--solver expects auto, cholmod or ldlt, got '" + *s + "'");
  }
  const std::vector<std::string> outputs = {"disk.obj", "disk_uv.off", "surface.off", "domain.json", "domain.svg"};
  std::optional<ClosedInput> in = open_closed_input(args, "param", outputs);
  if (!in) return kExitInvalidInput;
  if (options.harmonic.weights == param::Weights::Cotangent)
    std::cerr << "topomap: warning: cotangent weights can be negative and the map can fold; the exact certificate decides\n";
  const auto t0 = std::chrono::steady_clock::now();
  param::DiskEmbedding e;
  try {
    topology::BasisOptions bo;
    bo.count = index + 1;
    const topology::BasisSet set = topology::canonical_bases(in->loaded.mesh, in->base, bo);
    e = param::embed_disk(param::slice_along_basis(set, index), options);
  } catch (const param::EmbeddingError& err) {
    report_input_error(in->file, err.what());
    return kExitInvalidInput;
  } catch (const std::runtime_error& err) {
    report_input_error(in->file, err.what());
    return kExitInvalidInput;
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (e.report.uniform_vertices > 0)
    std::cerr << "topomap: warning: " << in->file << ": " << e.report.uniform_vertices
              << " vertices placed with uniform weights: their harmonic positions are not representable in double\n";
  if (!write_param_outputs(in->dir, in->file, e, index, seconds)) return kExitInvalidInput;
  std::cout << "topomap param: genus " << e.domain.genus << ", basis " << index << ": disk of " << e.uv.size() << " vertices, "
            << e.certificate.triangles << " triangles in the " << e.domain.sides() << "-gon; " << e.certificate.describe();
  if (e.report.failed_before_refinement > 0) std::cout << " (" << e.report.failed_before_refinement << " triangles repaired)";
  std::cout << "; " << seconds << " s; written to " << in->dir.string() << '\n';
  return kExitOk;
}

}  // namespace topomap::cli
