// Benchmark of the whole surface map (topomap map without writing files): bases, embeddings,
// exact overlay with its certificate, meta-mesh gluing and the measured homology, on genus-2
// pairs refined by Loop subdivision to ~5k, ~25k and ~100k vertices each (the bundled double
// torus and libcgal-demo's eight), plus both remeshed isotropically to ~25k vertices (the
// issue's goal size). Prints a table and writes per-stage CSV.
// Usage: map_bench [--csv FILE] [--max-vertices N] [--min-vertices N]
#include "map/surface_map.h"
#include "mesh/load_mesh.h"

#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Subdivision_method_3/subdivision_methods_3.h>

#include "bench_util.h"

#include <fstream>
#include <iomanip>
#include <iostream>

using namespace topomap;

int main(int argc, char** argv) {
  std::string csv = "map_bench.csv";
  std::size_t max_vertices = 120000, min_vertices = 0;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--csv") csv = argv[i + 1];
    else if (a == "--max-vertices") max_vertices = std::stoul(argv[i + 1]);
    else if (a == "--min-vertices") min_vertices = std::stoul(argv[i + 1]);
  }
  auto load = [](const std::string& path, int levels) {
    mesh::LoadedMesh lm = mesh::load_mesh(path);
    if (!lm.ok()) throw std::runtime_error(path + ": " + lm.errors.front().describe());
    mesh::Mesh m = lm.mesh;
    if (levels > 0) CGAL::Subdivision_method_3::Loop_subdivision(m, CGAL::parameters::number_of_iterations(levels));
    return m;
  };
  // Loop subdivision levels, or (levels < 0) isotropic remeshing with the edge length for
  // `vertices` equilateral-triangle vertices (which lands about 15% higher: 21,800 -> ~25k).
  struct Case {
    int source_levels, target_levels;
    std::size_t vertices = 0;
  };
  auto remeshed = [](mesh::Mesh m, std::size_t vertices) {
    namespace PMP = CGAL::Polygon_mesh_processing;
    const double area = PMP::area(m);
    const double edge = std::sqrt(2 * area / (std::sqrt(3.0) * static_cast<double>(vertices)));
    PMP::isotropic_remeshing(faces(m), edge, m, CGAL::parameters::number_of_iterations(3));
    m.collect_garbage();
    return m;
  };
  std::ofstream out(csv);
  out << "source_vertices,target_vertices,metamesh_vertices,bases_s,embeddings_s,overlay_s,metamesh_s,homology_s,total_s,peak_rss_mb,certified\n";
  std::cout << std::setw(9) << "src V" << std::setw(9) << "tgt V" << std::setw(10) << "meta V" << std::setw(9) << "bases" << std::setw(9)
            << "embed" << std::setw(9) << "overlay" << std::setw(9) << "meta" << std::setw(9) << "f*" << std::setw(9) << "total"
            << std::setw(9) << "MB" << "  ok\n";
  for (const Case c : {Case{0, 2}, Case{1, 3}, Case{-1, -1, 21800}, Case{2, 4}}) {
    mesh::Mesh s = load(std::string(TOPOMAP_DATA_DIR) + "/double_torus.off", std::max(c.source_levels, 0));
    mesh::Mesh t = load(std::string(TOPOMAP_EXTERNAL_DATA_DIR) + "/eight.off", std::max(c.target_levels, 2));
    if (c.source_levels < 0) {
      s = remeshed(s, c.vertices);
      t = remeshed(t, c.vertices);
    }
    if (s.number_of_vertices() > max_vertices || t.number_of_vertices() > max_vertices) continue;
    if (s.number_of_vertices() < min_vertices || t.number_of_vertices() < min_vertices) continue;
    struct Result {
      map::MapTimings t;
      double total;
      std::size_t meta;
      bool ok;
    };
    const auto r = bench::in_child([&] {
      const auto t0 = bench::Clock::now();
      const map::SurfaceMap m = map::map_surfaces(s, t);
      return Result{m.timings, bench::seconds_since(t0), m.meta.mesh.number_of_vertices(), m.certificate.valid()};
    });
    if (!r) {
      std::cerr << "map_bench: the map failed\n";
      return 1;
    }
    const Result& x = r->first;
    std::cout << std::fixed << std::setprecision(2) << std::setw(9) << s.number_of_vertices() << std::setw(9) << t.number_of_vertices()
              << std::setw(10) << x.meta << std::setw(9) << x.t.bases << std::setw(9) << x.t.embeddings << std::setw(9) << x.t.overlay
              << std::setw(9) << x.t.metamesh << std::setw(9) << x.t.homology << std::setw(9) << x.total << std::setprecision(0)
              << std::setw(9) << r->second << "  " << (x.ok ? "yes" : "NO") << '\n';
    out << s.number_of_vertices() << ',' << t.number_of_vertices() << ',' << x.meta << ',' << x.t.bases << ',' << x.t.embeddings << ','
        << x.t.overlay << ',' << x.t.metamesh << ',' << x.t.homology << ',' << x.total << ',' << r->second << ',' << x.ok << '\n';
  }
  std::cout << "wrote " << csv << '\n';
  return 0;
}
