#define BOOST_TEST_MODULE feature_curves
#include <boost/test/unit_test.hpp>

#include "features/feature_curves.h"
#include "mesh/topology_report.h"
#include "param/disk_embedding.h"
#include "param/slice_basis.h"
#include "support/mesh_fixtures.h"

#include <algorithm>
#include <functional>
#include <limits>
#include <map>
#include <set>

using namespace topomap;
using namespace topomap::features;
using fixtures::MeshFixture;

namespace {

const MeshFixture kCow{"cow.off", true, 0}, kNefertiti{"nefertiti.off", true, 0};

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const FeatureError& e) {
    return e.what();
  }
  return "";
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// One feature per entry of `vertex_lists`, the same curve on both sides.
std::vector<FeatureSpec> specs_of(const std::vector<std::vector<std::size_t>>& vertex_lists) {
  std::vector<FeatureSpec> s;
  for (std::size_t i = 0; i < vertex_lists.size(); ++i) {
    FeatureSpec f;
    f.name = "f" + std::to_string(i + 1);
    f.source.vertices = f.target.vertices = vertex_lists[i];
    s.push_back(f);
  }
  return s;
}

// An edge path of `edges` edges from v, walking to unvisited neighbours away from `avoid`.
std::vector<std::size_t> walk_from(const mesh::Mesh& m, std::size_t v, std::size_t edges, std::set<std::size_t>& avoid) {
  std::vector<std::size_t> out{v};
  avoid.insert(v);
  for (std::size_t k = 0; k < edges; ++k) {
    bool moved = false;
    for (mesh::Vertex w : m.vertices_around_target(m.halfedge(mesh::Vertex(static_cast<mesh::Mesh::size_type>(out.back()))))) {
      bool clear = !avoid.count(w.idx());
      for (mesh::Vertex x : m.vertices_around_target(m.halfedge(w))) clear = clear && (x.idx() == out.back() || !avoid.count(x.idx()));
      if (clear) {
        out.push_back(w.idx());
        avoid.insert(w.idx());
        moved = true;
        break;
      }
    }
    BOOST_TEST_REQUIRE(moved);
  }
  return out;
}

// The vertices neither on the boundary nor next to it.
std::vector<std::size_t> off_the_rim(const mesh::Mesh& m) {
  std::vector<std::size_t> out;
  for (mesh::Vertex v : m.vertices()) {
    bool deep = !m.is_border(v);
    for (mesh::Vertex w : m.vertices_around_target(m.halfedge(v))) deep = deep && !m.is_border(w);
    if (deep) out.push_back(v.idx());
  }
  return out;
}

}  // namespace

BOOST_AUTO_TEST_SUITE(feature_curves_suite)

BOOST_AUTO_TEST_CASE(parsing_accepts_both_forms_and_names_what_is_wrong) {
  const auto ok = parse_features(R"({"features": [{"name": "ear", "source": {"vertices": [1, 2, 3]}, "target": {"points": [[0, 0, 1]]}}]})");
  BOOST_TEST(ok.size() == 1u);
  BOOST_TEST(ok[0].name == "ear");
  BOOST_TEST(ok[0].source.vertices == (std::vector<std::size_t>{1, 2, 3}));
  BOOST_TEST(ok[0].target.by_points());
  BOOST_TEST(ok[0].target.points.size() == 1u);
  auto err = [](const std::string& text) { return error_of([&] { parse_features(text, "f.json"); }); };
  BOOST_TEST(contains(err("{"), "f.json: not valid JSON"));
  BOOST_TEST(contains(err(R"({"curves": []})"), "expected {\"features\""));
  BOOST_TEST(contains(err(R"({"features": []})"), "empty"));
  BOOST_TEST(contains(err(R"({"features": [{"name": "a", "source": {"vertices": [1]}}]})"), "unequal numbers of curves"));
  BOOST_TEST(contains(err(R"({"features": [{"name": "a", "source": {"vertices": [1]}, "target": {"vertices": [-1]}}]})"),
                      "feature 1 ('a') target: vertex 1 of the list is not a non-negative integer"));
  BOOST_TEST(contains(err(R"({"features": [{"source": {"points": [[1, 2]]}, "target": {"vertices": [1]}}]})"), "point 1 is not [x, y, z]"));
  BOOST_TEST(contains(err(R"({"features": [{"source": {"vertices": [1], "points": [[1, 2, 3]]}, "target": {"vertices": [1]}}]})"),
                      "exactly one of"));
  BOOST_TEST(contains(error_of([] { read_feature_file("/nonexistent/features.json"); }), "cannot read"));
}

BOOST_AUTO_TEST_CASE(each_invalid_curve_is_refused_naming_it) {
  const mesh::Mesh cow = fixtures::load_fixture(kCow);
  std::set<std::size_t> avoid;
  const std::vector<std::size_t> a = walk_from(cow, 100, 4, avoid), b = walk_from(cow, 1500, 4, avoid);
  BOOST_TEST(resolve_curves(cow, specs_of({a, b}), true).size() == 2u);
  auto err = [&](const std::vector<std::vector<std::size_t>>& lists) { return error_of([&] { resolve_curves(cow, specs_of(lists), true); }); };
  BOOST_TEST(contains(err({a, {999999}}), "feature 2 ('f2') (source): vertex 999999 is not a vertex of the mesh"));
  BOOST_TEST(contains(err({a, {b[0], b[2]}}), "is not an edge path"));
  std::vector<std::size_t> back = a;
  back.push_back(a[a.size() - 2]);
  BOOST_TEST(contains(err({back}), "self-intersecting"));
  std::vector<std::size_t> closed = {a[0], a[1]};
  for (mesh::Vertex w : cow.vertices_around_target(cow.halfedge(mesh::Vertex(static_cast<mesh::Mesh::size_type>(a[1])))))
    if (cow.halfedge(w, mesh::Vertex(static_cast<mesh::Mesh::size_type>(a[0]))) != mesh::Mesh::null_halfedge() && w.idx() != a[0]) {
      closed.push_back(w.idx());
      break;
    }
  closed.push_back(a[0]);
  // back at its start: a closed curve (test_closed_curves), unless it goes on from there
  const std::vector<FeatureCurve> loop = resolve_curves(cow, specs_of({closed}), true);
  BOOST_TEST(loop[0].closed);
  BOOST_TEST(loop[0].vertices.size() == 3u);
  closed.push_back(a[1]);
  BOOST_TEST(contains(err({closed}), "self-intersecting: it passes vertex " + std::to_string(a[0]) + " twice"));
  BOOST_TEST(contains(err({a, {a[2]}}), "touches or crosses feature 1 ('f1')"));
  // Points: snapped, joined by shortest paths; too far from the surface is refused.
  FeatureSpec p;
  p.name = "snapped";
  const mesh::Point3 q0 = cow.point(mesh::Vertex(static_cast<mesh::Mesh::size_type>(a[0])));
  const mesh::Point3 q1 = cow.point(mesh::Vertex(static_cast<mesh::Mesh::size_type>(b[4])));
  p.source.points = {{q0.x() + 1e-4, q0.y(), q0.z()}, {q1.x(), q1.y(), q1.z()}};
  const std::vector<FeatureCurve> snapped = resolve_curves(cow, {p}, true);
  BOOST_TEST(snapped[0].vertices.front().idx() == a[0]);
  BOOST_TEST(snapped[0].vertices.back().idx() == b[4]);
  BOOST_TEST(snapped[0].path.size() + 1 == snapped[0].vertices.size());
  for (std::size_t k = 0; k < snapped[0].path.size(); ++k) {
    BOOST_TEST((cow.source(snapped[0].path[k]) == snapped[0].vertices[k]));
    BOOST_TEST((cow.target(snapped[0].path[k]) == snapped[0].vertices[k + 1]));
  }
  p.source.points[1] = {q1.x() + 10, q1.y(), q1.z()};
  BOOST_TEST(contains(error_of([&] { resolve_curves(cow, {p}, true); }), "point 2 is"));
  BOOST_TEST(contains(error_of([&] { resolve_curves(cow, {p}, true); }), "from the surface"));
  // Numbering as in the file: with a file_vertex map, indices are looked up through it.
  std::vector<std::size_t> file_vertex(cow.number_of_vertices());
  for (std::size_t v = 0; v < file_vertex.size(); ++v) file_vertex[v] = v + 7;
  std::vector<std::size_t> shifted;
  for (std::size_t v : a) shifted.push_back(v + 7);
  BOOST_TEST(resolve_curves(cow, specs_of({shifted}), true, file_vertex)[0].vertices.front().idx() == a[0]);
}

BOOST_AUTO_TEST_CASE(curves_on_a_boundary_are_refused) {
  const mesh::Mesh face = fixtures::load_fixture(kNefertiti);
  std::size_t rim = 0;
  for (mesh::Vertex v : face.vertices())
    if (face.is_border(v)) rim = v.idx();
  const std::string e = error_of([&] { resolve_curves(face, specs_of({{rim}}), false); });
  BOOST_TEST(contains(e, "(target) is on a boundary of the surface"));
}

BOOST_AUTO_TEST_CASE(cut_trees_open_the_surface_into_one_polygon) {
  const mesh::Mesh cow = fixtures::load_fixture(kCow);
  std::set<std::size_t> avoid;
  std::vector<std::vector<std::size_t>> lists;
  for (std::size_t start : {10u, 600u, 1200u, 1800u, 2400u}) lists.push_back(walk_from(cow, start, 3, avoid));
  lists.push_back({2800});  // a point feature
  const std::vector<FeatureCurve> curves = resolve_curves(cow, specs_of(lists), true);
  const CutTree t = cut_tree(cow, curves);
  // Five curves, one point: 5 curve paths + 5 tethers, in order C1 T1 C2 T2 ... C5 T5 (to the point).
  BOOST_TEST(t.paths.size() == 10u);
  BOOST_TEST(t.boundaries.empty());
  std::vector<int> expected;
  for (int i = 0; i < 5; ++i) expected.insert(expected.end(), {i, -1});
  BOOST_TEST(t.role == expected);
  // Paths are simple, joined end to start, and disjoint except where they meet.
  std::map<std::size_t, int> uses;
  for (std::size_t k = 0; k < t.paths.size(); ++k) {
    if (k > 0) BOOST_TEST((cow.target(t.paths[k - 1].back()) == cow.source(t.paths[k].front())));
    for (mesh::Halfedge h : t.paths[k]) ++uses[cow.source(h).idx()];
  }
  ++uses[cow.target(t.paths.back().back()).idx()];
  BOOST_TEST(cow.target(t.paths.back().back()).idx() == 2800u);
  for (const auto& [v, n] : uses) BOOST_TEST(n == 1, "vertex " << v << " used " << n << " times");
  // The slice is one disk with the word 1 .. 10 -10 .. -1, genus 0 when glued.
  std::vector<topology::InputLocation> at;
  for (mesh::Vertex v : cow.vertices()) at.push_back({{v, 1.0}});
  const param::SlicedSurface s = param::slice_along_paths(cow, at, t.paths);
  std::vector<int> word;
  for (int i = 1; i <= 10; ++i) word.push_back(i);
  for (int i = 10; i >= 1; --i) word.push_back(-i);
  BOOST_TEST(s.word == word);
  const mesh::TopologyReport r = mesh::compute_topology_report(s.disk.mesh);
  BOOST_TEST(r.euler_characteristic == 1);
  BOOST_TEST(r.boundary_loops.size() == 1u);
  // Too few features on a closed sphere.
  const std::string e = error_of([&] { cut_tree(cow, {curves[0]}); });
  BOOST_TEST(contains(e, "at least two features"));
}

// A guided tether runs beside its polyline, even where that is a detour: two points on the cow
// joined through a third vertex ten edges off their shortest path.
BOOST_AUTO_TEST_CASE(guided_tethers_follow_their_polyline) {
  const mesh::Mesh cow = fixtures::load_fixture(kCow);
  const std::vector<FeatureCurve> curves = resolve_curves(cow, specs_of({{10}, {1800}}), true);
  CutTree plain = cut_tree(cow, curves);
  // two points: their one tether, split in two at its middle
  BOOST_TEST_REQUIRE(plain.tether_count() == 2u);
  BOOST_TEST_REQUIRE(plain.split);
  auto joined = [](CutTree& t) { t.paths.front().insert(t.paths.front().end(), t.paths[1].begin(), t.paths[1].end()); };
  joined(plain);
  // the detour: through the vertex farthest from the plain tether
  const std::vector<char> none(cow.number_of_vertices(), 0);
  auto distance_to = [&](const mesh::Point3& p, const std::vector<mesh::Point3>& line) {
    double d = std::sqrt(CGAL::squared_distance(p, line.front()));
    for (std::size_t i = 0; i + 1 < line.size(); ++i)
      d = std::min(d, std::sqrt(CGAL::squared_distance(p, mesh::Kernel::Segment_3(line[i], line[i + 1]))));
    return d;
  };
  auto points_of = [&](const topology::Loop& path) {
    std::vector<mesh::Point3> line{cow.point(cow.source(path.front()))};
    for (mesh::Halfedge h : path) line.push_back(cow.point(cow.target(h)));
    return line;
  };
  const std::vector<mesh::Point3> plain_line = points_of(plain.paths.front());
  double mean_edge = 0;
  for (auto e : cow.edges()) mean_edge += std::sqrt(CGAL::squared_distance(cow.point(cow.vertex(e, 0)), cow.point(cow.vertex(e, 1))));
  mean_edge /= static_cast<double>(cow.number_of_edges());
  // a vertex about ten edges off the plain tether, as far from one point as from the other (so
  // the detour's two legs arrive from different sides and do not run over each other)
  const mesh::Point3 &pa = cow.point(curves[0].vertices.front()), &pb = cow.point(curves[1].vertices.front());
  mesh::Vertex far = curves[0].vertices.front();
  double best = std::numeric_limits<double>::infinity();
  for (mesh::Vertex v : cow.vertices()) {
    const mesh::Point3& p = cow.point(v);
    const double score = std::abs(distance_to(p, plain_line) - 10 * mean_edge) +
                         std::abs(std::sqrt(CGAL::squared_distance(p, pa)) - std::sqrt(CGAL::squared_distance(p, pb)));
    if (score < best) {
      best = score;
      far = v;
    }
  }
  const auto leg1 = shortest_path(cow, {curves[0].vertices.front()}, far, none), leg2 = shortest_path(cow, {far}, curves[1].vertices.front(), none);
  BOOST_TEST_REQUIRE((leg1 && leg2));
  std::vector<mesh::Point3> detour = points_of(*leg1);
  const std::vector<mesh::Point3> second = points_of(*leg2);
  detour.insert(detour.end(), second.begin() + 1, second.end());
  const TetherGuide guide{detour};
  CutTree guided = cut_tree(cow, curves, {}, {}, &guide);
  BOOST_TEST((guided.role == plain.role));
  joined(guided);
  // every vertex of the guided tether near the detour, and the detour's far vertex near the tether
  const std::vector<mesh::Point3> guided_line = points_of(guided.paths.front());
  double worst = 0;
  for (const mesh::Point3& p : guided_line) worst = std::max(worst, distance_to(p, detour));
  BOOST_TEST_MESSAGE("guided tether: " << guided.paths.front().size() << " edges (plain " << plain.paths.front().size() << "), at most "
                                       << worst / mean_edge << " mean edges from its polyline; the plain one passes "
                                       << distance_to(cow.point(far), plain_line) / mean_edge << " from the far vertex");
  BOOST_TEST(worst <= 2 * mean_edge);
  BOOST_TEST(distance_to(cow.point(far), guided_line) <= 2 * mean_edge);
  BOOST_TEST(distance_to(cow.point(far), plain_line) > 8 * mean_edge);
  // the tree is still one simple path from the first point to the second
  std::set<std::uint32_t> seen{cow.source(guided.paths.front().front()).idx()};
  for (mesh::Halfedge h : guided.paths.front()) BOOST_TEST(seen.insert(cow.target(h).idx()).second);
  BOOST_TEST((cow.source(guided.paths.front().front()) == curves[0].vertices.front()));
  BOOST_TEST((cow.target(guided.paths.front().back()) == curves[1].vertices.front()));
}

// A guide that would wall off a later tether's end is not followed there: two points A and B and
// a curve C on the cow, the tree A -> B -> C's start; the first tether's polyline comes to the
// middle of C's one side, runs round C's start through the vertices next to C and back along the
// other side, so that the path following it would leave C's start no free neighbour. That tether
// is routed plain (counted), and the tree is made.
BOOST_AUTO_TEST_CASE(a_guide_that_walls_off_a_later_tether_is_not_followed) {
  const mesh::Mesh cow = fixtures::load_fixture(kCow);
  // C: a walk of 12 edges whose faces' rim is one simple loop (the first such start of a few)
  std::vector<std::size_t> c;
  std::set<std::uint32_t> on_c;
  std::vector<mesh::Vertex> loop;
  for (std::size_t from : {1800, 1500, 1200, 900, 600, 300}) {
    std::set<std::size_t> avoid;
    c = walk_from(cow, from, 12, avoid);
    on_c = std::set<std::uint32_t>(c.begin(), c.end());
    auto in_star = [&](mesh::Face f) {
      for (mesh::Vertex v : cow.vertices_around_face(cow.halfedge(f)))
        if (on_c.count(v.idx())) return true;
      return false;
    };
    std::map<std::uint32_t, mesh::Halfedge> rim_from;  // rim halfedge by its source
    std::size_t rim = 0;
    for (mesh::Halfedge h : cow.halfedges())
      if (!cow.is_border(h) && in_star(cow.face(h)) && !in_star(cow.face(cow.opposite(h)))) {
        rim_from[cow.source(h).idx()] = h;
        ++rim;
      }
    if (rim_from.size() != rim) continue;  // pinched
    loop = {cow.source(rim_from.begin()->second)};
    for (std::size_t guard = 0; guard < rim; ++guard) {
      const mesh::Vertex next = cow.target(rim_from.at(loop.back().idx()));
      if (next == loop.front()) break;
      loop.push_back(next);
    }
    if (loop.size() == rim) break;
    loop.clear();
  }
  BOOST_TEST_REQUIRE(!loop.empty());
  // each loop vertex's place along C (its nearest C vertex's index): the loop from one side's
  // middle round C's start (index 0) to the other side's middle
  auto along = [&](mesh::Vertex v) {
    std::size_t best = 0;
    for (std::size_t i = 1; i < c.size(); ++i)
      if (CGAL::squared_distance(cow.point(v), cow.point(mesh::Vertex(c[i]))) < CGAL::squared_distance(cow.point(v), cow.point(mesh::Vertex(c[best]))))
        best = i;
    return best;
  };
  const std::size_t n = loop.size();
  std::size_t start = 0;  // a loop vertex at C's start
  for (std::size_t i = 0; i < n; ++i)
    if (along(loop[i]) == 0) start = i;
  std::size_t lo = start, hi = start;  // walk out both ways to the middle
  while (along(loop[(lo + n - 1) % n]) <= 8 && (lo + n - 1) % n != hi) lo = (lo + n - 1) % n;
  while (along(loop[(hi + 1) % n]) <= 8 && (hi + 1) % n != lo) hi = (hi + 1) % n;
  std::vector<mesh::Vertex> u;
  for (std::size_t i = lo; i != hi; i = (i + 1) % n) u.push_back(loop[i]);
  u.push_back(loop[hi]);
  BOOST_TEST_REQUIRE(u.size() >= 10u);
  // A and B: about eight edges out from the two middles, each nearer its own
  std::vector<char> none(cow.number_of_vertices(), 0);
  auto hops = [&](mesh::Vertex from) {
    std::vector<std::size_t> d(cow.number_of_vertices(), SIZE_MAX);
    std::vector<mesh::Vertex> queue{from};
    d[from.idx()] = 0;
    for (std::size_t i = 0; i < queue.size(); ++i)
      for (mesh::Vertex w : cow.vertices_around_target(cow.halfedge(queue[i])))
        if (d[w.idx()] == SIZE_MAX && !on_c.count(w.idx())) {
          d[w.idx()] = d[queue[i].idx()] + 1;
          queue.push_back(w);
        }
    return d;
  };
  const std::vector<std::size_t> d_lo = hops(u.front()), d_hi = hops(u.back());
  auto out_from = [&](const std::vector<std::size_t>& mine, const std::vector<std::size_t>& other) {
    mesh::Vertex best = u.front();
    long score = -1000000;
    for (mesh::Vertex v : cow.vertices())
      if (mine[v.idx()] == 8 && other[v.idx()] != SIZE_MAX && static_cast<long>(other[v.idx()]) > score) {
        score = static_cast<long>(other[v.idx()]);
        best = v;
      }
    return best;
  };
  const mesh::Vertex a = out_from(d_lo, d_hi), b = out_from(d_hi, d_lo);
  BOOST_TEST_MESSAGE("A " << a.idx() << ", B " << b.idx() << ", C from " << c.front() << "; the polyline's loop part " << u.size() << " of the "
                           << loop.size() << " vertices next to C");
  const std::vector<FeatureCurve> curves = resolve_curves(cow, specs_of({{a.idx()}, {b.idx()}, c}), true);
  BOOST_TEST_CHECKPOINT("the plain tree");
  const CutTree plain = cut_tree(cow, curves);
  // the polyline: A to the first middle, the loop round C's start, the second middle to B
  const auto leg_a = shortest_path(cow, {a}, u.front(), none), leg_b = shortest_path(cow, {u.back()}, b, none);
  BOOST_TEST_REQUIRE((leg_a && leg_b));
  std::vector<mesh::Point3> line{cow.point(a)};
  for (mesh::Halfedge h : *leg_a) line.push_back(cow.point(cow.target(h)));
  for (std::size_t i = 1; i < u.size(); ++i) line.push_back(cow.point(u[i]));
  for (mesh::Halfedge h : *leg_b) line.push_back(cow.point(cow.target(h)));
  const TetherGuide guide{line};
  BOOST_TEST_CHECKPOINT("the guided tree");
  const CutTree guided = cut_tree(cow, curves, {}, {}, &guide);
  BOOST_TEST(guided.unguided_tethers == 1u);
  BOOST_TEST((guided.paths.front() == plain.paths.front()));
  BOOST_TEST(guided.tether_count() == plain.tether_count());
}

BOOST_AUTO_TEST_CASE(a_boundary_joins_the_tree_as_one_unpaired_side) {
  const mesh::Mesh face = fixtures::load_fixture(kNefertiti);
  // Two interior vertices far from the rim and from each other.
  const std::vector<std::size_t> interior = off_the_rim(face);
  BOOST_TEST_REQUIRE(interior.size() > 10u);
  const std::vector<FeatureCurve> curves = resolve_curves(face, specs_of({{interior[0]}, {interior[interior.size() / 2]}}), true);
  const CutTree t = cut_tree(face, curves);
  BOOST_TEST(t.role == (std::vector<int>{-1, -1}));  // T0 from the rim, T1 between the points
  BOOST_TEST_REQUIRE(t.boundaries.size() == 1u);
  BOOST_TEST((face.source(t.boundaries[0].front()) == face.source(t.paths[0].front())));
  std::vector<topology::InputLocation> at;
  for (mesh::Vertex v : face.vertices()) at.push_back({{v, 1.0}});
  const param::SlicedSurface s = param::slice_along_paths(face, at, t.paths, t.boundaries);
  BOOST_TEST(s.word == (std::vector<int>{1, 2, -2, -1, param::kBoundaryLetter}));
}

// A curve along two edges of one triangle, ending at a leaf of the tree (nothing leaves its last
// vertex): the triangle's third edge joins two vertices of the cut. Unsplit, the triangle would
// have its three corners on one straight side of the disk, zero area in any fixed-border map
// (the devil-to-Nefertiti nose ridge was refused so: "1 zero-area triangles").
BOOST_AUTO_TEST_CASE(a_curve_round_a_triangle_has_its_chord_split_at_the_leaf) {
  const mesh::Mesh face = fixtures::load_fixture(kNefertiti);
  const std::vector<std::size_t> deep = off_the_rim(face);
  const std::set<std::size_t> deep_set(deep.begin(), deep.end());
  std::vector<std::size_t> curve;
  for (mesh::Face f : face.faces()) {
    std::vector<std::size_t> corners;
    for (mesh::Vertex v : face.vertices_around_face(face.halfedge(f))) corners.push_back(v.idx());
    if (std::all_of(corners.begin(), corners.end(), [&](std::size_t v) { return deep_set.count(v) > 0; })) {
      curve = corners;
      break;
    }
  }
  BOOST_TEST_REQUIRE(curve.size() == 3u);
  const std::vector<FeatureCurve> curves = resolve_curves(face, specs_of({curve}), true);
  const CutTree t = cut_tree(face, curves);
  BOOST_TEST_REQUIRE(t.paths.size() == 2u);  // T0 from the rim to the curve's start, the curve
  BOOST_TEST((face.target(t.paths[1].back()) == mesh::Vertex(static_cast<std::uint32_t>(curve[2]))));
  std::vector<topology::InputLocation> at;
  for (mesh::Vertex v : face.vertices()) at.push_back({{v, 1.0}});
  const param::SlicedSurface s = param::slice_along_paths(face, at, t.paths, t.boundaries);
  BOOST_TEST(s.split_chords >= 1u);  // the edge from the curve's start to its leaf end, at least
  // No triangle of the disk has all three corners on the border.
  std::vector<char> on_border(s.disk.mesh.number_of_vertices(), 0);
  for (const param::DiskSide& side : s.sides)
    for (mesh::Vertex v : side.vertices) on_border[v.idx()] = 1;
  std::size_t flat = 0;
  for (mesh::Face f : s.disk.mesh.faces()) {
    bool all = true;
    for (mesh::Vertex v : s.disk.mesh.vertices_around_face(s.disk.mesh.halfedge(f))) all = all && on_border[v.idx()];
    flat += all ? 1 : 0;
  }
  BOOST_TEST(flat == 0u);
  const param::DiskEmbedding e = param::embed_disk(s);
  BOOST_TEST(e.certificate.valid(), e.certificate.describe());
}

BOOST_AUTO_TEST_CASE(double_covers_have_genus_2g_plus_n_minus_1) {
  const mesh::Mesh cow = fixtures::load_fixture(kCow);
  std::set<std::size_t> avoid;
  std::vector<std::vector<std::size_t>> lists;
  for (std::size_t start : {10u, 600u, 1200u, 1800u, 2400u, 2000u, 300u, 900u}) lists.push_back(walk_from(cow, start, 2, avoid));
  for (std::size_t n = 1; n <= lists.size(); ++n) {
    const std::vector<std::vector<std::size_t>> some(lists.begin(), lists.begin() + static_cast<std::ptrdiff_t>(n));
    const std::optional<long> g = doubled_genus(cow, resolve_curves(cow, specs_of(some), true));
    BOOST_TEST_REQUIRE(g.has_value());
    BOOST_TEST(*g == static_cast<long>(n) - 1);  // Table 1: g' = 2g + n - 1, g = 0
  }
  BOOST_TEST(!doubled_genus(cow, resolve_curves(cow, specs_of({{5}, {900}}), true)).has_value());  // points only
  // A face: its boundary is a feature too (n = 2 curves + 1 boundary: g' = 2).
  const mesh::Mesh face = fixtures::load_fixture(kNefertiti);
  const std::vector<std::size_t> deep = off_the_rim(face);
  std::set<std::size_t> face_avoid;
  for (mesh::Vertex v : face.vertices())
    if (face.is_border(v)) face_avoid.insert(v.idx());
  std::vector<std::vector<std::size_t>> two;
  for (std::size_t k : {deep[0], deep[deep.size() - 1]}) two.push_back(walk_from(face, k, 1, face_avoid));
  const std::optional<long> gf = doubled_genus(face, resolve_curves(face, specs_of(two), true));
  BOOST_TEST_REQUIRE(gf.has_value());
  BOOST_TEST(*gf == 2);
}

BOOST_AUTO_TEST_SUITE_END()
