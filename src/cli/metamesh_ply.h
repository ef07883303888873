#pragma once
// Reading back the meta-mesh `topomap map` writes (metamesh.ply), for `topomap verify`: a reader
// of its own, sharing no code with the writer.
#include "mesh/polygon_soup.h"

#include <filesystem>
#include <string>

namespace topomap::cli {

struct MetaPly {
  mesh::PolygonSoup source, target;  // the same faces, the two geometries
};

// Reads the ASCII PLY with vertex properties x y z x2 y2 z2 red green blue and triangles. False
// with `problem` set to one line when the header or a record is not that.
bool read_metamesh(const std::filesystem::path& path, MetaPly& out, std::string& problem);

}  // namespace topomap::cli
