// libFuzzer target: a feature file parsed and, when it parses, resolved on a closed torus and on
// an open square (curves, boundary markers, the cut tree), as `topomap map --features` does; the
// same bytes as a landmark file (`--landmarks`), parsed and resolved.
// Any input must give curves or a FeatureError naming the problem, never a crash.
#include "features/feature_curves.h"
#include "mesh/load_mesh.h"

#include <cstddef>
#include <cstdint>
#include <string>

namespace {
const topomap::mesh::LoadedMesh& fixture(const char* name) {
  static const topomap::mesh::LoadedMesh torus = topomap::mesh::load_mesh(std::string(TOPOMAP_DATA_DIR) + "/torus.off");
  static const topomap::mesh::LoadedMesh square = topomap::mesh::load_mesh(std::string(TOPOMAP_DATA_DIR) + "/edge_cases/open_square.off");
  return std::string(name) == "torus" ? torus : square;
}
}  // namespace

namespace {
void landmarks(const std::string& text) {
  namespace f = topomap::features;
  std::vector<f::FeatureSpec> specs;
  try {
    specs = f::parse_landmarks(text, "fuzz.json");
  } catch (const f::FeatureError& e) {
    if (std::string(e.what()).empty()) __builtin_trap();
    return;
  }
  const auto& m = fixture("torus");
  for (bool source : {true, false}) {
    try {
      if (f::resolve_landmarks(m.mesh, specs, source, m.input_vertex).size() != specs.size()) __builtin_trap();
    } catch (const f::FeatureError& e) {
      if (std::string(e.what()).empty()) __builtin_trap();
    }
  }
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace f = topomap::features;
  landmarks(std::string(reinterpret_cast<const char*>(data), size));
  std::vector<f::FeatureSpec> specs;
  try {
    specs = f::parse_features(std::string(reinterpret_cast<const char*>(data), size), "fuzz.json");
  } catch (const f::FeatureError& e) {
    if (std::string(e.what()).empty()) __builtin_trap();
    return 0;
  }
  for (const char* name : {"torus", "square"}) {
    const auto& m = fixture(name);
    if (!m.ok()) __builtin_trap();
    for (bool source : {true, false}) {
      try {
        const auto markers = f::resolve_boundaries(m.mesh, specs, source, m.input_vertex);
        const auto curves = f::resolve_curves(m.mesh, specs, source, m.input_vertex);
        const f::CutTree tree = f::cut_tree(m.mesh, curves, markers);
        if (tree.paths.size() != tree.role.size()) __builtin_trap();
      } catch (const f::FeatureError& e) {
        if (std::string(e.what()).empty()) __builtin_trap();
      }
    }
  }
  return 0;
}
