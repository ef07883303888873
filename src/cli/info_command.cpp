#include "cli/commands.h"
#include "cli/info_report.h"
#include "mesh/load_mesh.h"
#include "mesh/topology_report.h"

#include <iostream>

namespace topomap::cli {

int run_info(const Arguments& args) {
  const std::string file = args.positional(0);
  const MeshInfo info = gather_mesh_info(file, {.triangulate = args.flag("--triangulate"), .largest_component = args.flag("--largest-component")});
  if (args.flag("--json")) {
    std::cout << to_json(info).dump(2) << '\n';
  } else {
    print_text(info, std::cout);
  }
  for (const std::string& w : info.loaded.warnings) std::cerr << "topomap: warning: " << file << ": " << w << '\n';
  if (!info.loaded.ok()) {
    report_input_error(file, info.loaded.errors.front().describe());
    return kExitInvalidInput;
  }
  return kExitOk;
}

}  // namespace topomap::cli
