#include "cli/commands.h"
#include "cli/info_report.h"
#include "topology/canonical_basis.h"

#include <chrono>
#include <filesystem>
#include <iomanip>
#include <iostream>

#ifndef TOPOMAP_DATA_DIR
#error "TOPOMAP_DATA_DIR must point at the bundled data/ folder"
#endif

namespace topomap::cli {

// The demo validates the bundled meshes, computes a canonical homology basis of each and maps it
// onto its canonical fundamental domain (written like `topomap basis` and `topomap param` do),
// then runs `topomap map` on two bundled pairs: the torus onto itself a quarter turn round
// ((a, b) -> (b, a^-1)) and the double torus onto itself with its handles exchanged, and the bumpy
// torus onto the torus in the class --homotopy auto chooses; then, when
// the libcgal-demo meshes are unpacked, the cow onto the bull with legs, tail, nose and horns aligned.
int run_demo(const Arguments& args) {
  const std::filesystem::path data = args.value("--data").value_or(TOPOMAP_DATA_DIR);
  const std::filesystem::path out = args.value("--out").value_or("out/demo");
  const char* names[] = {"torus.off", "double_torus.off", "triple_torus.off"};
  std::cout << "topomap demo: validating the bundled meshes in " << data.string() << "\n\n"
            << std::left << std::setw(20) << "mesh" << std::right << std::setw(8) << "V" << std::setw(8)
            << "E" << std::setw(8) << "F" << std::setw(6) << "chi" << std::setw(7) << "genus"
            << std::setw(11) << "boundaries" << std::setw(14) << "basis loops" << std::setw(12) << "subdiv. V"
            << std::setw(9) << "disk V" << std::setw(7) << "sides" << "  certificate\n";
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
    const topology::BasisSet set = topology::canonical_bases(info.loaded.mesh, mesh::Vertex(0));
    const std::filesystem::path dir = out / std::filesystem::path(name).stem();
    std::filesystem::create_directories(dir);
    if (!write_basis_outputs(dir, file, info.loaded.mesh, t.genus, set)) status = kExitInvalidInput;
    const auto t0 = std::chrono::steady_clock::now();
    const param::DiskEmbedding e = param::embed_disk(param::slice_along_basis(set, 0));
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!write_param_outputs(dir, file, e, 0, seconds)) status = kExitInvalidInput;
    std::cout << std::left << std::setw(20) << name << std::right << std::setw(8) << t.vertices
              << std::setw(8) << t.edges << std::setw(8) << t.faces << std::setw(6)
              << t.euler_characteristic << std::setw(7) << t.genus << std::setw(11)
              << t.boundary_loops.size() << std::setw(14) << set.bases[0].loops.size() << std::setw(12)
              << set.mesh.number_of_vertices() << std::setw(9) << e.uv.size() << std::setw(7) << e.domain.sides() << "  "
              << (e.certificate.valid() ? "injective (exact)" : "FAILED") << '\n';
  }
  if (status != kExitOk) return status;
  std::cout << "\nEach mesh got a canonical homology basis a1 b1 ... ag bg (intersection matrix J,\n"
               "cutting it to one disk) and its canonical fundamental domain: the disk mapped\n"
               "harmonically onto the 4g-gon, boundary exactly on the polygon, every triangle\n"
               "positively oriented by exact arithmetic. Outputs in " << out.string() << "/<mesh>/:\n"
               "mesh.off, basis_0.obj, basis.json, disk.obj (with vt), disk_uv.off, surface.off,\n"
               "domain.json, domain.svg.\n\nSurface maps (topomap map):\n";
  const Command* map = nullptr;
  for (const Command& c : commands())
    if (c.spec.name == "map") map = &c;
  struct Pair {
    const char *source, *target, *rotate, *folder;
  };
  for (const Pair& p : {Pair{"torus.off", "torus.off", "1", "map_torus_quarter_turn"},
                        Pair{"double_torus.off", "double_torus.off", "1", "map_double_torus_handles_exchanged"}}) {
    const std::string dir = (out / p.folder).string();
    const int code = map->run(Arguments(map->spec, {(data / p.source).string(), (data / p.target).string(), "--rotate", p.rotate, "-o", dir}));
    if (code != kExitOk) return code;
  }
  {  // the homotopy class chosen by the shapes: the bumpy torus onto the round one, relaxed
    const std::string dir = (out / "map_bumpy_torus_auto").string();
    const int code = map->run(Arguments(map->spec, {(data / "bumpy_torus.off").string(), (data / "torus.off").string(), "--homotopy", "auto", "-o", dir}));
    if (code != kExitOk) return code;
  }
  // A feature map of two real genus-0 meshes when setup.sh has unpacked the libcgal-demo data.
  const std::filesystem::path external = data / "external";
  if (std::filesystem::exists(external / "cow.off") && std::filesystem::exists(external / "bull.off") &&
      std::filesystem::exists(data / "features" / "cow_bull.json")) {
    const std::string dir = (out / "map_cow_bull_features").string();
    const int code = map->run(Arguments(map->spec, {(external / "cow.off").string(), (external / "bull.off").string(), "--features",
                                                    (data / "features" / "cow_bull.json").string(), "-o", dir}));
    if (code != kExitOk) return code;
  }
  std::cout << "\nEach map folder holds report.json (certificate, induced map on homology or feature\n"
               "alignment, distortion, relaxation, timings), metamesh.ply (both geometries per vertex), source_colored.ply,\n"
               "target_colored.ply, transfer.ply and morph_0.25/0.5/0.75.ply.\n";
  return status;
}

}  // namespace topomap::cli
