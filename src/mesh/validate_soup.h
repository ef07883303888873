#pragma once
// Validation of a polygon soup as a closed-or-bounded, connected, oriented 2-manifold mesh.
//
// Always on, in every build type. Each check reports the first offending element by index (in
// the file's numbering). Checks run in dependency order; a check whose premise failed (manifold
// vertices need manifold edges, orientation needs both) is skipped, so every reported error is
// real. Zero-area faces are decided with exact predicates. Isolated vertices are not errors:
// they are dropped with a warning and the vertex numbering is compacted.
#include "mesh/mesh_status.h"
#include "mesh/polygon_soup.h"

#include <string>
#include <vector>

namespace topomap::mesh {

struct ValidationOptions {
  bool triangulate = false;  // fan-triangulate polygons with more than 3 vertices
  // Reject faces of zero area in 3D (exact). Off only for meshes whose faces are non-degenerate
  // elsewhere by construction and whose 3D positions are derived (the meta-mesh: its triangles
  // are certified in the plane; a tiny one may round to collinear in 3D).
  bool reject_zero_area = true;
};

struct ValidationResult {
  std::vector<MeshIssue> errors;      // empty when the soup is a valid mesh
  std::vector<std::string> warnings;  // e.g. dropped isolated vertices
  PolygonSoup soup;                   // triangulated and compacted (valid only if errors is empty)
  std::vector<std::size_t> input_vertex;  // soup vertex -> vertex index in the file
  std::size_t components = 0;             // connected components (through shared vertices)
  std::size_t edges = 0;                  // distinct undirected edges (when indices are valid)

  bool ok() const { return errors.empty(); }
};

ValidationResult validate_soup(PolygonSoup soup, const ValidationOptions& options = {});

}  // namespace topomap::mesh
