// Benchmark of the canonical fundamental domain's harmonic map (the paper's section 3.3) against
// CGAL's Surface_mesh_parameterization on the same disk, side by side in one run.
//
// Each case: a bundled mesh refined by Loop subdivision to ~25k, ~100k and ~1M vertices, its
// first canonical basis, the disk cut along it. Then, each in its own forked child (so each
// peak memory is that run's own; a child starts from the parent's resident set, reported as
// "input MB"):
//  - topomap with CHOLMOD (supernodal LLT) and with Eigen's SimplicialLDLT: assembly,
//    factorization and solve times, then the exact certificate's time and verdict;
//    each solver runs twice and the second run is reported (the first, also written to the CSV,
//    pays for the page faults of memory a forked child touches first: copy-on-write of the
//    parent's heap, which on this virtual machine costs more than the factorization);
//  - CGAL's Mean_value_coordinates_parameterizer_3 with its default solver (BiCGSTAB with an
//    incomplete LUT preconditioner), border fixed at topomap's exact border positions, timed as
//    one call (CGAL assembles and solves together), also twice; its result is then checked with
//    topomap's exact orientation test.
// Prints a table and writes CSV.
// Usage: param_bench [--csv FILE] [--max-vertices N] [--cgal-max-vertices N]
#include "exact/embedding_certificate.h"
#include "mesh/load_mesh.h"
#include "mesh/triangle_indices.h"
#include "param/disk_embedding.h"

#include <CGAL/Subdivision_method_3/subdivision_methods_3.h>
#include <CGAL/Surface_mesh_parameterization/Error_code.h>
#include <CGAL/Surface_mesh_parameterization/Mean_value_coordinates_parameterizer_3.h>
#include <CGAL/Surface_mesh_parameterization/parameterize.h>

#include "bench_util.h"
#include "mesh/allocator.h"

#include <fstream>
#include <iomanip>
#include <iostream>

using namespace topomap;
using bench::Clock;
namespace SMP = CGAL::Surface_mesh_parameterization;

namespace {

// A CGAL border parameterizer that puts each border vertex where topomap's domain puts it.
struct FixedBorder {
  const std::vector<exact::Point2>* uv = nullptr;
  template <class Mesh, class Halfedge, class UVMap, class IndexMap, class ParamMap>
  SMP::Error_code parameterize(const Mesh& m, Halfedge bhd, UVMap uvmap, IndexMap, ParamMap vpmap) {
    for (auto h : CGAL::halfedges_around_face(bhd, m)) {
      const auto v = source(h, m);
      put(uvmap, v, mesh::Kernel::Point_2((*uv)[v.idx()].x, (*uv)[v.idx()].y));
      put(vpmap, v, true);
    }
    return SMP::OK;
  }
  bool is_border_convex() const { return true; }
};

struct Ours {
  double assembly = -1, factorization = -1, solve = -1, certificate = -1;
  double first_total = -1;  // the first run in the child (page faults of fresh memory included)
  std::size_t failed = 0;
  bool certified = false;
};

struct Cgal {
  double seconds = -1, first_seconds = -1, max_difference = -1;
  std::size_t flipped = 0;
  int status = -1;
};

Ours run_ours(const param::SlicedSurface& s, const std::vector<char>& fixed, const std::vector<exact::Point2>& border,
              param::LinearSolver solver, const exact::PlanarTriangulation& topology, const std::vector<exact::BoundaryConstraint>& bc,
              const param::PolygonDomain& domain) {
  Ours o;
  {
    const param::HarmonicSolver first(s.disk.mesh, fixed, {.solver = solver});
    (void)first.solve(border);
    o.first_total = first.timings().assembly + first.timings().factorization + first.timings().solve;
  }
  const param::HarmonicSolver h(s.disk.mesh, fixed, {.solver = solver});
  const std::vector<exact::Point2> uv = h.solve(border);
  o.assembly = h.timings().assembly;
  o.factorization = h.timings().factorization;
  o.solve = h.timings().solve;
  const auto t = Clock::now();
  exact::PlanarTriangulation p = topology;
  p.points = uv;
  const exact::EmbeddingCertificate c = exact::certify_embedding(p, domain.corners, bc);
  o.certificate = bench::seconds_since(t);
  o.failed = c.flipped + c.degenerate;
  o.certified = c.valid();
  return o;
}

Cgal run_cgal(const param::SlicedSurface& s, const std::vector<exact::Point2>& border, const std::vector<exact::Point2>& ours,
              const exact::PlanarTriangulation& topology) {
  Cgal r;
  for (int run = 0; run < 2; ++run) {
  mesh::Mesh m = s.disk.mesh;
  auto uvmap = m.add_property_map<mesh::Vertex, mesh::Kernel::Point_2>("v:uv").first;
  mesh::Halfedge bhd;
  for (auto h : m.halfedges())
    if (m.is_border(h)) {
      bhd = h;
      break;
    }
  using Parameterizer = SMP::Mean_value_coordinates_parameterizer_3<mesh::Mesh, FixedBorder>;
  Parameterizer p(FixedBorder{&border});
  const auto t = Clock::now();
  r.status = static_cast<int>(SMP::parameterize(m, p, bhd, uvmap));
  (run == 0 ? r.first_seconds : r.seconds) = bench::seconds_since(t);
  if (run == 0) continue;
  exact::PlanarTriangulation pt = topology;
  r.max_difference = 0;
  for (auto v : m.vertices()) {
    pt.points[v.idx()] = {uvmap[v].x(), uvmap[v].y()};
    r.max_difference = std::max({r.max_difference, std::fabs(uvmap[v].x() - ours[v.idx()].x), std::fabs(uvmap[v].y() - ours[v.idx()].y)});
  }
  r.flipped = exact::non_positive_triangles(pt).size();
  }
  return r;
}

double current_rss_mb() {
  std::ifstream statm("/proc/self/statm");
  double pages = 0, resident = 0;
  statm >> pages >> resident;
  return resident * static_cast<double>(sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

}  // namespace

int main(int argc, char** argv) {
  topomap::mesh::keep_freed_memory();
  std::string csv = "param_bench.csv";
  std::size_t max_vertices = 1500000, cgal_max = 1500000;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--csv") csv = argv[i + 1];
    else if (a == "--max-vertices") max_vertices = std::stoul(argv[i + 1]);
    else if (a == "--cgal-max-vertices") cgal_max = std::stoul(argv[i + 1]);
  }
  struct Case {
    const char* file;
    int levels;
  };
  const Case cases[] = {{"triple_torus.off", 1}, {"triple_torus.off", 2}, {"double_torus.off", 4}};
  std::ofstream out(csv);
  out << "mesh,genus,surface_vertices,disk_vertices,free_vertices,basis_s,input_mb,"
         "cholmod_assembly_s,cholmod_factorization_s,cholmod_solve_s,cholmod_total_s,cholmod_peak_mb,cholmod_certified,"
         "ldlt_assembly_s,ldlt_factorization_s,ldlt_solve_s,ldlt_total_s,ldlt_peak_mb,ldlt_certified,certificate_s,"
         "cgal_s,cgal_peak_mb,cgal_status,cgal_flipped,cgal_max_difference,speedup_vs_cgal,"
         "cholmod_first_total_s,ldlt_first_total_s,cgal_first_s,first_run_speedup\n";
  std::cout << std::left << std::setw(22) << "mesh" << std::right << std::setw(3) << "g" << std::setw(9) << "disk V" << std::setw(8)
            << "in MB" << " | " << std::setw(7) << "asm s" << std::setw(8) << "fact s" << std::setw(8) << "solve s" << std::setw(8)
            << "total" << std::setw(8) << "MB" << " | " << std::setw(8) << "LDLT s" << std::setw(8) << "MB" << " | " << std::setw(8)
            << "cert s" << std::setw(5) << "ok" << " | " << std::setw(9) << "CGAL s" << std::setw(8) << "MB" << std::setw(7) << "flips"
            << std::setw(10) << "max |d|" << std::setw(9) << "speedup" << '\n';
  for (const Case& c : cases) {
    mesh::LoadedMesh lm = mesh::load_mesh(std::string(TOPOMAP_DATA_DIR) + "/" + c.file);
    if (!lm.ok()) {
      std::cerr << "param_bench: " << c.file << ": " << lm.errors.front().describe() << '\n';
      return 1;
    }
    mesh::Mesh m = lm.mesh;
    CGAL::Subdivision_method_3::Loop_subdivision(m, CGAL::parameters::number_of_iterations(c.levels));
    if (m.number_of_vertices() > max_vertices) continue;
    auto t = Clock::now();
    const topology::BasisSet set = topology::canonical_bases(m, mesh::Vertex(0));
    const param::SlicedSurface s = param::slice_along_basis(set, 0);
    const double basis_s = bench::seconds_since(t);
    const param::PolygonDomain domain = param::polygon_domain(static_cast<int>(s.loops.size() / 2));
    const std::vector<param::BoundaryPlace> places = param::border_places(s);
    std::vector<char> fixed(places.size(), 0);
    std::vector<exact::Point2> border(places.size());
    for (std::size_t v = 0; v < places.size(); ++v)
      if (places[v].on_border()) {
        fixed[v] = 1;
        border[v] = domain.side_point(static_cast<std::size_t>(places[v].side), places[v].parameter);
      }
    const exact::PlanarTriangulation topology{std::vector<exact::Point2>(places.size()), mesh::triangle_indices(s.disk.mesh)};
    const std::vector<exact::BoundaryConstraint> bc = param::boundary_constraints(s);
    // LDLT here: the parent must not start BLAS threads (CHOLMOD) before it forks.
    const std::vector<exact::Point2> ours =
        param::HarmonicSolver(s.disk.mesh, fixed, {.solver = param::LinearSolver::SimplicialLDLT}).solve(border);
    const double input_mb = current_rss_mb();
    const auto chol = bench::in_child([&] { return run_ours(s, fixed, border, param::LinearSolver::Cholmod, topology, bc, domain); });
    const auto ldlt = bench::in_child([&] { return run_ours(s, fixed, border, param::LinearSolver::SimplicialLDLT, topology, bc, domain); });
    std::optional<std::pair<Cgal, double>> cgal;
    if (s.disk.mesh.number_of_vertices() <= cgal_max) cgal = bench::in_child([&] { return run_cgal(s, border, ours, topology); });
    const Ours a = chol ? chol->first : Ours{}, b = ldlt ? ldlt->first : Ours{};
    const Cgal g = cgal ? cgal->first : Cgal{};
    const double total_a = a.assembly + a.factorization + a.solve, total_b = b.assembly + b.factorization + b.solve;
    const double best = std::min(total_a, total_b);
    const double speedup = g.seconds > 0 ? g.seconds / best : -1;
    const std::string name = std::string(c.file) + " L" + std::to_string(c.levels);
    std::cout << std::left << std::setw(22) << name << std::right << std::setw(3) << domain.genus << std::setw(9)
              << s.disk.mesh.number_of_vertices() << std::setw(8) << std::fixed << std::setprecision(0) << input_mb << " | "
              << std::setprecision(3) << std::setw(7) << a.assembly << std::setw(8) << a.factorization << std::setw(8) << a.solve
              << std::setw(8) << total_a << std::setprecision(0) << std::setw(8) << (chol ? chol->second : -1) << " | "
              << std::setprecision(3) << std::setw(8) << total_b << std::setprecision(0) << std::setw(8) << (ldlt ? ldlt->second : -1)
              << " | " << std::setprecision(3) << std::setw(8) << a.certificate << std::setw(5) << (a.certified ? "yes" : "NO")
              << " | " << std::setw(9) << g.seconds << std::setprecision(0) << std::setw(8) << (cgal ? cgal->second : -1)
              << std::setw(7) << g.flipped << std::scientific << std::setprecision(1) << std::setw(10) << g.max_difference
              << std::fixed << std::setprecision(1) << std::setw(8) << speedup << "x\n";
    out << name << ',' << domain.genus << ',' << s.surface.number_of_vertices() << ',' << s.disk.mesh.number_of_vertices() << ','
        << std::count(fixed.begin(), fixed.end(), 0) << ',' << basis_s << ',' << input_mb << ',' << a.assembly << ','
        << a.factorization << ',' << a.solve << ',' << total_a << ',' << (chol ? chol->second : -1) << ',' << a.certified << ','
        << b.assembly << ',' << b.factorization << ',' << b.solve << ',' << total_b << ',' << (ldlt ? ldlt->second : -1) << ','
        << b.certified << ',' << a.certificate << ',' << g.seconds << ',' << (cgal ? cgal->second : -1) << ',' << g.status << ','
        << g.flipped << ',' << g.max_difference << ',' << speedup << ',' << a.first_total << ',' << b.first_total << ','
        << g.first_seconds << ',' << (g.first_seconds > 0 ? g.first_seconds / std::min(a.first_total, b.first_total) : -1) << '\n';
    std::cout.unsetf(std::ios::floatfield);
  }
  std::cout << "wrote " << csv << '\n';
  return 0;
}
