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

namespace {

// The faces of the component with the most faces (ties: the one holding the lowest face),
// connected through shared vertices. The others' vertices become isolated, and validation drops
// them with their numbers mapped back as for any isolated vertex.
void keep_largest_component(PolygonSoup& soup, std::vector<std::string>& warnings) {
  std::vector<std::size_t> parent(soup.points.size());
  for (std::size_t i = 0; i < parent.size(); ++i) parent[i] = i;
  auto find = [&](std::size_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (const auto& p : soup.polygons)
    for (std::size_t k = 1; k < p.size(); ++k)
      if (p[0] < parent.size() && p[k] < parent.size()) parent[find(p[0])] = find(p[k]);
  std::vector<std::size_t> faces(parent.size(), 0);
  std::size_t components = 0;
  for (const auto& p : soup.polygons)
    if (!p.empty() && p[0] < parent.size() && faces[find(p[0])]++ == 0) ++components;
  if (components < 2) return;
  std::size_t best = SIZE_MAX;
  for (const auto& p : soup.polygons) {
    if (p.empty() || p[0] >= parent.size()) continue;
    const std::size_t r = find(p[0]);
    if (best == SIZE_MAX || faces[r] > faces[best]) best = r;
  }
  std::vector<std::vector<std::size_t>> kept;
  for (auto& p : soup.polygons)
    if (!p.empty() && p[0] < parent.size() && find(p[0]) == best) kept.push_back(std::move(p));
  const std::size_t dropped = soup.polygons.size() - kept.size();
  warnings.push_back("kept the largest of " + std::to_string(components) + " components (" + std::to_string(kept.size()) + " faces), dropped " +
                     std::to_string(dropped) + " faces; face numbers below count the kept faces");
  soup.polygons = std::move(kept);
}

}  // namespace

LoadedMesh load_mesh(const std::filesystem::path& file, const LoadOptions& options) {
  LoadedMesh out;
  SoupReadResult read = read_polygon_soup(file);
  if (read.error) {
    out.errors.push_back(*read.error);
    return out;
  }
  out = load_soup(std::move(read.soup), options);
  if (!out.ok()) return out;
  if (!read.vertex_colors.empty())
    for (std::size_t file_vertex : out.input_vertex) out.vertex_colors.push_back(read.vertex_colors.at(file_vertex));
  return out;
}

LoadedMesh load_soup(PolygonSoup soup, const LoadOptions& options) {
  LoadedMesh out;
  out.soup_vertices = soup.points.size();
  out.soup_faces = soup.polygons.size();
  if (options.largest_component) keep_largest_component(soup, out.warnings);
  ValidationResult v = validate_soup(std::move(soup), {.triangulate = options.triangulate});
  out.errors = std::move(v.errors);
  out.warnings.insert(out.warnings.end(), v.warnings.begin(), v.warnings.end());
  out.soup_edges = v.edges;
  out.soup_components = v.components;
  if (!out.ok()) return out;
  out.input_vertex = std::move(v.input_vertex);
  out.mesh = mesh_from_valid_soup(v.soup);
  out.face_corners.reserve(v.soup.polygons.size());
  for (const auto& p : v.soup.polygons)
    out.face_corners.push_back({static_cast<std::uint32_t>(p[0]), static_cast<std::uint32_t>(p[1]), static_cast<std::uint32_t>(p[2])});
  return out;
}

}  // namespace topomap::mesh
