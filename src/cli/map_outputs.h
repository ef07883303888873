#pragma once
// What `topomap map` writes: report.json (inputs with checksums, certificate, f*, relaxation,
// features, distortion, timings) and the meshes (metamesh.ply with both geometries, the morphs,
// the inputs coloured by the correspondence, transfer.ply; correspondence.csv for a preview).
// Shared by the command and the Python module's Map.save.
#include "features/feature_map.h"
#include "map/surface_map.h"
#include "mesh/load_mesh.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace topomap::cli {

// One finished map run and what it ran on.
struct MapRun {
  std::string files[2];                         // the inputs' paths (report.json names them, with their sha256)
  const mesh::LoadedMesh* meshes[2] = {nullptr, nullptr};
  long genus = 0;
  std::size_t boundaries = 0;                   // boundary loops (of each input)
  const map::MapOptions* options = nullptr;
  const std::optional<map::Matrix>* wanted = nullptr;  // --homology, when asked
  const map::SurfaceMap* map = nullptr;
  const features::FeatureMap* features = nullptr;      // a feature map (its `map` moved into *map), or null
  std::string feature_file;                            // the --features file, if one was given (report.json names it, with its sha256)
  std::string landmark_file;                           // the --landmarks file, if given, likewise (options->relaxation.landmarks holds the landmarks)
  std::vector<std::string> landmark_names;             // per landmark, its name in the file (may be empty)
  double seconds = 0;                                  // end to end
};

// report.json's "certificate": each part of the map's certificate, validity and the first problem.
nlohmann::json certificate_json(const MapRun& run);

// report.json's "timings_s": seconds per stage and `total`, end to end.
nlohmann::json timings_json(const map::MapTimings& t, double total);

// The names of the files write_map_outputs writes for these morph times.
std::vector<std::string> map_output_names(const std::vector<double>& morphs);

// Writes report.json and the meshes of `run` into `dir` (which exists). False, after a one-line
// report on stderr, if a file cannot be written or a preview misses target vertices.
bool write_map_outputs(const std::filesystem::path& dir, const MapRun& run, const std::vector<double>& morphs);

}  // namespace topomap::cli
