#pragma once
// Real meshes of genus 1, 2 and 3 (topomap's data/ and libcgal-demo), shared by the param suites.
#include "support/mesh_fixtures.h"
#include "topology/canonical_basis.h"

namespace topomap::fixtures {

inline const MeshFixture kParamMeshes[] = {{"torus.off", false, 1},        {"elk.off", true, 1},   {"knot1.off", true, 1},
                                           {"double_torus.off", false, 2}, {"eight.off", true, 2}, {"joint.off", true, 2},
                                           {"helmet.off", true, 3},        {"triple_torus.off", false, 3}};

// Two bases per mesh: the first and a second one, as `topomap param --basis-index` offers.
inline topology::BasisSet two_bases(const MeshFixture& f) {
  const mesh::Mesh input = load_fixture(f);
  topology::BasisOptions options;
  options.count = 2;
  return topology::canonical_bases(input, mesh::Vertex(0), options);
}

}  // namespace topomap::fixtures
