#include "cli/closed_input.h"
#include "cli/commands.h"
#include "cli/sha256.h"
#include "mesh/load_mesh.h"
#include "mesh/topology_report.h"
#include "mesh/write_mesh.h"
#include "topology/canonical_basis.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>

namespace topomap::cli {
namespace fs = std::filesystem;


bool write_basis_outputs(const std::filesystem::path& dir, const std::string& file, const mesh::Mesh& input,
                         long genus, const topology::BasisSet& set) {
  if (!mesh::write_mesh(dir / "mesh.off", set.mesh)) {
    report_input_error((dir / "mesh.off").string(), "cannot write");
    return false;
  }
  using nlohmann::json;
  json j;
  j["input"] = file;
  j["input_sha256"] = sha256_file(file);
  j["genus"] = genus;
  j["base_vertex"] = set.base.idx();
  j["ucs_layers"] = set.ucs_layers;
  j["vertices"] = set.mesh.number_of_vertices();
  j["input_vertices"] = input.number_of_vertices();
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
  for (std::size_t k = 0; k < set.bases.size(); ++k) {
    const topology::HomologyBasis& b = set.bases[k];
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
    bases.push_back(jb);
    // The loops as polylines for viewing.
    std::ofstream obj(dir / ("basis_" + std::to_string(k) + ".obj"));
    obj.precision(std::numeric_limits<double>::max_digits10);
    std::vector<std::size_t> index(set.mesh.number_of_vertices(), 0);
    std::size_t next = 1;
    for (const topology::Loop& l : b.loops)
      for (mesh::Halfedge h : l) {
        const auto v = set.mesh.source(h);
        if (index[v.idx()] == 0) {
          index[v.idx()] = next++;
          const auto& p = set.mesh.point(v);
          obj << "v " << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
        }
      }
    for (std::size_t i = 0; i < b.loops.size(); ++i) {
      obj << "# loop " << (i % 2 ? "b" : "a") << (i / 2 + 1) << "\nl";
      for (mesh::Halfedge h : b.loops[i]) obj << ' ' << index[set.mesh.source(h).idx()];
      obj << ' ' << index[set.base.idx()] << '\n';
    }
  }
  j["bases"] = bases;
  std::ofstream(dir / "basis.json") << j.dump(1) << '\n';
  return true;
}

int run_basis(const Arguments& args) {
  std::size_t count = 1;
  if (auto c = args.value("--count"); c && (!parse_size(*c, count) || count == 0))
    throw UsageError("--count expects a positive integer, got '" + *c + "'");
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
