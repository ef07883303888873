#pragma once
// The subcommands of the topomap executable. Each returns the process exit code:
// 0 success, 1 invalid input (one line on stderr naming the file and the reason), 2 usage error.
#include "cli/arguments.h"
#include "param/disk_embedding.h"
#include "topology/canonical_basis.h"

#include <nlohmann/json.hpp>

#include <filesystem>

#include <string>
#include <vector>

namespace topomap::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitInvalidInput = 1;
inline constexpr int kExitUsage = 2;
inline constexpr int kExitInternal = 3;  // a bug in topomap, never the input's fault

struct Command {
  CommandSpec spec;
  int (*run)(const Arguments&);
};

const std::vector<Command>& commands();

int run_info(const Arguments& args);
int run_demo(const Arguments& args);
int run_basis(const Arguments& args);
int run_param(const Arguments& args);
int run_map(const Arguments& args);
int run_verify(const Arguments& args);

// basis.json's content for a set of bases (without the input's name and checksum): genus, base,
// per basis its loops (vertex indices of set.mesh, base to base), lengths, intersection matrix,
// classes and classes relative to basis 0.
nlohmann::json basis_json(long genus, std::size_t input_vertices, const topology::BasisSet& set);

// Writes DIR/mesh.off, DIR/basis_K.obj and DIR/basis.json for a set of bases of `file`; false
// (after reporting) if a file cannot be written.
bool write_basis_outputs(const std::filesystem::path& dir, const std::string& file, const mesh::Mesh& input,
                         long genus, const topology::BasisSet& set);

// Writes DIR/disk.obj, DIR/disk_uv.off, DIR/surface.off, DIR/domain.json and DIR/domain.svg for
// an embedding of `file`'s fundamental domain; false (after reporting) if one cannot be written.
bool write_param_outputs(const std::filesystem::path& dir, const std::string& file, const param::DiskEmbedding& e,
                         std::size_t basis_index, double seconds);

// Prints "topomap: error: FILE: REASON" on stderr.
void report_input_error(const std::string& file, const std::string& reason);

}  // namespace topomap::cli
