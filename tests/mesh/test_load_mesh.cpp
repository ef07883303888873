#define BOOST_TEST_MODULE load_mesh
#include <boost/test/data/monomorphic.hpp>
#include <boost/test/data/test_case.hpp>
#include <boost/test/unit_test.hpp>
#include <cstdlib>
#include <chrono>

#include "mesh/load_mesh.h"

#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>
#include <unistd.h>

using namespace topomap::mesh;
namespace fs = std::filesystem;
namespace bdata = boost::unit_test::data;

namespace {

const fs::path kData = TOPOMAP_DATA_DIR;

struct BadFile {
  const char* file;
  Status status;
  const char* detail;  // must appear in the message: names the first offending element
};
std::ostream& operator<<(std::ostream& o, const BadFile& b) { return o << b.file; }

// One hand-made file per refusal status, in every format where the status can arise.
const BadFile kBadFiles[] = {
    {"empty.off", Status::FileEmpty, "file is empty"},
    {"unsupported.xyz", Status::UnsupportedFormat, "'.xyz'"},
    {"empty_solid.stl", Status::NoFaces, "0 vertices, 0 faces"},
    {"truncated.off", Status::FileTruncated, "declares 4 vertices and 4 faces"},
    {"truncated_binary.ply", Status::FileTruncated, "bytes after the header"},
    {"huge_header.off", Status::FileTruncated, "4000000000 vertices"},
    {"garbage.off", Status::FileMalformed, "'zero' is not a number"},
    {"not_a_mesh.off", Status::FileMalformed, "is not an OFF header"},
    {"keyword_comment.off", Status::FileMalformed, "'OFF' is followed by '#'"},
    {"counts_extra_values.off", Status::FileMalformed, "line 2: the counts line has 7 values, expected 3"},
    {"first_line_not_ply.ply", Status::FileMalformed, "the first line is ' ply', not 'ply'"},
    {"huge_list.ply", Status::FileMalformed, "PLY face 3: list size '1700000000'"},
    {"huge_list_binary.ply", Status::FileMalformed, "PLY face 3: list size 2000000000 does not fit"},
    {"colour_out_of_range.off", Status::FileMalformed, "vertex 1: colour values out of range"},
    {"face_two_colour_values.off", Status::FileMalformed, "face 0 has 2 colour values"},
    {"face_colour_missing.off", Status::FileMalformed, "face 1 has no colour, but face 0 before it has one"},
    {"binary.off", Status::FileMalformed, "binary OFF is not read"},
    {"nul_byte.off", Status::FileMalformed, "vertex 1: '0"},
    {"two_format_lines.ply", Status::FileMalformed, "PLY header line 3: a second format line"},
    {"element_without_properties.ply", Status::FileMalformed, "PLY element 'vertex' declares 432769999399999999 records but no properties"},
    {"points_only.off", Status::NoFaces, "4 vertices, 0 faces"},
    {"bad_index.off", Status::InvalidVertexIndex, "face 3 uses vertex 7"},
    {"bad_index.obj", Status::InvalidVertexIndex, "face 3 uses vertex 8"},
    {"bad_index.ply", Status::InvalidVertexIndex, "face 3 uses vertex 9"},
    {"nan_vertex.off", Status::NonFiniteCoordinate, "vertex 2"},
    {"infinite_vertex.obj", Status::NonFiniteCoordinate, "vertex 3"},
    {"nan_vertex_binary.ply", Status::NonFiniteCoordinate, "vertex 3"},
    {"two_vertex_face.off", Status::DegeneratePolygon, "face 3"},
    {"quad_cube.off", Status::NonTriangleFaces, "6 of 6 faces"},
    {"repeated_vertex.off", Status::RepeatedVertexInFace, "face 2"},
    {"zero_area.off", Status::ZeroAreaFace, "face 1"},
    {"zero_area_exact.off", Status::ZeroAreaFace, "face 2"},
    {"duplicate_face.off", Status::DuplicateFace, "faces 3 and 4"},
    {"nonmanifold_edge.off", Status::NonManifoldEdge, "edge (0, 1)"},
    {"nonmanifold_vertex.off", Status::NonManifoldVertex, "vertex 0"},
    {"flipped_face.off", Status::InconsistentOrientation, "face 2"},
    {"moebius.off", Status::NonOrientable, ""},
    {"two_components.off", Status::MultipleComponents, "2 components"},
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void spit(const fs::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary);
  out << bytes;
}

fs::path scratch_dir() {
  const fs::path d = fs::temp_directory_path() / ("topomap_test_load_mesh_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

// load_mesh must answer every input with a mesh or a status: never throw, crash or hang.
void expect_graceful(const fs::path& p) {
  LoadedMesh m;
  BOOST_REQUIRE_NO_THROW(m = load_mesh(p));
  if (m.ok()) BOOST_TEST(m.mesh.is_valid(false));
  else BOOST_TEST(!m.errors.front().describe().empty());
}

}  // namespace

BOOST_AUTO_TEST_SUITE(load_mesh_files)

BOOST_DATA_TEST_CASE(each_bad_file_gets_its_status, bdata::make(kBadFiles), bad) {
  const LoadedMesh m = load_mesh(kData / "bad" / bad.file);
  BOOST_TEST_REQUIRE(!m.ok());
  BOOST_TEST(std::string(name(m.errors.front().status)) == std::string(name(bad.status)));
  BOOST_TEST(m.errors.front().describe().find(bad.detail) != std::string::npos,
             "message: " << m.errors.front().describe());
  BOOST_TEST(m.mesh.is_empty());
}

// STL, ASCII and binary: every triangle carries its own corners; they come back merged, so the
// bundled torus written as STL reads as the same closed surface (vertices, faces, one component).
BOOST_AUTO_TEST_CASE(stl_ascii_and_binary_read_as_the_surface_they_store) {
  const LoadedMesh off = load_mesh(kData / "torus.off");
  BOOST_TEST_REQUIRE(off.ok());
  const fs::path dir = fs::temp_directory_path() / ("topomap_stl_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  {
    std::ofstream ascii(dir / "torus_ascii.stl");
    ascii.precision(17);
    ascii << "solid torus\n";
    std::ofstream binary(dir / "torus_binary.STL", std::ios::binary);
    const std::string header(80, ' ');
    binary.write(header.data(), 80);
    const std::uint32_t count = static_cast<std::uint32_t>(off.mesh.number_of_faces());
    binary.write(reinterpret_cast<const char*>(&count), 4);
    for (Face f : off.mesh.faces()) {
      ascii << " facet normal 0 0 0\n  outer loop\n";
      float data[12] = {0, 0, 0};
      int k = 3;
      for (Vertex v : off.mesh.vertices_around_face(off.mesh.halfedge(f))) {
        const Point3& p = off.mesh.point(v);
        ascii << "   vertex " << p.x() << ' ' << p.y() << ' ' << p.z() << "\n";
        for (int i = 0; i < 3; ++i) data[k++] = static_cast<float>(p[i]);
      }
      ascii << "  endloop\n endfacet\n";
      binary.write(reinterpret_cast<const char*>(data), sizeof data);
      const std::uint16_t attributes = 0;
      binary.write(reinterpret_cast<const char*>(&attributes), 2);
    }
    ascii << "endsolid torus\n";
  }
  for (const char* name : {"torus_ascii.stl", "torus_binary.STL"}) {
    const LoadedMesh stl = load_mesh(dir / name);
    BOOST_TEST_REQUIRE(stl.ok(), name << ": " << (stl.errors.empty() ? "" : stl.errors.front().detail));
    BOOST_TEST(stl.mesh.number_of_vertices() == off.mesh.number_of_vertices(), name);
    BOOST_TEST(stl.mesh.number_of_faces() == off.mesh.number_of_faces(), name);
    BOOST_TEST(stl.soup_components == 1u, name);
  }
  fs::remove_all(dir);
}

// Several components: refused by default, the largest kept on request (a warning says what was
// dropped, and the kept vertices keep their file numbers).
BOOST_AUTO_TEST_CASE(largest_component_is_kept_on_request) {
  BOOST_TEST((load_mesh(kData / "bad/two_components.off").errors.front().status == Status::MultipleComponents));
  const LoadedMesh m = load_mesh(kData / "bad/two_components.off", {.largest_component = true});
  BOOST_TEST_REQUIRE(m.ok());
  BOOST_TEST(m.soup_components == 1u);
  BOOST_TEST_REQUIRE(!m.warnings.empty());
  BOOST_TEST(m.warnings.front().find("kept the largest of 2 components") != std::string::npos, m.warnings.front());
  BOOST_TEST(m.input_vertex.size() == m.mesh.number_of_vertices());
  for (std::size_t i = 0; i + 1 < m.input_vertex.size(); ++i) BOOST_TEST(m.input_vertex[i] < m.input_vertex[i + 1]);
}

BOOST_AUTO_TEST_CASE(missing_file_and_directory_are_unreadable) {
  BOOST_TEST((load_mesh(kData / "no_such_mesh.off").errors.front().status == Status::FileUnreadable));
  BOOST_TEST((load_mesh(kData).errors.front().status == Status::FileUnreadable));
}

BOOST_AUTO_TEST_CASE(vertex_colours_are_read_from_ply_and_off) {
  const LoadedMesh ply = load_mesh(fs::path(TOPOMAP_EXTERNAL_DATA_DIR) / "colored_tetra.ply");
  BOOST_TEST_REQUIRE(ply.ok());
  BOOST_TEST_REQUIRE(ply.vertex_colors.size() == ply.mesh.number_of_vertices());
  // The file's first vertex, read independently.
  std::ifstream in(fs::path(TOPOMAP_EXTERNAL_DATA_DIR) / "colored_tetra.ply");
  std::string line;
  while (std::getline(in, line) && line != "end_header") {
  }
  double x, y, z, nx, ny, nz;
  int r, g, b;
  in >> x >> y >> z >> nx >> ny >> nz >> r >> g >> b;
  BOOST_TEST(int(ply.vertex_colors[0][0]) == r);
  BOOST_TEST(int(ply.vertex_colors[0][1]) == g);
  BOOST_TEST(int(ply.vertex_colors[0][2]) == b);
  const LoadedMesh plain = load_mesh(fs::path(TOPOMAP_DATA_DIR) / "torus.off");
  BOOST_TEST(plain.vertex_colors.empty());
}

BOOST_AUTO_TEST_CASE(isolated_vertex_is_dropped_and_mapped_back) {
  const LoadedMesh m = load_mesh(kData / "bad" / "isolated_vertex.off");
  BOOST_TEST_REQUIRE(m.ok());
  BOOST_TEST(m.warnings.size() == 1u);
  BOOST_TEST(m.mesh.number_of_vertices() == 4u);
  const std::vector<std::size_t> expected{0, 1, 3, 4};
  BOOST_TEST(m.input_vertex == expected, boost::test_tools::per_element());
}

BOOST_AUTO_TEST_CASE(sliver_one_ulp_from_degenerate_is_accepted) {
  const LoadedMesh m = load_mesh(kData / "edge_cases" / "near_zero_area.off");
  BOOST_TEST(m.ok());
  BOOST_TEST(m.mesh.number_of_faces() == 6u);
}

BOOST_AUTO_TEST_CASE(triangulate_option_accepts_polygons) {
  const LoadedMesh m = load_mesh(kData / "bad" / "quad_cube.off", {.triangulate = true});
  BOOST_TEST_REQUIRE(m.ok());
  BOOST_TEST(m.mesh.number_of_faces() == 12u);
}

// Every prefix of small files in each format, and seeded random byte corruptions.
BOOST_AUTO_TEST_CASE(truncated_and_corrupted_files_never_crash) {
  const fs::path dir = scratch_dir();
  const char* sources[] = {"bad/isolated_vertex.off", "bad/nan_vertex_binary.ply", "bad/bad_index.ply",
                           "bad/infinite_vertex.obj", "edge_cases/near_zero_area.off"};
  for (const char* src : sources) {
    const std::string bytes = slurp(kData / src);
    const fs::path p = dir / ("prefix" + fs::path(src).extension().string());
    for (std::size_t n = 0; n < bytes.size(); ++n) {
      spit(p, bytes.substr(0, n));
      expect_graceful(p);
    }
  }
  const std::uint32_t seed = std::random_device{}();
  std::cout << "corruption seed " << seed << '\n';
  std::mt19937 rng(seed);
  for (const char* src : sources) {
    const std::string bytes = slurp(kData / src);
    const fs::path p = dir / ("corrupt" + fs::path(src).extension().string());
    for (int trial = 0; trial < 200; ++trial) {
      std::string b = bytes;
      const int flips = 1 + static_cast<int>(rng() % 4);
      for (int k = 0; k < flips; ++k) b[rng() % b.size()] = static_cast<char>(rng() % 256);
      spit(p, b);
      BOOST_TEST_CONTEXT("seed " << seed << " source " << src << " trial " << trial) { expect_graceful(p); }
    }
  }
  fs::remove_all(dir);
}

// A file whose header declares more faces than the memory budget holds is refused up front with
// the estimate, without reading its body: a sparse 2.5 GB binary STL declaring 50 million
// triangles, under an 8 GiB budget; and any mesh under a budget smaller than it needs.
BOOST_AUTO_TEST_CASE(inputs_beyond_the_memory_budget_are_refused_up_front) {
  const fs::path dir = scratch_dir();
  const fs::path huge = dir / "huge.stl";
  {
    std::ofstream out(huge, std::ios::binary);
    std::string header(80, 'x');
    const std::uint32_t n = 50'000'000;
    for (int i = 0; i < 4; ++i) header.push_back(static_cast<char>((n >> (8 * i)) & 0xff));
    out << header;
  }
  fs::resize_file(huge, 84 + 50ull * 50'000'000);  // sparse: no disk space taken
  ::setenv("TOPOMAP_MEMORY_BUDGET", "8G", 1);
  const auto t0 = std::chrono::steady_clock::now();
  const LoadedMesh m = load_mesh(huge);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  BOOST_TEST_REQUIRE(!m.ok());
  BOOST_TEST((m.errors.front().status == Status::TooLarge));
  BOOST_TEST(m.errors.front().describe().find("50000000 faces") != std::string::npos, m.errors.front().describe());
  BOOST_TEST(m.errors.front().describe().find("8.0 GiB available") != std::string::npos, m.errors.front().describe());
  BOOST_TEST(seconds < 5.0);  // the body was never read
  ::setenv("TOPOMAP_MEMORY_BUDGET", "1M", 1);
  const LoadedMesh small = load_mesh(kData / "torus.off");
  BOOST_TEST_REQUIRE(!small.ok());
  BOOST_TEST((small.errors.front().status == Status::TooLarge));
  ::unsetenv("TOPOMAP_MEMORY_BUDGET");
  BOOST_TEST(load_mesh(kData / "torus.off").ok());
  fs::remove_all(dir);
}

BOOST_AUTO_TEST_SUITE_END()
