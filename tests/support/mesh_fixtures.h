#pragma once
// Meshes the test suites load by name: from topomap's own data/ or from the libcgal-demo data
// that setup.sh unpacks (TOPOMAP_EXTERNAL_DATA_DIR); a missing file fails the test.
#include "mesh/load_mesh.h"

#include <boost/test/unit_test.hpp>

#include <filesystem>
#include <ostream>

namespace topomap::fixtures {

struct MeshFixture {
  const char* file;
  bool external;  // libcgal-demo data (true) or data/ (false)
  int genus;
};
inline std::ostream& operator<<(std::ostream& o, const MeshFixture& f) { return o << f.file; }

inline std::filesystem::path fixture_path(const MeshFixture& f) {
  return (f.external ? std::filesystem::path(TOPOMAP_EXTERNAL_DATA_DIR) : std::filesystem::path(TOPOMAP_DATA_DIR)) / f.file;
}

inline mesh::Mesh load_fixture(const MeshFixture& f) {
  const std::filesystem::path p = fixture_path(f);
  mesh::LoadedMesh lm = mesh::load_mesh(p);
  BOOST_TEST_REQUIRE(lm.ok(), p << (lm.ok() ? "" : ": " + lm.errors.front().describe()));
  return std::move(lm.mesh);
}

}  // namespace topomap::fixtures
