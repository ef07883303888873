#define BOOST_TEST_MODULE closed_curves
#include <boost/test/unit_test.hpp>

// Closed feature curves (an eye rim, a neck line): a vertex list that ends where it starts. The
// map must send the whole loop, closing edge included, onto its partner, start onto start.
#include "features/feature_map.h"
#include "mesh/topology_report.h"
#include "support/deformed_copy.h"
#include "support/ground_truth.h"
#include "support/mesh_fixtures.h"
#include "topology/tree_cotree.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <set>

using namespace topomap;
using namespace topomap::features;

namespace {

// The boundary of a disc of `faces` faces grown from `seed` (a face is added only if the disc's
// boundary stays one simple loop), as the file vertex list of a closed curve: the disc on its
// left, the first vertex again at the end.
std::vector<std::size_t> disc_rim(const mesh::Mesh& m, mesh::Face seed, std::size_t faces) {
  std::vector<char> in_region(m.number_of_faces(), 0), on_rim(m.number_of_vertices(), 0);
  // (the outside of a surface with boundary is in no region; faces touching it are not taken)
  auto in = [&](mesh::Face f) { return f != mesh::Mesh::null_face() && in_region[f.idx()]; };
  auto touches_boundary = [&](mesh::Face f) {
    for (mesh::Vertex v : m.vertices_around_face(m.halfedge(f)))
      if (m.is_border(v)) return true;
    return false;
  };
  std::vector<mesh::Face> region{seed};
  in_region[seed.idx()] = 1;
  for (mesh::Vertex v : m.vertices_around_face(m.halfedge(seed))) on_rim[v.idx()] = 1;
  for (std::size_t k = 0; k < region.size() && region.size() < faces; ++k)
    for (mesh::Halfedge h : m.halfedges_around_face(m.halfedge(region[k]))) {
      const mesh::Halfedge o = m.opposite(h);
      if (m.is_border(o) || in(m.face(o)) || region.size() >= faces || touches_boundary(m.face(o))) continue;
      const mesh::Face f = m.face(o);
      int shared = 0;
      for (mesh::Halfedge g : m.halfedges_around_face(m.halfedge(f))) shared += in(m.face(m.opposite(g))) ? 1 : 0;
      const mesh::Vertex apex = m.target(m.next(o));
      if (!(shared == 2 || (shared == 1 && !on_rim[apex.idx()]))) continue;
      in_region[f.idx()] = 1;
      on_rim[apex.idx()] = 1;
      region.push_back(f);
    }
  mesh::Halfedge start = mesh::Mesh::null_halfedge();  // a region halfedge whose opposite is outside
  for (mesh::Face f : region)
    for (mesh::Halfedge h : m.halfedges_around_face(m.halfedge(f)))
      if (!in(m.face(m.opposite(h)))) start = h;
  std::vector<std::size_t> rim;
  for (mesh::Halfedge h = start;;) {
    rim.push_back(m.source(h).idx());
    // the next rim halfedge: turn round the target until leaving the region's border
    mesh::Halfedge n = m.next(h);
    while (in(m.face(m.opposite(n)))) n = m.next(m.opposite(n));
    h = n;
    if (h == start) break;
  }
  rim.push_back(rim.front());
  return rim;
}

struct Pair {
  mesh::Mesh a;
  fixtures::DeformedCopy c;
  std::vector<std::uint32_t> in_b;  // A's vertex i is B's vertex in_b[i]
};

Pair deformed_pair(const fixtures::MeshFixture& f, unsigned seed) {
  Pair p;
  p.a = fixtures::load_fixture(f);
  p.c = fixtures::deformed_copy(p.a, seed);
  p.in_b.resize(p.c.order.size());
  for (std::uint32_t i = 0; i < p.c.order.size(); ++i) p.in_b[p.c.order[i]] = i;
  return p;
}

FeatureSpec spec_of(const Pair& p, const std::string& name, const std::vector<std::size_t>& on_a) {
  FeatureSpec s;
  s.name = name;
  s.source.vertices = on_a;
  for (std::size_t v : on_a) s.target.vertices.push_back(p.in_b[v]);
  return s;
}

double distance_to_polyline(const mesh::Mesh& m, const FeatureCurve& c, const mesh::Point3& q) {
  std::vector<mesh::Vertex> line = c.vertices;
  if (c.closed) line.push_back(c.vertices.front());
  double best = line.size() == 1 ? std::sqrt(CGAL::squared_distance(q, m.point(line[0]))) : 1e300;
  for (std::size_t k = 0; k + 1 < line.size(); ++k)
    best = std::min(best, std::sqrt(CGAL::squared_distance(q, mesh::Kernel::Segment_3(m.point(line[k]), m.point(line[k + 1])))));
  return best;
}

// Independent of the map's own check: every meta-vertex on a source curve (closing edge
// included) lies, in the target geometry, on the partner curve, and the other way round; the
// curves' first vertices are one meta-vertex.
void check_alignment(const FeatureMap& fm, const mesh::Mesh& s, const mesh::Mesh& t) {
  const map::MetaMesh& meta = fm.map.meta;
  const double ds = mesh::compute_topology_report(s).bbox_diagonal, dt = mesh::compute_topology_report(t).bbox_diagonal;
  for (std::size_t i = 0; i < fm.source_curves.size(); ++i) {
    const FeatureCurve &sc = fm.source_curves[i], &tc = fm.target_curves[i];
    BOOST_TEST((meta.source_vertex_at[sc.vertices.front().idx()] == meta.target_vertex_at[tc.vertices.front().idx()]), sc.name);
    std::size_t on = 0, off = 0;
    for (mesh::Vertex v : meta.mesh.vertices()) {
      const bool on_s = distance_to_polyline(s, sc, meta.mesh.point(v)) <= 1e-9 * ds;
      const bool on_t = distance_to_polyline(t, tc, meta.target_position[v.idx()]) <= 1e-9 * dt;
      on += on_s ? 1 : 0;
      off += on_s != on_t ? 1 : 0;
    }
    BOOST_TEST(on >= std::max(sc.vertices.size(), tc.vertices.size()), sc.name);
    BOOST_TEST(off == 0u, sc.name << ": " << off << " meta-vertices on one curve but not on its partner");
  }
}

void check_certified(const FeatureMap& fm) {
  const map::MapCertificate& c = fm.map.certificate;
  BOOST_TEST(c.valid(), c.problem);
  BOOST_TEST(c.features_aligned);
  for (bool a : fm.features.aligned) BOOST_TEST(a);
  BOOST_TEST((fm.map.computed == fm.map.predicted));
}

// The pair's map with `specs` (raw or relaxed), certified and aligned, its meta-mesh of Euler
// characteristic chi.
FeatureMap mapped_and_checked(const Pair& p, const std::vector<FeatureSpec>& specs, bool relax, int chi) {
  FeatureMapOptions o;
  o.relax = relax;
  const FeatureMap fm = map_with_features(p.a, p.c.b, resolve_curves(p.a, specs, true), resolve_curves(p.c.b, specs, false), o);
  check_certified(fm);
  check_alignment(fm, p.a, p.c.b);
  BOOST_TEST(mesh::compute_topology_report(fm.map.meta.mesh).euler_characteristic == chi);
  return fm;
}

std::string message(const std::function<void()>& f) {
  try {
    f();
  } catch (const FeatureError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

BOOST_AUTO_TEST_SUITE(closed_curves_suite)

BOOST_AUTO_TEST_CASE(a_closed_list_is_a_closed_curve, *boost::unit_test::label("quick")) {
  const mesh::Mesh cow = fixtures::load_fixture({"cow.off", true, 0});
  const std::vector<std::size_t> rim = disc_rim(cow, mesh::Face(100), 40);
  BOOST_TEST_REQUIRE(rim.size() >= 8u);
  FeatureSpec f;
  f.name = "rim";
  f.source.vertices = f.target.vertices = rim;
  const std::vector<FeatureCurve> c = resolve_curves(cow, {f}, true);
  BOOST_TEST(c[0].closed);
  BOOST_TEST(c[0].vertices.size() == rim.size() - 1);  // each vertex once
  BOOST_TEST(c[0].path.size() == rim.size() - 2);      // the closing edge apart
  BOOST_TEST((cow.halfedge(c[0].closing().first, c[0].closing().second) != mesh::Mesh::null_halfedge()));
  // By points: the same loop's positions, the first again at the end.
  FeatureSpec p;
  p.name = "rim by points";
  for (std::size_t v : rim) {
    const mesh::Point3& q = cow.point(mesh::Vertex(static_cast<mesh::Mesh::size_type>(v)));
    p.source.points.push_back({q.x(), q.y(), q.z()});
  }
  p.target = p.source;
  const std::vector<FeatureCurve> by_points = resolve_curves(cow, {p}, true);
  BOOST_TEST(by_points[0].closed);
  BOOST_TEST((by_points[0].vertices == c[0].vertices));
  // A loop of two edges is no closed curve; a vertex met twice elsewhere is still refused.
  FeatureSpec two = f;
  two.source.vertices = {rim[0], rim[1], rim[0]};
  BOOST_TEST(message([&] { resolve_curves(cow, {two}, true); }).find("a closed curve needs three at least") != std::string::npos);
  FeatureSpec twice = f;
  twice.source.vertices = {rim[0], rim[1], rim[2], rim[1]};
  BOOST_TEST(message([&] { resolve_curves(cow, {twice}, true); }).find("self-intersecting") != std::string::npos);
}

// One closed curve alone opens a closed genus-0 surface (the two halves of its path and their
// copies make a square, the closing edge its diagonal); with points inside and outside it,
// the tree reaches it from both sides. Raw and relaxed, certified, aligned, near the truth.
BOOST_AUTO_TEST_CASE(closed_curves_on_a_closed_genus_0_surface) {
  const Pair p = deformed_pair({"cow.off", true, 0}, 3);
  const std::vector<std::size_t> rim = disc_rim(p.a, mesh::Face(1000), 120);
  BOOST_TEST_MESSAGE("the rim has " << rim.size() - 1 << " edges");
  std::set<std::size_t> on_rim(rim.begin(), rim.end());
  // a vertex inside the disc and one far outside it
  std::size_t inside = SIZE_MAX;
  for (mesh::Vertex v : p.a.vertices_around_face(p.a.halfedge(mesh::Face(1000))))
    if (!on_rim.count(v.idx())) inside = v.idx();
  const std::size_t outside = (*std::max_element(rim.begin(), rim.end()) + p.a.number_of_vertices() / 2) % p.a.number_of_vertices();
  BOOST_TEST_REQUIRE(!on_rim.count(outside));
  for (const std::vector<FeatureSpec>& specs : {std::vector<FeatureSpec>{spec_of(p, "neck", rim)},
                                                std::vector<FeatureSpec>{spec_of(p, "far", {outside}), spec_of(p, "neck", rim)},
                                                std::vector<FeatureSpec>{spec_of(p, "far", {outside}), spec_of(p, "neck", rim),
                                                                         spec_of(p, "in", {inside == SIZE_MAX ? outside : inside})}}) {
    for (bool relax : {false, true}) {
      BOOST_TEST_CONTEXT(specs.size() << " features, " << (relax ? "relaxed" : "raw")) {
        const FeatureMap fm = mapped_and_checked(p, specs, relax, 2);
        const auto [mean, worst] = fixtures::ground_truth_error(fm.map, p.a, p.c);
        BOOST_TEST_MESSAGE("ground-truth error mean " << mean << ", max " << worst << ", symmetric Dirichlet "
                                                      << fm.map.distortion.symmetric_dirichlet.mean);
        if (!relax) continue;
        BOOST_TEST(fm.map.relaxation.relaxed, fm.map.relaxation.status);
        // Measured: the curve alone 0.32% and 1.5% (symmetric Dirichlet 1.50); with the far
        // point 4.0% and 13% (4.49), with both points 1.4% and 9.5% (2.88): the tethers' cost,
        // as with open curves (#13).
        BOOST_TEST(mean <= (specs.size() == 1 ? 0.01 : 0.05));
        BOOST_TEST(worst <= (specs.size() == 1 ? 0.05 : 0.15));
      }
    }
  }
}

// A surface with boundary: nefertiti (a disc) with a loop round part of the face; the tree runs
// from the boundary to the loop's start.
BOOST_AUTO_TEST_CASE(a_closed_curve_on_a_disc, *boost::unit_test::label("quick")) {
  const Pair p = deformed_pair({"nefertiti.off", true, 0}, 5);
  const std::vector<std::size_t> rim = disc_rim(p.a, mesh::Face(500), 80);
  const std::vector<FeatureSpec> specs{spec_of(p, "eye", rim)};
  const FeatureMap fm = mapped_and_checked(p, specs, true, 1);
  BOOST_TEST(fm.features.boundaries_aligned.size() == 1u);
  for (bool a : fm.features.boundaries_aligned) BOOST_TEST(a);
  const auto [mean, worst] = fixtures::ground_truth_error(fm.map, p.a, p.c);
  BOOST_TEST_MESSAGE("nefertiti with a closed curve: ground-truth error mean " << mean << ", max " << worst << ", symmetric Dirichlet "
                                                                              << fm.map.distortion.symmetric_dirichlet.mean << " ("
                                                                              << fm.map.relaxation.status << ")");
  // Measured 3.2% and 11%, SD 1.26: the raw map, kept (relaxed, the meta-mesh measured 1.43).
  BOOST_TEST(mean <= 0.05);
  BOOST_TEST(fm.map.distortion.symmetric_dirichlet.mean <= 1.5);
}

// The same curve given in opposite directions on the two sides puts the other features on its
// left on one surface and on its right on the other: refused naming the curve, not mapped
// wrong. A curve closed on one side only is refused too.
BOOST_AUTO_TEST_CASE(closed_curves_that_disagree_are_refused, *boost::unit_test::label("quick")) {
  const Pair p = deformed_pair({"cow.off", true, 0}, 3);
  const std::vector<std::size_t> rim = disc_rim(p.a, mesh::Face(1000), 60);
  std::set<std::size_t> on_rim(rim.begin(), rim.end());
  const std::size_t outside = (*std::max_element(rim.begin(), rim.end()) + p.a.number_of_vertices() / 2) % p.a.number_of_vertices();
  std::vector<FeatureSpec> specs{spec_of(p, "far", {outside}), spec_of(p, "neck", rim)};
  std::reverse(specs[1].target.vertices.begin(), specs[1].target.vertices.end());
  FeatureMapOptions o;
  o.relax = false;
  const std::string reversed = message([&] { map_with_features(p.a, p.c.b, resolve_curves(p.a, specs, true), resolve_curves(p.c.b, specs, false), o); });
  BOOST_TEST(reversed.find("feature 2 ('neck') is a closed curve with the other features on its left") != std::string::npos, reversed);
  specs[1] = spec_of(p, "neck", rim);
  specs[1].target.vertices.pop_back();
  const std::string open = message([&] { map_with_features(p.a, p.c.b, resolve_curves(p.a, specs, true), resolve_curves(p.c.b, specs, false), o); });
  BOOST_TEST(open.find("is a closed curve on the source but open on the target") != std::string::npos, open);
}

// Genus 1: a closed curve that bounds a disc is mapped (with the canonical loops routed clear
// of it and its closing edge); one round the handle is refused up front, naming what to do.
BOOST_AUTO_TEST_CASE(closed_curves_on_a_torus, *boost::unit_test::label("quick")) {
  const Pair p = deformed_pair({"bumpy_torus.off", false, 1}, 7);
  const std::vector<std::size_t> rim = disc_rim(p.a, mesh::Face(10), 30);
  std::set<std::size_t> on_rim(rim.begin(), rim.end());
  const std::size_t outside = (*std::max_element(rim.begin(), rim.end()) + p.a.number_of_vertices() / 2) % p.a.number_of_vertices();
  BOOST_TEST_REQUIRE(!on_rim.count(outside));
  const std::vector<FeatureSpec> specs{spec_of(p, "spot", rim), spec_of(p, "far", {outside})};
  for (bool relax : {false, true}) BOOST_TEST_CONTEXT((relax ? "relaxed" : "raw")) { mapped_and_checked(p, specs, relax, 0); }
  // A coarse genus-2 pair with a curve round a quarter of it: the meshes are refined for the
  // loops to pass the curve (the closing edge split with the rest, the curve still closed), and
  // the basis starts outside the disc the curve bounds.
  const Pair d = deformed_pair({"double_torus_coarse.off", false, 2}, 9);
  const std::vector<std::size_t> big = disc_rim(d.a, mesh::Face(0), 400);
  BOOST_TEST_REQUIRE(std::count(big.begin(), big.end(), 379u) == 0);
  const std::vector<FeatureSpec> on_d{spec_of(d, "eye", big), spec_of(d, "far", {379})};
  FeatureMapOptions raw;
  raw.relax = false;
  const FeatureMap fd = mapped_and_checked(d, on_d, false, -2);
  BOOST_TEST(fd.features.refinements >= 1u);
  // A loop whose last vertex has no free neighbour outside: the tree leaves it from its second
  // (the loop walked the other way from its start on both surfaces).
  const std::vector<std::size_t> tight = disc_rim(d.a, mesh::Face(0), 50);
  mapped_and_checked(d, {spec_of(d, "eye", tight), spec_of(d, "far", {379})}, false, -2);
  // Neither: the refusal says what to change.
  const std::vector<std::size_t> tighter = disc_rim(d.a, mesh::Face(700), 200);
  const std::vector<FeatureSpec> on_tight{spec_of(d, "eye", tighter), spec_of(d, "far", {379})};
  const std::string stuck = message([&] { map_with_features(d.a, d.c.b, resolve_curves(d.a, on_tight, true), resolve_curves(d.c.b, on_tight, false), raw); });
  BOOST_TEST(stuck.find("cannot join feature 1 ('eye') and feature 2 ('far')") != std::string::npos, stuck);
  BOOST_TEST(stuck.find("start it elsewhere") != std::string::npos, stuck);
  // Round the handle: a greedy generator's loop from where its two tree paths part (simple).
  const topology::TreeCotree tree = topology::tree_cotree(p.a, mesh::Vertex(0));
  const mesh::Halfedge g = p.a.halfedge(tree.generators.front());
  auto to_base = [&](mesh::Vertex v) {
    std::vector<std::size_t> up{v.idx()};
    for (; tree.parent[v.idx()] != mesh::Mesh::null_halfedge(); v = p.a.source(tree.parent[v.idx()])) up.push_back(p.a.source(tree.parent[v.idx()]).idx());
    return up;
  };
  std::vector<std::size_t> from_u = to_base(p.a.source(g)), from_w = to_base(p.a.target(g));
  while (from_u.size() > 1 && from_w.size() > 1 && from_u[from_u.size() - 2] == from_w[from_w.size() - 2]) {
    from_u.pop_back();
    from_w.pop_back();
  }
  std::vector<std::size_t> loop(from_u.rbegin(), from_u.rend());  // branch point ... u
  loop.insert(loop.end(), from_w.begin(), from_w.end());          // w ... branch point
  BOOST_TEST_REQUIRE(loop.size() >= 4u);
  const std::vector<FeatureSpec> round{spec_of(p, "round", loop), spec_of(p, "far", {outside})};
  const std::string why = message([&] { map_with_features(p.a, p.c.b, resolve_curves(p.a, round, true), resolve_curves(p.c.b, round, false)); });
  BOOST_TEST(why.find("feature 1 ('round') is a closed curve that bounds no disc on the source (it runs round a handle") != std::string::npos, why);
}

BOOST_AUTO_TEST_SUITE_END()
