// Benchmark of the canonical homology basis and the stages it is made of: tree-cotree
// generators, homology coordinates, the generators' intersection matrix, the homology-cover
// candidate search and the whole canonical_bases (one basis), on genus 1-3 meshes refined by
// Loop subdivision to ~10k, ~50k and ~200k vertices. Prints a table and writes CSV.
// Usage: basis_bench [--csv FILE] [--max-vertices N]
#include "mesh/load_mesh.h"
#include "topology/canonical_basis.h"

#include <CGAL/Subdivision_method_3/subdivision_methods_3.h>

#include "bench_util.h"
#include "mesh/allocator.h"

#include <chrono>
#include <fstream>
#include <iomanip>
#include <iostream>

using namespace topomap;
using bench::Clock;
constexpr auto since = bench::seconds_since;
constexpr auto peak_mb = bench::peak_rss_mb;

int main(int argc, char** argv) {
  topomap::mesh::keep_freed_memory();
  std::string csv = "basis_bench.csv";
  std::size_t max_vertices = 250000;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--csv") csv = argv[i + 1];
    else if (a == "--max-vertices") max_vertices = std::stoul(argv[i + 1]);
  }
  std::ofstream out(csv);
  out << "mesh,genus,vertices,tree_cotree_s,homology_s,intersection_s,cover_s,candidates,cover_states,basis_s,"
         "basis_vertices,peak_rss_mb\n";
  std::cout << std::left << std::setw(24) << "mesh" << std::right << std::setw(4) << "g" << std::setw(9) << "V"
            << std::setw(10) << "tc s" << std::setw(10) << "H1 s" << std::setw(10) << "iota s" << std::setw(10)
            << "cover s" << std::setw(7) << "cand" << std::setw(10) << "states" << std::setw(10) << "basis s"
            << std::setw(9) << "basis V" << std::setw(9) << "RSS MB" << '\n';
  for (const char* name : {"torus.off", "double_torus.off", "triple_torus.off"}) {
    mesh::LoadedMesh lm = mesh::load_mesh(std::string(TOPOMAP_DATA_DIR) + "/" + name);
    if (!lm.ok()) {
      std::cerr << "topology_bench: " << name << ": " << lm.errors.front().describe() << '\n';
      return 1;
    }
    mesh::Mesh m = lm.mesh;
    for (std::size_t target : {10000u, 50000u, 200000u}) {
      while (m.number_of_vertices() < target * 7 / 10 && m.number_of_vertices() < max_vertices)
        CGAL::Subdivision_method_3::Loop_subdivision(m, CGAL::parameters::number_of_iterations(1));
      if (m.number_of_vertices() > max_vertices) break;
      auto t = Clock::now();
      const topology::TreeCotree tc = topology::tree_cotree(m, mesh::Vertex(0));
      const double t_tc = since(t);
      t = Clock::now();
      const topology::HomologyCoordinates h(m, tc);
      const double t_h = since(t);
      t = Clock::now();
      std::vector<topology::Loop> loops;
      for (mesh::Edge e : tc.generators) loops.push_back(topology::generator_loop(m, tc, e));
      const auto q = topology::intersection_matrix(m, loops);
      const double t_i = since(t);
      t = Clock::now();
      const topology::CoverSearch s =
          topology::shortest_loops_by_class(m, tc, h, {.layers = 2, .length_factor = 1.5, .max_candidates = 40});
      const double t_c = since(t);
      t = Clock::now();
      topology::BasisSet basis;
      double t_b = -1;  // -1: no basis found (the error is printed)
      try {
        basis = topology::canonical_bases(m, mesh::Vertex(0));
        t_b = since(t);
      } catch (const std::exception& e) {
        std::cerr << "basis_bench: " << name << " at " << m.number_of_vertices() << " vertices: " << e.what() << '\n';
      }
      const long g = static_cast<long>(tc.generators.size() / 2);
      std::cout << std::left << std::setw(24) << name << std::right << std::setw(4) << g << std::setw(9)
                << m.number_of_vertices() << std::fixed << std::setprecision(3) << std::setw(10) << t_tc << std::setw(10)
                << t_h << std::setw(10) << t_i << std::setw(10) << t_c << std::setw(7) << s.candidates.size()
                << std::setw(10) << s.states_explored << std::setprecision(3) << std::setw(10) << t_b << std::setw(9)
                << basis.mesh.number_of_vertices() << std::setprecision(1) << std::setw(9) << peak_mb() << std::endl
                << std::defaultfloat;
      out << name << ',' << g << ',' << m.number_of_vertices() << ',' << t_tc << ',' << t_h << ',' << t_i << ','
          << t_c << ',' << s.candidates.size() << ',' << s.states_explored << ',' << t_b << ','
          << basis.mesh.number_of_vertices() << ',' << peak_mb() << '\n';
      (void)q;
    }
  }
  std::cout << "wrote " << csv << '\n';
  return 0;
}
