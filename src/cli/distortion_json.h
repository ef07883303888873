#pragma once
// The `distortion` block of report.json (mesh/distortion.h), written by `topomap map` and
// recomputed by `topomap verify` from the written meta-mesh.
#include "mesh/distortion.h"

#include <nlohmann/json.hpp>

#include <string>

namespace topomap::cli {

nlohmann::json distortion_json(const mesh::Distortion& d);

// Whether a reported block and a recomputed one agree (each figure to 1e-6 relative); the first
// disagreement in `what`.
bool distortion_agrees(const nlohmann::json& reported, const mesh::Distortion& recomputed, std::string& what);

}  // namespace topomap::cli
