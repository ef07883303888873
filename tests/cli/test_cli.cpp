#define BOOST_TEST_MODULE cli
#include <boost/test/unit_test.hpp>

#include <nlohmann/json.hpp>

#include "support/torus_off.h"

#include <array>
#include <cmath>
#include <cstdlib>
#include <iterator>
#include <vector>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;

// Cases labelled "quick" (a few seconds in all) also run under the sanitizers as test_cli_quick.
namespace {

struct Run {
  int code;
  std::string out, err;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs a topomap binary with the given argument string (already shell-quoted).
Run run_binary(const std::string& binary, const std::string& args) {
  const fs::path dir = fs::temp_directory_path();
  const std::string tag = std::to_string(::getpid());
  const fs::path out = dir / ("topomap_cli_out_" + tag), err = dir / ("topomap_cli_err_" + tag);
  const std::string cmd = "'" + binary + "' " + args + " >'" + out.string() + "' 2>'" + err.string() + "' </dev/null";
  const int status = std::system(cmd.c_str());
  Run r{WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status), slurp(out), slurp(err)};
  fs::remove(out);
  fs::remove(err);
  return r;
}
// Runs this build's topomap.
Run topomap(const std::string& args) { return run_binary(TOPOMAP_BINARY, args); }

std::string external(const std::string& rel) { return "'" + (fs::path(TOPOMAP_EXTERNAL_DATA_DIR) / rel).string() + "'"; }
std::string data(const std::string& rel) { return "'" + (fs::path(TOPOMAP_DATA_DIR) / rel).string() + "'"; }

std::size_t lines(const std::string& s) { return std::count(s.begin(), s.end(), '\n'); }

// The count after `key` in a PLY header ("element vertex " -> its number).
std::size_t header_count(const std::string& ply, const std::string& key) { return std::stoul(ply.substr(ply.find(key) + key.size())); }

}  // namespace

BOOST_AUTO_TEST_SUITE(cli)

BOOST_AUTO_TEST_CASE(help_and_version, *boost::unit_test::label("quick")) {
  const Run h = topomap("--help");
  BOOST_TEST(h.code == 0);
  BOOST_TEST(h.out.find("info") != std::string::npos);
  BOOST_TEST(h.out.find("demo") != std::string::npos);
  const Run v = topomap("--version");
  BOOST_TEST(v.code == 0);
  BOOST_TEST(v.out.rfind("topomap ", 0) == 0u);
  const Run ih = topomap("info --help");
  BOOST_TEST(ih.code == 0);
  BOOST_TEST(ih.out.find("--json") != std::string::npos);
  BOOST_TEST(ih.out.find("--triangulate") != std::string::npos);
}

BOOST_AUTO_TEST_CASE(usage_errors_exit_2, *boost::unit_test::label("quick")) {
  for (const char* args : {"", "frobnicate", "info", "info a.off b.off", "info --no-such-flag x.off",
                           "demo --data"}) {
    const Run r = topomap(args);
    BOOST_TEST(r.code == 2, "args '" << args << "'");
    BOOST_TEST(!r.err.empty());
  }
}

BOOST_AUTO_TEST_CASE(info_json_on_a_valid_mesh, *boost::unit_test::label("quick")) {
  const Run r = topomap("info --json " + data("double_torus.off"));
  BOOST_TEST_REQUIRE(r.code == 0);
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"vertices", "edges", "faces", "components", "boundaries", "euler_characteristic",
                          "genus", "valid", "errors"})
    BOOST_TEST(j.contains(key), key);
  BOOST_TEST(j["valid"].get<bool>());
  BOOST_TEST(j["genus"].get<int>() == 2);
  BOOST_TEST(j["euler_characteristic"].get<int>() == -2);
  BOOST_TEST(j["boundaries"].get<int>() == 0);
  BOOST_TEST(j["errors"].empty());
  BOOST_TEST(j["vertices"].get<int>() - j["edges"].get<int>() + j["faces"].get<int>() == -2);
}

BOOST_AUTO_TEST_CASE(every_bad_file_exits_1_with_one_line_naming_file_and_reason, *boost::unit_test::label("quick")) {
  std::size_t checked = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(TOPOMAP_DATA_DIR) / "bad")) {
    const std::string file = entry.path().string();
    if (entry.path().filename() == "isolated_vertex.off") continue;  // valid, with a warning
    BOOST_TEST_CONTEXT(file) {
      const Run text = topomap("info '" + file + "'");
      BOOST_TEST(text.code == 1);
      BOOST_TEST(lines(text.err) == 1u);
      BOOST_TEST(text.err.rfind("topomap: error: " + file + ": ", 0) == 0u);
      const Run json = topomap("info --json '" + file + "'");
      BOOST_TEST(json.code == 1);
      const auto j = nlohmann::json::parse(json.out);
      BOOST_TEST(!j["valid"].get<bool>());
      BOOST_TEST(!j["errors"].empty());
      BOOST_TEST(j["genus"].is_null());
    }
    ++checked;
  }
  BOOST_TEST(checked >= 25u);
}

BOOST_AUTO_TEST_CASE(warnings_go_to_stderr_and_do_not_fail, *boost::unit_test::label("quick")) {
  const Run r = topomap("info " + data("bad/isolated_vertex.off"));
  BOOST_TEST(r.code == 0);
  BOOST_TEST(r.err.find("warning") != std::string::npos);
  BOOST_TEST(r.out.find("genus:                 0") != std::string::npos);
}

BOOST_AUTO_TEST_CASE(info_leaves_its_input_untouched, *boost::unit_test::label("quick")) {
  const fs::path src = fs::path(TOPOMAP_DATA_DIR) / "torus.off";
  const std::string before = slurp(src);
  const auto mtime = fs::last_write_time(src);
  BOOST_TEST(topomap("info --json '" + src.string() + "'").code == 0);
  BOOST_TEST((slurp(src) == before));
  BOOST_TEST((fs::last_write_time(src) == mtime));
}

BOOST_AUTO_TEST_CASE(demo_summarizes_the_bundled_meshes) {
  const Run r = topomap("demo");
  BOOST_TEST_REQUIRE(r.code == 0, r.err);
  for (const char* m : {"torus.off", "double_torus.off", "triple_torus.off"})
    BOOST_TEST(r.out.find(m) != std::string::npos, m);
  // setup.sh unpacked the libcgal-demo meshes, so the feature map of the cow onto the bull ran.
  BOOST_TEST(r.out.find("map_cow_bull_features") != std::string::npos, r.out);
  BOOST_TEST(r.out.find("map_bumpy_torus_auto") != std::string::npos, r.out);
  BOOST_TEST(r.out.find("every feature aligned") != std::string::npos, r.out);
  const Run missing = topomap("demo --data /nonexistent");
  BOOST_TEST(missing.code == 1);
}

namespace {
// Checks that two runs' output folders hold the same files, byte for byte; report.json,
// basis.json and domain.json may differ only in what measures time (timings_s, seconds).
void expect_same_outputs(const fs::path& a_dir, const fs::path& b_dir, const std::string& name) {
  std::function<void(nlohmann::json&)> untimed = [&](nlohmann::json& j) {
    if (!j.is_object() && !j.is_array()) return;
    if (j.is_object()) {
      j.erase("timings_s");
      j.erase("seconds");
    }
    for (auto& x : j) untimed(x);
  };
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(a_dir)) {
    const fs::path other = b_dir / e.path().filename();
    BOOST_TEST_REQUIRE(fs::exists(other), name << ": " << other);
    ++files;
    if (e.path().filename() == "report.json" || e.path().filename() == "basis.json" || e.path().filename() == "domain.json") {
      auto a = nlohmann::json::parse(slurp(e.path())), b = nlohmann::json::parse(slurp(other));
      untimed(a);
      untimed(b);
      BOOST_TEST(a.dump() == b.dump(), name << ": " << e.path().filename());
    } else {
      BOOST_TEST(slurp(e.path()) == slurp(other), name << ": " << e.path().filename() << " differs");
    }
  }
  BOOST_TEST(files == static_cast<std::size_t>(std::distance(fs::directory_iterator(b_dir), fs::directory_iterator())), name);
  BOOST_TEST(files >= 2u, name);
}
}  // namespace

// The same inputs and options give byte-identical outputs: every file of basis, param, map and
// map --features, twice. report.json may differ only in its timings.
BOOST_AUTO_TEST_CASE(outputs_are_deterministic) {
  const fs::path dir = fs::temp_directory_path() / ("topomap_det_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const std::vector<std::pair<std::string, std::string>> jobs = {
      {"basis", "basis " + data("torus.off") + " --count 2"},
      {"param", "param " + data("bumpy_torus.off")},
      {"map", "map " + data("bumpy_torus.off") + " " + data("torus.off") + " --morph 0.5"},
      {"landmarks", "map " + data("torus.off") + " " + data("bumpy_torus.off") + " --homotopy auto --landmarks " +
                        data("landmarks/torus_bumpy_torus.json") + " --morph 0.5"},
      {"sphere", "map " + external("cow.off") + " " + external("bull.off")},
      {"features", "map " + external("mannequin-devil.off") + " " + external("nefertiti.off") + " --features " +
                       data("features/devil_nefertiti.json")}};
  for (const auto& [name, args] : jobs) {
    for (int run = 0; run < 2; ++run) {
      const Run r = topomap(args + " -o '" + (dir / name / std::to_string(run)).string() + "'");
      BOOST_TEST_REQUIRE(r.code == 0, name << ": " << r.err);
      if (name == "basis" || name == "param") continue;
      // The summary line states the map's mean distortion as report.json has it, and whether
      // the map was relaxed.
      const auto j = nlohmann::json::parse(slurp(dir / name / std::to_string(run) / "report.json"));
      std::ostringstream sd;
      sd.precision(4);
      sd << j["distortion"]["symmetric_dirichlet"]["mean"].get<double>();
      const std::string said = "; symmetric Dirichlet " + sd.str() + (j["relaxation"]["relaxed"].get<bool>() ? " (relaxed)" : " (the raw map");
      BOOST_TEST(r.out.find(said) != std::string::npos, name << ": " << r.out << " lacks " << said);
    }
    expect_same_outputs(dir / name / "0", dir / name / "1", name);
  }
  fs::remove_all(dir);
}

#ifdef TOPOMAP_REFERENCE_BINARY
// Across builds: this build (in CI the sanitized one: clang 16, -O1, ASan + UBSan) and another
// (TOPOMAP_REFERENCE_BUILD; in CI the Release one: GCC, -O2) write the same files, byte for byte:
// basis, param, a raw map with a morph, a map relaxed on the glued polygon with the class chosen
// (two small generated tori, so it stays quick under the sanitizers) and a relaxed feature map.
BOOST_AUTO_TEST_CASE(outputs_agree_across_builds, *boost::unit_test::label("quick")) {
  BOOST_TEST_REQUIRE(fs::exists(TOPOMAP_REFERENCE_BINARY), TOPOMAP_REFERENCE_BINARY);
  const fs::path dir = fs::temp_directory_path() / ("topomap_builds_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  // A plain torus (16 x 8) and a bumpy, stretched one (20 x 11): different meshes of genus 1.
  auto write_torus = [&](const fs::path& file, int nu, int nv, double bump, double stretch) {
    test_support::write_grid_torus(file, nu, nv, [&](double u, double v) {
      const double r = 0.7 * (1 + bump * std::sin(3 * u) * std::cos(v)), rr = 2 + r * std::cos(v);
      return std::array<double, 3>{stretch * rr * std::cos(u), rr * std::sin(u), r * std::sin(v)};
    });
  };
  const fs::path a = dir / "plain.off", b = dir / "bumpy.off";
  write_torus(a, 16, 8, 0, 1);
  write_torus(b, 20, 11, 0.15, 1.2);
  const std::vector<std::pair<std::string, std::string>> jobs = {
      {"basis", "basis " + data("torus.off") + " --count 2"},
      {"param", "param " + data("bumpy_torus.off")},
      {"map", "map " + data("bumpy_torus.off") + " " + data("torus.off") + " --no-relax --morph 0.5"},
      {"relaxed", "map '" + a.string() + "' '" + b.string() + "' --homotopy auto"},
      {"features", "map " + data("torus.off") + " " + external("elk.off") + " --features " + data("features/torus_elk.json")}};
  for (const auto& [name, args] : jobs) {
    const Run here = topomap(args + " -o '" + (dir / name / "here").string() + "'");
    BOOST_TEST_REQUIRE(here.code == 0, name << ": " << here.err);
    const Run there = run_binary(TOPOMAP_REFERENCE_BINARY, args + " -o '" + (dir / name / "reference").string() + "'");
    BOOST_TEST_REQUIRE(there.code == 0, name << ": " << there.err);
    expect_same_outputs(dir / name / "here", dir / name / "reference", name);
  }
  const auto report = nlohmann::json::parse(slurp(dir / "relaxed" / "here" / "report.json"));
  BOOST_TEST(report["relaxation"]["relaxed"].get<bool>(), report["relaxation"].dump());  // the relaxed path was compared
  fs::remove_all(dir);
}
#endif

BOOST_AUTO_TEST_SUITE_END()

BOOST_AUTO_TEST_SUITE(cli_basis)

BOOST_AUTO_TEST_CASE(basis_writes_mesh_loops_and_json, *boost::unit_test::label("quick")) {
  const fs::path dir = fs::temp_directory_path() / ("topomap_basis_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const Run r = topomap("basis " + data("torus.off") + " --count 2 -o '" + dir.string() + "'");
  BOOST_TEST_REQUIRE(r.code == 0, r.err);
  for (const char* f : {"mesh.off", "basis.json", "basis_0.obj", "basis_1.obj"}) BOOST_TEST(fs::exists(dir / f), f);
  const auto j = nlohmann::json::parse(slurp(dir / "basis.json"));
  for (const char* key : {"input_sha256", "genus", "base_vertex", "ucs_layers", "bases"}) BOOST_TEST(j.contains(key), key);
  BOOST_TEST(j["genus"].get<int>() == 1);
  BOOST_TEST(j["input_sha256"].get<std::string>().size() == 64u);
  BOOST_TEST_REQUIRE(j["bases"].size() == 2u);
  const long base = j["base_vertex"].get<long>();
  for (const auto& b : j["bases"]) {
    BOOST_TEST(b["loops"].size() == 2u);
    for (const auto& loop : b["loops"]) {
      BOOST_TEST(loop.front().get<long>() == base);
      BOOST_TEST(loop.back().get<long>() == base);
    }
    BOOST_TEST((b["intersection_matrix"] == nlohmann::json::parse("[[0,1],[-1,0]]")));
  }
  BOOST_TEST((j["bases"][0]["relative_classes"] == nlohmann::json::parse("[[1,0],[0,1]]")));
  // Two bases that are not canonical beside them: each basis' initial system, the generators.
  for (const char* f : {"initial_0.obj", "initial_1.obj", "generators.obj"}) BOOST_TEST(fs::exists(dir / f), f);
  const auto g = j["generators"]["intersection_matrix"];
  BOOST_TEST_REQUIRE(g.size() == 2u);
  BOOST_TEST(std::abs(g[0][0].get<long>() * g[1][1].get<long>() - g[0][1].get<long>() * g[1][0].get<long>()) == 1);
  for (const auto& b : j["bases"]) BOOST_TEST(b.contains("initial_word"));
  // The mesh it wrote is a valid closed torus that the loops' indices refer to.
  const Run info = topomap("info --json '" + (dir / "mesh.off").string() + "'");
  BOOST_TEST_REQUIRE(info.code == 0);
  const auto ij = nlohmann::json::parse(info.out);
  BOOST_TEST(ij["genus"].get<int>() == 1);
  for (const auto& loop : j["bases"][0]["loops"])
    for (const auto& v : loop) BOOST_TEST(v.get<long>() < ij["vertices"].get<long>());
  fs::remove_all(dir);
}

BOOST_AUTO_TEST_CASE(basis_refuses_what_it_cannot_map, *boost::unit_test::label("quick")) {
  const std::string out = "-o '" + (fs::temp_directory_path() / "topomap_basis_refused").string() + "'";
  const Run sphere = topomap("basis " + data("bad/isolated_vertex.off") + " " + out);  // a tetrahedron
  BOOST_TEST(sphere.code == 1);
  BOOST_TEST(sphere.err.find("this command needs genus >= 1") != std::string::npos);
  const Run open = topomap("basis " + data("edge_cases/open_square.off") + " " + out);
  BOOST_TEST(open.code == 1);
  BOOST_TEST(open.err.find("surfaces with boundary are mapped through their features") != std::string::npos);
  // Genus beyond the basis search (cheese.off has 133 handles): a refusal naming the range, not
  // an internal error.
  const Run cheese = topomap("basis " + external("cheese.off") + " " + out);
  BOOST_TEST(cheese.code == 1, cheese.err);
  BOOST_TEST(cheese.err.find("genus 133 is beyond what the basis search supports (genus 1 to 16)") != std::string::npos, cheese.err);
  BOOST_TEST(lines(cheese.err) == 1u);
  const Run invalid = topomap("basis " + data("bad/moebius.off") + " " + out);
  BOOST_TEST(invalid.code == 1);
  BOOST_TEST(lines(invalid.err) == 1u);
  BOOST_TEST(topomap("basis " + data("torus.off")).code == 2);                      // no -o
  BOOST_TEST(topomap("basis " + data("torus.off") + " --count 0 " + out).code == 2);
  BOOST_TEST(topomap("basis " + data("torus.off") + " --base-vertex 100000 " + out).code == 1);
}

BOOST_AUTO_TEST_SUITE_END()

BOOST_AUTO_TEST_SUITE(cli_param)

BOOST_AUTO_TEST_CASE(param_writes_a_certified_fundamental_domain) {
  const fs::path dir = fs::temp_directory_path() / ("topomap_param_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const Run r = topomap("param " + data("double_torus.off") + " --basis-index 1 -o '" + dir.string() + "'");
  BOOST_TEST_REQUIRE(r.code == 0, r.err);
  BOOST_TEST(r.out.find("injective") != std::string::npos);
  for (const char* f : {"disk.obj", "disk_uv.off", "surface.off", "domain.json", "domain.svg"}) BOOST_TEST(fs::exists(dir / f), f);
  const auto j = nlohmann::json::parse(slurp(dir / "domain.json"));
  BOOST_TEST(j["genus"].get<int>() == 2);
  BOOST_TEST(j["basis_index"].get<int>() == 1);
  BOOST_TEST(j["certificate"]["valid"].get<bool>());
  BOOST_TEST(j["certificate"]["twice_area"] == j["certificate"]["twice_polygon_area"]);
  BOOST_TEST(j["polygon"].size() == 8u);
  BOOST_TEST(j["sides"].size() == 8u);
  BOOST_TEST(j["sides"][0]["letter"].get<std::string>() == "a1");
  BOOST_TEST(j["sides"][2]["letter"].get<std::string>() == "a1^-1");
  BOOST_TEST(j["sides"][2]["partner"].get<int>() == 0);
  BOOST_TEST(j["solve"]["weights"].get<std::string>() == "mean-value");
  // disk.obj: one vt per v, faces referencing both; the flat OFF has the same counts.
  const std::string obj = slurp(dir / "disk.obj");
  std::size_t v = 0, vt = 0, f = 0;
  std::istringstream in(obj);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("v ", 0) == 0) ++v;
    if (line.rfind("vt ", 0) == 0) ++vt;
    if (line.rfind("f ", 0) == 0) ++f;
  }
  BOOST_TEST(v == vt);
  BOOST_TEST(v == j["disk_to_surface_vertex"].size());
  BOOST_TEST(f == j["certificate"]["triangles"].get<std::size_t>());
  // The flat mesh is a valid disk (no zero-area face) with one boundary loop, read back by info.
  const Run info = topomap("info --json '" + (dir / "disk_uv.off").string() + "'");
  BOOST_TEST_REQUIRE(info.code == 0, info.err);
  const auto ij = nlohmann::json::parse(info.out);
  BOOST_TEST(ij["euler_characteristic"].get<int>() == 1);
  BOOST_TEST(ij["boundary_loops"].size() == 1u);
  BOOST_TEST(slurp(dir / "domain.svg").find("<svg") == 0u);
  fs::remove_all(dir);
}

BOOST_AUTO_TEST_CASE(param_refuses_bad_input_and_options) {
  const std::string out = "-o '" + (fs::temp_directory_path() / "topomap_param_refused").string() + "'";
  const Run sphere = topomap("param " + data("bad/isolated_vertex.off") + " " + out);
  BOOST_TEST(sphere.code == 1);
  BOOST_TEST(sphere.err.find("topomap: error: ") == sphere.err.rfind("topomap: error: "), "one error line");
  BOOST_TEST(sphere.err.find("genus-0") != std::string::npos);
  const Run open = topomap("param " + data("edge_cases/open_square.off") + " " + out);
  BOOST_TEST(open.code == 1);
  BOOST_TEST(lines(open.err) == 1u);
  BOOST_TEST(topomap("param " + data("torus.off")).code == 2);  // no -o
  BOOST_TEST(topomap("param " + data("torus.off") + " --weights harmonic " + out).code == 2);
  BOOST_TEST(topomap("param " + data("torus.off") + " --solver lu " + out).code == 2);
  BOOST_TEST(topomap("param " + data("torus.off") + " --basis-index x " + out).code == 2);
  // The enumeration does not run dry (Dehn twists), but it is bounded: an index past it is a
  // usage error, at once.
  const Run many = topomap("param " + data("torus.off") + " --basis-index 64 " + out);
  BOOST_TEST(many.code == 2);
  BOOST_TEST(many.err.find("enumerated up to index 63") != std::string::npos, many.err);
}

BOOST_AUTO_TEST_CASE(param_options_cotan_and_uniform) {
  const fs::path dir = fs::temp_directory_path() / ("topomap_param_w_" + std::to_string(::getpid()));
  for (const char* w : {"uniform", "cotan"}) {
    const Run r = topomap("param " + data("torus.off") + " --weights " + w + " --solver ldlt -o '" + dir.string() + "'");
    if (std::string(w) == "cotan") BOOST_TEST(r.err.find("warning: cotangent weights") != std::string::npos);
    // Cotangent weights may fold: then exit 1 with the certificate's reason, never an output that fails it.
    BOOST_TEST((r.code == 0 || r.code == 1), r.err);
    if (r.code == 0) {
      const auto j = nlohmann::json::parse(slurp(dir / "domain.json"));
      BOOST_TEST(j["certificate"]["valid"].get<bool>());
      BOOST_TEST(j["solve"]["weights"].get<std::string>() == w);
      BOOST_TEST(j["solve"]["solver"].get<std::string>() == "simplicial-ldlt");
    }
  }
  fs::remove_all(dir);
}

BOOST_AUTO_TEST_SUITE_END()

BOOST_AUTO_TEST_SUITE(cli_map)

BOOST_AUTO_TEST_CASE(map_writes_a_certified_meta_mesh_and_its_products) {
  const fs::path dir = fs::temp_directory_path() / ("topomap_map_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const Run r = topomap("map " + data("torus.off") + " " + data("torus.off") + " --rotate 1 --morph 0,0.5,1 -o '" + dir.string() + "'");
  BOOST_TEST_REQUIRE(r.code == 0, r.err);
  for (const char* f : {"report.json", "metamesh.ply", "source_colored.ply", "target_colored.ply", "transfer.ply", "morph_0.ply",
                        "morph_0.5.ply", "morph_1.ply"})
    BOOST_TEST(fs::exists(dir / f), f);
  const auto j = nlohmann::json::parse(slurp(dir / "report.json"));
  for (const char* k : {"source_embedding_injective", "target_embedding_injective", "overlay_valid", "metamesh_closed_manifold",
                        "homology_matches_request"})
    BOOST_TEST(j["certificate"][k].get<bool>(), k);
  BOOST_TEST(j["genus"].get<int>() == 1);
  BOOST_TEST(j["rotate"].get<int>() == 1);
  // A quarter turn: a -> b, b -> a^-1.
  BOOST_TEST((j["homology_matrix"] == nlohmann::json::parse("[[0,1],[-1,0]]")));
  BOOST_TEST((j["homology_matrix_measured"] == j["homology_matrix"]));
  BOOST_TEST(j["metamesh"]["euler_characteristic"].get<int>() == 0);
  for (const char* k : {"bases", "embeddings", "relax", "overlay", "metamesh", "homology", "total"}) BOOST_TEST(j["timings_s"].contains(k), k);
  // The meta-mesh and the morphs read back as valid closed genus-1 meshes; morph 0 is the
  // meta-mesh on the source.
  for (const char* f : {"metamesh.ply", "morph_0.ply", "morph_1.ply"}) {
    const Run info = topomap("info --json '" + (dir / f).string() + "'");
    BOOST_TEST_REQUIRE(info.code == 0, f << ": " << info.err);
    const auto ij = nlohmann::json::parse(info.out);
    BOOST_TEST(ij["genus"].get<int>() == 1, f);
    BOOST_TEST(ij["boundaries"].get<int>() == 0, f);
    BOOST_TEST(ij["vertices"] == j["metamesh"]["vertices"], f);
  }
  const std::string ply = slurp(dir / "metamesh.ply");
  BOOST_TEST(ply.find("property double x2") != std::string::npos);
  BOOST_TEST(ply.find("property uchar red") != std::string::npos);
  // verify re-checks the outputs; a meta-vertex moved off the target surface is caught.
  const Run ok = topomap("verify '" + dir.string() + "'");
  BOOST_TEST(ok.code == 0, ok.out << ok.err);
  BOOST_TEST(ok.out.find("verified") != std::string::npos);
  BOOST_TEST(ok.out.find("ok    the reported distortion recomputed from the meta-mesh") != std::string::npos, ok.out);
  // The report carries the distortion block and says what the relaxation did.
  for (const char* m : {"symmetric_dirichlet", "conformal", "area"})
    for (const char* s : {"mean", "p95", "max"}) BOOST_TEST(j["distortion"][m].contains(s), m << " " << s);
  BOOST_TEST(j["distortion"]["symmetric_dirichlet"]["mean"].get<double>() >= 1.0);
  BOOST_TEST(j["metamesh"]["ratio_to_inputs"].get<double>() > 0);
  BOOST_TEST(j["relaxation"]["requested"].get<bool>());
  BOOST_TEST(!j["relaxation"]["status"].get<std::string>().empty());
  {  // a reported distortion that the meta-mesh does not bear out is caught
    nlohmann::json tampered = j;
    tampered["distortion"]["symmetric_dirichlet"]["mean"] = j["distortion"]["symmetric_dirichlet"]["mean"].get<double>() * 0.5;
    std::ofstream(dir / "report.json") << tampered.dump(1);
    const Run lie = topomap("verify '" + dir.string() + "'");
    BOOST_TEST(lie.code == 1);
    BOOST_TEST(lie.out.find("FAIL  the reported distortion") != std::string::npos, lie.out);
    std::ofstream(dir / "report.json") << j.dump(1);
  }
  const std::size_t body = ply.find("end_header\n") + 11;
  const std::size_t eol = ply.find('\n', body);
  std::istringstream first(ply.substr(body, eol - body));
  double x, y, z, x2, y2, z2;
  first >> x >> y >> z >> x2 >> y2 >> z2;
  std::ostringstream moved;
  moved.precision(17);
  moved << x << ' ' << y << ' ' << z << ' ' << x2 + 0.5 << ' ' << y2 << ' ' << z2 << " 0 0 0";
  std::ofstream(dir / "metamesh.ply") << ply.substr(0, body) << moved.str() << ply.substr(eol);
  const Run bad = topomap("verify '" + dir.string() + "'");
  BOOST_TEST(bad.code == 1);
  BOOST_TEST(bad.out.find("FAIL  every meta-vertex on the target") != std::string::npos, bad.out);
  BOOST_TEST(topomap("verify '" + (dir / "nothing").string() + "'").code == 1);
  fs::remove_all(dir);
}

// A written map tampered so that every meta-vertex still lies on its surface and every input
// vertex is still a meta-vertex, but the lifted meta-mesh folds: verify must say NOT verified.
BOOST_AUTO_TEST_CASE(verify_catches_folded_maps, *boost::unit_test::label("quick")) {
  const fs::path dir = fs::temp_directory_path() / ("topomap_fold_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  {  // a torus symmetric under z -> -z (its rings at angles 2 pi k / 8), so a reflected map stays on it
    std::ofstream off(dir / "torus.off");
    off.precision(17);
    const int nu = 12, nv = 8;
    off << "OFF\n" << nu * nv << ' ' << 2 * nu * nv << " 0\n";
    const double pi = 3.14159265358979323846;
    const double ring_z[8] = {0, 0.5 * std::sqrt(2.0), 1, 0.5 * std::sqrt(2.0), 0, -0.5 * std::sqrt(2.0), -1, -0.5 * std::sqrt(2.0)};
    const double ring_r[8] = {1, 0.5 * std::sqrt(2.0), 0, -0.5 * std::sqrt(2.0), -1, -0.5 * std::sqrt(2.0), 0, 0.5 * std::sqrt(2.0)};
    for (int i = 0; i < nu; ++i)
      for (int k = 0; k < nv; ++k) {
        const double rr = 2 + 0.7 * ring_r[k];
        off << rr * std::cos(2 * pi * i / nu) << ' ' << rr * std::sin(2 * pi * i / nu) << ' ' << 0.7 * ring_z[k] << '\n';
      }
    for (int i = 0; i < nu; ++i)
      for (int k = 0; k < nv; ++k) {
        const int a = i * nv + k, b = ((i + 1) % nu) * nv + k, c = ((i + 1) % nu) * nv + (k + 1) % nv, d = i * nv + (k + 1) % nv;
        off << "3 " << a << ' ' << b << ' ' << c << "\n3 " << a << ' ' << c << ' ' << d << '\n';
      }
  }
  const fs::path out = dir / "map";
  const Run r = topomap("map '" + (dir / "torus.off").string() + "' '" + (dir / "torus.off").string() + "' -o '" + out.string() + "'");
  BOOST_TEST_REQUIRE(r.code == 0, r.err);
  const Run ok = topomap("verify '" + out.string() + "'");
  BOOST_TEST_REQUIRE(ok.code == 0, ok.out);
  BOOST_TEST(ok.out.find("ok    the meta-mesh covers the source once") != std::string::npos, ok.out);
  BOOST_TEST(ok.out.find("ok    the meta-mesh covers the target once") != std::string::npos, ok.out);
  // The meta-mesh's vertices (both positions) and faces, as written.
  const std::string ply = slurp(out / "metamesh.ply");
  const std::size_t body = ply.find("end_header\n") + 11;
  std::istringstream in(ply.substr(body));
  const std::size_t n = header_count(ply, "element vertex "), m = header_count(ply, "element face ");
  std::vector<std::array<double, 6>> xyz(n);
  std::vector<std::array<int, 3>> rgb(n);
  for (std::size_t v = 0; v < n; ++v) {
    for (double& c : xyz[v]) in >> c;
    for (int& c : rgb[v]) in >> c;
  }
  std::string faces((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::istringstream fin(faces);
  std::vector<std::array<std::size_t, 3>> tri(m);
  for (auto& t : tri) {
    std::size_t k;
    fin >> k >> t[0] >> t[1] >> t[2];
  }
  auto verify_tampered = [&](const std::vector<std::array<double, 6>>& p, const std::string& what) {
    std::ofstream o(out / "metamesh.ply");
    o << ply.substr(0, body);
    o.precision(17);
    for (std::size_t v = 0; v < n; ++v)
      o << p[v][0] << ' ' << p[v][1] << ' ' << p[v][2] << ' ' << p[v][3] << ' ' << p[v][4] << ' ' << p[v][5] << ' ' << rgb[v][0] << ' '
        << rgb[v][1] << ' ' << rgb[v][2] << '\n';
    o << faces.substr(faces.find_first_not_of('\n'));
    o.close();
    const Run v = topomap("verify '" + out.string() + "'");
    BOOST_TEST(v.code == 1, what << ": " << v.out);
    BOOST_TEST(v.out.find("NOT verified") != std::string::npos, what);
    BOOST_TEST(v.out.find("FAIL  the meta-mesh covers the target once") != std::string::npos, what << ": " << v.out);
    BOOST_TEST(v.out.find("ok    every meta-vertex on the target") != std::string::npos, what << ": " << v.out);
  };
  {  // two adjacent meta-vertices swap their images
    auto p = xyz;
    for (int c = 3; c < 6; ++c) std::swap(p[tri[0][0]][c], p[tri[0][1]][c]);
    verify_tampered(p, "swap");
  }
  {  // the map followed by the reflection z -> -z: every image still on the torus, orientation reversed
    auto p = xyz;
    for (auto& v : p) v[5] = -v[5];
    verify_tampered(p, "reflect");
  }
  {  // one meta-vertex's image shifted along the surface onto another, far away
    auto p = xyz;
    const std::size_t from = tri[0][0], to = tri[m / 2][0];
    for (int c = 3; c < 6; ++c) p[from][c] = p[to][c];
    verify_tampered(p, "shift");
  }
  fs::remove_all(dir);
}

BOOST_AUTO_TEST_CASE(map_homology_requests_and_preview) {
  const fs::path dir = fs::temp_directory_path() / ("topomap_map_h_" + std::to_string(::getpid()));
  const std::string out = " -o '" + dir.string() + "'";
  // (a, b) -> (a^-1, b^-1): two quarter turns, found by the search; preview writes the report only.
  const Run r = topomap("map " + data("torus.off") + " " + data("torus.off") + " --preview --homology '[[-1,0],[0,-1]]'" + out);
  BOOST_TEST_REQUIRE(r.code == 0, r.err);
  const auto j = nlohmann::json::parse(slurp(dir / "report.json"));
  BOOST_TEST(j["rotate"].get<int>() == 2);
  BOOST_TEST(j["preview"].get<bool>());
  BOOST_TEST(!fs::exists(dir / "metamesh.ply"));
  BOOST_TEST(fs::exists(dir / "target_colored.ply"));
  BOOST_TEST(j["correspondence"]["located"] == j["correspondence"]["target_vertices"]);
  BOOST_TEST(lines(slurp(dir / "correspondence.csv")) == j["correspondence"]["located"].get<std::size_t>() + 1);
  fs::remove_all(dir);
}

// A mesh mapped onto itself with the identity class carries its own vertex colours over exactly.
BOOST_AUTO_TEST_CASE(map_transfers_the_source_colours) {
  const fs::path dir = fs::temp_directory_path() / ("topomap_map_c_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  // torus.off with a colour per vertex (COFF).
  std::istringstream in(slurp(fs::path(TOPOMAP_DATA_DIR) / "torus.off"));
  std::string header;
  std::size_t nv = 0, nf = 0, ne = 0;
  in >> header >> nv >> nf >> ne;
  std::ostringstream coff;
  coff.precision(17);
  coff << "COFF\n" << nv << ' ' << nf << " 0\n";
  std::vector<std::array<int, 3>> colours;
  for (std::size_t v = 0; v < nv; ++v) {
    double x, y, z;
    in >> x >> y >> z;
    colours.push_back({static_cast<int>(v * 37 % 256), static_cast<int>(v * 101 % 256), static_cast<int>(v * 7 % 256)});
    coff << x << ' ' << y << ' ' << z << ' ' << colours.back()[0] << ' ' << colours.back()[1] << ' ' << colours.back()[2] << " 255\n";
  }
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) coff << line << '\n';
  const fs::path src = dir / "coloured_torus.off";
  std::ofstream(src) << coff.str();
  const Run r = topomap("map '" + src.string() + "' '" + src.string() + "' --morph 0.5 -o '" + (dir / "out").string() + "'");
  BOOST_TEST_REQUIRE(r.code == 0, r.err);
  const auto j = nlohmann::json::parse(slurp(dir / "out" / "report.json"));
  BOOST_TEST(j["transfer"].get<std::string>() == "source vertex colours");
  std::istringstream ply(slurp(dir / "out" / "transfer.ply"));
  for (std::string line; std::getline(ply, line) && line != "end_header";) {
  }
  std::size_t same = 0;
  for (std::size_t v = 0; v < nv; ++v) {
    double x, y, z;
    int cr, cg, cb;
    ply >> x >> y >> z >> cr >> cg >> cb;
    same += cr == colours[v][0] && cg == colours[v][1] && cb == colours[v][2];
  }
  BOOST_TEST(same == nv);
  fs::remove_all(dir);
}

BOOST_AUTO_TEST_CASE(map_homotopy_auto_lists_its_candidates_and_verifies) {
  const fs::path dir = fs::temp_directory_path() / ("topomap_map_auto_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const Run r = topomap("map " + data("bumpy_torus.off") + " " + data("torus.off") + " --homotopy auto --morph 0.5 -o '" + dir.string() + "'");
  BOOST_TEST_REQUIRE(r.code == 0, r.err);
  const auto j = nlohmann::json::parse(slurp(dir / "report.json"));
  BOOST_TEST(j["homotopy"]["mode"].get<std::string>() == "auto");
  BOOST_TEST(j["homotopy"]["candidates"].size() >= 2u);
  const std::size_t chosen = j["homotopy"]["chosen"].get<std::size_t>();
  BOOST_TEST((j["homotopy"]["candidates"][chosen]["homology_matrix"] == j["homology_matrix_measured"]));
  for (const auto& c : j["homotopy"]["candidates"])  // the chosen class has the least energy
    BOOST_TEST(c["energy"].get<double>() >= j["homotopy"]["candidates"][chosen]["energy"].get<double>());
  BOOST_TEST(j["certificate"]["valid"].get<bool>());
  BOOST_TEST(j["relaxation"]["relaxed"].get<bool>());
  const Run v = topomap("verify '" + dir.string() + "'");
  BOOST_TEST(v.code == 0, v.out);
  fs::remove_all(dir);
}

// Genus 2: the target's base is searched for; every candidate names its base and rotation, and
// mapping again from the best one not carried by the pose (--target-base, --rotate) gives the
// same class, reported in the default bases' coordinates.
BOOST_AUTO_TEST_CASE(map_homotopy_auto_on_genus_two_names_its_base) {
  const fs::path dir = fs::temp_directory_path() / ("topomap_map_auto2_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  auto external = [](const std::string& rel) { return "'" + (fs::path(TOPOMAP_EXTERNAL_DATA_DIR) / rel).string() + "'"; };
  const Run r = topomap("map " + data("double_torus.off") + " " + external("eight.off") + " --homotopy auto --morph 0.5 -o '" + dir.string() + "'");
  BOOST_TEST_REQUIRE(r.code == 0, r.err);
  const auto j = nlohmann::json::parse(slurp(dir / "report.json"));
  BOOST_TEST_REQUIRE(j["homotopy"]["candidates"].size() >= 4u);
  const auto& chosen = j["homotopy"]["candidates"][j["homotopy"]["chosen"].get<std::size_t>()];
  BOOST_TEST((chosen["homology_matrix"] == j["homology_matrix_measured"]));
  for (const auto& c : j["homotopy"]["candidates"]) BOOST_TEST((c.contains("target_base") && c.contains("rotate")));
  BOOST_TEST(j["certificate"]["valid"].get<bool>());
  const Run v = topomap("verify '" + dir.string() + "'");
  BOOST_TEST(v.code == 0, v.out);
  nlohmann::json plain;
  for (const auto& c : j["homotopy"]["candidates"])
    if (!c.contains("carried_by_pose")) {
      plain = c;
      break;
    }
  BOOST_TEST_REQUIRE(!plain.is_null());
  const fs::path again = dir / "again";
  const Run a = topomap("map " + data("double_torus.off") + " " + external("eight.off") + " --target-base " + std::to_string(plain["target_base"].get<long>()) +
                        " --rotate " + std::to_string(plain["rotate"].get<int>()) + " --morph 0.5 -o '" + again.string() + "'");
  BOOST_TEST_REQUIRE(a.code == 0, a.err);
  const auto k = nlohmann::json::parse(slurp(again / "report.json"));
  BOOST_TEST((k["homology_matrix_measured"] == plain["homology_matrix"]));
  BOOST_TEST(k["certificate"]["valid"].get<bool>());
  fs::remove_all(dir);
}

BOOST_AUTO_TEST_CASE(map_refuses_with_one_line, *boost::unit_test::label("quick")) {
  const std::string out = " -o '" + (fs::temp_directory_path() / "topomap_map_refused").string() + "'";
  auto one_error = [](const Run& r) { return r.code == 1 && r.err.find("topomap: error: ") == r.err.rfind("topomap: error: ") && lines(r.err) == 1; };
  const Run genus = topomap("map " + data("torus.off") + " " + data("double_torus.off") + out);
  BOOST_TEST(one_error(genus), genus.err);
  BOOST_TEST(genus.err.find("genus") != std::string::npos);
  BOOST_TEST(one_error(topomap("map " + data("edge_cases/open_square.off") + " " + data("torus.off") + out)));
  BOOST_TEST(one_error(topomap("map " + data("bad/moebius.off") + " " + data("torus.off") + out)));
  BOOST_TEST(one_error(topomap("map " + data("torus.off") + " " + data("torus.off") + " --rotate 4" + out)));
  BOOST_TEST(one_error(topomap("map " + data("torus.off") + " " + data("torus.off") + " --homology '[[1,1],[1,1]]'" + out)));
  BOOST_TEST(one_error(topomap("map " + data("torus.off") + " " + data("torus.off") + " --homology '[[1,0,0],[0,1,0]]'" + out)));
  BOOST_TEST(one_error(topomap("map " + data("torus.off") + " " + data("torus.off") + " --homology 'x'" + out)));
  BOOST_TEST(topomap("map " + data("torus.off") + " " + data("torus.off") + " --morph 2" + out).code == 2);
  // --homotopy: one mode, and it chooses the class alone
  auto usage = [](const Run& r) { return r.code == 2 && r.err.rfind("topomap: usage error: ", 0) == 0 && r.err.find("topomap:", 1) == std::string::npos; };
  BOOST_TEST(usage(topomap("map " + data("torus.off") + " " + data("torus.off") + " --homotopy best" + out)));
  BOOST_TEST(usage(topomap("map " + data("torus.off") + " " + data("torus.off") + " --homotopy auto --homology '[[1,0],[0,1]]'" + out)));
  BOOST_TEST(usage(topomap("map " + data("torus.off") + " " + data("torus.off") + " --homotopy auto --rotate 1" + out)));
  BOOST_TEST(usage(topomap("map " + data("torus.off") + " " + data("torus.off") + " --homotopy auto --no-relax" + out)));
  BOOST_TEST(usage(topomap("map " + data("torus.off") + " " + data("torus.off") + " --relax --no-relax" + out)));
  BOOST_TEST(usage(topomap("map " + data("torus.off") + " " + data("torus.off") + " --target-base 3 --homotopy auto" + out)));
  BOOST_TEST(usage(topomap("map " + data("torus.off") + " " + data("torus.off") + " --target-base x" + out)));
  BOOST_TEST(one_error(topomap("map " + data("torus.off") + " " + data("torus.off") + " --target-base 999999" + out)));
  BOOST_TEST(topomap("map " + data("torus.off") + " " + data("torus.off")).code == 2);
}

namespace {
}  // namespace

// Closed genus 0 with no feature file: mapped on the sphere, certified and verified, with or
// without relaxing the map (--no-relax: the evened sphere embeddings only turned into place).
BOOST_AUTO_TEST_CASE(map_genus_zero_without_features_on_the_sphere) {
  const fs::path dir = fs::temp_directory_path() / ("topomap_sphere_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const Run r = topomap("map " + external("cow.off") + " " + external("bull.off") + " --morph 0.5 -o '" + dir.string() + "'");
  BOOST_TEST_REQUIRE(r.code == 0, r.err);
  const auto j = nlohmann::json::parse(slurp(dir / "report.json"));
  BOOST_TEST(j["genus"].get<int>() == 0);
  BOOST_TEST(j["certificate"]["valid"].get<bool>());
  BOOST_TEST(j["certificate"]["contains_every_vertex"].get<bool>());
  BOOST_TEST(j["metamesh"]["euler_characteristic"].get<int>() == 2);
  BOOST_TEST(j["relaxation"]["relaxed"].get<bool>());
  BOOST_TEST(j["relaxation"]["energy_relaxed"].get<double>() <= j["relaxation"]["energy_raw"].get<double>());
  const double relaxed = j["distortion"]["symmetric_dirichlet"]["mean"].get<double>();
  BOOST_TEST(relaxed < 20.0);  // measured 4.9 (the eight-curve feature map of this pair: about 750)
  const Run v = topomap("verify '" + dir.string() + "'");
  BOOST_TEST(v.code == 0, v.out << v.err);
  const fs::path raw_dir = dir / "raw";
  const Run raw = topomap("map " + external("cow.off") + " " + external("bull.off") + " --no-relax -o '" + raw_dir.string() + "'");
  BOOST_TEST_REQUIRE(raw.code == 0, raw.err);
  const auto jr = nlohmann::json::parse(slurp(raw_dir / "report.json"));
  BOOST_TEST(jr["certificate"]["valid"].get<bool>());
  BOOST_TEST(!jr["relaxation"]["relaxed"].get<bool>());
  BOOST_TEST(jr["distortion"]["symmetric_dirichlet"]["mean"].get<double>() < 20.0);
  fs::remove_all(dir);
}

BOOST_AUTO_TEST_CASE(map_with_features_aligns_them_and_verifies) {
  const fs::path dir = fs::temp_directory_path() / ("topomap_features_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const Run r = topomap("map " + external("cow.off") + " " + external("bull.off") + " --features " + data("features/cow_bull.json") +
                        " --morph 0,1 -o '" + dir.string() + "'");
  BOOST_TEST_REQUIRE(r.code == 0, r.err);
  BOOST_TEST(r.out.find("every feature aligned") != std::string::npos);
  const auto j = nlohmann::json::parse(slurp(dir / "report.json"));
  BOOST_TEST(j["features"].get<int>() == 8);
  BOOST_TEST(j["feature_curves"].get<int>() == 8);
  BOOST_TEST(j["point_features"].get<int>() == 0);
  BOOST_TEST(j["genus_after_features"].get<int>() == 7);  // g' = 2g + n - 1 with n = 8 curves (Table 1's 0 -> 7)
  BOOST_TEST(j["genus_after_features_measured"]["source"].get<int>() == 7);
  BOOST_TEST(j["genus_after_features_measured"]["target"].get<int>() == 7);
  BOOST_TEST(j["certificate"]["features_aligned"].get<bool>());
  BOOST_TEST(j["certificate"]["valid"].get<bool>());
  BOOST_TEST(j["metamesh"]["euler_characteristic"].get<int>() == 2);
  for (const auto& f : j["feature_curves_list"]) BOOST_TEST(f["aligned"].get<bool>());
  // Relaxed in the cut disk by default, the chord energy lowered and the report saying so.
  BOOST_TEST(j["relaxation"]["requested"].get<bool>());
  BOOST_TEST(j["relaxation"]["relaxed"].get<bool>(), j["relaxation"]["status"]);
  BOOST_TEST(j["relaxation"]["energy_relaxed"].get<double>() < j["relaxation"]["energy_raw"].get<double>());
  BOOST_TEST(j["distortion"]["symmetric_dirichlet"]["mean"].get<double>() < 100.0);  // 754 raw, 18 relaxed
  const Run v = topomap("verify '" + dir.string() + "'");
  BOOST_TEST(v.code == 0, v.out << v.err);
  BOOST_TEST(v.out.find("every feature curve vertex lands on its partner curve") != std::string::npos);
  // An open pair (one boundary each): the meta-mesh keeps one boundary loop.
  const fs::path open_dir = dir / "faces";
  const Run o = topomap("map " + external("mannequin-devil.off") + " " + external("nefertiti.off") + " --features " +
                        data("features/devil_nefertiti.json") + " -o '" + open_dir.string() + "'");
  BOOST_TEST_REQUIRE(o.code == 0, o.err);
  const auto jo = nlohmann::json::parse(slurp(open_dir / "report.json"));
  BOOST_TEST(jo["boundary_loops"].get<int>() == 1);
  BOOST_TEST(jo["point_features"].get<int>() == 1);  // the nose tip
  BOOST_TEST(jo["genus_after_features"].get<int>() == 3);  // 3 curves + 1 boundary - 1
  BOOST_TEST(jo["certificate"]["metamesh_manifold_with_boundary"].get<bool>());
  BOOST_TEST(jo["metamesh"]["euler_characteristic"].get<int>() == 1);
  const Run ov = topomap("verify '" + open_dir.string() + "'");
  BOOST_TEST(ov.code == 0, ov.out << ov.err);
  // A genus-1 pair with two features: the basis kept clear of them, f* measured as predicted.
  const fs::path torus_dir = dir / "torus";
  const Run t = topomap("map " + data("torus.off") + " " + external("elk.off") + " --features " + data("features/torus_elk.json") +
                        " -o '" + torus_dir.string() + "'");
  BOOST_TEST_REQUIRE(t.code == 0, t.err);
  const auto jt = nlohmann::json::parse(slurp(torus_dir / "report.json"));
  BOOST_TEST(jt["genus"].get<int>() == 1);
  BOOST_TEST(jt["genus_after_features"].get<int>() == 3);
  BOOST_TEST((jt["homology_matrix_measured"] == jt["homology_matrix"]));
  BOOST_TEST(jt["metamesh"]["euler_characteristic"].get<int>() == 0);
  BOOST_TEST(jt["certificate"]["valid"].get<bool>());
  BOOST_TEST(topomap("verify '" + torus_dir.string() + "'").code == 0);
  // tau with the features: a quarter turn of the target's polygon, another class, still every
  // feature aligned and verified; basis choices are refused as usage errors.
  const fs::path turned_dir = dir / "turned";
  const Run turned = topomap("map " + data("torus.off") + " " + external("elk.off") + " --features " + data("features/torus_elk.json") +
                             " --rotate 1 -o '" + turned_dir.string() + "'");
  BOOST_TEST_REQUIRE(turned.code == 0, turned.err);
  const auto jr = nlohmann::json::parse(slurp(turned_dir / "report.json"));
  BOOST_TEST(jr["rotate"].get<int>() == 1);
  BOOST_TEST((jr["homology_matrix_measured"] == jr["homology_matrix"]));
  BOOST_TEST((jr["homology_matrix"] != jt["homology_matrix"]));
  BOOST_TEST(jr["certificate"]["valid"].get<bool>());
  BOOST_TEST(topomap("verify '" + turned_dir.string() + "'").code == 0);
  // Basis choices and --homology with features: the class asked for, measured, verified (the
  // second one deeper in the bases' enumeration: the search doubles while it is not found).
  for (const std::string wanted : {"[[2,1],[1,1]]", "[[5,2],[2,1]]"}) {
    const fs::path asked_dir = dir / ("asked" + wanted.substr(2, 1));
    const Run asked = topomap("map " + data("torus.off") + " " + external("elk.off") + " --features " + data("features/torus_elk.json") +
                              " --homology '" + wanted + "' -o '" + asked_dir.string() + "'");
    BOOST_TEST_REQUIRE(asked.code == 0, wanted << ": " << asked.err);
    const auto ja = nlohmann::json::parse(slurp(asked_dir / "report.json"));
    BOOST_TEST((ja["homology_matrix_measured"] == nlohmann::json::parse(wanted)));
    BOOST_TEST(ja["certificate"]["homology_matches_request"].get<bool>());
    BOOST_TEST(ja["certificate"]["features_aligned"].get<bool>());
    BOOST_TEST(ja["certificate"]["valid"].get<bool>());
    BOOST_TEST(topomap("verify '" + asked_dir.string() + "'").code == 0);
  }
  const fs::path basis_dir = dir / "b";
  const Run basis = topomap("map " + data("torus.off") + " " + external("elk.off") + " --features " + data("features/torus_elk.json") +
                            " --target-basis 2 -o '" + basis_dir.string() + "'");
  BOOST_TEST_REQUIRE(basis.code == 0, basis.err);
  const auto jb = nlohmann::json::parse(slurp(basis_dir / "report.json"));
  BOOST_TEST(jb["target_basis"].get<int>() == 2);
  BOOST_TEST((jb["homology_matrix_measured"] == jb["homology_matrix"]));
  BOOST_TEST((jb["homology_matrix"] != jt["homology_matrix"]));
  BOOST_TEST(topomap("verify '" + basis_dir.string() + "'").code == 0);
  // A class outside the search: one line naming what chooses among the classes inside it.
  const Run far = topomap("map " + data("torus.off") + " " + external("elk.off") + " --features " + data("features/torus_elk.json") +
                          " --homology '[[1,7],[0,1]]' -o '" + (dir / "far").string() + "'");
  BOOST_TEST(far.code == 1);
  BOOST_TEST(far.err.find("--source-basis, --target-basis and --rotate choose") != std::string::npos, far.err);
  BOOST_TEST(!fs::exists(dir / "far" / "report.json"));
  // The quick look works with features too: every target vertex located, no meta-mesh.
  const fs::path preview = dir / "preview";
  const Run p = topomap("map " + external("cow.off") + " " + external("bull.off") + " --features " + data("features/cow_bull.json") +
                        " --preview -o '" + preview.string() + "'");
  BOOST_TEST_REQUIRE(p.code == 0, p.err);
  const auto jp = nlohmann::json::parse(slurp(preview / "report.json"));
  BOOST_TEST((jp["correspondence"]["located"] == jp["correspondence"]["target_vertices"]));
  BOOST_TEST(!fs::exists(preview / "metamesh.ply"));
  fs::remove_all(dir);
}

// Point features alone on closed genus 0 (one is enough): mapped on the sphere with the points
// pinned, relaxed, certified and verified; each point a meta-vertex on both partners.
BOOST_AUTO_TEST_CASE(map_with_only_point_features_on_the_sphere) {
  const fs::path dir = fs::temp_directory_path() / ("topomap_points_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path one = dir / "one.json", two = dir / "two.json";
  std::ofstream(one) << R"({"features": [{"name": "north", "source": {"vertices": [0]}, "target": {"vertices": [10]}}]})";
  std::ofstream(two) << R"({"features": [{"name": "north", "source": {"vertices": [0]}, "target": {"vertices": [10]}},
                                          {"name": "east", "source": {"points": [[0, 10, 0]]}, "target": {"points": [[10, 0, 0]]}}]})";
  for (const fs::path& f : {one, two}) {
    const fs::path out = dir / f.stem();
    const Run r = topomap("map " + external("sphere966.off") + " " + external("sphere966.off") + " --features '" + f.string() + "' -o '" + out.string() + "'");
    BOOST_TEST_REQUIRE(r.code == 0, r.err);
    BOOST_TEST(r.out.find("every feature aligned") != std::string::npos);
    const auto j = nlohmann::json::parse(slurp(out / "report.json"));
    BOOST_TEST(j["point_features"].get<int>() == (f == one ? 1 : 2));
    BOOST_TEST(j["feature_curves"].get<int>() == 0);
    BOOST_TEST(j["genus_after_features"].get<int>() == 0);
    BOOST_TEST(j["relaxation"]["relaxed"].get<bool>());
    BOOST_TEST(j["certificate"]["features_aligned"].get<bool>());
    BOOST_TEST(j["certificate"]["valid"].get<bool>());
    BOOST_TEST(j["metamesh"]["euler_characteristic"].get<int>() == 2);
    BOOST_TEST(j["distortion"]["symmetric_dirichlet"]["mean"].get<double>() < 3.0);
    const Run v = topomap("verify '" + out.string() + "'");
    BOOST_TEST(v.code == 0, v.out << v.err);
  }
  fs::remove_all(dir);
}

// A closed feature curve (its list ends at its first vertex again): the torus onto itself with
// the ring round vertex 0 and a point. The report lists it closed, as the file gave it, and
// verify checks every vertex of the loop lands on its partner.
BOOST_AUTO_TEST_CASE(map_with_a_closed_feature_curve_verifies, *boost::unit_test::label("quick")) {
  const fs::path dir = fs::temp_directory_path() / ("topomap_closed_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path f = dir / "closed.json";
  std::ofstream(f) << R"({"features": [{"name": "ring", "source": {"vertices": [1758, 1761, 1763, 2010, 2011, 2143, 1758]},
                                                            "target": {"vertices": [1758, 1761, 1763, 2010, 2011, 2143, 1758]}},
                                          {"name": "far", "source": {"vertices": [1333]}, "target": {"vertices": [1333]}}]})";
  const Run r = topomap("map " + data("torus.off") + " " + data("torus.off") + " --features '" + f.string() + "' -o '" + (dir / "out").string() + "'");
  BOOST_TEST_REQUIRE(r.code == 0, r.err);
  BOOST_TEST(r.out.find("every feature aligned") != std::string::npos, r.out);
  const auto j = nlohmann::json::parse(slurp(dir / "out" / "report.json"));
  BOOST_TEST(j["certificate"]["valid"].get<bool>());
  BOOST_TEST(j["feature_curves_list"][0]["closed"].get<bool>());
  BOOST_TEST(j["feature_curves_list"][0]["source_vertices"].size() == 7u);
  BOOST_TEST(j["feature_curves_list"][0]["source_vertices"][0] == j["feature_curves_list"][0]["source_vertices"][6]);
  BOOST_TEST(!j["feature_curves_list"][1]["closed"].get<bool>());
  BOOST_TEST(j["refinements"].get<int>() >= 0);
  const Run v = topomap("verify '" + (dir / "out").string() + "'");
  BOOST_TEST(v.code == 0, v.out << v.err);
  BOOST_TEST(v.out.find("every feature curve vertex lands on its partner curve (16 vertices, 0 off)") != std::string::npos, v.out);
  fs::remove_all(dir);
}

// Surfaces with boundary need no feature file: a disc onto itself (its boundary's start on the
// target searched for: the identity is found) and head.off's three boundaries paired by a file
// with only a "boundaries" list.
BOOST_AUTO_TEST_CASE(map_open_surfaces_without_feature_curves) {
  const fs::path dir = fs::temp_directory_path() / ("topomap_open_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const Run r = topomap("map " + external("nefertiti.off") + " " + external("nefertiti.off") + " -o '" + (dir / "disc").string() + "'");
  BOOST_TEST_REQUIRE(r.code == 0, r.err);
  const auto j = nlohmann::json::parse(slurp(dir / "disc" / "report.json"));
  BOOST_TEST(j["certificate"]["valid"].get<bool>());
  BOOST_TEST(j["certificate"]["metamesh_manifold_with_boundary"].get<bool>());
  BOOST_TEST(j["features"].get<int>() == 0);
  BOOST_TEST(j["boundaries_aligned"].size() == 1u);
  BOOST_TEST(j["boundary_start"]["energies"].size() >= 8u);
  BOOST_TEST(j["distortion"]["symmetric_dirichlet"]["mean"].get<double>() < 1.001);  // the identity
  BOOST_TEST(topomap("verify '" + (dir / "disc").string() + "'").code == 0);
  const fs::path rims = dir / "rims.json";
  std::ofstream(rims) << R"({"features": [], "boundaries": [{"name": "neck", "source": {"vertices": [18]}, "target": {"vertices": [18]}},
    {"name": "eye", "source": {"vertices": [397]}, "target": {"vertices": [488]}}, {"name": "other eye", "source": {"vertices": [488]}, "target": {"vertices": [397]}}]})";
  const Run h = topomap("map " + external("head.off") + " " + external("head.off") + " --features '" + rims.string() + "' -o '" + (dir / "head").string() + "'");
  BOOST_TEST_REQUIRE(h.code == 0, h.err);
  const auto jh = nlohmann::json::parse(slurp(dir / "head" / "report.json"));
  BOOST_TEST(jh["boundary_loops"].get<int>() == 3);
  BOOST_TEST(jh["metamesh"]["euler_characteristic"].get<int>() == -1);
  for (const auto& a : jh["boundaries_aligned"]) BOOST_TEST(a.get<bool>());
  BOOST_TEST(topomap("verify '" + (dir / "head").string() + "'").code == 0);
  // Three boundaries and no file: which loop goes where is the user's to say.
  const Run none = topomap("map " + external("head.off") + " " + external("head.off") + " -o '" + (dir / "none").string() + "'");
  BOOST_TEST(none.code == 1);
  BOOST_TEST(lines(none.err) == 1u, none.err);
  BOOST_TEST(none.err.find("\"boundaries\" list") != std::string::npos, none.err);
  fs::remove_all(dir);
}

BOOST_AUTO_TEST_CASE(bad_feature_files_exit_1_naming_the_curve, *boost::unit_test::label("quick")) {
  const fs::path dir = fs::temp_directory_path() / ("topomap_badfeatures_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  auto run_with = [&](const std::string& json, const std::string& source = "cow.off", const std::string& target = "bull.off") {
    const fs::path f = dir / "f.json";
    std::ofstream(f) << json;
    return topomap("map " + external(source) + " " + external(target) + " --features '" + f.string() + "' -o '" + (dir / "out").string() + "'");
  };
  struct Case {
    const char* json;
    const char* message;
  };
  const Case cases[] = {
      {"{", "not valid JSON"},
      {R"({"features": [{"name": "a", "source": {"vertices": [1, 2]}}]})", "unequal numbers of curves"},
      {R"({"features": [{"name": "gap", "source": {"vertices": [0, 2000]}, "target": {"vertices": [0]}}]})", "feature 1 ('gap') (source) is not an edge path"},
      {R"({"features": [{"name": "far", "source": {"points": [[5, 5, 5]]}, "target": {"vertices": [0]}}]})", "from the surface"},
      {R"({"features": [{"name": "big", "source": {"vertices": [99999]}, "target": {"vertices": [0]}}]})", "vertex 99999 is not a vertex of the mesh"},
      {R"({"features": [{"name": "one", "source": {"vertices": [5, 7]}, "target": {"points": [[-0.328926, 0.119837, 0.0891343], [-0.330385, 0.0996919, 0.138198]]}}]})",
       "a point will do"},
      {R"({"features": [{"name": "p", "source": {"vertices": [5]}, "target": {"vertices": [5]}}, {"name": "q", "source": {"vertices": [5]}, "target": {"vertices": [9]}}]})",
       "touches or crosses feature 1 ('p')"},
      {R"({"features": [{"name": "eye", "source": {"vertices": [514, 499, 485, 486, 487, 501, 514]}, "target": {"vertices": [5]}},
                        {"name": "q", "source": {"vertices": [9]}, "target": {"vertices": [9]}}]})",
       "feature 1 ('eye') is a curve on the source but a point on the target"},
      {R"({"features": [{"name": "eye", "source": {"vertices": [514, 499, 514]}, "target": {"vertices": [5]}}]})",
       "feature 1 ('eye') (source) returns to vertex 514 after 2 vertices: a closed curve needs three at least"},
  };
  for (const Case& c : cases) {
    const Run r = run_with(c.json);
    BOOST_TEST(r.code == 1, c.json);
    BOOST_TEST(lines(r.err) == 1u, c.json << ": " << r.err);
    BOOST_TEST(r.err.find(c.message) != std::string::npos, c.json << ": " << r.err);
  }
  // A curve on the boundary of an open mesh; points far from the torus; options that do not apply.
  const Run rim = run_with(R"({"features": [{"name": "edge", "source": {"vertices": [571]}, "target": {"vertices": [0]}}]})",
                           "mannequin-devil.off", "nefertiti.off");
  BOOST_TEST(rim.code == 1);
  BOOST_TEST(rim.err.find("feature 1 ('edge') (target) is on a boundary of the surface") != std::string::npos, rim.err);
  const Run g1 = topomap("map " + data("torus.off") + " " + data("torus.off") + " --features " + data("features/cow_bull.json") + " -o '" +
                         (dir / "out").string() + "'");
  BOOST_TEST(g1.code == 1);
  BOOST_TEST(lines(g1.err) == 1u, g1.err);
  const Run rot = topomap("map " + external("cow.off") + " " + external("bull.off") + " --features " + data("features/cow_bull.json") +
                          " --rotate 1 -o '" + (dir / "out").string() + "'");
  BOOST_TEST(rot.code == 1);  // genus 0 has no polygon to turn: out of range, in one line
  BOOST_TEST(lines(rot.err) == 1u, rot.err);
  BOOST_TEST(rot.err.find("--rotate 1 is out of range") != std::string::npos, rot.err);
  // A curve closed on one side only.
  const Run half = run_with(R"({"features": [{"name": "eye", "source": {"vertices": [514, 499, 485, 486, 487, 501, 514]},
                                                              "target": {"vertices": [514, 499, 485, 486, 487, 501]}},
                                             {"name": "q", "source": {"vertices": [9]}, "target": {"vertices": [9]}}]})",
                            "cow.off", "cow.off");
  BOOST_TEST(half.code == 1);
  BOOST_TEST(lines(half.err) == 1u, half.err);
  BOOST_TEST(half.err.find("feature 1 ('eye') is a closed curve on the source but open on the target") != std::string::npos, half.err);
  fs::remove_all(dir);
}

// --landmarks: a bad file or a landmark that cannot be placed is one line naming the file and
// the landmark, exit 1; with --features it is a usage error; surfaces with boundary refuse it.
BOOST_AUTO_TEST_CASE(bad_landmark_files_exit_1_naming_the_landmark, *boost::unit_test::label("quick")) {
  const fs::path dir = fs::temp_directory_path() / ("topomap_badlandmarks_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path f = dir / "l.json";
  auto run_with = [&](const std::string& json, const std::string& extra = "") {
    std::ofstream(f) << json;
    return topomap("map " + data("torus.off") + " " + data("bumpy_torus.off") + " --landmarks '" + f.string() + "'" + extra + " -o '" +
                   (dir / "out").string() + "'");
  };
  struct Case {
    const char* json;
    const char* message;
  };
  const Case cases[] = {
      {"{", "not valid JSON"},
      {R"({"features": []})", "expected {\"landmarks\""},
      {R"({"landmarks": []})", "the landmark list is empty"},
      {R"({"landmarks": [{"name": "nose", "source": {"vertices": [1]}}]})", "landmark 1 ('nose') needs a \"source\" and a \"target\""},
      {R"({"landmarks": [{"source": {"vertices": [1, 2]}, "target": {"vertices": [3]}}]})", "landmark 1: a landmark is one vertex or one point per side"},
      {R"({"landmarks": [{"source": {"vertices": [1]}, "target": {"vertices": [3]}}, {"name": "ear", "source": {"vertices": [99999]}, "target": {"vertices": [3]}}]})",
       "landmark 2 ('ear') (source): vertex 99999 is not a vertex of the mesh"},
      {R"({"landmarks": [{"name": "far", "source": {"vertices": [1]}, "target": {"points": [[9, 9, 9]]}}]})", "landmark 1 ('far') (target): the point is"},
  };
  for (const Case& c : cases) {
    const Run r = run_with(c.json);
    BOOST_TEST(r.code == 1, c.json);
    BOOST_TEST(lines(r.err) == 1u, c.json << ": " << r.err);
    BOOST_TEST(r.err.find(f.string()) != std::string::npos, c.json << ": " << r.err);
    BOOST_TEST(r.err.find(c.message) != std::string::npos, c.json << ": " << r.err);
  }
  const std::string good = R"({"landmarks": [{"source": {"vertices": [1]}, "target": {"vertices": [3]}}]})";
  const Run both = run_with(good, " --features " + data("features/torus_elk.json"));
  BOOST_TEST(both.code == 2, both.err);
  BOOST_TEST(both.err.rfind("topomap: usage error: ", 0) == 0u, both.err);
  std::ofstream(f) << good;
  const Run open = topomap("map " + external("mannequin-devil.off") + " " + external("nefertiti.off") + " --landmarks '" + f.string() + "' -o '" +
                           (dir / "out").string() + "'");
  BOOST_TEST(open.code == 1, open.err);
  BOOST_TEST(lines(open.err) == 1u, open.err);
  BOOST_TEST(open.err.find("closed surfaces") != std::string::npos, open.err);
  fs::remove_all(dir);
}

// --landmarks with --homotopy auto: report.json lists each landmark with its error on the
// meta-mesh (over the target's diagonal) and every candidate's, names the file with its sha256,
// and verify accepts the map.
BOOST_AUTO_TEST_CASE(map_with_landmarks_reports_them_and_verifies) {
  const fs::path dir = fs::temp_directory_path() / ("topomap_landmarks_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path f = dir / "l.json";
  std::ofstream(f) << R"({"landmarks": [{"name": "a", "source": {"vertices": [0]}, "target": {"vertices": [0]}},
                                         {"name": "b", "source": {"vertices": [900]}, "target": {"vertices": [1500]}},
                                         {"source": {"vertices": [1800]}, "target": {"vertices": [2500]}}]})";
  const Run r = topomap("map " + data("torus.off") + " " + data("bumpy_torus.off") + " --homotopy auto --landmarks '" + f.string() +
                        "' --morph 0.5 -o '" + (dir / "out").string() + "'");
  BOOST_TEST_REQUIRE(r.code == 0, r.err);
  const auto j = nlohmann::json::parse(slurp(dir / "out" / "report.json"));
  BOOST_TEST_REQUIRE(j.contains("landmarks"));
  const auto& l = j["landmarks"];
  BOOST_TEST(l["count"].get<int>() == 3);
  BOOST_TEST(l["sha256"].get<std::string>().size() == 64u);
  BOOST_TEST_REQUIRE(l["list"].size() == 3u);
  BOOST_TEST(l["list"][1]["name"].get<std::string>() == "b");
  BOOST_TEST(l["list"][1]["target_vertex"].get<int>() == 1500);
  double sum = 0, worst = 0;
  for (const auto& x : l["list"]) {
    const double e = x["error"].get<double>();
    BOOST_TEST((e >= 0 && e < 1));
    sum += e;
    worst = std::max(worst, e);
  }
  BOOST_TEST(std::abs(l["error_mean"].get<double>() - sum / 3) < 1e-12);
  BOOST_TEST(l["error_max"].get<double>() == worst);
  for (const auto& c : j["homotopy"]["candidates"]) BOOST_TEST(c.contains("landmark_error"));
  BOOST_TEST(j["certificate"]["valid"].get<bool>());
  const Run v = topomap("verify '" + (dir / "out").string() + "'");
  BOOST_TEST(v.code == 0, v.out);
  BOOST_TEST(v.out.find("every landmark's error recomputed from the meta-mesh (3 of 3 agree)") != std::string::npos, v.out);
  // a landmark error that is not the meta-mesh's is caught
  auto tampered = j;
  tampered["landmarks"]["list"][2]["error"] = j["landmarks"]["list"][2]["error"].get<double>() + 1e-3;
  std::ofstream(dir / "out" / "report.json") << tampered.dump();
  const Run t = topomap("verify '" + (dir / "out").string() + "'");
  BOOST_TEST(t.code != 0, t.out);
  BOOST_TEST(t.out.find("(2 of 3 agree)") != std::string::npos, t.out);
  fs::remove_all(dir);
}

BOOST_AUTO_TEST_CASE(basis_with_features_writes_the_cut_graph) {
  const fs::path dir = fs::temp_directory_path() / ("topomap_basis_features_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const Run r = topomap("basis " + external("cow.off") + " --features " + data("features/cow_bull.json") + " -o '" + dir.string() + "'");
  BOOST_TEST_REQUIRE(r.code == 0, r.err);
  const auto j = nlohmann::json::parse(slurp(dir / "features.json"));
  BOOST_TEST(j["genus_after_features"].get<int>() == 7);
  BOOST_TEST(j["genus_after_features_measured"].get<int>() == 7);
  BOOST_TEST(j["paths"].size() == 15u);          // 8 curves and the 7 tethers between them
  BOOST_TEST(j["polygon_word"].size() == 30u);   // each path twice
  std::ifstream obj(dir / "cut_graph.obj");
  std::size_t polylines = 0;
  bool leg = false;
  for (std::string line; std::getline(obj, line);) {
    polylines += line.rfind("l ", 0) == 0 ? 1 : 0;
    leg = leg || line == "o front right leg";
  }
  BOOST_TEST(polylines == 15u);
  BOOST_TEST(leg);
  // Genus 1, the target side of a file: the basis loops come first, then the tether and tree.
  const Run t = topomap("basis " + external("elk.off") + " --features " + data("features/torus_elk.json") + " --side target -o '" +
                        (dir / "elk").string() + "'");
  BOOST_TEST_REQUIRE(t.code == 0, t.err);
  const auto jt = nlohmann::json::parse(slurp(dir / "elk" / "features.json"));
  BOOST_TEST(jt["genus_after_features"].get<int>() == 3);
  BOOST_TEST(jt["paths"][0]["label"].get<std::string>() == "a1");
  BOOST_TEST(jt["paths"][2]["label"].get<std::string>() == "tether 0");
  BOOST_TEST(topomap("basis " + external("elk.off") + " --features " + data("features/torus_elk.json") + " --side left -o '" +
                     (dir / "x").string() + "'").code == 2);
  const Run bad = topomap("basis " + external("elk.off") + " --features " + data("features/cow_bull.json") + " -o '" + (dir / "y").string() + "'");
  BOOST_TEST(bad.code == 1);
  BOOST_TEST(lines(bad.err) == 1u, bad.err);
  fs::remove_all(dir);
}

BOOST_AUTO_TEST_SUITE_END()
