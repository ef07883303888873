#include "mesh/load_mesh.h"

#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>

#include <stdexcept>

namespace topomap::mesh {

#define TOPOMAP_INTERNAL_CHECK(cond, what)                                                   \
  do {                                                                                       \
    if (!(cond))                                                                             \
      throw std::logic_error(std::string(__FILE__) + ":" + std::to_string(__LINE__) + ": " + \
                             (what));                                                        \
  } while (0)

Mesh mesh_from_valid_soup(const PolygonSoup& soup) {
  std::vector<Point3> points;
  points.reserve(soup.points.size());
  for (const auto& p : soup.points) points.emplace_back(p[0], p[1], p[2]);
  Mesh mesh;
  TOPOMAP_INTERNAL_CHECK(CGAL::Polygon_mesh_processing::is_polygon_soup_a_polygon_mesh(soup.polygons),
                         "validated soup is not a polygon mesh");
  CGAL::Polygon_mesh_processing::polygon_soup_to_polygon_mesh(points, soup.polygons, mesh);
  TOPOMAP_INTERNAL_CHECK(mesh.number_of_vertices() == soup.points.size() &&
                             mesh.number_of_faces() == soup.polygons.size() && mesh.is_valid(false),
                         "Surface_mesh built from a validated soup is inconsistent");
  return mesh;
}

LoadedMesh load_mesh(const std::filesystem::path& file, const LoadOptions& options) {
  LoadedMesh out;
  SoupReadResult read = read_polygon_soup(file);
  if (read.error) {
    out.errors.push_back(*read.error);
    return out;
  }
  out.soup_vertices = read.soup.points.size();
  out.soup_faces = read.soup.polygons.size();
  ValidationResult v = validate_soup(std::move(read.soup), {.triangulate = options.triangulate});
  out.errors = std::move(v.errors);
  out.warnings = std::move(v.warnings);
  out.soup_edges = v.edges;
  out.soup_components = v.components;
  if (!out.ok()) return out;
  out.input_vertex = std::move(v.input_vertex);
  if (!read.vertex_colors.empty())
    for (std::size_t file_vertex : out.input_vertex) out.vertex_colors.push_back(read.vertex_colors.at(file_vertex));
  out.mesh = mesh_from_valid_soup(v.soup);
  return out;
}

}  // namespace topomap::mesh
