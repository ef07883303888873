// Generates the small closed meshes committed under data/: a torus and the genus-2 and genus-3
// surfaces obtained as smooth unions of 2 and 3 tori in a row, and "bumpy" variants of the torus
// and the double torus without symmetries (tubes whose thickness and height vary round the
// ring, tori of unequal sizes), whose maps onto deformed copies of themselves are fixed by their
// shape: what the ground-truth quality benchmark needs; and the double torus again at 3.3 times
// the edge length (double_torus_coarse.off), near the size of the paper's 2H-Torus in Table 1.
// Their genus is known by construction (each torus adds one handle; neighbouring tubes merge,
// holes stay open), which is what the tests compare topomap's report against.
//
// Surfaces are meshed with CGAL's Delaunay-refinement surface mesher (Manifold_tag), which
// produces well-shaped triangles. Usage: make_meshes OUT_DIR [--size h]  (h: target edge length)
#include <CGAL/Complex_2_in_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/facets_in_complex_2_to_triangle_mesh.h>
#include <CGAL/boost/graph/IO/polygon_mesh_io.h>
#include <CGAL/Implicit_surface_3.h>
#include <CGAL/Random.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_default_triangulation_3.h>
#include <CGAL/make_surface_mesh.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>
#include <string>

namespace {
using Tr = CGAL::Surface_mesh_default_triangulation_3;
using C2t3 = CGAL::Complex_2_in_triangulation_3<Tr>;
using GT = Tr::Geom_traits;
using Sphere = GT::Sphere_3;
using Point = GT::Point_3;
using FT = GT::FT;
using Mesh = CGAL::Surface_mesh<CGAL::Epick::Point_3>;

constexpr double kRadius = 1.0;   // torus circle radius
constexpr double kTube = 0.35;    // tube radius
constexpr double kSpacing = 2.0;  // distance between neighbouring torus centres
constexpr double kBlend = 24.0;   // sharpness of the smooth union

// Signed function of g tori in a row along x (negative inside), smoothly united.
struct ToriRow {
  int g;
  FT operator()(const Point& p) const {
    double acc = 0;
    for (int i = 0; i < g; ++i) {
      const double cx = (i - (g - 1) / 2.0) * kSpacing;
      const double rho = std::hypot(p.x() - cx, p.y()) - kRadius;
      const double t = std::sqrt(rho * rho + p.z() * p.z()) - kTube;
      acc += std::exp(-kBlend * t);
    }
    return -std::log(acc) / kBlend;
  }
};

// Tori of unequal sizes along x whose tubes thicken, thin and rise unevenly round each ring.
struct BumpyTori {
  int g;
  FT operator()(const Point& p) const {
    double acc = 0;
    for (int i = 0; i < g; ++i) {
      const double scale = i == 0 ? 1.0 : 0.75;
      const double cx = i == 0 ? 0.0 : kSpacing * 0.92;
      const double theta = std::atan2(p.y(), p.x() - cx);
      // harmonics with unrelated phases: no reflection or half turn maps the surface near itself
      const double ring = kRadius * scale * (1 + 0.1 * std::sin(theta + 0.4 * i));
      const double tube = kTube * scale * (1 + 0.35 * std::sin(theta) + 0.3 * std::sin(2 * theta + 1.3) + 0.15 * std::cos(3 * theta + 0.5));
      const double rho = std::hypot(p.x() - cx, p.y()) - ring;
      const double z = p.z() - 0.15 * std::sin(theta + 0.7) - 0.4 * rho * std::cos(theta);  // tilted, off-centre tube
      const double t = std::sqrt(rho * rho + z * z) - tube;
      acc += std::exp(-kBlend * t);
    }
    return -std::log(acc) / kBlend;
  }
};

template <class Function>
bool make_surface(const Function& f, const Point& inside, double half, double size, const std::filesystem::path& file) {
  // The mesher draws its initial points from CGAL's default random generator: seeded per surface,
  // a run gives the same files every time (the files committed before the seed came from
  // unseeded runs, so regenerating changes them).
  CGAL::get_default_random() = CGAL::Random(1);
  Tr tr;
  C2t3 c2t3(tr);
  CGAL::Implicit_surface_3<GT, Function> surface(f, Sphere(Point(0, 0, 0), half * half), 1e-6);

  if (f(inside) >= 0) return false;
  CGAL::Surface_mesh_default_criteria_3<Tr> criteria(30.0, size, size / 10);
  CGAL::make_surface_mesh(c2t3, surface, criteria, CGAL::Manifold_tag());
  Mesh mesh;
  CGAL::facets_in_complex_2_to_triangle_mesh(c2t3, mesh);
  std::cout << file.string() << ": " << mesh.number_of_vertices() << " vertices, "
            << mesh.number_of_faces() << " faces\n";
  return CGAL::IO::write_OFF(file.string(), mesh,
                             CGAL::parameters::stream_precision(std::numeric_limits<double>::max_digits10));
}

bool make(int g, double size, const std::filesystem::path& file) {
  const double half = (g - 1) / 2.0 * kSpacing + kRadius + kTube + 0.5;
  const Point inside(-(g - 1) / 2.0 * kSpacing + kRadius, 0, 0);  // on the first tube's core
  return make_surface(ToriRow{g}, inside, half, size, file);
}

bool make_bumpy(int g, double size, const std::filesystem::path& file) {
  // the first ring's core at theta = 0 is inside
  return make_surface(BumpyTori{g}, Point(kRadius, 0, 0.15 * std::sin(0.7)), kSpacing * (g - 1) + kRadius + kTube + 1.0, size, file);
}
}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: make_meshes OUT_DIR [--size h]\n";
    return 2;
  }
  const std::filesystem::path out = argv[1];
  double size = 0.06;
  if (argc == 4 && std::string(argv[2]) == "--size") size = std::stod(argv[3]);
  std::filesystem::create_directories(out);
  const bool ok = make(1, size, out / "torus.off") && make(2, size, out / "double_torus.off") &&
                  make(3, size, out / "triple_torus.off") && make_bumpy(1, size, out / "bumpy_torus.off") &&
                  make_bumpy(2, size, out / "bumpy_double_torus.off") &&
                  // the double torus at about the size of the paper's (Table 1's 2H-Torus, 770 vertices)
                  make(2, size * 3.3, out / "double_torus_coarse.off");
  return ok ? 0 : 1;
}
