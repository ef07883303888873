#pragma once
// Reading mesh files as polygon soups (points plus index polygons), before any validation.
//
// OFF, OBJ and PLY (ASCII and binary) are read with CGAL's IO. A file that cannot be read gives
// a MeshIssue instead of a soup; nothing is printed. Declared element counts are checked against
// the file size first, so a truncated file is reported as such and a corrupt header cannot make
// the reader allocate unbounded memory.
#include "exact/predicates.h"
#include "mesh/mesh_status.h"

#include <cstddef>
#include <filesystem>
#include <array>
#include <optional>
#include <vector>

namespace topomap::mesh {

struct PolygonSoup {
  std::vector<exact::Point3> points;
  std::vector<std::vector<std::size_t>> polygons;
};

using Rgb = std::array<unsigned char, 3>;

struct SoupReadResult {
  PolygonSoup soup;
  std::vector<Rgb> vertex_colors;  // one per point when the file has vertex colours (OFF, PLY), else empty
  std::optional<MeshIssue> error;  // set when the file could not be read
};

SoupReadResult read_polygon_soup(const std::filesystem::path& file);

}  // namespace topomap::mesh
