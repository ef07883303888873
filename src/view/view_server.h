#pragma once
// `topomap view`'s HTTP server: a local web viewer for maps, bases and feature picking.
//
// Bound to the loopback interface only. It serves its own page (assets/) and three.js (from the
// npm packages set-up installs into the build tree), the files of one output folder, the current
// map's meta-mesh and the two inputs as binary arrays (view_data.h), and runs new maps through
// the map command, one at a time, into subfolders of that folder. Nothing outside the folder is
// served or written; nothing already in it is overwritten.
//
// Routes (errors are 4xx with a one-line text/plain reason):
//   GET  /                        the page
//   GET  /assets/PATH             the page's own files
//   GET  /modules/three/PATH      three.js's ES modules
//   GET  /files/PATH              a file of the output folder
//   GET  /api/state               inputs, the current map's folder and report, whether busy
//   GET  /api/metamesh.bin        the current map's meta-mesh (both geometries, colours, domain); 204 before any
//   GET  /api/input/source.bin    an input mesh (positions, triangles, file vertex numbers)
//   GET  /api/input/target.bin
//   POST /api/map                 {"rotate", "source_basis", "target_basis", "homology",
//                                  "homotopy": "auto", "relax": false, "features": "FILE.json"
//                                  (of the folder, or ":map" for the file the shown map was made with)}:
//                                 202 {"run": K}, or 409 while another map is being computed
//   GET  /api/progress            {"status": idle | running | done | failed, "run", "seconds", "error"}
//   POST /api/features            a feature file's JSON: checked on both inputs, saved as
//                                 features_K.json in the folder; {"file": "features_K.json"}
#include <atomic>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace topomap::view {

// Runs `topomap map` with these arguments (after the word "map"); returns its exit code and
// writes its messages to std::cout and std::cerr (which the server captures while it runs).
using MapRunner = std::function<int(const std::vector<std::string>& arguments)>;

struct ViewConfig {
  std::filesystem::path folder;            // served and written into (created if needed)
  std::string source, target;              // the input meshes
  std::optional<std::filesystem::path> map;  // a folder with a map of them (report.json, metamesh.ply), inside `folder`
  std::optional<std::filesystem::path> map_features;  // the feature file that map was made with (its report names it; unchanged since)
  bool largest_component = false;          // the inputs are read keeping their largest component (and so are maps made)
  std::filesystem::path assets;            // the page (index.html, viewer.js, viewer.css)
  std::filesystem::path modules;           // node_modules holding three/
  int port = 0;                            // 0: any free port
  std::size_t max_body = 4 << 20;          // bytes of a request body
  MapRunner run_map;
  const std::atomic<bool>* interrupt = nullptr;  // raised: a running map stops (mesh::check_interrupt)
};

class ViewServer {
 public:
  // Loads both inputs (throws std::runtime_error with a one-line reason if one is not a valid mesh).
  explicit ViewServer(ViewConfig config);
  ~ViewServer();
  ViewServer(const ViewServer&) = delete;
  ViewServer& operator=(const ViewServer&) = delete;

  // Binds 127.0.0.1:port; returns the port, or -1 when it cannot.
  int bind();
  // Serves until stop(); then waits for a running map to end.
  void run();
  void stop();

 private:
  struct State;
  std::unique_ptr<State> state_;
};

// `rel` resolved inside `root`, or nullopt: empty, absolute, with "..", a backslash or a NUL,
// missing, not a regular file, or leading (through a symbolic link) outside `root`.
std::optional<std::filesystem::path> resolve_inside(const std::filesystem::path& root, const std::string& rel);

}  // namespace topomap::view
