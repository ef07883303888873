#include "cli/closed_input.h"
#include "cli/commands.h"
#include "cli/homology_option.h"
#include "cli/map_outputs.h"
#include "features/feature_map.h"
#include "map/surface_map.h"
#include "mesh/load_mesh.h"
#include "mesh/memory_budget.h"
#include "mesh/topology_report.h"
#include "param/disk_embedding.h"
#include "relax/sphere_map.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <optional>
#include <sstream>

namespace topomap::cli {
namespace fs = std::filesystem;

namespace {

// Peak bytes per input face (both inputs summed) of a whole map run, relaxation included:
// measured 9.6 KB for the hyperbolic relaxation of two 4k-vertex genus-2 meshes, 4.3 KB on the
// sphere (cow -> bull), 2.6 KB for feature maps, 2.9 KB for map_bench's 80k-vertex pair unrelaxed.
constexpr std::uint64_t kMapBytesPerFace = 12 * 1024;

std::vector<double> parse_times(const std::string& s) {
  std::vector<double> t;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, ',');) {
    std::size_t used = 0;
    double x = 0;
    try {
      x = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != item.size() || item.empty() || !(x >= 0 && x <= 1)) throw UsageError("--morph expects times in [0, 1] separated by commas, got '" + s + "'");
    t.push_back(x);
  }
  return t;
}

}  // namespace

int run_map(const Arguments& args) {
  input_options().largest_component = args.flag("--largest-component");
  const std::string source_file = args.positional(0), target_file = args.positional(1);
  const auto out_dir = args.value("-o");
  if (!out_dir) throw UsageError("'topomap map' needs -o DIR");
  map::MapOptions options;
  std::size_t value = 0;
  if (auto r = args.value("--rotate")) {
    if (!parse_size(*r, value)) throw UsageError("--rotate expects a non-negative integer, got '" + *r + "'");
    options.rotate = static_cast<int>(value);
  }
  if (auto b = args.value("--source-basis")) {
    if (!parse_size(*b, options.source_basis)) throw UsageError("--source-basis expects a non-negative integer, got '" + *b + "'");
  }
  if (auto b = args.value("--target-basis")) {
    if (!parse_size(*b, options.target_basis)) throw UsageError("--target-basis expects a non-negative integer, got '" + *b + "'");
  }
  for (const std::size_t index : {options.source_basis, options.target_basis})
    if (index >= topology::kMaxBases)
      throw UsageError("--source-basis and --target-basis: bases are enumerated up to index " + std::to_string(topology::kMaxBases - 1) +
                       ", got " + std::to_string(index));
  std::optional<std::size_t> target_base;
  if (auto b = args.value("--target-base")) {
    if (!parse_size(*b, value)) throw UsageError("--target-base expects a vertex index, got '" + *b + "'");
    if (args.value("--homology") || args.value("--homotopy") || args.value("--features"))
      throw UsageError("--target-base picks the target's loops; it does not combine with --homology, --homotopy or --features");
    target_base = value;
  }
  const std::vector<double> morphs = parse_times(args.value("--morph").value_or("0.25,0.5,0.75"));
  options.preview = args.flag("--preview");
  if (args.flag("--relax") && args.flag("--no-relax")) throw UsageError("--relax and --no-relax contradict each other");
  if (args.flag("--relax")) options.relax = map::MapOptions::Relax::Always;
  if (args.flag("--no-relax")) options.relax = map::MapOptions::Relax::Never;
  if (auto h = args.value("--homotopy")) {
    if (*h != "auto") throw UsageError("--homotopy expects 'auto', got '" + *h + "'");
    if (args.value("--homology") || args.value("--rotate") || args.value("--source-basis") || args.value("--target-basis"))
      throw UsageError("--homotopy auto chooses the class itself; it does not combine with --homology, --rotate, --source-basis or --target-basis");
    if (args.flag("--no-relax")) throw UsageError("--homotopy auto judges classes by their relaxed maps; it does not combine with --no-relax");
    if (args.value("--features")) throw UsageError("--homotopy auto does not combine with --features yet");
    options.homotopy_auto = true;
  }

  const std::optional<std::string> landmark_file = args.value("--landmarks");
  if (landmark_file && args.value("--features"))
    throw UsageError("--landmarks are soft correspondences for maps without features; with --features, give them as point features (exact)");
  const std::optional<std::string> feature_file = args.value("--features");

  mesh::LoadedMesh meshes[2];
  const std::string files[2] = {source_file, target_file};
  long genus[2] = {0, 0};
  std::size_t boundaries[2] = {0, 0};
  for (int i = 0; i < 2; ++i) {
    std::optional<mesh::LoadedMesh> read = read_mesh(files[i]);
    if (!read) return kExitInvalidInput;
    meshes[i] = std::move(*read);
    const mesh::TopologyReport r = mesh::compute_topology_report(meshes[i].mesh);
    genus[i] = r.genus;
    boundaries[i] = r.boundary_loops.size();
  }
  // Surfaces with boundary go through the feature construction, with or without a file (the
  // boundary is a feature already); closed ones without a file through the bases or the sphere.
  const bool open_pair = !feature_file && (boundaries[0] > 0 || boundaries[1] > 0);
  const bool feature_mode = feature_file || open_pair;
  if (open_pair && landmark_file) {
    report_input_error(*landmark_file, "--landmarks apply to closed surfaces; a surface with boundary takes its correspondences as point features (--features)");
    return kExitInvalidInput;
  }
  if (open_pair && (args.value("--rotate") || args.value("--source-basis") || args.value("--target-basis") || args.value("--homology") ||
                    args.value("--homotopy") || target_base))
    throw UsageError("surfaces with boundary are mapped through the feature construction; --rotate, --source-basis, --target-basis, --homology, --homotopy and --target-base do not apply");
  if (!feature_mode)
    for (int i = 0; i < 2; ++i)
      if (!basis_genus_supported(files[i], genus[i])) return kExitInvalidInput;
  const long g0 = genus[0], g1 = genus[1];
  // Refused before the work starts, not killed by the kernel halfway through writing.
  if (const auto budget = mesh::memory_budget()) {
    const std::uint64_t faces = meshes[0].mesh.number_of_faces() + meshes[1].mesh.number_of_faces();
    if (faces > *budget / kMapBytesPerFace) {
      report_input_error(source_file, "mapping these meshes needs about " + mesh::human_bytes(faces * kMapBytesPerFace) + " (" +
                                          std::to_string(meshes[0].mesh.number_of_faces()) + " + " + std::to_string(meshes[1].mesh.number_of_faces()) +
                                          " faces), " + mesh::human_bytes(*budget) + " available: simplify them or raise TOPOMAP_MEMORY_BUDGET");
      return kExitInvalidInput;
    }
  }

  if (feature_mode && boundaries[0] != boundaries[1]) {
    report_input_error(target_file, std::to_string(boundaries[1]) + " boundary loops differ from the source's " + std::to_string(boundaries[0]));
    return kExitInvalidInput;
  }
  if (feature_mode && !basis_genus_supported(source_file, g0)) return kExitInvalidInput;
  if (g0 != g1) {
    report_input_error(target_file, "genus " + std::to_string(g1) + " differs from the source's genus " + std::to_string(g0));
    return kExitInvalidInput;
  }
  const int limit = g0 == 1 ? 4 : std::max(1, static_cast<int>(g0));
  if (options.rotate >= limit) {
    report_input_error(target_file, "--rotate " + std::to_string(options.rotate) + " is out of range 0.." + std::to_string(limit - 1) +
                                        " for genus " + std::to_string(g0));
    return kExitInvalidInput;
  }
  if (target_base) {
    // The user numbers vertices as in the file; the mesh may have dropped isolated ones.
    const auto& numbers = meshes[1].input_vertex;
    const auto it = std::find(numbers.begin(), numbers.end(), *target_base);
    if (numbers.empty() ? *target_base >= meshes[1].mesh.number_of_vertices() : it == numbers.end()) {
      report_input_error(target_file, "--target-base " + std::to_string(*target_base) + " is not a vertex of the mesh");
      return kExitInvalidInput;
    }
    options.target_base = mesh::Vertex(static_cast<mesh::Mesh::size_type>(numbers.empty() ? *target_base : static_cast<std::size_t>(it - numbers.begin())));
  }
  // --landmarks: resolved on both meshes (vertex numbers as in the files; points snapped).
  std::vector<features::FeatureSpec> landmark_specs;
  if (landmark_file) {
    try {
      landmark_specs = features::read_landmark_file(*landmark_file);  // its messages name the file
    } catch (const features::FeatureError& e) {
      std::cerr << "topomap: error: " << e.what() << '\n';
      return kExitInvalidInput;
    }
    try {
      const std::vector<mesh::Vertex> s = features::resolve_landmarks(meshes[0].mesh, landmark_specs, true, meshes[0].input_vertex);
      const std::vector<mesh::Vertex> t = features::resolve_landmarks(meshes[1].mesh, landmark_specs, false, meshes[1].input_vertex);
      for (std::size_t i = 0; i < s.size(); ++i) options.relaxation.landmarks.push_back({s[i], t[i]});
    } catch (const features::FeatureError& e) {
      report_input_error(*landmark_file, e.what());
      return kExitInvalidInput;
    }
  }

  const fs::path dir = *out_dir;
  if (!make_output_dir(dir)) return kExitInvalidInput;
  std::vector<std::string> inputs(std::begin(files), std::end(files));
  for (const auto& extra : {feature_file, landmark_file})
    if (extra) inputs.push_back(*extra);
  for (const std::string& name : map_output_names(morphs))
    for (const std::string& f : inputs)
      if (same_file(dir / name, f)) {
        report_input_error(f, "writing " + (dir / name).string() + " would overwrite the input");
        return kExitInvalidInput;
      }

  // --homology: a 2g x 2g integer symplectic matrix, realized by searching bases and rotations.
  std::optional<map::Matrix> wanted;
  if (auto h = args.value("--homology")) {
    std::string problem;
    wanted = parse_homology(*h, g0, problem);
    if (!wanted) {
      report_input_error(source_file, problem);
      return kExitInvalidInput;
    }
  }

  const auto t0 = std::chrono::steady_clock::now();
  map::SurfaceMap m;
  std::optional<features::FeatureMap> fm;
  std::vector<features::FeatureSpec> specs;
  if (feature_file) {
    try {
      specs = features::read_feature_file(*feature_file);  // its messages name the file
    } catch (const features::FeatureError& e) {
      std::cerr << "topomap: error: " << e.what() << '\n';
      return kExitInvalidInput;
    }
  }
  try {
    if (feature_mode) {
      std::vector<features::FeatureCurve> curves[2];
      std::vector<mesh::Vertex> markers[2];
      for (int i = 0; i < 2; ++i) {
        curves[i] = features::resolve_curves(meshes[i].mesh, specs, i == 0, meshes[i].input_vertex);
        markers[i] = features::resolve_boundaries(meshes[i].mesh, specs, i == 0, meshes[i].input_vertex);
      }
      features::FeatureMapOptions fo;
      fo.embed = options.embed;
      fo.preview = options.preview;
      fo.relax = options.relax != map::MapOptions::Relax::Never;
      fo.rotate = options.rotate;
      fo.source_basis = options.source_basis;
      fo.target_basis = options.target_basis;
      fo.homology = wanted;
      fm = features::map_with_features(meshes[0].mesh, meshes[1].mesh, curves[0], curves[1], markers[0], markers[1], fo);
      m = std::move(fm->map);
    } else if (wanted) {
      m = map::map_in_class(meshes[0].mesh, meshes[1].mesh, options, *wanted);
    } else {
      m = map::map_surfaces(meshes[0].mesh, meshes[1].mesh, options);
    }
  } catch (const features::FeatureError& e) {
    report_input_error(feature_file.value_or(source_file), e.what());
    return kExitInvalidInput;
  } catch (const relax::SphereError& e) {
    report_input_error(files[e.side], e.what());
    return kExitInvalidInput;
  } catch (const param::EmbeddingError& e) {
    report_input_error(e.side == 1 ? files[1] : source_file, e.what());
    return kExitInvalidInput;
  } catch (const std::runtime_error& e) {
    report_input_error(source_file, e.what());
    return kExitInvalidInput;
  } catch (const std::invalid_argument& e) {
    report_input_error(source_file, e.what());
    return kExitInvalidInput;
  }
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  MapRun run;
  run.files[0] = files[0];
  run.files[1] = files[1];
  run.meshes[0] = &meshes[0];
  run.meshes[1] = &meshes[1];
  run.genus = g0;
  run.boundaries = boundaries[0];
  run.options = &options;
  run.wanted = &wanted;
  run.map = &m;
  run.features = fm ? &*fm : nullptr;
  run.feature_file = feature_file.value_or("");
  run.landmark_file = landmark_file.value_or("");
  for (const features::FeatureSpec& l : landmark_specs) run.landmark_names.push_back(l.name);
  run.seconds = total;
  if (!write_map_outputs(dir, run, morphs)) return kExitInvalidInput;
  const map::MapCertificate& c = m.certificate;
  if (!options.preview && !c.valid()) {
    report_input_error(source_file, "the map failed its certificate: " + c.problem);
    return kExitInvalidInput;
  }
  if (fm)
    std::cout << "topomap map: genus " << m.genus << ", " << fm->features.curves << " feature curves, " << fm->features.points << " point features, "
              << boundaries[0] << " boundary loops (g' = " << fm->features.expected_doubled_genus << ")";
  else
    std::cout << "topomap map: genus " << m.genus << ", rotate " << m.rotate << ", bases " << m.source_basis << "/" << m.target_basis;
  if (options.preview) std::cout << " (preview: vertex correspondence and colours, no meta-mesh)";
  else std::cout << ": meta-mesh of " << m.meta.mesh.number_of_vertices() << " vertices, " << m.meta.mesh.number_of_faces() << " faces; certified" << (fm ? ", every feature aligned" : "");
  if (!options.preview) {
    // the geometry first: the map's mean distortion on its meta-mesh, and whether it was relaxed
    std::ostringstream sd;
    sd.precision(4);
    sd << m.distortion.symmetric_dirichlet.mean;
    std::cout << "; symmetric Dirichlet " << sd.str()
              << (options.relax == map::MapOptions::Relax::Never ? " (--no-relax)"
                  : m.relaxation.relaxed                         ? " (relaxed)"
                                                                 : " (the raw map: relaxation.status in report.json says why)");
  }
  if (!options.preview && std::isfinite(m.landmark_mean()))
  {
    std::ostringstream pct;
    pct.precision(3);
    pct << 100 * m.landmark_mean();
    std::cout << "; landmarks " << pct.str() << "% of the diagonal from their partners on average";
  }
  std::cout << "; " << total << " s; written to " << dir.string() << '\n';
  return kExitOk;
}

}  // namespace topomap::cli
