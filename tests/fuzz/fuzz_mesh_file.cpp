// libFuzzer target: a mesh file of one format (TOPOMAP_FUZZ_EXTENSION: .off, .obj, .ply, .stl)
// read, validated and, when valid, reported on, as `topomap info` does. Any input must give a
// mesh or errors, never a crash, a sanitizer report or a hang.
#include "mesh/load_mesh.h"
#include "mesh/topology_report.h"

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <string>
#include <unistd.h>

namespace {
const std::string& scratch() {
  static const std::string path = "/tmp/topomap_fuzz_" + std::to_string(::getpid()) + TOPOMAP_FUZZ_EXTENSION;
  return path;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  // The last byte picks the load options; the rest is the file.
  const std::uint8_t flags = data[size - 1];
  {
    std::ofstream out(scratch(), std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size - 1));
  }
  topomap::mesh::LoadOptions options;
  options.triangulate = flags & 1;
  options.largest_component = flags & 2;
  const topomap::mesh::LoadedMesh m = topomap::mesh::load_mesh(scratch(), options);
  if (m.ok()) {
    const topomap::mesh::TopologyReport r = topomap::mesh::compute_topology_report(m.mesh);
    if (r.vertices != m.mesh.number_of_vertices()) __builtin_trap();
  } else if (m.errors.front().describe().empty()) {
    __builtin_trap();  // every refusal says why
  }
  return 0;
}
