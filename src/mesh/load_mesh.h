#pragma once
// Reading and validating a mesh file into a Surface_mesh: the entry point of every pipeline.
//
// load_mesh reads the file as a polygon soup, validates it (validate_soup.h: always on) and, only
// when it is valid, builds the Surface_mesh. Vertex i of the mesh is vertex input_vertex[i] of
// the file (they differ only where isolated vertices were dropped).
#include "mesh/mesh_types.h"
#include "mesh/validate_soup.h"

#include <array>
#include <cstdint>
#include <filesystem>
#include <vector>

namespace topomap::mesh {

struct LoadOptions {
  bool triangulate = false;  // fan-triangulate polygons instead of refusing them
  // Keep only the connected component with the most faces (vertices shared by faces connect
  // them) instead of refusing a file of several; a warning says what was dropped.
  bool largest_component = false;
};

struct LoadedMesh {
  Mesh mesh;                              // empty unless ok()
  std::vector<MeshIssue> errors;          // why the file was refused; first is the headline
  std::vector<std::string> warnings;
  std::vector<std::size_t> input_vertex;  // mesh vertex index -> file vertex index
  std::vector<Rgb> vertex_colors;         // per mesh vertex, when the file has vertex colours
  // Per mesh face, its corners in the order the file lists them (mesh numbering); Surface_mesh
  // may start a face's cycle at another corner. For triangle files face i is the file's face i.
  std::vector<std::array<std::uint32_t, 3>> face_corners;
  // What could be counted even when the mesh is invalid (for reports).
  std::size_t soup_vertices = 0, soup_faces = 0, soup_edges = 0, soup_components = 0;

  bool ok() const { return errors.empty(); }
};

LoadedMesh load_mesh(const std::filesystem::path& file, const LoadOptions& options = {});
// The same for a soup already in memory (arrays from Python, say): the same validation, the
// same messages; no vertex colours.
LoadedMesh load_soup(PolygonSoup soup, const LoadOptions& options = {});

// Builds a Surface_mesh from a validated triangle soup. \pre validate_soup(soup).ok()
// Throws std::logic_error (with file:line) if CGAL's builder disagrees with the validation.
Mesh mesh_from_valid_soup(const PolygonSoup& soup);

}  // namespace topomap::mesh
