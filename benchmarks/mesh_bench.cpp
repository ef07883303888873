// Benchmark of pipeline stage 1: reading, validating and summarizing meshes.
//
// For each mesh: wall time of read (polygon soup), validation, Surface_mesh construction and
// the topology report, plus the process's peak resident memory after it. Prints a table and
// writes CSV. Usage: mesh_bench [--csv FILE] [--repeat N] [MESH ...]
// With no meshes it runs the largest libcgal-demo meshes unpacked by setup.sh.
#include "mesh/load_mesh.h"
#include "mesh/topology_report.h"

#include "bench_util.h"
#include "mesh/allocator.h"

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using topomap::bench::Clock;
using topomap::bench::peak_rss_mb;
using topomap::bench::seconds_since;

int main(int argc, char** argv) {
  topomap::mesh::keep_freed_memory();
  std::string csv = "mesh_bench.csv";
  int repeat = 3;
  std::vector<fs::path> meshes;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--csv" && i + 1 < argc) csv = argv[++i];
    else if (a == "--repeat" && i + 1 < argc) repeat = std::max(1, std::stoi(argv[++i]));
    else meshes.emplace_back(a);
  }
  if (meshes.empty()) {
    const fs::path ext = TOPOMAP_EXTERNAL_DATA_DIR;
    for (const char* m : {"elk.off", "refined_elephant.off", "armadillo.off", "bunny00.off", "fandisk_large.off"})
      meshes.push_back(ext / m);
  }
  std::ofstream out(csv);
  out << "mesh,vertices,faces,genus,read_s,validate_s,build_s,report_s,total_s,peak_rss_mb\n";
  std::cout << std::left << std::setw(24) << "mesh" << std::right << std::setw(9) << "V" << std::setw(9) << "F"
            << std::setw(6) << "g" << std::setw(10) << "read s" << std::setw(11) << "valid. s" << std::setw(10)
            << "build s" << std::setw(10) << "report s" << std::setw(10) << "total s" << std::setw(10) << "RSS MB"
            << '\n';
  for (const fs::path& m : meshes) {
    double best[4] = {1e30, 1e30, 1e30, 1e30};
    topomap::mesh::TopologyReport report;
    bool ok = true;
    for (int r = 0; r < repeat && ok; ++r) {
      auto t = Clock::now();
      auto read = topomap::mesh::read_polygon_soup(m);
      const double t_read = seconds_since(t);
      if (read.error) {
        std::cerr << "mesh_bench: " << m.string() << ": " << read.error->describe() << '\n';
        ok = false;
        break;
      }
      t = Clock::now();
      auto valid = topomap::mesh::validate_soup(std::move(read.soup));
      const double t_valid = seconds_since(t);
      if (!valid.ok()) {
        std::cerr << "mesh_bench: " << m.string() << ": " << valid.errors.front().describe() << '\n';
        ok = false;
        break;
      }
      t = Clock::now();
      const auto mesh = topomap::mesh::mesh_from_valid_soup(valid.soup);
      const double t_build = seconds_since(t);
      t = Clock::now();
      report = topomap::mesh::compute_topology_report(mesh);
      const double t_report = seconds_since(t);
      const double times[4] = {t_read, t_valid, t_build, t_report};
      for (int k = 0; k < 4; ++k) best[k] = std::min(best[k], times[k]);
    }
    if (!ok) continue;
    const double total = best[0] + best[1] + best[2] + best[3];
    const double rss = peak_rss_mb();
    std::cout << std::left << std::setw(24) << m.filename().string() << std::right << std::setw(9) << report.vertices
              << std::setw(9) << report.faces << std::setw(6) << report.genus << std::fixed << std::setprecision(4)
              << std::setw(10) << best[0] << std::setw(11) << best[1] << std::setw(10) << best[2] << std::setw(10)
              << best[3] << std::setw(10) << total << std::setprecision(1) << std::setw(10) << rss << '\n'
              << std::defaultfloat;
    out << m.filename().string() << ',' << report.vertices << ',' << report.faces << ',' << report.genus << ','
        << best[0] << ',' << best[1] << ',' << best[2] << ',' << best[3] << ',' << total << ',' << rss << '\n';
  }
  std::cout << "wrote " << csv << " (best of " << repeat << " runs; RSS is the process peak so far)\n";
  return 0;
}
