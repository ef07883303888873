// Coverage: what the real `topomap` command does with every mesh nobody here wrote (the
// libcgal-demo set in data/external/) and the project's own (data/*.off).
//
// 1. `topomap info --json` on each file: valid or the reason.
// 2. Each valid closed mesh of genus >= 1: `topomap basis --count 3`. Outcome: ok, or the one-line
//    refusal and how long it took (the goal: a refusal within 5 s, with a reason the user can act on).
// 3. Pairs of valid closed meshes of one genus (neighbours in name order, up to --pairs per
//    genus, each at most --max-vertices): `topomap map A B`. The same outcomes.
//
// Prints a table and writes CSV (kind, file or pair, genus, vertices, outcome, seconds, reason).
// Usage: coverage_bench [--csv FILE] [--work DIR] [--topomap PATH] [--pairs N] [--max-vertices V]
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <vector>

namespace fs = std::filesystem;

namespace {

std::string topomap_binary = TOPOMAP_BINARY;

struct Outcome {
  int code = 0;
  double seconds = 0;
  std::string out, err;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string quote(const std::string& s) { return "'" + s + "'"; }

// Runs topomap with `args` (shell-quoted), stopped after `limit` seconds (exit 124).
Outcome run(const std::string& args, const fs::path& work, int limit) {
  const fs::path out = work / "stdout", err = work / "stderr";
  const std::string cmd = "timeout " + std::to_string(limit) + " " + quote(topomap_binary) + " " + args + " >" + quote(out.string()) +
                          " 2>" + quote(err.string()) + " </dev/null";
  const auto t0 = std::chrono::steady_clock::now();
  const int status = std::system(cmd.c_str());
  Outcome o;
  o.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  o.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128;
  o.out = slurp(out);
  o.err = slurp(err);
  return o;
}

// The last line of stderr, without the "topomap: error: FILE: " prefix.
std::string reason(const Outcome& o) {
  if (o.code == 124) return "stopped after the time limit";
  std::string e = o.err;
  while (!e.empty() && e.back() == '\n') e.pop_back();
  e = e.substr(e.rfind('\n') == std::string::npos ? 0 : e.rfind('\n') + 1);
  const std::string prefix = "topomap: error: ";
  if (e.rfind(prefix, 0) == 0) e = e.substr(prefix.size());
  return e;
}

struct Mesh {
  fs::path path;
  bool valid = false;
  long genus = -1, boundaries = 0, vertices = 0;
  std::string why;
};

struct Row {
  std::string kind, what;
  long genus, vertices;
  std::string outcome;
  double seconds;
  std::string reason;
};

std::string csv_field(std::string s) {
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

}  // namespace

int main(int argc, char** argv) {
  std::string csv = "coverage_bench.csv";
  fs::path work = fs::temp_directory_path() / "topomap_coverage";
  int pairs_per_genus = 4;
  long max_vertices = 30000;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 < argc && a == "--csv") csv = argv[++i];
    else if (i + 1 < argc && a == "--work") work = argv[++i];
    else if (i + 1 < argc && a == "--topomap") topomap_binary = argv[++i];
    else if (i + 1 < argc && a == "--pairs") pairs_per_genus = std::stoi(argv[++i]);
    else if (i + 1 < argc && a == "--max-vertices") max_vertices = std::stol(argv[++i]);
    else {
      std::cerr << "usage: coverage_bench [--csv FILE] [--work DIR] [--topomap PATH] [--pairs N] [--max-vertices V]\n";
      return 2;
    }
  }
  fs::create_directories(work);
  std::vector<fs::path> files;
  for (const fs::path& dir : {fs::path(TOPOMAP_DATA_DIR), fs::path(TOPOMAP_EXTERNAL_DATA_DIR)})
    for (const auto& e : fs::directory_iterator(dir)) {
      const std::string ext = e.path().extension().string();
      if (e.is_regular_file() && (ext == ".off" || ext == ".obj" || ext == ".ply" || ext == ".stl")) files.push_back(e.path());
    }
  std::sort(files.begin(), files.end());

  std::vector<Row> rows;
  std::vector<Mesh> meshes;
  std::size_t valid = 0;
  for (const fs::path& f : files) {
    Mesh m;
    m.path = f;
    const Outcome o = run("info --json " + quote(f.string()), work, 60);
    try {
      const auto j = nlohmann::json::parse(o.out);
      m.valid = j.value("valid", false);
      if (m.valid) {
        m.genus = j["genus"].get<long>();
        m.boundaries = j["boundaries"].get<long>();
        m.vertices = j["vertices"].get<long>();
      } else if (!j["errors"].empty()) {
        m.why = j["errors"][0].is_string() ? j["errors"][0].get<std::string>() : j["errors"][0].dump();
      }
    } catch (const std::exception&) {
      m.why = reason(o);
    }
    valid += m.valid;
    rows.push_back({"info", f.filename().string(), m.genus, m.vertices, m.valid ? "valid" : "invalid", o.seconds, m.why});
    meshes.push_back(m);
  }

  std::size_t basis_ok = 0, basis_runs = 0;
  for (const Mesh& m : meshes) {
    if (!m.valid || m.boundaries != 0 || m.genus < 1) continue;
    ++basis_runs;
    const fs::path out = work / "basis";
    fs::remove_all(out);
    const Outcome o = run("basis " + quote(m.path.string()) + " --count 3 -o " + quote(out.string()), work, 300);
    basis_ok += o.code == 0;
    rows.push_back({"basis --count 3", m.path.filename().string(), m.genus, m.vertices, o.code == 0 ? "ok" : "refused", o.seconds,
                    o.code == 0 ? "" : reason(o)});
    std::cout << "." << std::flush;
  }

  std::map<long, std::vector<const Mesh*>> by_genus;
  for (const Mesh& m : meshes)
    if (m.valid && m.boundaries == 0 && m.vertices <= max_vertices) by_genus[m.genus].push_back(&m);
  std::size_t map_ok = 0, map_runs = 0;
  for (const auto& [genus, list] : by_genus)
    for (std::size_t i = 0; i + 1 < list.size() && static_cast<int>(i) < pairs_per_genus; ++i) {
      ++map_runs;
      const fs::path out = work / "map";
      fs::remove_all(out);
      const Outcome o = run("map " + quote(list[i]->path.string()) + " " + quote(list[i + 1]->path.string()) + " -o " + quote(out.string()), work, 600);
      map_ok += o.code == 0;
      rows.push_back({"map", list[i]->path.filename().string() + " -> " + list[i + 1]->path.filename().string(), genus,
                      list[i]->vertices + list[i + 1]->vertices, o.code == 0 ? "ok" : "refused", o.seconds, o.code == 0 ? "" : reason(o)});
      std::cout << "." << std::flush;
    }
  std::cout << "\n";

  std::ofstream out(csv);
  out << "kind,what,genus,vertices,outcome,seconds,reason\n";
  std::cout << std::left << std::setw(17) << "kind" << std::setw(46) << "what" << std::setw(6) << "g" << std::setw(9) << "verts"
            << std::setw(9) << "outcome" << std::setw(8) << "s" << "reason\n";
  std::size_t slow_refusals = 0;
  for (const Row& r : rows) {
    out << csv_field(r.kind) << ',' << csv_field(r.what) << ',' << r.genus << ',' << r.vertices << ',' << r.outcome << ',' << r.seconds << ','
        << csv_field(r.reason) << '\n';
    if (r.kind == "info" && r.outcome == "valid") continue;  // listed: invalid files, every basis and map run
    slow_refusals += r.outcome == "refused" && r.seconds > 5;
    std::ostringstream s;
    s << std::fixed << std::setprecision(1) << r.seconds;
    std::cout << std::setw(17) << r.kind << std::setw(46) << r.what.substr(0, 45) << std::setw(6) << r.genus << std::setw(9) << r.vertices
              << std::setw(9) << r.outcome << std::setw(8) << s.str() << r.reason.substr(0, 120) << '\n';
  }
  std::cout << "\n" << files.size() << " files, " << valid << " valid; basis --count 3: " << basis_ok << " of " << basis_runs
            << " ok; map: " << map_ok << " of " << map_runs << " ok; " << slow_refusals << " refusals took more than 5 s\n"
            << "written to " << csv << '\n';
  return 0;
}
