#include "cli/commands.h"
#include "cli/info_report.h"

#include <filesystem>
#include <iomanip>
#include <iostream>

#ifndef TOPOMAP_DATA_DIR
#error "TOPOMAP_DATA_DIR must point at the bundled data/ folder"
#endif

namespace topomap::cli {

// Until the map stage lands, the demo validates and summarizes the bundled meshes; it grows
// with the pipeline.
int run_demo(const Arguments& args) {
  const std::filesystem::path data = args.value("--data").value_or(TOPOMAP_DATA_DIR);
  const char* names[] = {"torus.off", "double_torus.off", "triple_torus.off"};
  std::cout << "topomap demo: validating the bundled meshes in " << data.string() << "\n\n"
            << std::left << std::setw(20) << "mesh" << std::right << std::setw(8) << "V" << std::setw(8)
            << "E" << std::setw(8) << "F" << std::setw(6) << "chi" << std::setw(7) << "genus"
            << std::setw(11) << "boundaries" << '\n';
  int status = kExitOk;
  for (const char* name : names) {
    const std::string file = (data / name).string();
    const MeshInfo info = gather_mesh_info(file, {});
    if (!info.loaded.ok()) {
      report_input_error(file, info.loaded.errors.front().describe());
      status = kExitInvalidInput;
      continue;
    }
    const auto& t = *info.topology;
    std::cout << std::left << std::setw(20) << name << std::right << std::setw(8) << t.vertices
              << std::setw(8) << t.edges << std::setw(8) << t.faces << std::setw(6)
              << t.euler_characteristic << std::setw(7) << t.genus << std::setw(11)
              << t.boundary_loops.size() << '\n';
  }
  if (status == kExitOk)
    std::cout << "\nAll bundled meshes are valid closed surfaces. The mapping pipeline "
                 "(basis, fundamental domain, overlay, map) is not built yet; `topomap info MESH` "
                 "summarizes any mesh.\n";
  return status;
}

}  // namespace topomap::cli
