#pragma once
// Writing meshes to OFF, OBJ or PLY (chosen by the file extension), at full double precision.
#include "mesh/mesh_types.h"

#include <filesystem>

namespace topomap::mesh {

struct WriteOptions {
  bool binary = false;  // binary PLY (ignored for OFF and OBJ)
};

// Writes mesh to file; returns false (and writes nothing useful) if the file cannot be written
// or the extension is not .off, .obj or .ply.
bool write_mesh(const std::filesystem::path& file, const Mesh& mesh, const WriteOptions& options = {});

}  // namespace topomap::mesh
