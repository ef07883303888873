#include "view/view_server.h"

#include "cli/closed_input.h"
#include "features/feature_curves.h"
#include "mesh/interrupt.h"
#include "view/view_data.h"

#include <httplib.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <fstream>
#include <iostream>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace topomap::view {
namespace fs = std::filesystem;
using nlohmann::json;

std::optional<fs::path> resolve_inside(const fs::path& root, const std::string& rel) {
  if (rel.empty() || rel.front() == '/' || rel.find('\\') != std::string::npos || rel.find('\0') != std::string::npos) return std::nullopt;
  const fs::path p(rel);
  for (const auto& part : p)
    if (part == "..") return std::nullopt;
  std::error_code ec;
  const fs::path base = fs::canonical(root, ec);
  if (ec) return std::nullopt;
  const fs::path full = fs::canonical(base / p, ec);
  if (ec || !fs::is_regular_file(full, ec)) return std::nullopt;
  // Component by component: /a/bc is not inside /a/b.
  auto b = base.begin();
  auto f = full.begin();
  for (; b != base.end(); ++b, ++f)
    if (f == full.end() || *f != *b) return std::nullopt;
  return full;
}

namespace {

// (cpp-httplib compresses text/*, "application/json" and "application/javascript" bodies with
// brotli at its slowest setting, seconds for a megabyte; on the loopback that only costs time,
// so large types carry a parameter that keeps them out of that list.)
std::string mime_type(const fs::path& p) {
  const std::string e = p.extension().string();
  if (e == ".html") return "text/html; charset=utf-8";
  if (e == ".js" || e == ".mjs") return "application/javascript; charset=utf-8";
  if (e == ".css") return "text/css; charset=utf-8";
  if (e == ".json") return "application/json; charset=utf-8";
  if (e == ".png") return "image/png";
  return "application/octet-stream";
}

void refuse(httplib::Response& res, int status, const std::string& reason) {
  res.status = status;
  res.set_content("topomap view: " + reason + "\n", "text/plain; charset=utf-8");
}

// std::cout and std::cerr captured while a map runs on the worker thread.
class Capture {
 public:
  Capture() : out_(std::cout.rdbuf(text_.rdbuf())), err_(std::cerr.rdbuf(text_.rdbuf())) {}
  ~Capture() {
    std::cout.rdbuf(out_);
    std::cerr.rdbuf(err_);
  }
  std::string text() const { return text_.str(); }

 private:
  std::ostringstream text_;
  std::streambuf* out_;
  std::streambuf* err_;
};

}  // namespace

struct ViewServer::State {
  ViewConfig config;
  fs::path folder;  // canonical
  mesh::LoadedMesh inputs[2];
  std::string input_blobs[2];
  httplib::Server http;
  std::atomic<bool> stop_requested{false}, in_run{false};

  std::mutex mutex;  // guards everything below
  std::optional<fs::path> map_dir;  // the current map (inside folder)
  std::string map_blob;             // its meta-mesh, or empty when not loaded yet
  std::string map_error;            // why it could not be loaded
  bool busy = false;
  std::string status = "idle";
  std::string error;
  std::size_t run_number = 0;
  std::chrono::steady_clock::time_point started;
  double seconds = 0;
  std::thread worker;

  // Loads the meta-mesh of `dir` (called without the lock held; takes it to publish).
  void load_map(const fs::path& dir) {
    std::string blob, problem;
    try {
      blob = metamesh_blob(dir);
    } catch (const std::exception& e) {
      problem = e.what();
    }
    std::lock_guard<std::mutex> lock(mutex);
    map_dir = dir;
    map_blob = std::move(blob);
    map_error = problem;
  }

  json state_json() {
    std::lock_guard<std::mutex> lock(mutex);
    json j = {{"source", config.source}, {"target", config.target}, {"folder", folder.string()}, {"busy", busy}, {"run", run_number}};
    j["map"] = nullptr;
    j["report"] = nullptr;
    if (map_dir) {
      j["map"] = fs::relative(*map_dir, folder).generic_string();
      std::ifstream in(*map_dir / "report.json");
      try {
        j["report"] = json::parse(in);
      } catch (const json::exception&) {
      }
      if (!map_error.empty()) j["map_error"] = map_error;
      j["has_cuts"] = fs::exists(*map_dir / "cuts.json");
    }
    json saved = json::array();
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(folder, ec))
      if (e.path().extension() == ".json" && e.path().filename().string().rfind("features", 0) == 0) saved.push_back(e.path().filename().string());
    j["feature_files"] = saved;
    j["map_features"] = config.map_features ? json(config.map_features->filename().string()) : json(nullptr);
    return j;
  }

  // The map command's arguments for a POST /api/map body; throws std::invalid_argument.
  std::vector<std::string> map_arguments(const json& body, const fs::path& out) {
    if (!body.is_object()) throw std::invalid_argument("the body is not a JSON object");
    std::vector<std::string> args = {config.source, config.target, "-o", out.string()};
    if (config.largest_component) args.push_back("--largest-component");
    for (const auto& [key, value] : body.items()) {
      if (key == "rotate" || key == "source_basis" || key == "target_basis") {
        if (!value.is_number_unsigned()) throw std::invalid_argument("'" + key + "' must be a non-negative integer");
        std::string option = key == "rotate" ? "--rotate" : key == "source_basis" ? "--source-basis" : "--target-basis";
        args.insert(args.end(), {option, std::to_string(value.get<std::uint64_t>())});
      } else if (key == "homology") {
        if (!value.is_array()) throw std::invalid_argument("'homology' must be an array of integer rows");
        args.insert(args.end(), {"--homology", value.dump()});
      } else if (key == "homotopy") {
        if (value != "auto") throw std::invalid_argument("'homotopy' can only be \"auto\"");
        args.insert(args.end(), {"--homotopy", "auto"});
      } else if (key == "relax") {
        if (!value.is_boolean()) throw std::invalid_argument("'relax' must be true or false");
        if (!value.get<bool>()) args.push_back("--no-relax");
      } else if (key == "features") {
        if (!value.is_string()) throw std::invalid_argument("'features' must name a feature file of the folder");
        if (value == ":map") {
          if (!config.map_features) throw std::invalid_argument("'features': the map shown was made without a feature file");
          args.insert(args.end(), {"--features", config.map_features->string()});
          continue;
        }
        const auto file = resolve_inside(folder, value.get<std::string>());
        if (!file) throw std::invalid_argument("'features': no file '" + value.get<std::string>() + "' in the folder");
        args.insert(args.end(), {"--features", file->string()});
      } else {
        throw std::invalid_argument("unknown option '" + key + "' (expected rotate, source_basis, target_basis, homology, homotopy, relax, features)");
      }
    }
    return args;
  }

  void compute(std::vector<std::string> args, fs::path out) {
    int code = 0;
    std::string text;
    {
      mesh::InterruptWatch watch(config.interrupt);
      Capture capture;
      try {
        code = config.run_map(args);
      } catch (const mesh::Interrupted&) {
        code = -1;
        std::cerr << "topomap: error: interrupted\n";
      } catch (const std::exception& e) {
        code = 3;
        std::cerr << "topomap: internal error: " << e.what() << '\n';
      }
      text = capture.text();
    }
    if (code == 0) load_map(out);
    std::lock_guard<std::mutex> lock(mutex);
    busy = false;
    seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    status = code == 0 ? "done" : "failed";
    error.clear();
    if (code != 0) {
      // The first error line the command printed (its one-line reason).
      std::istringstream lines(text);
      for (std::string line; std::getline(lines, line);)
        if (line.find("error") != std::string::npos) {
          error = line;
          break;
        }
      if (error.empty()) error = text.substr(0, text.find('\n'));
    }
  }

  fs::path free_name(const std::string& stem, const std::string& ext) {
    for (std::size_t k = 1;; ++k) {
      fs::path p = folder / (stem + std::to_string(k) + ext);
      if (!fs::exists(p)) return p;
    }
  }

  void routes();
};

ViewServer::ViewServer(ViewConfig config) : state_(std::make_unique<State>()) {
  State& s = *state_;
  s.config = std::move(config);
  std::error_code ec;
  fs::create_directories(s.config.folder, ec);
  s.folder = fs::canonical(s.config.folder, ec);
  if (ec) throw std::runtime_error(s.config.folder.string() + ": cannot create the output folder");
  const std::string files[2] = {s.config.source, s.config.target};
  for (int i = 0; i < 2; ++i) {
    std::optional<mesh::LoadedMesh> m = cli::read_mesh(files[i]);
    if (!m) throw std::runtime_error("");  // read_mesh reported it
    s.inputs[i] = std::move(*m);
    s.input_blobs[i] = input_blob(s.inputs[i]);
  }
  if (s.config.map) {
    s.load_map(*s.config.map);
    if (!s.map_error.empty()) throw std::runtime_error(s.map_error);
  }
  s.routes();
}

ViewServer::~ViewServer() {
  stop();
  if (state_->worker.joinable()) state_->worker.join();
}

int ViewServer::bind() { return state_->config.port == 0 ? state_->http.bind_to_any_port("127.0.0.1") : (state_->http.bind_to_port("127.0.0.1", state_->config.port) ? state_->config.port : -1); }

void ViewServer::run() {
  state_->in_run = true;
  if (!state_->stop_requested) state_->http.listen_after_bind();
  state_->in_run = false;
  if (state_->worker.joinable()) state_->worker.join();
}

// (cpp-httplib's stop() does nothing before its listen loop runs, so a stop that comes between
// run() starting and the loop starting would be lost: it is repeated until run() returns.)
void ViewServer::stop() {
  state_->stop_requested = true;
  while (state_->in_run) {
    if (state_->http.is_running()) state_->http.stop();
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

void ViewServer::State::routes() {
  http.set_payload_max_length(config.max_body);
  http.set_error_handler([](const httplib::Request&, httplib::Response& res) {
    if (!res.body.empty()) return;
    const std::string reason = res.status == 413 ? "request body too large" : res.status == 404 ? "not found" : "request refused";
    res.set_content("topomap view: " + reason + " (HTTP " + std::to_string(res.status) + ")\n", "text/plain; charset=utf-8");
  });
  auto serve_from = [](const fs::path& root, const std::string& rel, httplib::Response& res) {
    const auto file = resolve_inside(root, rel);
    if (!file) return refuse(res, 404, "no file '" + rel + "' here");
    std::string bytes;
    try {
      bytes = read_bytes(*file);
    } catch (const std::runtime_error&) {
      return refuse(res, 404, "'" + rel + "' cannot be read");
    }
    res.set_header("Cache-Control", "no-store");
    res.set_content(bytes, mime_type(*file).c_str());
  };
  http.Get("/", [this, serve_from](const httplib::Request&, httplib::Response& res) { serve_from(config.assets, "index.html", res); });
  http.Get(R"(/assets/(.+))", [this, serve_from](const httplib::Request& req, httplib::Response& res) { serve_from(config.assets, req.matches[1], res); });
  http.Get(R"(/modules/three/(.+))", [this, serve_from](const httplib::Request& req, httplib::Response& res) {
    serve_from(config.modules / "three", req.matches[1], res);
  });
  http.Get(R"(/files/(.+))", [this, serve_from](const httplib::Request& req, httplib::Response& res) { serve_from(folder, req.matches[1], res); });
  http.Get("/api/state", [this](const httplib::Request&, httplib::Response& res) { res.set_content(state_json().dump(), "application/json; charset=utf-8"); });
  http.Get("/api/metamesh.bin", [this](const httplib::Request&, httplib::Response& res) {
    std::lock_guard<std::mutex> lock(mutex);
    if (!map_dir) {
      res.status = 204;  // no map yet (not an error: the page shows the inputs)
      return;
    }
    if (map_blob.empty()) return refuse(res, 404, "the map cannot be shown: " + map_error);
    res.set_content(map_blob, "application/octet-stream");
  });
  http.Get(R"(/api/input/(source|target)\.bin)", [this](const httplib::Request& req, httplib::Response& res) {
    res.set_content(input_blobs[req.matches[1] == "source" ? 0 : 1], "application/octet-stream");
  });
  http.Get("/api/progress", [this](const httplib::Request&, httplib::Response& res) {
    std::lock_guard<std::mutex> lock(mutex);
    const double t = busy ? std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count() : seconds;
    res.set_content(json{{"status", status}, {"run", run_number}, {"seconds", t}, {"error", error}}.dump(), "application/json; charset=utf-8");
  });
  http.Post("/api/map", [this](const httplib::Request& req, httplib::Response& res) {
    json body;
    try {
      body = json::parse(req.body.empty() ? std::string("{}") : req.body);
    } catch (const json::exception&) {
      return refuse(res, 400, "the body is not valid JSON");
    }
    std::lock_guard<std::mutex> lock(mutex);
    if (busy) return refuse(res, 409, "busy: map " + std::to_string(run_number) + " is still being computed");
    // The next run number whose folder does not exist yet (an earlier session's runs are kept).
    std::size_t next = run_number + 1;
    while (fs::exists(folder / "view_runs" / ("run_" + std::to_string(next)))) ++next;
    const fs::path out = folder / "view_runs" / ("run_" + std::to_string(next));
    std::vector<std::string> args;
    try {
      args = map_arguments(body, out);
    } catch (const std::invalid_argument& e) {
      return refuse(res, 400, e.what());
    }
    if (worker.joinable()) worker.join();
    busy = true;
    status = "running";
    error.clear();
    run_number = next;
    started = std::chrono::steady_clock::now();
    worker = std::thread([this, args, out] { compute(args, out); });
    res.status = 202;
    res.set_content(json{{"run", run_number}}.dump(), "application/json; charset=utf-8");
  });
  http.Post("/api/features", [this](const httplib::Request& req, httplib::Response& res) {
    std::vector<features::FeatureSpec> specs;
    try {
      specs = features::parse_features(req.body, "the picked features");
      for (int i = 0; i < 2; ++i) {
        features::resolve_curves(inputs[i].mesh, specs, i == 0, inputs[i].input_vertex);
        features::resolve_boundaries(inputs[i].mesh, specs, i == 0, inputs[i].input_vertex);
      }
    } catch (const features::FeatureError& e) {
      return refuse(res, 400, e.what());
    }
    std::lock_guard<std::mutex> lock(mutex);
    const fs::path file = free_name("features_", ".json");
    std::ofstream out(file);
    out << req.body << '\n';
    if (!out) return refuse(res, 500, "cannot write " + file.string());
    res.set_content(json{{"file", file.filename().string()}}.dump(), "application/json; charset=utf-8");
  });
}

}  // namespace topomap::view
