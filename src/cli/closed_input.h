#pragma once
// What `topomap basis` and `topomap param` share before computing anything: read and validate a
// closed mesh of genus >= 1, pick the base vertex (--base-vertex, numbered as in the file, or one
// of highest valence), and create the output directory (-o) without overwriting the input.
#include "cli/arguments.h"
#include "mesh/load_mesh.h"
#include "mesh/topology_report.h"

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace topomap::cli {

struct ClosedMesh {
  mesh::LoadedMesh loaded;
  mesh::TopologyReport report;
};

// Reads `file` (warnings to stderr); reports why in one line and returns nullopt when it is not a
// valid mesh.
// How every command reads its meshes (--largest-component), set by the command from its arguments.
mesh::LoadOptions& input_options();
std::optional<mesh::LoadedMesh> read_mesh(const std::string& file);

// Creates the output directory if needed; reports and returns false when it cannot.
bool make_output_dir(const std::filesystem::path& dir);

// Reads `file` (warnings to stderr) and checks that it is a closed mesh of genus >= 1; reports the
// problem in one line and returns nullopt otherwise.
// genus_zero: closed genus-0 meshes are accepted too (topomap map maps them on the sphere).
std::optional<ClosedMesh> read_closed_mesh(const std::string& file, bool genus_zero = false);

// False, with the one-line refusal reported, when `genus` is beyond what the basis search
// supports (topology::kMaxBasisGenus).
bool basis_genus_supported(const std::string& file, long genus);

// Whether two paths name the same existing file.
bool same_file(const std::filesystem::path& a, const std::filesystem::path& b);

struct ClosedInput {
  std::string file;
  mesh::LoadedMesh loaded;
  mesh::TopologyReport report;
  mesh::Vertex base;
  std::filesystem::path dir;
};

// Reports the problem and returns nullopt (exit code 1) for bad input; throws UsageError for
// bad options. `outputs` are the file names the command will write into the directory.
std::optional<ClosedInput> open_closed_input(const Arguments& args, const std::string& command,
                                             const std::vector<std::string>& outputs);

bool parse_size(const std::string& s, std::size_t& out);

}  // namespace topomap::cli
