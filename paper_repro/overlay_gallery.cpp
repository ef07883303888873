// The degenerate-overlay stress cases as data for paper_repro's gallery: per case both input
// triangulations, the exact overlay's meta-vertices (rational positions rounded to doubles, for
// drawing only) and meta-edges, the counts per kind of meta-vertex and the overlay certificate.
// Usage: overlay_gallery OUT.json
#include "exact/overlay.h"
#include "support/planar_fixtures.h"

#include <nlohmann/json.hpp>

#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <string>

using namespace topomap;
namespace fx = topomap::fixtures;

namespace {

nlohmann::json triangulation(const exact::PlanarTriangulation& t) {
  nlohmann::json points = nlohmann::json::array(), triangles = nlohmann::json::array();
  for (const exact::Point2& p : t.points) points.push_back({p.x, p.y});
  for (const auto& f : t.triangles) triangles.push_back({f[0], f[1], f[2]});
  return {{"points", points}, {"triangles", triangles}};
}

nlohmann::json gallery_case(const std::string& name, const std::string& what, const exact::PlanarTriangulation& a,
                            const exact::PlanarTriangulation& b) {
  const exact::Overlay o = exact::overlay(a, b);
  const exact::TriangulationTopology ta(a), tb(b);
  const exact::OverlayCertificate c = exact::certify_overlay(o, a, b);
  nlohmann::json vertices = nlohmann::json::array(), edges = nlohmann::json::array();
  std::map<std::string, int> kinds;
  for (std::uint32_t v = 0; v < o.vertices.size(); ++v) {
    const exact::RationalPoint2 p = exact::exact_position(o, v, ta, tb);
    vertices.push_back({p.x.get_d(), p.y.get_d()});
    ++kinds[std::string(exact::name(o.vertices[v].kind))];
  }
  // each meta-edge with what carries it: an edge of A, of B, of both, or neither (inside both)
  for (const exact::MetaEdge& e : o.edges) {
    const bool on_a = e.a.kind == exact::Support::Edge, on_b = e.b.kind == exact::Support::Edge;
    edges.push_back({e.v0, e.v1, on_a && on_b ? "both" : on_a ? "a" : on_b ? "b" : "neither"});
  }
  return {{"name", name},
          {"what", what},
          {"a", triangulation(a)},
          {"b", triangulation(b)},
          {"meta_vertices", vertices},
          {"meta_edges", edges},
          {"faces", o.faces.size()},
          {"kinds", kinds},
          {"certificate",
           {{"valid", c.valid()},
            {"euler_characteristic", c.euler_characteristic},
            {"faces_in_one_a_and_one_b_face", c.faces_in_one_a_and_one_b_face},
            {"faces_convex", c.faces_convex},
            {"areas_sum_exactly", c.areas_sum_exactly},
            {"problem", c.problem}}}};
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: overlay_gallery OUT.json\n";
    return 2;
  }
  nlohmann::json cases = nlohmann::json::array();
  cases.push_back(gallery_case("same", "a triangulation overlaid with itself: every vertex shared, every edge collinear", fx::grid(4, 4), fx::grid(4, 4)));
  cases.push_back(gallery_case("refinement", "a 4x4 grid refined by an 8x8 one: vertices on edges, collinear runs, no crossing", fx::grid(4, 4), fx::grid(8, 8)));
  cases.push_back(gallery_case("flipped", "the same grid with the other diagonals: a crossing in every cell", fx::grid(4, 4), fx::grid(4, 4, 0, 0, 1, 1, true)));
  cases.push_back(gallery_case("half shifted", "grid lines half a cell apart on both axes: T-junctions along the sides", fx::grid(4, 4), fx::half_shifted_grid(4, true)));
  cases.push_back(gallery_case("fan", "a corner of valence 13 against a grid: many edges through one shared vertex", fx::corner_fan(6, false), fx::grid(3, 3)));
  cases.push_back(gallery_case("two fans", "fans from opposite corners: every edge crosses many", fx::corner_fan(5, false), fx::corner_fan(5, true)));
  cases.push_back(gallery_case("lattice", "Delaunay triangulations of random points on a coarse lattice (shared points, collinear edges)",
                               fx::delaunay(fx::random_square_points(7, 14, 6, 8)), fx::delaunay(fx::random_square_points(8, 14, 6, 8))));
  cases.push_back(gallery_case("extreme scale", "random triangulations scaled by 2^-60: the same decisions as unscaled (exact predicates)",
                               fx::scaled(fx::delaunay(fx::random_square_points(3, 12, 5, 0)), -60),
                               fx::scaled(fx::delaunay(fx::random_square_points(4, 12, 5, 0)), -60)));
  cases.push_back(gallery_case("perturbed", "a grid against its own copy with interior vertices moved by 1e-12: near-degenerate crossings",
                               fx::grid(4, 4), fx::perturb_interior(fx::grid(4, 4), 5, 1e-12)));
  std::ofstream out(argv[1]);
  out << cases.dump(1) << '\n';
  if (!out) {
    std::cerr << "overlay_gallery: cannot write " << argv[1] << '\n';
    return 1;
  }
  std::cout << "overlay_gallery: " << cases.size() << " cases written to " << argv[1] << '\n';
  return 0;
}
