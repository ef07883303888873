#include "mesh/write_mesh.h"

#include <CGAL/boost/graph/IO/polygon_mesh_io.h>

#include <fstream>
#include <limits>

namespace topomap::mesh {

bool write_mesh(const std::filesystem::path& file, const Mesh& mesh, const WriteOptions& options) {
  const std::string ext = file.extension().string();
  const auto precision = CGAL::parameters::stream_precision(std::numeric_limits<double>::max_digits10);
  if (ext == ".off") return CGAL::IO::write_OFF(file.string(), mesh, precision);
  if (ext == ".obj") return CGAL::IO::write_OBJ(file.string(), mesh, precision);
  if (ext == ".ply") {
    std::ofstream out(file, std::ios::binary);
    if (!out) return false;
    if (options.binary) {
      CGAL::IO::set_binary_mode(out);
      return CGAL::IO::write_PLY(out, mesh, CGAL::parameters::use_binary_mode(true));
    }
    out.precision(std::numeric_limits<double>::max_digits10);
    return CGAL::IO::write_PLY(out, mesh, CGAL::parameters::use_binary_mode(false));
  }
  return false;
}

}  // namespace topomap::mesh
