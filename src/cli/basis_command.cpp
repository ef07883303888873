#include "cli/closed_input.h"
#include "cli/commands.h"
#include "cli/sha256.h"
#include "features/feature_map.h"
#include "mesh/load_mesh.h"
#include "mesh/topology_report.h"
#include "mesh/write_mesh.h"
#include "topology/canonical_basis.h"
#include "topology/polygon_schema.h"
#include "topology/tree_cotree.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>

namespace topomap::cli {
namespace fs = std::filesystem;


nlohmann::json basis_json(long genus, std::size_t input_vertices, const topology::BasisSet& set) {
  using nlohmann::json;
  json j;
  j["genus"] = genus;
  j["base_vertex"] = set.base.idx();
  j["ucs_layers"] = set.ucs_layers;
  j["vertices"] = set.mesh.number_of_vertices();
  j["input_vertices"] = input_vertices;
  j["boundary_reading"] = set.bases.empty() || set.bases[0].counter_clockwise ? "counter-clockwise" : "clockwise";
  // Classes of basis k relative to basis 0: rows of C_k C_0^-1 (integer, symplectic).
  const auto& c0 = set.bases.front().classes;
  const std::size_t n = c0.size();
  std::vector<std::vector<double>> inv(n, std::vector<double>(2 * n, 0));  // exact: small integers
  {
    std::vector<std::vector<long double>> a(n, std::vector<long double>(2 * n, 0));
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t k = 0; k < n; ++k) a[i][k] = static_cast<long double>(c0[i][k]);
      a[i][n + i] = 1;
    }
    for (std::size_t c = 0; c < n; ++c) {
      std::size_t p = c;
      while (p < n && a[p][c] == 0) ++p;
      std::swap(a[p], a[c]);
      const long double d = a[c][c];
      for (auto& x : a[c]) x /= d;
      for (std::size_t r = 0; r < n; ++r)
        if (r != c && a[r][c] != 0) {
          const long double f = a[r][c];
          for (std::size_t k = 0; k < 2 * n; ++k) a[r][k] -= f * a[c][k];
        }
    }
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t k = 0; k < n; ++k) inv[i][k] = static_cast<double>(a[i][n + k]);
  }
  json bases = json::array();
  for (const topology::HomologyBasis& b : set.bases) {
    json jb;
    json loops = json::array();
    for (const topology::Loop& l : b.loops) {
      json vs = json::array();
      for (mesh::Halfedge h : l) vs.push_back(set.mesh.source(h).idx());
      vs.push_back(set.base.idx());
      loops.push_back(vs);
    }
    jb["loops"] = loops;
    jb["lengths"] = b.lengths;
    jb["intersection_matrix"] = topology::intersection_matrix(set.mesh, b.loops);
    jb["classes"] = b.classes;
    json rel = json::array();
    for (std::size_t x = 0; x < n; ++x) {
      json row = json::array();
      for (std::size_t y = 0; y < n; ++y) {
        double v = 0;
        for (std::size_t s = 0; s < n; ++s) v += static_cast<double>(b.classes[x][s]) * inv[s][y];
        row.push_back(static_cast<long>(std::llround(v)));
      }
      rel.push_back(row);
    }
    jb["relative_classes"] = rel;
    jb["initial_word"] = topology::to_string(b.initial_word);
    jb["initial_canonical"] = topology::is_canonical(b.initial_word);
    jb["initial_intersection_matrix"] = topology::intersection_matrix(set.mesh, b.initial);
    bases.push_back(jb);
  }
  j["bases"] = bases;
  return j;
}

// Closed walks as OBJ polylines for viewing: each walk's vertices, back to its first.
void write_loops_obj(const fs::path& file, const mesh::Mesh& m, const std::vector<topology::Loop>& loops,
                     const std::vector<std::string>& labels) {
  std::ofstream obj(file);
  obj.precision(std::numeric_limits<double>::max_digits10);
  std::vector<std::size_t> index(m.number_of_vertices(), 0);
  std::size_t next = 1;
  for (const topology::Loop& l : loops)
    for (mesh::Halfedge h : l) {
      const auto v = m.source(h);
      if (index[v.idx()] == 0) {
        index[v.idx()] = next++;
        const auto& p = m.point(v);
        obj << "v " << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
      }
    }
  for (std::size_t i = 0; i < loops.size(); ++i) {
    if (loops[i].empty()) continue;
    obj << "# loop " << labels[i] << "\nl";
    for (mesh::Halfedge h : loops[i]) obj << ' ' << index[m.source(h).idx()];
    obj << ' ' << index[m.source(loops[i].front()).idx()] << '\n';
  }
}

bool write_basis_outputs(const std::filesystem::path& dir, const std::string& file, const mesh::Mesh& input,
                         long genus, const topology::BasisSet& set) {
  if (!mesh::write_mesh(dir / "mesh.off", set.mesh)) {
    report_input_error((dir / "mesh.off").string(), "cannot write");
    return false;
  }
  nlohmann::json j = basis_json(genus, input.number_of_vertices(), set);
  j["input"] = file;
  j["input_sha256"] = sha256_file(file);
  const std::size_t n = static_cast<std::size_t>(2 * genus);
  std::vector<std::string> handle_labels, numbered;
  for (std::size_t i = 0; i < n; ++i) {
    handle_labels.push_back((i % 2 ? "b" : "a") + std::to_string(i / 2 + 1));
    numbered.push_back(std::to_string(i + 1));
  }
  for (std::size_t k = 0; k < set.bases.size(); ++k) {
    write_loops_obj(dir / ("basis_" + std::to_string(k) + ".obj"), set.mesh, set.bases[k].loops, handle_labels);
    write_loops_obj(dir / ("initial_" + std::to_string(k) + ".obj"), set.mesh, set.bases[k].initial, numbered);
  }
  // Two bases of H1 that are not canonical, for comparison: each basis' initial system (above)
  // and the input's tree-cotree generators through the base (loops sharing the tree's edges).
  const topology::TreeCotree tc = topology::tree_cotree(input, set.base);
  std::vector<topology::Loop> generators;
  for (mesh::Edge e : tc.generators) generators.push_back(topology::generator_loop(input, tc, e));
  write_loops_obj(dir / "generators.obj", input, generators, numbered);
  j["generators"] = {{"loops", generators.size()}, {"intersection_matrix", topology::intersection_matrix(input, generators)}};
  std::ofstream(dir / "basis.json") << j.dump(1) << '\n';
  return true;
}

namespace {

// topomap basis MESH --features FILE: the cut graph the features give this mesh on its own (the
// tree of features and tethers, and for genus >= 1 the canonical basis kept clear of it), as
// OBJ polylines, with g' and the polygon word in features.json.
int run_basis_features(const Arguments& args, const std::string& feature_file) {
  const std::string file = args.positional(0);
  const auto out_dir = args.value("-o");
  if (!out_dir) throw UsageError("'topomap basis' needs -o DIR");
  if (args.value("--count") || args.value("--base-vertex")) throw UsageError("--features chooses its own base; --count and --base-vertex do not apply");
  const std::string side = args.value("--side").value_or("source");
  if (side != "source" && side != "target") throw UsageError("--side expects source or target, got '" + side + "'");
  std::optional<mesh::LoadedMesh> read = read_mesh(file);
  if (!read) return kExitInvalidInput;
  const mesh::LoadedMesh& loaded = *read;
  const fs::path dir = *out_dir;
  if (!make_output_dir(dir)) return kExitInvalidInput;
  for (const char* name : {"cut_graph.obj", "features.json"})
    for (const std::string& f : {file, feature_file})
      if (same_file(dir / name, f)) {
        report_input_error(f, "writing " + (dir / name).string() + " would overwrite the input");
        return kExitInvalidInput;
      }
  features::FeatureCutGraph g;
  std::vector<features::FeatureCurve> curves;
  try {
    const std::vector<features::FeatureSpec> specs = features::read_feature_file(feature_file);
    curves = features::resolve_curves(loaded.mesh, specs, side == "source", loaded.input_vertex);
    g = features::feature_cut_graph(loaded.mesh, curves, features::resolve_boundaries(loaded.mesh, specs, side == "source", loaded.input_vertex));
  } catch (const features::FeatureError& e) {
    report_input_error(feature_file, e.what());
    return kExitInvalidInput;
  }
  const mesh::TopologyReport r = mesh::compute_topology_report(loaded.mesh);
  {
    std::ofstream o(dir / "cut_graph.obj");
    o.precision(std::numeric_limits<double>::max_digits10);
    o << "# topomap basis --features: the cut graph of " << file << " (vertices of the surface it lives on)\n";
    for (mesh::Vertex v : g.mesh.vertices()) o << "v " << g.mesh.point(v).x() << ' ' << g.mesh.point(v).y() << ' ' << g.mesh.point(v).z() << '\n';
    for (std::size_t i = 0; i < g.paths.size(); ++i) {
      o << "o " << g.labels[i] << "\nl";
      o << ' ' << g.mesh.source(g.paths[i].front()).idx() + 1;
      for (mesh::Halfedge h : g.paths[i]) o << ' ' << g.mesh.target(h).idx() + 1;
      o << '\n';
    }
    if (!o) {
      report_input_error((dir / "cut_graph.obj").string(), "cannot write");
      return kExitInvalidInput;
    }
  }
  using nlohmann::json;
  json j;
  j["input"] = file;
  j["input_sha256"] = sha256_file(file);
  j["side"] = side;
  j["genus"] = r.genus;
  j["boundary_loops"] = r.boundary_loops.size();
  std::size_t points = 0;
  for (const auto& c : curves) points += c.is_point() ? 1 : 0;
  j["features"] = curves.size();
  j["feature_curves"] = curves.size() - points;
  j["point_features"] = points;
  j["genus_after_features"] = 2 * r.genus + static_cast<long>(curves.size() - points + r.boundary_loops.size()) - 1;
  j["genus_after_features_measured"] = g.doubled_genus ? json(*g.doubled_genus) : json(nullptr);
  j["polygon_word"] = g.word;
  json paths = json::array();
  for (std::size_t i = 0; i < g.paths.size(); ++i) paths.push_back({{"label", g.labels[i]}, {"edges", g.paths[i].size()}});
  j["paths"] = paths;
  {
    std::ofstream o(dir / "features.json");
    o << j.dump(1) << '\n';
    if (!o) {
      report_input_error((dir / "features.json").string(), "cannot write");
      return kExitInvalidInput;
    }
  }
  std::cout << "topomap basis: genus " << r.genus << ", " << curves.size() << " features (g' = " << j["genus_after_features"].get<long>()
            << "): a cut graph of " << g.paths.size() << " paths opening the surface into a " << g.word.size()
            << "-gon, written to " << dir.string() << '\n';
  return kExitOk;
}

}  // namespace

int run_basis(const Arguments& args) {
  input_options().largest_component = args.flag("--largest-component");
  if (auto f = args.value("--features")) return run_basis_features(args, *f);
  if (args.value("--side")) throw UsageError("--side only applies with --features");
  std::size_t count = 1;
  if (auto c = args.value("--count"); c && (!parse_size(*c, count) || count == 0))
    throw UsageError("--count expects a positive integer, got '" + *c + "'");
  if (count > topology::kMaxBases)
    throw UsageError("--count " + std::to_string(count) + ": at most " + std::to_string(topology::kMaxBases) +
                     " bases per run (each subdivides the mesh further)");
  std::optional<ClosedInput> in = open_closed_input(args, "basis", {"mesh.off", "basis.json"});
  if (!in) return kExitInvalidInput;
  topology::BasisSet set;
  try {
    topology::BasisOptions options;
    options.count = count;
    set = topology::canonical_bases(in->loaded.mesh, in->base, options);
  } catch (const std::runtime_error& e) {
    report_input_error(in->file, e.what());
    return kExitInvalidInput;
  }
  if (!write_basis_outputs(in->dir, in->file, in->loaded.mesh, in->report.genus, set)) return kExitInvalidInput;
  std::cout << "topomap basis: " << set.bases.size() << " canonical basis(es) of genus " << in->report.genus
            << " through vertex " << set.base.idx() << " on a mesh of " << set.mesh.number_of_vertices()
            << " vertices (input " << in->loaded.mesh.number_of_vertices() << "), written to " << in->dir.string() << '\n';
  return kExitOk;
}

}  // namespace topomap::cli
