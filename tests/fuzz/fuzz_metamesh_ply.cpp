// libFuzzer target: the meta-mesh PLY reader of `topomap verify`, then the validation verify runs
// on what it read. Any input must be read or refused with a problem, never a crash.
#include "cli/metamesh_ply.h"
#include "mesh/validate_soup.h"

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <string>
#include <unistd.h>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = "/tmp/topomap_fuzz_" + std::to_string(::getpid()) + "_metamesh.ply";
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  topomap::cli::MetaPly ply;
  std::string problem;
  if (!topomap::cli::read_metamesh(path, ply, problem)) {
    if (problem.empty()) __builtin_trap();
    return 0;
  }
  topomap::mesh::ValidationOptions vo;
  vo.reject_zero_area = false;
  topomap::mesh::validate_soup(ply.source, vo);
  topomap::mesh::validate_soup(ply.target, vo);
  return 0;
}
