// Ground-truth quality benchmark: pairs whose true map is known, mapped by the real command.
//
// Each pair is (A, B): A a bundled or libcgal-demo mesh, B = A moved by a smooth
// orientation-preserving deformation of space (anisotropic scale, a bend, a twist and a rigid
// motion), remeshed isotropically (CGAL), and shuffled (vertices and faces in a seeded random
// order); every B vertex's preimage on A (a face and barycentrics) is recorded. `topomap map A B`
// runs per mode (raw: --no-relax; relaxed: --relax, in the default bases' class; auto:
// --homotopy auto, relaxed where the command relaxes by default, the torus), and from its metamesh.ply each true
// preimage is pushed through the computed map (located in the meta-mesh's source copy, read off
// its target copy). Reported per pair and mode: ground-truth error (distance from the image of
// the true preimage to the B vertex over B's bounding-box diagonal: mean, p95, max), the map's
// mean and p95 symmetric Dirichlet energy (report.json, checked here as well), the truth's own,
// the meta-mesh over the combined input vertices, f*, time and peak memory of the command, and
// the mean error up to A's rigid symmetries (the least over the truth followed by each).
// Pairs: libcgal-demo's cow and homer (genus 0, mapped on the sphere; no auto mode, genus 0 has
// one class; also with three point features, 3pt-raw (--no-relax: the paper's cut tree) and
// 3pt-rel (on the sphere, pinned and relaxed): three spread B vertices, each with the A vertex
// nearest its true preimage; with six short feature curves, 6c-raw and 6c-rel, relaxed in
// the cut disk; and with one closed curve, a disc's rim, loop-raw and loop-rel), libcgal-demo's mannequin-devil (a head open at the neck: genus 0,
// one boundary, no feature file needed), the bundled bumpy torus (no symmetry), torus (rotationally symmetric: its truth cannot
// be told from its shape), bumpy double torus, double and triple torus, libcgal-demo's elk, and the
// bumpy torus and the bumpy double torus at ~25k + ~25k vertices (the speed goal's size, genus 1
// and 2). Closed pairs are also mapped with
// the same three spread points as landmarks (soft, relax/landmarks.h): auto-3lm (--homotopy auto
// --landmarks) for genus >= 1, 3lm (--landmarks) for closed genus 0.
// Usage: quality_bench [--csv FILE] [--work DIR] [--topomap PATH] [--only NAME] [--modes M1,M2,...]
#include "map/shape_alignment.h"
#include "mesh/distortion.h"
#include "mesh/load_mesh.h"
#include "mesh/triangle_indices.h"

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Polygon_mesh_processing/compute_normal.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>

#include <nlohmann/json.hpp>

#include <set>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <random>
#include <sstream>

using namespace topomap;
namespace fs = std::filesystem;
namespace PMP = CGAL::Polygon_mesh_processing;
using mesh::Mesh;
using mesh::Point3;
using Vector3 = mesh::Kernel::Vector_3;

namespace {

struct Preimage {
  std::uint32_t face;
  std::array<double, 3> bary;
};

// The deformation: in the unit box of A, x -> rigid(twist(bend(scale(x)))).
Point3 deform(const Point3& p, const std::array<double, 3>& lo, double size) {
  double x = (p.x() - lo[0]) / size - 0.5, y = (p.y() - lo[1]) / size - 0.5, z = (p.z() - lo[2]) / size - 0.5;
  x *= 1.06, y *= 0.95, z *= 1.02;                      // anisotropic scale
  const double bend = 0.25 * x;                          // bend round the z axis, growing along x
  const double bx = x * std::cos(bend) - y * std::sin(bend), by = x * std::sin(bend) + y * std::cos(bend);
  const double twist = 0.3 * z;                          // twist round z
  const double tx = bx * std::cos(twist) - by * std::sin(twist), ty = bx * std::sin(twist) + by * std::cos(twist);
  const double c = std::cos(0.6), s = std::sin(0.6);     // rigid motion
  return Point3(size * (c * tx - s * z) + 3, size * ty - 1, size * (s * tx + c * z) + 2);
}

struct Pair {
  std::string name;
  Mesh a, b;
  std::vector<Preimage> truth;  // per B vertex (in B's file order)
};

// A remeshed isotropically to about `vertices` vertices (0: as it is).
Mesh remeshed(Mesh m, std::size_t vertices) {
  if (vertices == 0) return m;
  const double edge = std::sqrt(2 * PMP::area(m) / (std::sqrt(3.0) * static_cast<double>(vertices)));
  PMP::isotropic_remeshing(faces(m), edge, m, CGAL::parameters::number_of_iterations(3));
  m.collect_garbage();
  return m;
}

std::optional<Pair> make_pair(const std::string& name, const std::string& path, std::size_t source_vertices, std::size_t target_vertices,
                              unsigned seed) {
  mesh::LoadedMesh lm = mesh::load_mesh(path);
  if (!lm.ok()) return std::nullopt;
  Pair p;
  p.name = name;
  p.a = remeshed(lm.mesh, source_vertices);
  std::array<double, 3> lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  for (auto v : p.a.vertices())
    for (int i = 0; i < 3; ++i) lo[i] = std::min(lo[i], p.a.point(v)[i]), hi[i] = std::max(hi[i], p.a.point(v)[i]);
  const double size = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
  Mesh moved = p.a;
  for (auto v : moved.vertices()) moved.point(v) = deform(p.a.point(v), lo, size);
  // (the edge length of ~n equilateral-triangle vertices lands about 15% above n)
  Mesh b = remeshed(moved, target_vertices);
  // Preimages: the closest point of the deformed A (same faces as A).
  using Primitive = CGAL::AABB_face_graph_triangle_primitive<Mesh>;
  using Tree = CGAL::AABB_tree<CGAL::AABB_traits<mesh::Kernel, Primitive>>;
  Tree tree(faces(moved).first, faces(moved).second, moved);
  tree.accelerate_distance_queries();
  std::vector<std::uint32_t> order(b.number_of_vertices());
  std::iota(order.begin(), order.end(), 0u);
  std::mt19937 rng(seed);
  std::shuffle(order.begin(), order.end(), rng);  // order[i]: the remeshed vertex written i-th
  std::vector<std::uint32_t> position(order.size());
  for (std::uint32_t i = 0; i < order.size(); ++i) position[order[i]] = i;
  std::vector<Point3> points(order.size());
  for (std::uint32_t i = 0; i < order.size(); ++i) {
    const Point3 q = b.point(Mesh::Vertex_index(order[i]));
    points[i] = q;
    const auto [closest, f] = tree.closest_point_and_primitive(q);
    const auto h = moved.halfedge(f);
    const Point3 &x0 = moved.point(moved.source(h)), &x1 = moved.point(moved.target(h)), &x2 = moved.point(moved.target(moved.next(h)));
    const auto e1 = x1 - x0, e2 = x2 - x0, d = closest - x0;
    const double a11 = e1 * e1, a12 = e1 * e2, a22 = e2 * e2, b1 = d * e1, b2 = d * e2, det = a11 * a22 - a12 * a12;
    const double l1 = (a22 * b1 - a12 * b2) / det, l2 = (a11 * b2 - a12 * b1) / det;
    // the barycentrics refer to A's face f in the order source(h), target(h), target(next(h))
    p.truth.push_back({static_cast<std::uint32_t>(f.idx()), {1 - l1 - l2, l1, l2}});
  }
  std::vector<std::array<std::uint32_t, 3>> tri = mesh::triangle_indices(b);
  for (auto& t : tri)
    for (auto& v : t) v = position[v];
  std::shuffle(tri.begin(), tri.end(), rng);
  for (std::uint32_t i = 0; i < points.size(); ++i) p.b.add_vertex(points[i]);
  for (const auto& t : tri) p.b.add_face(Mesh::Vertex_index(t[0]), Mesh::Vertex_index(t[1]), Mesh::Vertex_index(t[2]));
  return p;
}

Point3 on_a(const Mesh& a, const Preimage& pre) {
  const auto h = a.halfedge(Mesh::Face_index(pre.face));
  const Point3 &x0 = a.point(a.source(h)), &x1 = a.point(a.target(h)), &x2 = a.point(a.target(a.next(h)));
  return Point3(pre.bary[0] * x0.x() + pre.bary[1] * x1.x() + pre.bary[2] * x2.x(), pre.bary[0] * x0.y() + pre.bary[1] * x1.y() + pre.bary[2] * x2.y(),
                pre.bary[0] * x0.z() + pre.bary[1] * x1.z() + pre.bary[2] * x2.z());
}

double diagonal(const Mesh& m) {
  std::array<double, 3> lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  for (auto v : m.vertices())
    for (int i = 0; i < 3; ++i) lo[i] = std::min(lo[i], m.point(v)[i]), hi[i] = std::max(hi[i], m.point(v)[i]);
  return std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) + (hi[2] - lo[2]) * (hi[2] - lo[2]));
}

bool write_off(const fs::path& path, const Mesh& m) {
  std::ofstream o(path);
  o.precision(17);
  o << "OFF\n" << m.number_of_vertices() << ' ' << m.number_of_faces() << " 0\n";
  for (auto v : m.vertices()) o << m.point(v) << '\n';
  for (const auto& t : mesh::triangle_indices(m)) o << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
  return static_cast<bool>(o);
}

struct Run {
  int exit_code = -1;
  double seconds = 0, peak_mb = 0;
};

Run run(const std::vector<std::string>& argv, const fs::path& log) {
  Run r;
  const auto t0 = std::chrono::steady_clock::now();
  std::cout.flush();
  std::fflush(nullptr);  // a child must not write out this process's buffered output again
  const pid_t pid = fork();
  if (pid == 0) {
    FILE* f = std::freopen(log.c_str(), "w", stdout);
    (void)f;
    dup2(fileno(stdout), 2);
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execv(args[0], args.data());
    _exit(127);
  }
  int status = 0;
  rusage u{};
  wait4(pid, &status, 0, &u);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.peak_mb = u.ru_maxrss / 1024.0;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

// metamesh.ply as topomap map writes it: x y z x2 y2 z2 r g b, then triangles.
bool read_metamesh(const fs::path& path, std::vector<Point3>& src, std::vector<Point3>& dst, std::vector<std::array<std::uint32_t, 3>>& tri) {
  std::ifstream in(path);
  std::string line;
  std::size_t nv = 0, nf = 0;
  while (std::getline(in, line) && line != "end_header") {
    std::istringstream s(line);
    std::string a, b;
    std::size_t n = 0;
    s >> a >> b >> n;
    if (a == "element" && b == "vertex") nv = n;
    if (a == "element" && b == "face") nf = n;
  }
  for (std::size_t i = 0; i < nv; ++i) {
    double x, y, z, x2, y2, z2;
    int r, g, b;
    if (!(in >> x >> y >> z >> x2 >> y2 >> z2 >> r >> g >> b)) return false;
    src.emplace_back(x, y, z);
    dst.emplace_back(x2, y2, z2);
  }
  for (std::size_t i = 0; i < nf; ++i) {
    int k;
    std::array<std::uint32_t, 3> t{};
    if (!(in >> k >> t[0] >> t[1] >> t[2]) || k != 3) return false;
    tri.push_back(t);
  }
  return true;
}

struct Errors {
  double mean = 0, p95 = 0, max = 0;
};

// The map's error against the truth (first), then against the truth followed by each of
// `symmetries` (rigid motions of A onto itself: each true preimage moved before it is pushed
// through). One read of the meta-mesh; NaNs when it cannot be read.
std::vector<Errors> ground_truth_errors(const Pair& p, const fs::path& dir, const std::vector<map::RigidMotion>& symmetries) {
  std::vector<Point3> src, dst;
  std::vector<std::array<std::uint32_t, 3>> tri;
  if (!read_metamesh(dir / "metamesh.ply", src, dst, tri)) return std::vector<Errors>(symmetries.size() + 1, Errors{NAN, NAN, NAN});
  using Triangle = mesh::Kernel::Triangle_3;
  std::vector<Triangle> triangles;
  for (const auto& t : tri) triangles.emplace_back(src[t[0]], src[t[1]], src[t[2]]);
  using Primitive = CGAL::AABB_triangle_primitive<mesh::Kernel, std::vector<Triangle>::const_iterator>;
  using Tree = CGAL::AABB_tree<CGAL::AABB_traits<mesh::Kernel, Primitive>>;
  Tree tree(triangles.cbegin(), triangles.cend());
  tree.accelerate_distance_queries();
  const double diag = diagonal(p.b);
  std::vector<Errors> out;
  for (std::size_t s = 0; s <= symmetries.size(); ++s) {
    std::vector<double> err;
    for (std::uint32_t v = 0; v < p.truth.size(); ++v) {
      const Point3 x = s == 0 ? on_a(p.a, p.truth[v]) : symmetries[s - 1].apply(on_a(p.a, p.truth[v]));
      const auto [closest, it] = tree.closest_point_and_primitive(x);
      const std::size_t k = static_cast<std::size_t>(it - triangles.cbegin());
      const Triangle& t = triangles[k];
      const auto e1 = t[1] - t[0], e2 = t[2] - t[0], d = closest - t[0];
      const double a11 = e1 * e1, a12 = e1 * e2, a22 = e2 * e2, b1 = d * e1, b2 = d * e2, det = a11 * a22 - a12 * a12;
      const double l1 = det > 0 ? (a22 * b1 - a12 * b2) / det : 0, l2 = det > 0 ? (a11 * b2 - a12 * b1) / det : 0;
      const Point3 &y0 = dst[tri[k][0]], &y1 = dst[tri[k][1]], &y2 = dst[tri[k][2]];
      const Point3 image(y0.x() + l1 * (y1.x() - y0.x()) + l2 * (y2.x() - y0.x()), y0.y() + l1 * (y1.y() - y0.y()) + l2 * (y2.y() - y0.y()),
                         y0.z() + l1 * (y1.z() - y0.z()) + l2 * (y2.z() - y0.z()));
      err.push_back(std::sqrt(CGAL::squared_distance(image, p.b.point(Mesh::Vertex_index(v)))) / diag);
    }
    Errors e;
    for (double x : err) e.mean += x / static_cast<double>(err.size());
    std::sort(err.begin(), err.end());
    e.p95 = err[static_cast<std::size_t>(0.95 * static_cast<double>(err.size() - 1))];
    e.max = err.back();
    out.push_back(e);
  }
  return out;
}

// The true map's own distortion: each B triangle against the triangle its vertices' preimages span on A.
double truth_energy(const Pair& p) {
  std::vector<Point3> pre, here;
  for (std::uint32_t v = 0; v < p.truth.size(); ++v) {
    pre.push_back(on_a(p.a, p.truth[v]));
    here.push_back(p.b.point(Mesh::Vertex_index(v)));
  }
  return mesh::measure_distortion(pre, here, mesh::triangle_indices(p.b)).symmetric_dirichlet.mean;
}

}  // namespace

int main(int argc, char** argv) {
  std::string csv = "quality_bench.csv", only, modes;
  fs::path work = fs::temp_directory_path() / "topomap_quality_bench";
  std::string topomap_binary = TOPOMAP_BINARY;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 < argc && a == "--csv") csv = argv[++i];
    else if (i + 1 < argc && a == "--work") work = argv[++i];
    else if (i + 1 < argc && a == "--topomap") topomap_binary = argv[++i];
    else if (i + 1 < argc && a == "--only") only = argv[++i];
    else if (i + 1 < argc && a == "--modes") modes = "," + std::string(argv[++i]) + ",";
    else {
      std::cerr << "quality_bench: unknown argument " << a << '\n';
      return 2;
    }
  }
  fs::create_directories(work);
  struct Source {
    std::string name, path;
    std::size_t vertices;             // of B
    std::size_t source_vertices = 0;  // A remeshed to this many first (0: A as it is)
    bool genus_zero = false;
  };
  const std::string data = TOPOMAP_DATA_DIR, external = TOPOMAP_EXTERNAL_DATA_DIR;
  const std::vector<Source> sources = {{"cow", external + "/cow.off", 3000, 0, true},
                                       {"homer", external + "/homer.off", 4000, 0, true},
                                       {"devil", external + "/mannequin-devil.off", 4000, 4000, true},
                                       {"bumpy_torus", data + "/bumpy_torus.off", 4000},
                                       {"torus", data + "/torus.off", 4000},
                                       {"elk", external + "/elk.off", 3000},
                                       {"bumpy_double", data + "/bumpy_double_torus.off", 5000},
                                       {"double_torus", data + "/double_torus.off", 5000},
                                       {"triple_torus", data + "/triple_torus.off", 7000},
                                       {"bumpy_25k", data + "/bumpy_torus.off", 21800, 21800},
                                       // the speed goal is stated for genus 2
                                       {"bumpy2_25k", data + "/bumpy_double_torus.off", 21800, 21800}};
  std::ofstream out(csv);
  out << "pair,genus,mode,source_vertices,target_vertices,exit,gt_error_mean,gt_error_p95,gt_error_max,sd_mean,sd_p95,truth_sd_mean,"
         "metamesh_ratio,relaxed,seconds,peak_mb,gt_error_mean_up_to_symmetry\n";
  std::cout << std::left << std::setw(14) << "pair" << std::right << std::setw(4) << "g" << std::setw(9) << "mode" << std::setw(7) << "V_A"
            << std::setw(7) << "V_B" << std::setw(9) << "err mean" << std::setw(9) << "err p95" << std::setw(9) << "err max" << std::setw(10)
            << "SD mean" << std::setw(10) << "SD p95" << std::setw(9) << "truth" << std::setw(8) << "M/V" << std::setw(8) << "time" << std::setw(8)
            << "MB" << std::setw(9) << "err sym" << '\n';
  unsigned seed = 1;
  for (const Source& s : sources) {
    if (!only.empty() && s.name != only) continue;
    const std::optional<Pair> p = make_pair(s.name, s.path, s.source_vertices, s.vertices, seed++);
    if (!p) {
      std::cout << s.name << ": " << s.path << " not found, skipped\n";
      continue;
    }
    // A's rigid symmetries: self-alignments that lay A onto itself within 1% of its size (on a
    // symmetric shape the truth cannot be told from its images under them).
    const std::vector<map::RigidMotion> self = map::rigid_alignments(p->a, p->a);
    std::vector<map::RigidMotion> symmetries;
    std::cout << s.name << ": self-alignment residuals";
    for (const map::RigidMotion& m : self) {
      std::cout << ' ' << m.residual;
      if (m.residual < 1e-2) symmetries.push_back(m);
    }
    std::cout << '\n';
    const fs::path a = work / (s.name + "_A.off"), b = work / (s.name + "_B.off");
    write_off(a, p->a);
    write_off(b, p->b);
    {  // the truth, for other tools: per B vertex its preimage on A
      std::ofstream t(work / (s.name + "_truth.csv"));
      t.precision(17);
      t << "b_vertex,a_face,b0,b1,b2,x,y,z\n";
      for (std::uint32_t v = 0; v < p->truth.size(); ++v) {
        const Point3 x = on_a(p->a, p->truth[v]);
        t << v << ',' << p->truth[v].face << ',' << p->truth[v].bary[0] << ',' << p->truth[v].bary[1] << ',' << p->truth[v].bary[2] << ',' << x.x() << ','
          << x.y() << ',' << x.z() << '\n';
      }
    }
    const double truth = truth_energy(*p);
    {  // the recorded preimages, moved by the deformation, are the B vertices
      std::array<double, 3> lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
      for (auto v : p->a.vertices())
        for (int i = 0; i < 3; ++i) lo[i] = std::min(lo[i], p->a.point(v)[i]), hi[i] = std::max(hi[i], p->a.point(v)[i]);
      const double size = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
      double worst = 0;
      for (std::uint32_t v = 0; v < p->truth.size(); ++v)
        worst = std::max(worst, std::sqrt(CGAL::squared_distance(deform(on_a(p->a, p->truth[v]), lo, size), p->b.point(Mesh::Vertex_index(v)))));
      std::cout << s.name << ": preimages checked, worst " << worst / diagonal(p->b) << " of the diagonal\n";
    }
    // Genus 0: three point features too, as a user would click them: three B vertices spread
    // out (farthest points), each matched with the A vertex nearest its true preimage.
    // The same three, as landmarks (soft; closed surfaces of any genus): mode auto-3lm
    // (--homotopy auto --landmarks) for genus >= 1, 3lm (--landmarks) for closed genus 0.
    const fs::path points = work / (s.name + "_points.json"), landmarks = work / (s.name + "_landmarks.json");
    bool open = false;
    for (auto v : p->b.vertices()) open = open || p->b.is_border(v);
    {
      std::vector<Mesh::Vertex_index> picked{Mesh::Vertex_index(0)};
      while (picked.size() < 3) {
        Mesh::Vertex_index far = picked[0];
        double best = -1;
        for (auto v : p->b.vertices()) {
          double d = 1e300;
          for (auto q : picked) d = std::min(d, CGAL::squared_distance(p->b.point(v), p->b.point(q)));
          if (d > best) best = d, far = v;
        }
        picked.push_back(far);
      }
      nlohmann::json f = nlohmann::json::array();
      for (auto v : picked) {
        const Point3 x = on_a(p->a, p->truth[v.idx()]);
        f.push_back({{"name", "p" + std::to_string(v.idx())}, {"source", {{"points", {{x.x(), x.y(), x.z()}}}}}, {"target", {{"vertices", {v.idx()}}}}});
      }
      if (s.genus_zero) std::ofstream(points) << nlohmann::json{{"features", f}}.dump(1) << '\n';
      std::ofstream(landmarks) << nlohmann::json{{"landmarks", f}}.dump(1) << '\n';
    }
    // Genus 0: six short feature curves too (the "6 curves" rows): from each of six spread
    // B vertices to the B vertex nearest 4% of the diagonal away, each end's true preimage on A;
    // both sides given as points, joined by shortest edge paths on each mesh.
    const fs::path curves = work / (s.name + "_curves.json");
    if (s.genus_zero) {
      // (on an open surface, ends at least 8% of the diagonal from the boundary, so that no
      // curve runs into it)
      std::vector<Point3> rim;
      for (auto v : p->b.vertices())
        if (p->b.is_border(v)) rim.push_back(p->b.point(v));
      auto clear_of_rim = [&](Mesh::Vertex_index v) {
        for (const Point3& q : rim)
          if (CGAL::squared_distance(q, p->b.point(v)) < std::pow(0.08 * diagonal(p->b), 2)) return false;
        return true;
      };
      Mesh::Vertex_index first(0);
      while (!clear_of_rim(first)) first = Mesh::Vertex_index(first.idx() + 1);
      std::vector<Mesh::Vertex_index> picked{first};
      auto nearest_picked = [&](Mesh::Vertex_index v) {
        double d = 1e300;
        for (auto q : picked) d = std::min(d, CGAL::squared_distance(p->b.point(v), p->b.point(q)));
        return d;
      };
      while (picked.size() < 6) {
        Mesh::Vertex_index far = picked[0];
        double best = -1;
        for (auto v : p->b.vertices())
          if (nearest_picked(v) > best && clear_of_rim(v)) best = nearest_picked(v), far = v;
        picked.push_back(far);
      }
      const double reach = 0.04 * diagonal(p->b);
      nlohmann::json f = nlohmann::json::array();
      for (auto v : picked) {
        Mesh::Vertex_index end = v;
        double off = 1e300;
        for (auto w : p->b.vertices()) {
          const double d = std::abs(std::sqrt(CGAL::squared_distance(p->b.point(v), p->b.point(w))) - reach);
          if (d < off && clear_of_rim(w)) off = d, end = w;
        }
        const Point3 x = on_a(p->a, p->truth[v.idx()]), y = on_a(p->a, p->truth[end.idx()]);
        const Point3 &bx = p->b.point(v), &by = p->b.point(end);
        f.push_back({{"name", "c" + std::to_string(v.idx())},
                     {"source", {{"points", {{x.x(), x.y(), x.z()}, {y.x(), y.y(), y.z()}}}}},
                     {"target", {{"points", {{bx.x(), bx.y(), bx.z()}, {by.x(), by.y(), by.z()}}}}}});
      }
      std::ofstream(curves) << nlohmann::json{{"features", f}}.dump(1) << '\n';
    }
    // Genus 0: one closed curve too (modes loop-raw, loop-rel; a neck line or an eye rim): on B
    // the rim of a disc grown face by face from B's vertex 0 (or the first vertex far enough from
    // a boundary) in order of distance, to 6% of the diagonal, each face taken only if the rim
    // stays one simple loop; on A every third rim vertex's true preimage, as points (joined by
    // shortest edge paths there).
    const fs::path loop = work / (s.name + "_loop.json");
    if (s.genus_zero) {
      const double r = 0.06 * diagonal(p->b);
      Mesh::Vertex_index c(0);
      auto far_from_rim = [&](Mesh::Vertex_index v) {
        for (auto w : p->b.vertices())
          if (p->b.is_border(w) && CGAL::squared_distance(p->b.point(w), p->b.point(v)) < std::pow(2 * r, 2)) return false;
        return true;
      };
      while (!far_from_rim(c)) c = Mesh::Vertex_index(c.idx() + 1);
      const Mesh& m = p->b;
      std::vector<char> in(m.number_of_faces(), 0), on_rim(m.number_of_vertices(), 0);
      auto inside = [&](Mesh::Face_index f) { return f != Mesh::null_face() && in[f.idx()]; };
      auto dist = [&](Mesh::Face_index f) {
        double d = 0;
        for (auto v : m.vertices_around_face(m.halfedge(f))) d = std::max(d, std::sqrt(CGAL::squared_distance(m.point(v), m.point(c))));
        return d;
      };
      const Mesh::Face_index seed = m.face(m.halfedge(c));
      in[seed.idx()] = 1;
      for (auto v : m.vertices_around_face(m.halfedge(seed))) on_rim[v.idx()] = 1;
      std::set<std::pair<double, std::uint32_t>> front;
      auto offer = [&](Mesh::Face_index f) {
        for (auto h : m.halfedges_around_face(m.halfedge(f)))
          if (!m.is_border(m.opposite(h)) && !inside(m.face(m.opposite(h)))) front.insert({dist(m.face(m.opposite(h))), m.face(m.opposite(h)).idx()});
      };
      offer(seed);
      while (!front.empty() && front.begin()->first <= r) {
        const Mesh::Face_index f(front.begin()->second);
        front.erase(front.begin());
        if (inside(f)) continue;
        int shared = 0;
        Mesh::Halfedge_index across;
        for (auto h : m.halfedges_around_face(m.halfedge(f)))
          if (inside(m.face(m.opposite(h)))) ++shared, across = h;
        if (!(shared == 2 || (shared == 1 && !on_rim[m.target(m.next(across)).idx()]))) continue;
        in[f.idx()] = 1;
        for (auto v : m.vertices_around_face(m.halfedge(f))) on_rim[v.idx()] = 1;
        offer(f);
      }
      Mesh::Halfedge_index start;
      for (auto f : m.faces())
        if (in[f.idx()])
          for (auto h : m.halfedges_around_face(m.halfedge(f)))
            if (!inside(m.face(m.opposite(h)))) start = h;
      nlohmann::json src = nlohmann::json::array(), dst = nlohmann::json::array();
      for (Mesh::Halfedge_index h = start;;) {
        const auto v = m.source(h);
        const Point3 x = on_a(p->a, p->truth[v.idx()]);
        if (dst.size() % 3 == 0) src.push_back({x.x(), x.y(), x.z()});  // (every third: sparse enough not to snap back on itself)
        dst.push_back(v.idx());
        Mesh::Halfedge_index n = m.next(h);
        while (inside(m.face(m.opposite(n)))) n = m.next(m.opposite(n));
        h = n;
        if (h == start) break;
      }
      src.push_back(src.front());
      dst.push_back(dst.front());
      nlohmann::json f = nlohmann::json::array();
      f.push_back({{"name", "loop"}, {"source", {{"points", src}}}, {"target", {{"vertices", dst}}}});
      std::ofstream(loop) << nlohmann::json{{"features", f}}.dump(1) << '\n';
    }
    for (const std::string mode : {"raw", "relaxed", "auto", "auto-3lm", "3lm", "3pt-raw", "3pt-rel", "6c-raw", "6c-rel", "loop-raw", "loop-rel"}) {
      if (!modes.empty() && modes.find("," + mode + ",") == std::string::npos) continue;
      if (mode.starts_with("auto") && s.genus_zero) continue;  // genus 0 has one class
      if (mode == "3lm" && (!s.genus_zero || open)) continue;  // (landmarks are for closed surfaces)
      if ((mode.starts_with("3pt") || mode.starts_with("6c") || mode.starts_with("loop")) && !s.genus_zero) continue;
      const fs::path dir = work / (s.name + "_" + mode);
      std::vector<std::string> cmd = {topomap_binary, "map", a.string(), b.string(), "-o", dir.string(), "--morph", "0.5"};
      if (mode.ends_with("raw")) cmd.push_back("--no-relax");
      if (mode == "relaxed") cmd.push_back("--relax");
      if (mode.starts_with("3pt") || mode.starts_with("6c") || mode.starts_with("loop")) {
        cmd.push_back("--features");
        cmd.push_back((mode.starts_with("3pt") ? points : mode.starts_with("6c") ? curves : loop).string());
      }
      if (mode.starts_with("auto")) {
        cmd.push_back("--homotopy");
        cmd.push_back("auto");
      }
      if (mode.ends_with("3lm")) {
        cmd.push_back("--landmarks");
        cmd.push_back(landmarks.string());
      }
      const Run r = run(cmd, work / (s.name + "_" + mode + ".log"));
      nlohmann::json rep;
      Errors e{NAN, NAN, NAN};
      double sd = NAN, sd95 = NAN, ratio = NAN, sym = NAN;
      bool relaxed = false;
      long genus = -1;
      if (r.exit_code == 0) {
        std::ifstream in(dir / "report.json");
        rep = nlohmann::json::parse(in);
        const std::vector<Errors> all = ground_truth_errors(*p, dir, symmetries);
        e = all.front();
        sym = e.mean;
        for (const Errors& x : all) sym = std::min(sym, x.mean);
        sd = rep["distortion"]["symmetric_dirichlet"]["mean"].get<double>();
        sd95 = rep["distortion"]["symmetric_dirichlet"]["p95"].get<double>();
        ratio = rep["metamesh"]["ratio_to_inputs"].get<double>();
        relaxed = rep["relaxation"]["relaxed"].get<bool>();
        genus = rep["genus"].get<long>();
      }
      std::cout << std::left << std::setw(14) << s.name << std::right << std::setw(4) << genus << std::setw(9) << mode << std::setw(7)
                << p->a.number_of_vertices() << std::setw(7) << p->b.number_of_vertices() << std::fixed << std::setprecision(4) << std::setw(9)
                << e.mean << std::setw(9) << e.p95 << std::setw(9) << e.max << std::setprecision(3) << std::setw(10) << sd << std::setw(10) << sd95
                << std::setw(9) << truth << std::setprecision(2) << std::setw(8) << ratio << std::setw(8) << r.seconds << std::setw(8)
                << std::setprecision(0) << r.peak_mb << std::setprecision(4) << std::setw(9) << sym
                << (r.exit_code == 0 ? "" : "  (exit " + std::to_string(r.exit_code) + ")")
                << (!mode.ends_with("raw") && r.exit_code == 0 && !relaxed ? "  (" + rep["relaxation"]["status"].get<std::string>() + ")" : "")
                << '\n';
      std::cout.unsetf(std::ios::fixed);
      out << s.name << ',' << genus << ',' << mode << ',' << p->a.number_of_vertices() << ',' << p->b.number_of_vertices() << ',' << r.exit_code << ','
          << e.mean << ',' << e.p95 << ',' << e.max << ',' << sd << ',' << sd95 << ',' << truth << ',' << ratio << ',' << relaxed << ','
          << r.seconds << ',' << r.peak_mb << ',' << sym << '\n';
    }
  }
  std::cout << "quality_bench: wrote " << csv << '\n';
  return 0;
}
