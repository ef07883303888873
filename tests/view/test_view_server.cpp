#define BOOST_TEST_MODULE view_server
#include <boost/test/unit_test.hpp>

#include "support/torus_off.h"
#include "view/view_server.h"

#include <httplib.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <sys/wait.h>
#include <thread>

// The server of `topomap view` over the loopback: its assets, the map data as binary arrays,
// feature files, recomputing in another class, and what it must refuse (path traversal, symbolic
// links out of the folder, bad and oversized bodies, a second computation while one runs).
// Maps are computed by the topomap binary (the command runs them in its own process; the
// browser test covers that path).

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string quote(const std::string& s) { return "'" + s + "'"; }

// Runs `topomap map ARGS`, its output copied to std::cout/std::cerr (which the server captures).
int run_binary_map(const std::vector<std::string>& args) {
  std::string cmd = quote(TOPOMAP_BINARY) + " map";
  for (const auto& a : args) cmd += " " + quote(a);
  cmd += " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return 3;
  char buffer[4096];
  std::string text;
  while (std::size_t n = std::fread(buffer, 1, sizeof buffer, p)) text.append(buffer, n);
  const int status = pclose(p);
  std::cerr << text;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 3;
}

struct Blob {
  json header;
  std::string data;
  std::size_t count(const std::string& name) const {
    for (const auto& a : header["arrays"])
      if (a["name"] == name) return a["count"];
    return 0;
  }
};

Blob parse_blob(const std::string& s) {
  BOOST_REQUIRE(s.size() >= 8);
  BOOST_REQUIRE_EQUAL(s.substr(0, 4), "TMV1");
  std::uint32_t n = 0;
  std::memcpy(&n, s.data() + 4, 4);
  Blob b{json::parse(s.substr(8, n)), s.substr(8 + n)};
  for (const auto& a : b.header["arrays"]) {
    const std::size_t size = a["type"] == "u8" ? 1 : 4;
    BOOST_CHECK_EQUAL(a["offset"].get<std::size_t>() % 4, 0u);
    BOOST_CHECK_LE(a["offset"].get<std::size_t>() + size * a["count"].get<std::size_t>(), b.data.size());
  }
  return b;
}

// A torus sampled on an nu x nv grid (the second one bumpy and shifted by half a cell): small,
// so the maps the cases compute take seconds under the sanitizers too.
void write_torus(const fs::path& file, int nu, int nv, double bumps, double shift) {
  const double pi = 3.14159265358979323846;
  test_support::write_grid_torus(file, nu, nv, [&](double u, double v) {
    u += shift * 2 * pi / nu;
    v += shift * 2 * pi / nv;
    const double r = 0.4 * (1 + bumps * std::sin(5 * u) * std::cos(3 * v));
    return std::array<double, 3>{(1 + r * std::cos(v)) * std::cos(u), (1 + r * std::cos(v)) * std::sin(u), r * std::sin(v)};
  });
}

// The torus map every case starts from, computed once (removed when the module ends).
struct Template {
  fs::path root = fs::temp_directory_path() / ("topomap_view_template_" + std::to_string(::getpid()));
  Template() {
    fs::remove_all(root);
    fs::create_directories(root);
    write_torus(root / "torus.off", 30, 12, 0, 0);
    write_torus(root / "bumpy_torus.off", 32, 12, 0.15, 0.5);
    BOOST_REQUIRE_EQUAL(run_binary_map({(root / "torus.off").string(), (root / "bumpy_torus.off").string(), "-o", (root / "map").string()}), 0);
  }
  ~Template() { fs::remove_all(root); }
};

const Template& template_map() {
  static Template t;
  return t;
}

// A copy of that map's folder and inputs, served.
struct Fixture {
  fs::path root, folder, source, target;
  std::unique_ptr<topomap::view::ViewServer> server;
  std::thread thread;
  std::unique_ptr<httplib::Client> client;
  std::atomic<bool> interrupt{false};

  Fixture() {
    root = fs::temp_directory_path() / ("topomap_view_test_" + std::to_string(::getpid()));
    fs::remove_all(root);
    folder = root / "map";
    fs::copy(template_map().root, root, fs::copy_options::recursive);
    source = root / "torus.off";
    target = root / "bumpy_torus.off";
    topomap::view::ViewConfig c;
    c.folder = folder;
    c.map = folder;
    c.source = source.string();
    c.target = target.string();
    c.assets = TOPOMAP_VIEW_ASSETS;
    c.modules = TOPOMAP_VIEW_MODULES;
    c.max_body = 64 * 1024;
    c.run_map = run_binary_map;
    c.interrupt = &interrupt;
    server = std::make_unique<topomap::view::ViewServer>(c);
    const int port = server->bind();
    BOOST_REQUIRE_GT(port, 0);
    thread = std::thread([this] { server->run(); });
    client = std::make_unique<httplib::Client>("127.0.0.1", port);
    client->set_read_timeout(60, 0);
  }
  ~Fixture() {
    server->stop();
    thread.join();
    server.reset();
    fs::remove_all(root);
  }
  json get_json(const std::string& path) {
    auto r = client->Get(path.c_str());
    BOOST_REQUIRE(r);
    BOOST_REQUIRE_EQUAL(r->status, 200);
    return json::parse(r->body);
  }
  int status(const std::string& path) {
    auto r = client->Get(path.c_str());
    BOOST_REQUIRE(r);
    return r->status;
  }
  httplib::Result post(const std::string& path, const std::string& body) {
    auto r = client->Post(path.c_str(), body, "application/json");
    BOOST_REQUIRE(r);
    return r;
  }
  json wait_done() {
    for (int i = 0; i < 3000; ++i) {
      json p = get_json("/api/progress");
      if (p["status"] != "running") return p;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    BOOST_FAIL("the map did not finish within five minutes");
    return {};
  }
};

}  // namespace

BOOST_FIXTURE_TEST_SUITE(view_server, Fixture)

BOOST_AUTO_TEST_CASE(assets_state_and_binary_arrays) {
  auto page = client->Get("/");
  BOOST_REQUIRE(page);
  BOOST_CHECK_EQUAL(page->status, 200);
  BOOST_CHECK_NE(page->body.find("viewer.js"), std::string::npos);
  BOOST_CHECK_EQUAL(page->get_header_value("Content-Type").rfind("text/html", 0), 0u);
  BOOST_CHECK_EQUAL(status("/assets/viewer.js"), 200);
  BOOST_CHECK_EQUAL(status("/assets/meshdata.js"), 200);
  BOOST_CHECK_EQUAL(status("/modules/three/build/three.module.js"), 200);
  BOOST_CHECK_EQUAL(status("/modules/three/examples/jsm/controls/OrbitControls.js"), 200);
  BOOST_CHECK_EQUAL(status("/assets/nothing.js"), 404);

  const json state = get_json("/api/state");
  BOOST_CHECK_EQUAL(state["map"], ".");
  BOOST_CHECK_EQUAL(state["busy"], false);
  BOOST_CHECK_EQUAL(state["has_cuts"], true);
  const json& report = state["report"];
  BOOST_REQUIRE(report.is_object());
  BOOST_CHECK_EQUAL(report["certificate"]["valid"], true);

  // The meta-mesh: both geometries and the colours per vertex, triangles, the place in the polygon.
  auto r = client->Get("/api/metamesh.bin");
  BOOST_REQUIRE(r);
  BOOST_REQUIRE_EQUAL(r->status, 200);
  const Blob meta = parse_blob(r->body);
  const std::size_t V = report["metamesh"]["vertices"], F = report["metamesh"]["faces"];
  BOOST_CHECK_EQUAL(meta.header["meta"]["vertices"], V);
  BOOST_CHECK_EQUAL(meta.count("source"), 3 * V);
  BOOST_CHECK_EQUAL(meta.count("target"), 3 * V);
  BOOST_CHECK_EQUAL(meta.count("color"), 3 * V);
  BOOST_CHECK_EQUAL(meta.count("faces"), 3 * F);
  BOOST_CHECK_EQUAL(meta.count("domain"), 2 * V);
  // Every place in the polygon lies in the unit square (the torus' domain), up to float rounding.
  for (const auto& a : meta.header["arrays"])
    if (a["name"] == "domain") {
      std::vector<float> uv(a["count"].get<std::size_t>());
      std::memcpy(uv.data(), meta.data.data() + a["offset"].get<std::size_t>(), uv.size() * sizeof(float));
      for (float x : uv) {
        BOOST_CHECK_GE(x, -1e-5f);
        BOOST_CHECK_LE(x, 1 + 1e-5f);
      }
    }

  for (const char* side : {"source", "target"}) {
    auto in = client->Get((std::string("/api/input/") + side + ".bin").c_str());
    BOOST_REQUIRE(in);
    const Blob b = parse_blob(in->body);
    const std::size_t n = report[side]["vertices"], f = report[side]["faces"];
    BOOST_CHECK_EQUAL(b.count("positions"), 3 * n);
    BOOST_CHECK_EQUAL(b.count("faces"), 3 * f);
    BOOST_CHECK_EQUAL(b.count("file_vertex"), n);
  }
  // cuts.json: the polygon and the two basis loops of each side, a1 and b1.
  const json cuts = get_json("/files/cuts.json");
  BOOST_CHECK_EQUAL(cuts["corners"].size(), 4u);
  BOOST_CHECK_EQUAL(cuts["source"]["cuts"].size(), 2u);
  BOOST_CHECK_EQUAL(cuts["source"]["cuts"][0]["label"], "a1");
  // Each cut disk: triangles naming only vertices that have a place in the polygon.
  for (const char* side : {"source", "target"}) {
    const json& disk = cuts[side];
    BOOST_CHECK_EQUAL(disk["uv"].size() % 2, 0u);
    BOOST_CHECK_EQUAL(disk["triangles"].size() % 3, 0u);
    BOOST_CHECK_GT(disk["triangles"].size(), 0u);
    for (const auto& v : disk["triangles"]) BOOST_CHECK_LT(v.get<std::size_t>(), disk["uv"].size() / 2);
  }
}

BOOST_AUTO_TEST_CASE(path_traversal_is_refused) {
  BOOST_CHECK_EQUAL(status("/files/report.json"), 200);
  for (const char* bad : {"/files/../torus.off", "/files/%2e%2e/torus.off", "/files/./../torus.off", "/files//etc/passwd",
                          "/files/%2Fetc%2Fpasswd", "/assets/../view_server.cpp", "/assets/%2e%2e/view_server.cpp",
                          "/modules/three/../playwright-core/package.json", "/files/report.json%00.png", "/files/..%5Ctorus.off",
                          "/files/view_runs"}) {
    auto r = client->Get(bad);
    BOOST_REQUIRE(r);
    BOOST_TEST_INFO(bad);
    BOOST_CHECK(r->status == 404 || r->status == 400);
    BOOST_CHECK_EQUAL(r->body.find("OFF"), std::string::npos);
    BOOST_CHECK_EQUAL(r->body.find("root:"), std::string::npos);
  }
  // A symbolic link inside the folder that leads out of it is not followed.
  fs::create_symlink(source, folder / "link.off");
  fs::create_directory_symlink(root, folder / "up");
  BOOST_CHECK_EQUAL(status("/files/link.off"), 404);
  BOOST_CHECK_EQUAL(status("/files/up/torus.off"), 404);
}

BOOST_AUTO_TEST_CASE(bad_bodies_get_a_4xx_and_one_line) {
  struct Case {
    const char* path;
    std::string body;
    int status;
    const char* says;
  };
  const std::vector<Case> cases = {
      {"/api/map", "{", 400, "not valid JSON"},
      {"/api/map", "[1, 2]", 400, "not a JSON object"},
      {"/api/map", R"({"rotate": -1})", 400, "non-negative integer"},
      {"/api/map", R"({"rotate": "1"})", 400, "non-negative integer"},
      {"/api/map", R"({"bogus": 1})", 400, "unknown option 'bogus'"},
      {"/api/map", R"({"relax": "no"})", 400, "true or false"},
      {"/api/map", R"({"features": "../torus.off"})", 400, "no file"},
      {"/api/map", R"({"features": "/etc/passwd"})", 400, "no file"},
      {"/api/map", R"({"homotopy": "manual"})", 400, "auto"},
      {"/api/map", R"({"features": ":map"})", 400, "made without a feature file"},
      {"/api/features", "{", 400, "not valid JSON"},
      {"/api/features", R"({"features": [{"name": "x", "source": {"vertices": [999999]}, "target": {"vertices": [0]}}]})", 400, "999999"},
      {"/api/map", std::string(100 * 1024, ' '), 413, "too large"},
  };
  for (const Case& c : cases) {
    auto r = post(c.path, c.body);
    BOOST_TEST_INFO(std::string(c.path) + " " + c.body.substr(0, 80));
    BOOST_CHECK_EQUAL(r->status, c.status);
    BOOST_CHECK_NE(r->body.find(c.says), std::string::npos);
    BOOST_CHECK_EQUAL(std::count(r->body.begin(), r->body.end(), '\n'), 1);
  }
  BOOST_CHECK(!fs::exists(folder / "view_runs"));
  BOOST_CHECK_EQUAL(get_json("/api/progress")["status"], "idle");
}

BOOST_AUTO_TEST_CASE(features_are_checked_and_saved_without_overwriting) {
  std::ofstream(folder / "features_1.json") << "mine\n";  // the user's own file
  const std::string body = R"({"features": [{"name": "p", "source": {"vertices": [0]}, "target": {"vertices": [5]}}]})";
  auto r = post("/api/features", body);
  BOOST_REQUIRE_EQUAL(r->status, 200);
  BOOST_CHECK_EQUAL(json::parse(r->body)["file"], "features_2.json");
  BOOST_CHECK_EQUAL(slurp(folder / "features_1.json"), "mine\n");
  BOOST_CHECK_EQUAL(json::parse(slurp(folder / "features_2.json")), json::parse(body));
  r = post("/api/features", body);
  BOOST_CHECK_EQUAL(json::parse(r->body)["file"], "features_3.json");
  const json files = get_json("/api/state")["feature_files"];
  BOOST_CHECK_EQUAL(files.size(), 3u);
}

BOOST_AUTO_TEST_CASE(recompute_in_another_class_one_at_a_time) {
  const std::string before_source = slurp(source), before_target = slurp(target);
  const json first = get_json("/api/state")["report"];
  // A run folder left by an earlier session is kept: the next free number is used.
  fs::create_directories(folder / "view_runs" / "run_1");
  std::ofstream(folder / "view_runs" / "run_1" / "keep.txt") << "earlier\n";
  auto r = post("/api/map", R"({"rotate": 1})");
  BOOST_REQUIRE_EQUAL(r->status, 202);
  BOOST_CHECK_EQUAL(json::parse(r->body)["run"], 2);
  // A second request while the first runs is answered "busy", not queued and not a crash.
  auto busy = post("/api/map", R"({"rotate": 2})");
  BOOST_CHECK_EQUAL(busy->status, 409);
  BOOST_CHECK_NE(busy->body.find("busy"), std::string::npos);
  BOOST_CHECK_EQUAL(get_json("/api/state")["busy"], true);
  const json done = wait_done();
  BOOST_REQUIRE_EQUAL(done["status"], "done");
  const json state = get_json("/api/state");
  BOOST_CHECK_EQUAL(state["map"], "view_runs/run_2");
  BOOST_CHECK_EQUAL(slurp(folder / "view_runs" / "run_1" / "keep.txt"), "earlier\n");
  const json& report = state["report"];
  BOOST_CHECK_EQUAL(report["rotate"], 1);
  BOOST_CHECK_EQUAL(report["certificate"]["valid"], true);
  BOOST_CHECK_NE(report["homology_matrix_measured"], first["homology_matrix_measured"]);
  // The served meta-mesh is the new map's.
  auto m = client->Get("/api/metamesh.bin");
  BOOST_CHECK_EQUAL(parse_blob(m->body).header["meta"]["vertices"], report["metamesh"]["vertices"]);
  // A refused map reports the command's one-line reason and keeps the map shown.
  BOOST_REQUIRE_EQUAL(post("/api/map", R"({"rotate": 9})")->status, 202);
  const json failed = wait_done();
  BOOST_CHECK_EQUAL(failed["status"], "failed");
  BOOST_CHECK_NE(failed["error"].get<std::string>().find("out of range"), std::string::npos);
  BOOST_CHECK_EQUAL(get_json("/api/state")["map"], "view_runs/run_2");
  // The inputs and the first map are untouched.
  BOOST_CHECK(slurp(source) == before_source);
  BOOST_CHECK(slurp(target) == before_target);
  BOOST_CHECK_EQUAL(json::parse(slurp(folder / "report.json"))["rotate"], 0);
}

BOOST_AUTO_TEST_CASE(resolve_inside_is_strict) {
  using topomap::view::resolve_inside;
  BOOST_CHECK(resolve_inside(folder, "report.json"));
  BOOST_CHECK(!resolve_inside(folder, ""));
  BOOST_CHECK(!resolve_inside(folder, "/etc/passwd"));
  BOOST_CHECK(!resolve_inside(folder, "a/../report.json"));
  BOOST_CHECK(!resolve_inside(folder, "..\\report.json"));
  BOOST_CHECK(!resolve_inside(folder, std::string("report.json\0x", 13)));
  BOOST_CHECK(!resolve_inside(folder, "missing.json"));
  BOOST_CHECK(!resolve_inside(folder, "."));  // a folder, not a file
  // A sibling whose name starts like the folder's is outside it.
  fs::create_directories(root / "map2");
  std::ofstream(root / "map2" / "x.json") << "{}";
  fs::create_directory_symlink(root / "map2", folder / "sib");
  BOOST_CHECK(!resolve_inside(folder, "sib/x.json"));
}

BOOST_AUTO_TEST_SUITE_END()
