// Benchmark of the whole surface map (topomap map without writing files): bases, embeddings,
// exact overlay with its certificate, meta-mesh gluing and the measured homology, on genus-2
// pairs refined by Loop subdivision to ~5k, ~25k and ~100k vertices each (the bundled double
// torus and libcgal-demo's eight), plus both remeshed isotropically to ~25k vertices (the
// issue's goal size). Then feature maps of genus-0 pairs: the bundled cow/bull and devil/face
// feature files, and the feature goal size: armadillo (26k) onto the bull refined once (24.8k),
// with 8 features at farthest-point-sampled places (curves of 4 edges, g' = 7), each raw (the
// paper's construction) and relaxed in the cut disk (the default). Prints tables and
// writes per-stage CSV (feature rows to FILE with "_features" before the extension).
// Usage: map_bench [--csv FILE] [--max-vertices N] [--min-vertices N] [--features-only]
#include "features/feature_map.h"
#include "map/surface_map.h"
#include "mesh/load_mesh.h"

#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Subdivision_method_3/subdivision_methods_3.h>

#include "bench_util.h"
#include "mesh/allocator.h"

#include <algorithm>
#include <fstream>
#include <set>
#include <iomanip>
#include <iostream>

using namespace topomap;

int main(int argc, char** argv) {
  topomap::mesh::keep_freed_memory();
  std::string csv = "map_bench.csv";
  std::size_t max_vertices = 120000, min_vertices = 0;
  bool features_only = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--features-only") features_only = true;
    else if (i + 1 < argc && a == "--csv") csv = argv[++i];
    else if (i + 1 < argc && a == "--max-vertices") max_vertices = std::stoul(argv[++i]);
    else if (i + 1 < argc && a == "--min-vertices") min_vertices = std::stoul(argv[++i]);
    else {
      std::cerr << "map_bench: unknown argument " << a << '\n';
      return 2;
    }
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
    if (features_only) break;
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
      map::MapOptions o;
      o.relax = map::MapOptions::Relax::Never;  // the paper's construction (quality_bench times the relaxation)
      const map::SurfaceMap m = map::map_surfaces(s, t, o);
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

  // Feature maps.
  const std::string fcsv = csv.substr(0, csv.rfind('.')) + "_features.csv";
  std::ofstream fout(fcsv);
  fout << "pair,mode,source_vertices,target_vertices,features,boundaries,genus_after_features,metamesh_vertices,features_s,embeddings_s,"
          "guide_s,relax_s,overlay_s,metamesh_s,alignment_s,total_s,peak_rss_mb,certified,aligned,relaxed,sd_mean\n";
  std::cout << '\n' << std::left << std::setw(22) << "feature pair" << std::right << std::setw(8) << "mode" << std::setw(8) << "src V"
            << std::setw(8) << "tgt V" << std::setw(5) << "n" << std::setw(4) << "g'" << std::setw(9) << "meta V" << std::setw(8) << "feat"
            << std::setw(8) << "guide" << std::setw(8) << "embed" << std::setw(8) << "relax" << std::setw(9) << "overlay" << std::setw(8) << "meta" << std::setw(8)
            << "total" << std::setw(7) << "MB" << std::setw(9) << "SD" << "  ok\n";
  // n well-spread vertices (Euclidean farthest-point sampling from vertex 0), each starting a
  // curve of `edges` edges that keeps clear of the others.
  auto spread_features = [](const mesh::Mesh& m, std::size_t n, std::size_t edges) {
    std::vector<double> d(m.number_of_vertices(), 1e300);
    std::vector<std::size_t> picks;
    std::set<std::size_t> taken;
    std::vector<features::FeatureCurve> curves;
    for (std::size_t next = 0; curves.size() < n;) {
      picks.push_back(next);
      for (mesh::Vertex v : m.vertices())
        d[v.idx()] = std::min(d[v.idx()], CGAL::squared_distance(m.point(v), m.point(mesh::Vertex(static_cast<mesh::Mesh::size_type>(next)))));
      features::FeatureCurve c;
      c.name = "f" + std::to_string(curves.size() + 1);
      mesh::Vertex at(static_cast<mesh::Mesh::size_type>(next));
      bool clear = !taken.count(at.idx());
      for (mesh::Vertex x : m.vertices_around_target(m.halfedge(at))) clear = clear && !taken.count(x.idx());
      if (clear) {
        c.vertices.push_back(at);
        std::set<std::size_t> mine{at.idx()};
        for (std::size_t k = 0; k < edges; ++k) {
          for (mesh::Halfedge in : m.halfedges_around_target(m.halfedge(at))) {
            const mesh::Halfedge h = m.opposite(in);
            const mesh::Vertex w = m.target(h);
            bool ok = !mine.count(w.idx()) && !taken.count(w.idx());
            for (mesh::Vertex x : m.vertices_around_target(m.halfedge(w))) ok = ok && (x == at || (!mine.count(x.idx()) && !taken.count(x.idx())));
            if (!ok) continue;
            c.path.push_back(h);
            c.vertices.push_back(w);
            mine.insert(w.idx());
            at = w;
            break;
          }
        }
        for (mesh::Vertex v : c.vertices) {
          taken.insert(v.idx());
          for (mesh::Vertex x : m.vertices_around_target(m.halfedge(v))) taken.insert(x.idx());
        }
        curves.push_back(c);
      }
      next = static_cast<std::size_t>(std::max_element(d.begin(), d.end()) - d.begin());
    }
    return curves;
  };
  struct FeaturePair {
    std::string name, source, target, file;  // file empty: spread features
    int target_levels = 0;
    std::size_t spread = 0;
  };
  const std::string ext = TOPOMAP_EXTERNAL_DATA_DIR, own = TOPOMAP_DATA_DIR;
  for (const FeaturePair& p : {FeaturePair{"cow-bull (file)", ext + "/cow.off", ext + "/bull.off", own + "/features/cow_bull.json"},
                               FeaturePair{"devil-face (file)", ext + "/mannequin-devil.off", ext + "/nefertiti.off",
                                           own + "/features/devil_nefertiti.json"},
                               FeaturePair{"torus-elk (file, g 1)", own + "/torus.off", ext + "/elk.off", own + "/features/torus_elk.json"},
                               FeaturePair{"armadillo-bull (8)", ext + "/armadillo.off", ext + "/bull.off", "", 1, 8}}) {
    mesh::LoadedMesh ls = mesh::load_mesh(p.source), lt = mesh::load_mesh(p.target);
    if (!ls.ok() || !lt.ok()) {
      std::cerr << "map_bench: cannot read " << p.source << " or " << p.target << '\n';
      return 1;
    }
    mesh::Mesh s = ls.mesh, t = lt.mesh;
    if (p.target_levels > 0) CGAL::Subdivision_method_3::Loop_subdivision(t, CGAL::parameters::number_of_iterations(p.target_levels));
    if (s.number_of_vertices() > max_vertices || t.number_of_vertices() > max_vertices) continue;
    std::vector<features::FeatureCurve> sc, tc;
    if (!p.file.empty()) {
      const auto specs = features::read_feature_file(p.file);
      sc = features::resolve_curves(s, specs, true, ls.input_vertex);
      tc = features::resolve_curves(t, specs, false, lt.input_vertex);
    } else {
      sc = spread_features(s, p.spread, 4);
      tc = spread_features(t, p.spread, 4);
    }
    struct Result {
      map::MapTimings t;
      double total;
      std::size_t meta, n, b;
      long g;
      bool ok, aligned, relaxed;
      double sd, guide;  // guide: the tether guide's seconds (part of the features stage)
    };
    // The paper's construction (raw, --no-relax) and the default relaxed in the cut disk.
    for (const bool relax : {false, true}) {
    const auto r = bench::in_child([&] {
      const auto t0 = bench::Clock::now();
      features::FeatureMapOptions o;
      o.relax = relax;
      const features::FeatureMap m = features::map_with_features(s, t, sc, tc, o);
      const map::SurfaceMap& x = m.map;
      return Result{x.timings, bench::seconds_since(t0), x.meta.mesh.number_of_vertices(), m.features.curves + m.features.points,
                    m.features.boundaries, m.features.expected_doubled_genus, x.certificate.valid(), x.certificate.features_aligned,
                    x.relaxation.relaxed, x.distortion.symmetric_dirichlet.mean, m.features.guide_seconds};
    });
    if (!r) {
      std::cerr << "map_bench: the feature map " << p.name << " failed\n";
      return 1;
    }
    const Result& x = r->first;
    const char* mode = relax ? "relaxed" : "raw";
    std::cout << std::left << std::setw(22) << p.name << std::right << std::setw(8) << mode << std::setw(8) << s.number_of_vertices()
              << std::setw(8) << t.number_of_vertices() << std::setw(5) << x.n << std::setw(4) << x.g << std::setw(9) << x.meta << std::fixed
              << std::setprecision(2) << std::setw(8) << x.t.features << std::setw(8) << x.guide << std::setw(8) << x.t.embeddings << std::setw(8) << x.t.relax
              << std::setw(9) << x.t.overlay << std::setw(8) << x.t.metamesh << std::setw(8) << x.total << std::setprecision(0) << std::setw(7)
              << r->second << std::setprecision(2) << std::setw(9) << x.sd << "  " << (x.ok && x.aligned ? "yes" : "NO")
              << (relax && !x.relaxed ? " (raw kept)" : "") << '\n';
    fout << p.name << ',' << mode << ',' << s.number_of_vertices() << ',' << t.number_of_vertices() << ',' << x.n << ',' << x.b << ','
         << x.g << ',' << x.meta << ',' << x.t.features << ',' << x.guide << ',' << x.t.embeddings << ',' << x.t.relax << ',' << x.t.overlay << ','
         << x.t.metamesh << ',' << x.t.homology << ',' << x.total << ',' << r->second << ',' << x.ok << ',' << x.aligned << ','
         << x.relaxed << ',' << x.sd << '\n';
    }
  }
  std::cout << "wrote " << fcsv << '\n';
  return 0;
}
