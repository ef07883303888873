// The topomap command: dispatches to the subcommands in commands.h.
#include "cli/commands.h"
#include "mesh/allocator.h"
#include "view/view_command.h"

#include <exception>
#include <iostream>
#include <new>

#ifndef TOPOMAP_VERSION
#define TOPOMAP_VERSION "unknown"
#endif

namespace topomap::cli {

namespace {

// `topomap view` computes maps through the map command, in this process.
int run_view_command(const Arguments& args) {
  return view::run_view(args, [](const std::vector<std::string>& map_args) {
    for (const auto& c : commands())
      if (c.spec.name == "map") {
        try {
          return c.run(Arguments(c.spec, map_args));
        } catch (const UsageError& e) {
          std::cerr << "topomap: usage error: " << e.what() << '\n';
          return kExitUsage;
        }
      }
    return kExitInternal;
  });
}

}  // namespace

const std::vector<Command>& commands() {
  static const std::vector<Command> all = {
      {{"info",
        "Read, validate and summarize a mesh.\n"
        "Reads OFF, OBJ, PLY or STL and reports counts, components, boundary loops, Euler\n"
        "characteristic, genus, orientability and the bounding-box diagonal.",
        {"MESH"},
        {{"--json", "", "print one JSON object instead of text"},
         {"--triangulate", "", "fan-triangulate polygons instead of refusing them"},
         {"--largest-component", "", "keep the connected component with the most faces instead of refusing a file of several"}}},
       run_info},
      {{"basis",
        "Compute canonical homology bases of a closed mesh.\n"
        "The loops a1 b1 ... ag bg through one vertex (the paper's section 3.2); writes the\n"
        "possibly subdivided mesh, the loops as OBJ polylines and basis.json.",
        {"MESH"},
        {{"-o", "DIR", "output directory (created if needed)"},
         {"--largest-component", "", "keep the connected component with the most faces instead of refusing a file of several"},
         {"--count", "K", "number of distinct bases to compute (default 1)"},
         {"--base-vertex", "V", "base vertex, as numbered in the file (default: one of highest valence)"},
         {"--features", "FILE", "instead: the cut graph the feature curves give (cut_graph.obj, features.json), any genus"},
         {"--side", "S", "with --features: which side of the file's curves, source (default) or target"}}},
       run_basis},
      {{"param",
        "Map a closed mesh onto its canonical fundamental domain, certified injective.\n"
        "Slices along a canonical basis and maps the disk harmonically onto the unit square\n"
        "(genus 1) or the regular 4g-gon (the paper's section 3.3), boundary exactly on the\n"
        "polygon; writes disk.obj (with vt), disk_uv.off, surface.off, domain.json and domain.svg.",
        {"MESH"},
        {{"-o", "DIR", "output directory (created if needed)"},
         {"--largest-component", "", "keep the connected component with the most faces instead of refusing a file of several"},
         {"--basis-index", "I", "which canonical basis to use (default 0)"},
         {"--weights", "W", "mean-value (default), cotan or uniform"},
         {"--solver", "S", "auto (default: ldlt below 400k vertices, else cholmod), cholmod or ldlt"},
         {"--base-vertex", "V", "base vertex, as numbered in the file (default: one of highest valence)"}}},
       run_param},
      {{"map",
        "Map one mesh onto another of the same topology, in a chosen homotopy class.\n"
        "rho = phi1^-1 o tau o phi2 (the paper's equation (2)): both meshes on the canonical\n"
        "4g-gon, tau a rotation, an exact overlay glued into one closed meta-mesh carrying both\n"
        "geometries; the induced map on homology is predicted and measured on the meta-mesh.\n"
        "Writes report.json, metamesh.ply, source_colored.ply, target_colored.ply, transfer.ply\n"
        "and morph_T.ply. Closed genus 0 is mapped on the sphere, relaxed. With --features\n"
        "(genus 0 closed or with boundaries, or closed genus >= 1) every feature curve and point\n"
        "is sent exactly onto its partner (points alone on closed genus 0: pinned on the sphere;\n"
        "otherwise the map is relaxed in its cut disk, vertices sliding along curves and boundaries).\n"
        "Surfaces with one boundary loop each need no file; with more, a file's \"boundaries\" list.",
        {"SOURCE", "TARGET"},
        {{"-o", "DIR", "output directory (created if needed)"},
         {"--largest-component", "", "keep the connected component with the most faces instead of refusing a file of several"},
         {"--rotate", "K", "tau: handle i -> i+K (genus g >= 2, K < g) or K quarter turns (torus, K < 4)"},
         {"--source-basis", "I", "which canonical basis of the source (default 0; with --features, among those routed clear of the features)"},
         {"--target-basis", "J", "which canonical basis of the target (default 0; with --features, among those routed clear of the features)"},
         {"--target-base", "V", "start the target's loops at vertex V, as numbered in the file (a candidate of --homotopy auto)"},
         {"--homology", "MATRIX", "the induced map on H1 wanted, JSON rows in source/target basis 0 coordinates (with --features: each side's first basis clear of the features)"},
         {"--morph", "T1,T2,...", "morph times in [0, 1] (default 0.25,0.5,0.75)"},
         {"--features", "FILE", "feature curves, points and boundary pairs to align exactly (JSON, see the README): genus 0 closed or with boundaries, or closed genus >= 1"},
         {"--preview", "", "quick look: vertex correspondence (correspondence.csv) and colours, no meta-mesh"},
         {"--homotopy", "auto", "choose the homotopy class: the least distorted relaxed map among the likely classes"},
         {"--landmarks", "FILE", "corresponding points (JSON, see the README), soft: they choose the class with --homotopy auto, the placement on a torus or sphere, and pull the map while it relaxes; closed surfaces without --features"},
         {"--relax", "", "relax the map in its class: over the glued polygon, on the sphere, or a feature map in its cut disk (the default; kept for scripts)"},
         {"--no-relax", "", "keep the paper's construction: no relaxation (genus 0 without features: the two evened sphere embeddings, turned into place, the map not relaxed; feature maps: the paper's cut tree as is, two or more point features included)"}}},
       run_map},
      {{"verify",
        "Re-check what `topomap map` wrote, independently of the code that wrote it.\n"
        "Reads DIR/report.json and DIR/metamesh.ply and checks: a valid closed manifold with\n"
        "chi = 2 - 2g, the counts, both inputs unchanged (sha256), every meta-vertex on both\n"
        "surfaces and every input vertex among the meta-vertices (CGAL AABB tree), and the\n"
        "reported distortion recomputed from the meta-mesh.",
        {"DIR"},
        {}},
       run_verify},
      {view::view_spec(), run_view_command},
      {{"demo", "Run the pipeline on the bundled example meshes and say what it produced.", {},
        {{"--data", "DIR", "folder holding the bundled meshes (default: the source tree's data/)"},
         {"--out", "DIR", "where to write the outputs (default: out/demo)"}}},
       run_demo},
  };
  return all;
}

namespace {

std::string main_usage() {
  std::string s =
      "usage: topomap [--help] [--version] COMMAND [ARGS]\n\n"
      "Continuous, bijective maps between triangle meshes of the same topology.\n\ncommands:\n";
  for (const auto& c : commands()) {
    const std::string first_line = c.spec.summary.substr(0, c.spec.summary.find('\n'));
    s += "  " + c.spec.name + std::string(10 - c.spec.name.size(), ' ') + first_line + "\n";
  }
  s += "\n`topomap COMMAND --help` lists a command's options.\n"
       "exit codes: 0 success, 1 invalid input, 2 usage error, 3 internal error\n";
  return s;
}

int dispatch(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty()) {
    std::cerr << main_usage();
    return kExitUsage;
  }
  if (args[0] == "--help" || args[0] == "-h") {
    std::cout << main_usage();
    return kExitOk;
  }
  if (args[0] == "--version") {
    std::cout << "topomap " << TOPOMAP_VERSION << '\n';
    return kExitOk;
  }
  for (const auto& c : commands()) {
    if (c.spec.name != args[0]) continue;
    try {
      const Arguments parsed(c.spec, {args.begin() + 1, args.end()});
      if (parsed.help()) {
        std::cout << c.spec.usage();
        return kExitOk;
      }
      return c.run(parsed);
    } catch (const UsageError& e) {
      std::cerr << "topomap: usage error: " << e.what() << "\n(see 'topomap " << c.spec.name
                << " --help')\n";
      return kExitUsage;
    }
  }
  std::cerr << "topomap: usage error: unknown command '" << args[0] << "' (see 'topomap --help')\n";
  return kExitUsage;
}

}  // namespace
}  // namespace topomap::cli

int main(int argc, char** argv) {
  topomap::mesh::keep_freed_memory();
  try {
    return topomap::cli::dispatch(argc, argv);
  } catch (const std::bad_alloc&) {
    std::cerr << "topomap: error: out of memory\n";
    return topomap::cli::kExitInternal;
  } catch (const std::exception& e) {
    std::cerr << "topomap: internal error: " << e.what() << '\n';
    return topomap::cli::kExitInternal;
  }
}
