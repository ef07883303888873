#pragma once
// What `topomap info` reports about one mesh file, as text and as JSON.
#include "mesh/load_mesh.h"
#include "mesh/topology_report.h"

#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <string>

namespace topomap::cli {

struct MeshInfo {
  std::string file;
  mesh::LoadedMesh loaded;
  std::optional<mesh::TopologyReport> topology;  // only for valid meshes
};

MeshInfo gather_mesh_info(const std::string& file, const mesh::LoadOptions& options);
nlohmann::json to_json(const MeshInfo& info);
void print_text(const MeshInfo& info, std::ostream& out);

}  // namespace topomap::cli
