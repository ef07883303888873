#include "view/view_command.h"

#include "cli/closed_input.h"
#include "cli/commands.h"
#include "cli/sha256.h"

#include <nlohmann/json.hpp>

#include <csignal>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <thread>

#ifndef TOPOMAP_VIEW_ASSETS
#define TOPOMAP_VIEW_ASSETS ""
#endif
#ifndef TOPOMAP_VIEW_MODULES
#define TOPOMAP_VIEW_MODULES ""
#endif

namespace topomap::view {
namespace fs = std::filesystem;

namespace {

std::atomic<bool> stop_requested{false};

extern "C" void on_signal(int) { stop_requested.store(true); }

}  // namespace

cli::CommandSpec view_spec() {
  cli::CommandSpec spec{"view",
                        "Look at a map, its bases and features in the browser; pick features.\n"
                        "Starts a local web server on 127.0.0.1 and prints its URL; Ctrl-C stops it. With DIR\n"
                        "(a folder `topomap map` wrote) shows that map; with SOURCE TARGET shows the two meshes,\n"
                        "for picking feature curves and computing maps. New maps and picked features are written\n"
                        "into the folder (DIR, or -o, or a new temporary one): view_runs/run_K/, features_K.json.",
                        {"DIR|SOURCE", "TARGET"},
                        {{"--port", "P", "port to listen on (default: a free one)"},
                         {"-o", "DIR", "with SOURCE TARGET: the folder to write into (default: a new one under the temporary directory)"},
                         {"--largest-component", "", "keep the connected component with the most faces instead of refusing a file of several"}},
                        1};
  return spec;
}

int run_view(const cli::Arguments& args, const MapRunner& run_map) {
  cli::input_options().largest_component = args.flag("--largest-component");
  ViewConfig config;
  config.run_map = run_map;
  config.largest_component = args.flag("--largest-component");
  config.interrupt = &stop_requested;
  if (auto p = args.value("--port")) {
    std::size_t port = 0;
    if (!cli::parse_size(*p, port) || port == 0 || port > 65535) throw cli::UsageError("--port expects a port number 1..65535, got '" + *p + "'");
    config.port = static_cast<int>(port);
  }
  if (args.positionals() == 1) {
    if (args.value("-o")) throw cli::UsageError("-o is for SOURCE TARGET; with DIR the viewer writes into DIR");
    const fs::path dir = args.positional(0);
    std::ifstream in(dir / "report.json");
    if (!in) {
      cli::report_input_error(dir.string(), "no report.json here (a folder `topomap map` wrote, or give SOURCE TARGET)");
      return cli::kExitInvalidInput;
    }
    nlohmann::json report;
    try {
      report = nlohmann::json::parse(in);
      config.source = report.at("source").at("absolute_path").get<std::string>();
      config.target = report.at("target").at("absolute_path").get<std::string>();
    } catch (const nlohmann::json::exception&) {
      cli::report_input_error((dir / "report.json").string(), "not a report of `topomap map` (no source and target paths)");
      return cli::kExitInvalidInput;
    }
    config.folder = dir;
    config.map = dir;
    // The feature file the map was made with, if it is still what it was (checksum).
    if (report.contains("features_file")) {
      const auto& f = report["features_file"];
      const fs::path path = f.value("absolute_path", "");
      if (fs::is_regular_file(path) && cli::sha256_file(path.string()) == f.value("sha256", "")) config.map_features = path;
    }
  } else {
    config.source = args.positional(0);
    config.target = args.positional(1);
    if (auto o = args.value("-o")) {
      config.folder = *o;
    } else {
      std::string pattern = (fs::temp_directory_path() / "topomap-view-XXXXXX").string();
      if (!mkdtemp(pattern.data())) {
        cli::report_input_error(pattern, "cannot create a temporary folder");
        return cli::kExitInvalidInput;
      }
      config.folder = pattern;
    }
  }
  config.assets = std::getenv("TOPOMAP_VIEW_ASSETS") ? fs::path(std::getenv("TOPOMAP_VIEW_ASSETS")) : fs::path(TOPOMAP_VIEW_ASSETS);
  config.modules = std::getenv("TOPOMAP_VIEW_MODULES") ? fs::path(std::getenv("TOPOMAP_VIEW_MODULES")) : fs::path(TOPOMAP_VIEW_MODULES);
  if (!fs::exists(config.modules / "three" / "build" / "three.module.js")) {
    cli::report_input_error(config.modules.string(), "three.js is not installed here (setup.sh installs it with npm; or set TOPOMAP_VIEW_MODULES)");
    return cli::kExitInvalidInput;
  }
  std::unique_ptr<ViewServer> server;
  try {
    server = std::make_unique<ViewServer>(config);
  } catch (const std::runtime_error& e) {
    if (*e.what()) cli::report_input_error(config.folder.string(), e.what());
    return cli::kExitInvalidInput;
  }
  const int port = server->bind();
  if (port < 0) {
    std::cerr << "topomap: error: cannot listen on 127.0.0.1:" << config.port << " (in use?)\n";
    return cli::kExitInvalidInput;
  }
  struct sigaction action {};
  action.sa_handler = on_signal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  std::cout << "topomap view: http://127.0.0.1:" << port << "/  (folder " << fs::absolute(config.folder).string() << "; Ctrl-C stops)" << std::endl;
  std::thread watcher([&] {
    while (!stop_requested.load()) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    server->stop();
  });
  server->run();
  stop_requested.store(true);
  watcher.join();
  server.reset();
  std::cout << "topomap view: stopped" << std::endl;
  return cli::kExitOk;
}

}  // namespace topomap::view
