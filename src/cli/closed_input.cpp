#include "cli/closed_input.h"

#include "cli/commands.h"
#include "topology/canonical_basis.h"

#include <algorithm>
#include <iostream>

namespace topomap::cli {
namespace fs = std::filesystem;

namespace {

// The default base vertex: one of highest valence (most room for loops to leave it apart),
// the smallest index among those.
mesh::Vertex default_base(const mesh::Mesh& m) {
  mesh::Vertex best(0);
  std::size_t best_degree = 0;
  for (mesh::Vertex v : m.vertices())
    if (m.degree(v) > best_degree) {
      best = v;
      best_degree = m.degree(v);
    }
  return best;
}

}  // namespace

bool same_file(const fs::path& a, const fs::path& b) {
  std::error_code ec;
  return fs::exists(a, ec) && fs::exists(b, ec) && fs::equivalent(a, b, ec);
}

mesh::LoadOptions& input_options() {
  static mesh::LoadOptions options;
  return options;
}

void report_input_error(const std::string& file, const std::string& reason) {
  std::cerr << "topomap: error: " << file << ": " << reason << '\n';
}

std::optional<mesh::LoadedMesh> read_mesh(const std::string& file) {
  mesh::LoadedMesh loaded = mesh::load_mesh(file, input_options());
  for (const std::string& w : loaded.warnings) std::cerr << "topomap: warning: " << file << ": " << w << '\n';
  if (!loaded.ok()) {
    const bool several = loaded.errors.front().status == mesh::Status::MultipleComponents;
    report_input_error(file, loaded.errors.front().describe() + (several ? " (--largest-component keeps the largest)" : ""));
    return std::nullopt;
  }
  return loaded;
}

bool make_output_dir(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) {
    report_input_error(dir.string(), "cannot create the output directory");
    return false;
  }
  return true;
}

bool basis_genus_supported(const std::string& file, long genus) {
  if (genus <= topology::kMaxBasisGenus) return true;
  report_input_error(file, "genus " + std::to_string(genus) + " is beyond what the basis search supports (genus 1 to " +
                               std::to_string(topology::kMaxBasisGenus) + ")");
  return false;
}

std::optional<ClosedMesh> read_closed_mesh(const std::string& file, bool genus_zero) {
  ClosedMesh m;
  std::optional<mesh::LoadedMesh> loaded = read_mesh(file);
  if (!loaded) return std::nullopt;
  m.loaded = std::move(*loaded);
  m.report = mesh::compute_topology_report(m.loaded.mesh);
  if (!m.report.boundary_loops.empty()) {
    report_input_error(file, "surfaces with boundary are mapped through their features");
    return std::nullopt;
  }
  if (!basis_genus_supported(file, m.report.genus)) return std::nullopt;
  if (m.report.genus == 0 && !genus_zero) {
    report_input_error(file, "genus-0 meshes are mapped by 'topomap map' (this command needs genus >= 1)");
    return std::nullopt;
  }
  return m;
}

bool parse_size(const std::string& s, std::size_t& out) {
  if (s.empty() || s.size() > 9 || s.find_first_not_of("0123456789") != std::string::npos) return false;
  out = std::stoul(s);
  return true;
}

std::optional<ClosedInput> open_closed_input(const Arguments& args, const std::string& command,
                                             const std::vector<std::string>& outputs) {
  ClosedInput in;
  in.file = args.positional(0);
  const auto out_dir = args.value("-o");
  if (!out_dir) throw UsageError("'topomap " + command + "' needs -o DIR");
  std::optional<std::size_t> base_index;
  if (auto b = args.value("--base-vertex")) {
    std::size_t v = 0;
    if (!parse_size(*b, v)) throw UsageError("--base-vertex expects a vertex index, got '" + *b + "'");
    base_index = v;
  }
  std::optional<ClosedMesh> closed = read_closed_mesh(in.file);
  if (!closed) return std::nullopt;
  in.loaded = std::move(closed->loaded);
  in.report = std::move(closed->report);
  in.base = default_base(in.loaded.mesh);
  if (base_index) {
    // The user numbers vertices as in the file; the mesh may have dropped isolated ones.
    const auto it = std::find(in.loaded.input_vertex.begin(), in.loaded.input_vertex.end(), *base_index);
    if (it == in.loaded.input_vertex.end()) {
      report_input_error(in.file, "--base-vertex " + std::to_string(*base_index) + " is not a vertex of the mesh");
      return std::nullopt;
    }
    in.base = mesh::Vertex(static_cast<mesh::Mesh::size_type>(it - in.loaded.input_vertex.begin()));
  }
  in.dir = *out_dir;
  if (!make_output_dir(in.dir)) return std::nullopt;
  for (const std::string& name : outputs)
    if (same_file(in.dir / name, in.file)) {
      report_input_error(in.file, "writing " + (in.dir / name).string() + " would overwrite the input");
      return std::nullopt;
    }
  return in;
}

}  // namespace topomap::cli
