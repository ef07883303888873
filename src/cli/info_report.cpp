#include "cli/info_report.h"

#include <iomanip>

namespace topomap::cli {

MeshInfo gather_mesh_info(const std::string& file, const mesh::LoadOptions& options) {
  MeshInfo info{file, mesh::load_mesh(file, options), std::nullopt};
  if (info.loaded.ok()) info.topology = mesh::compute_topology_report(info.loaded.mesh);
  return info;
}

nlohmann::json to_json(const MeshInfo& info) {
  using nlohmann::json;
  json j;
  j["file"] = info.file;
  j["valid"] = info.loaded.ok();
  json errors = json::array();
  json statuses = json::array();
  for (const auto& e : info.loaded.errors) {
    errors.push_back(e.describe());
    statuses.push_back(std::string(mesh::name(e.status)));
  }
  j["errors"] = errors;
  j["error_statuses"] = statuses;
  j["warnings"] = info.loaded.warnings;
  if (info.topology) {
    const mesh::TopologyReport& t = *info.topology;
    j["vertices"] = t.vertices;
    j["edges"] = t.edges;
    j["faces"] = t.faces;
    j["components"] = t.components;
    j["boundaries"] = t.boundary_loops.size();
    json loops = json::array();
    for (const auto& l : t.boundary_loops)
      loops.push_back({{"edges", l.edges}, {"length", l.length}, {"first_vertex", l.first_vertex}});
    j["boundary_loops"] = loops;
    j["euler_characteristic"] = t.euler_characteristic;
    j["genus"] = t.genus;
    j["orientable"] = t.orientable;
    j["bbox_diagonal"] = t.bbox_diagonal;
  } else {
    // Counts of the file as read; topological quantities are undefined for an invalid mesh.
    const auto& l = info.loaded;
    j["vertices"] = l.soup_vertices;
    j["faces"] = l.soup_faces;
    j["edges"] = l.soup_edges ? json(l.soup_edges) : json(nullptr);
    j["components"] = l.soup_components ? json(l.soup_components) : json(nullptr);
    j["boundaries"] = nullptr;
    j["boundary_loops"] = nullptr;
    j["euler_characteristic"] = nullptr;
    j["genus"] = nullptr;
    j["orientable"] = nullptr;
    j["bbox_diagonal"] = nullptr;
  }
  return j;
}

void print_text(const MeshInfo& info, std::ostream& out) {
  out << "file:                  " << info.file << '\n';
  if (!info.topology) {
    out << "valid:                 no\n";
    for (const auto& e : info.loaded.errors)
      out << "error:                 " << e.describe() << (e.status == mesh::Status::MultipleComponents ? " (--largest-component keeps the largest)" : "") << '\n';
    return;
  }
  const mesh::TopologyReport& t = *info.topology;
  out << "valid:                 yes\n"
      << "vertices:              " << t.vertices << '\n'
      << "edges:                 " << t.edges << '\n'
      << "faces:                 " << t.faces << '\n'
      << "components:            " << t.components << '\n'
      << "boundary loops:        " << t.boundary_loops.size() << '\n';
  for (std::size_t i = 0; i < t.boundary_loops.size(); ++i) {
    const auto& l = t.boundary_loops[i];
    out << "  loop " << i << ":              " << l.edges << " edges, length " << std::setprecision(6)
        << l.length << ", from vertex " << l.first_vertex << '\n';
  }
  out << "euler characteristic:  " << t.euler_characteristic << '\n'
      << "genus:                 " << t.genus << '\n'
      << "orientable:            " << (t.orientable ? "yes" : "no") << '\n'
      << "bounding box diagonal: " << std::setprecision(9) << t.bbox_diagonal << '\n';
}

}  // namespace topomap::cli
