#define BOOST_TEST_MODULE write_mesh
#include <boost/test/data/monomorphic.hpp>
#include <boost/test/data/test_case.hpp>
#include <boost/test/unit_test.hpp>

#include "mesh/load_mesh.h"
#include "mesh/write_mesh.h"

#include <filesystem>
#include <unistd.h>

using namespace topomap::mesh;
namespace fs = std::filesystem;
namespace bdata = boost::unit_test::data;

namespace {
struct Format {
  const char* extension;
  bool binary;
};
std::ostream& operator<<(std::ostream& o, const Format& f) {
  return o << f.extension << (f.binary ? " (binary)" : "");
}
const Format kFormats[] = {{".off", false}, {".obj", false}, {".ply", false}, {".ply", true}};
}  // namespace

BOOST_AUTO_TEST_SUITE(round_trip)

// Writing and reading back keeps every coordinate bit for bit and every face.
BOOST_DATA_TEST_CASE(each_format_round_trips_exactly, bdata::make(kFormats), format) {
  const LoadedMesh in = load_mesh(fs::path(TOPOMAP_DATA_DIR) / "double_torus.off");
  BOOST_TEST_REQUIRE(in.ok());
  const fs::path out = fs::temp_directory_path() /
                       ("topomap_rt_" + std::to_string(::getpid()) + (format.binary ? "_bin" : "") + format.extension);
  BOOST_TEST_REQUIRE(write_mesh(out, in.mesh, {.binary = format.binary}));
  const LoadedMesh back = load_mesh(out);
  fs::remove(out);
  BOOST_TEST_REQUIRE(back.ok(), (back.ok() ? "" : back.errors.front().describe()));
  BOOST_TEST_REQUIRE(back.mesh.number_of_vertices() == in.mesh.number_of_vertices());
  BOOST_TEST_REQUIRE(back.mesh.number_of_faces() == in.mesh.number_of_faces());
  std::size_t differing = 0;
  for (Vertex v : in.mesh.vertices()) differing += in.mesh.point(v) != back.mesh.point(v);
  BOOST_TEST(differing == 0u);
  std::size_t face_mismatch = 0;
  for (Face f : in.mesh.faces()) {
    std::vector<std::size_t> a, b;
    for (Vertex v : in.mesh.vertices_around_face(in.mesh.halfedge(f))) a.push_back(v.idx());
    for (Vertex v : back.mesh.vertices_around_face(back.mesh.halfedge(f))) b.push_back(v.idx());
    std::rotate(b.begin(), std::find(b.begin(), b.end(), a[0]), b.end());
    face_mismatch += a != b;
  }
  BOOST_TEST(face_mismatch == 0u);
}

BOOST_AUTO_TEST_CASE(unwritable_targets_fail_cleanly) {
  const LoadedMesh in = load_mesh(fs::path(TOPOMAP_DATA_DIR) / "torus.off");
  BOOST_TEST_REQUIRE(in.ok());
  BOOST_TEST(!write_mesh("/nonexistent_dir/x.off", in.mesh));
  BOOST_TEST(!write_mesh(fs::temp_directory_path() / "x.stl_unknown", in.mesh));
}

BOOST_AUTO_TEST_SUITE_END()
