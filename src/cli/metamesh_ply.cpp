#include "cli/metamesh_ply.h"

#include <fstream>
#include <sstream>

namespace topomap::cli {

// The ASCII PLY `topomap map` writes: x y z x2 y2 z2 red green blue, then triangles.
bool read_metamesh(const std::filesystem::path& path, MetaPly& out, std::string& problem) {
  std::ifstream in(path);
  std::string line;
  std::size_t vertices = 0, faces = 0;
  std::vector<std::string> props;
  bool in_vertex = false;
  while (std::getline(in, line) && line != "end_header") {
    std::istringstream s(line);
    std::string w;
    s >> w;
    if (w == "element") {
      std::string what;
      std::size_t n = 0;
      s >> what >> n;
      in_vertex = what == "vertex";
      if (in_vertex) vertices = n;
      if (what == "face") faces = n;
    } else if (w == "property" && in_vertex) {
      std::string type, name;
      s >> type >> name;
      props.push_back(name);
    }
  }
  const std::vector<std::string> want = {"x", "y", "z", "x2", "y2", "z2", "red", "green", "blue"};
  if (props != want) {
    problem = "vertex properties are not x y z x2 y2 z2 red green blue";
    return false;
  }
  for (std::size_t v = 0; v < vertices; ++v) {
    exact::Point3 a, b;
    int r, g, bl;
    if (!(in >> a[0] >> a[1] >> a[2] >> b[0] >> b[1] >> b[2] >> r >> g >> bl)) {
      problem = "vertex " + std::to_string(v) + " cannot be read";
      return false;
    }
    out.source.points.push_back(a);
    out.target.points.push_back(b);
  }
  for (std::size_t f = 0; f < faces; ++f) {
    std::size_t k, a, b, c;
    if (!(in >> k >> a >> b >> c) || k != 3) {
      problem = "face " + std::to_string(f) + " is not a triangle";
      return false;
    }
    out.source.polygons.push_back({a, b, c});
  }
  out.target.polygons = out.source.polygons;
  return true;
}

}  // namespace topomap::cli
