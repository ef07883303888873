#include "features/feature_map.h"

#include "mesh/build_mesh.h"
#include "mesh/topology_report.h"
#include "param/slice_basis.h"
#include "relax/disk_relax.h"
#include "relax/progressive_sphere.h"
#include "topology/canonical_basis.h"

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Polygon_mesh_processing/locate.h>

#include <algorithm>
#include <chrono>
#include <limits>
#include <map>
#include <memory>
#include <set>

namespace topomap::features {
namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::vector<topology::InputLocation> identity_locations(const Mesh& m) {
  std::vector<topology::InputLocation> at;
  at.reserve(m.number_of_vertices());
  for (Vertex v : m.vertices()) at.push_back({{v, 1.0}});
  return at;
}

using EdgeKey = std::pair<std::uint32_t, std::uint32_t>;
EdgeKey key(std::uint32_t a, std::uint32_t b) { return {std::min(a, b), std::max(a, b)}; }

// Per feature: the glued meta-mesh edges carried by that feature's edges of one input.
std::vector<std::set<EdgeKey>> meta_edges_along(const map::SurfaceMap& m, const map::GluedOverlay& g, bool of_source,
                                               const std::vector<FeatureCurve>& curves) {
  std::map<EdgeKey, std::size_t> feature_of;  // surface edge -> feature (input vertices keep their numbers)
  for (std::size_t i = 0; i < curves.size(); ++i) {
    for (std::size_t k = 0; k + 1 < curves[i].vertices.size(); ++k)
      feature_of[key(curves[i].vertices[k].idx(), curves[i].vertices[k + 1].idx())] = i;
    if (curves[i].closed) feature_of[key(curves[i].closing().first.idx(), curves[i].closing().second.idx())] = i;
  }
  const param::DiskEmbedding& e = of_source ? m.source : m.target;
  const exact::TriangulationTopology& topo = of_source ? *g.ta : *g.tb;
  std::vector<std::set<EdgeKey>> along(curves.size());
  for (const exact::MetaEdge& me : m.overlay.edges) {
    const exact::Support& s = of_source ? me.a : me.b;
    if (s.kind != exact::Support::Edge) continue;
    const auto& ends = topo.edge_vertices(s.id);
    const auto it = feature_of.find(key(e.sliced.disk.original_vertex[ends[0]].idx(), e.sliced.disk.original_vertex[ends[1]].idx()));
    if (it == feature_of.end()) continue;
    along[it->second].insert(key(m.meta.glued_from[me.v0], m.meta.glued_from[me.v1]));
  }
  return along;
}


// The closed curves of `curves` walked the other way from their start: v0, vk, ..., v1.
std::vector<FeatureCurve> walked_back(const Mesh& m, std::vector<FeatureCurve> curves) {
  for (FeatureCurve& c : curves) {
    if (!c.closed) continue;
    std::reverse(c.vertices.begin() + 1, c.vertices.end());
    c.path.clear();
    for (std::size_t k = 0; k + 1 < c.vertices.size(); ++k) c.path.push_back(m.halfedge(c.vertices[k], c.vertices[k + 1]));
  }
  return curves;
}

// The faces on the side of a closed curve that is a disc (Euler characteristic 1), or nullopt
// when neither side is one: the curve runs round a handle (does not separate), or has handles
// on both sides.
std::optional<std::vector<char>> disc_side(const Mesh& m, const FeatureCurve& c) {
  std::vector<char> wall(m.number_of_edges(), 0), side(m.number_of_faces(), 0);
  for (Halfedge h : c.path) wall[m.edge(h).idx()] = 1;
  wall[m.edge(m.halfedge(c.closing().first, c.closing().second)).idx()] = 1;
  std::vector<mesh::Face> stack{*m.faces().begin()};
  side[stack.back().idx()] = 1;
  while (!stack.empty()) {
    const mesh::Face f = stack.back();
    stack.pop_back();
    for (Halfedge h : m.halfedges_around_face(m.halfedge(f))) {
      if (wall[m.edge(h).idx()] || m.is_border(m.opposite(h))) continue;
      const mesh::Face g = m.face(m.opposite(h));
      if (!side[g.idx()]) {
        side[g.idx()] = 1;
        stack.push_back(g);
      }
    }
  }
  for (char inside : {char(1), char(0)}) {
    std::set<std::uint32_t> v, e;
    long faces = 0;
    for (mesh::Face f : m.faces()) {
      if (side[f.idx()] != inside) continue;
      ++faces;
      for (Halfedge h : m.halfedges_around_face(m.halfedge(f))) {
        v.insert(m.target(h).idx());
        e.insert(m.edge(h).idx());
      }
    }
    if (faces > 0 && static_cast<long>(v.size()) - static_cast<long>(e.size()) + faces == 1) {
      if (!inside)
        for (char& x : side) x = !x;
      return side;
    }
  }
  return std::nullopt;
}

// A canonical basis whose loops keep clear of the feature tree, and the cut graph made of it, a
// tether T0 from the base into one corner of the polygon, and the tree (genus >= 1).
struct BasisCut {
  topology::BasisSet set;                        // one basis: the one the cut is made of
  std::vector<topology::Loop> tree_paths;        // on set.mesh
  std::vector<char> blocked;                     // loop and feature vertices of set.mesh
  std::vector<std::vector<Vertex>> first_steps;  // per polygon corner: T0's possible first vertices
  std::vector<topology::Loop> paths;             // a1 b1 ... ag bg, T0, then the tree's paths
  std::vector<std::pair<Vertex, Vertex>> chords; // the tree's (closed curves' closing edges; same vertices on set.mesh)
  // Classes (input generator coordinates) of the enumeration's basis 0, the frame f* is given in,
  // and of the basis the cut is made of.
  map::Matrix frame_classes, own_classes;
};

// Per vertex of m: whether it is on the tree's paths or on a feature (points included).
std::vector<char> tree_vertices(const Mesh& m, const CutTree& tree, const std::vector<FeatureCurve>& curves) {
  std::vector<char> on_tree(m.number_of_vertices(), 0);
  for (const topology::Loop& p : tree.paths)
    for (Halfedge h : p) on_tree[m.source(h).idx()] = on_tree[m.target(h).idx()] = 1;
  for (const FeatureCurve& c : curves)
    for (Vertex v : c.vertices) on_tree[v.idx()] = 1;
  return on_tree;
}

// The first `count` canonical bases through one vertex clear of the tree and features, their
// loops routed clear of the tree (the enumeration of topology::canonical_bases).
topology::BasisSet bases_clear_of(const Mesh& m, const CutTree& tree, const std::vector<FeatureCurve>& curves, std::size_t count) {
  Vertex base = Mesh::null_vertex();
  const std::vector<char> on_tree = tree_vertices(m, tree, curves);
  // (not inside a closed curve: the loops could not leave the disc it bounds)
  std::vector<char> in_disc(m.number_of_vertices(), 0);
  for (const FeatureCurve& c : curves)
    if (c.closed)
      if (const std::optional<std::vector<char>> disc = disc_side(m, c))
        for (mesh::Face f : m.faces())
          if ((*disc)[f.idx()])
            for (Vertex x : m.vertices_around_face(m.halfedge(f))) in_disc[x.idx()] = 1;
  for (Vertex v : m.vertices()) {
    bool clear = !on_tree[v.idx()] && !in_disc[v.idx()];
    for (Vertex w : m.vertices_around_target(m.halfedge(v))) clear = clear && !on_tree[w.idx()];
    if (clear && (base == Mesh::null_vertex() || m.degree(v) > m.degree(base))) base = v;
  }
  if (base == Mesh::null_vertex()) throw FeatureError("the features leave no vertex clear of them for the basis");
  // The routing treats the tree's edges as already cut: loops cross faces and edges only, never
  // vertices but the base, so they keep clear of the whole tree.
  topology::BasisOptions options;
  options.count = count;
  for (const topology::Loop& p : tree.paths)
    for (Halfedge h : p) options.keep_clear.emplace_back(m.source(h), m.target(h));
  options.keep_clear.insert(options.keep_clear.end(), tree.chords.begin(), tree.chords.end());  // kept whole
  try {
    return topology::canonical_bases(m, base, options);
  } catch (const std::exception& e) {
    // With edges kept clear the routing has less room; where it runs out (or its cut-and-paste
    // moves no longer fit) the pair cannot be mapped this way.
    throw FeatureError(std::string("the canonical basis cannot be routed clear of the features (") + e.what() + ")");
  }
}

// The cut graph of basis `index` of `set` (from bases_clear_of on m), before T0 is attached.
BasisCut cut_of(const Mesh& m, const CutTree& tree, const std::vector<FeatureCurve>& curves, const topology::BasisSet& set,
                std::size_t index) {
  const std::vector<char> on_tree = tree_vertices(m, tree, curves);
  BasisCut out;
  // The basis' own slice splits the chords between loop vertices: T0 then has room to leave the
  // base, and the cut graph lives on that surface (its loops are the same curves).
  const param::SlicedSurface plain = param::slice_along_basis(set, index);
  out.set.mesh = plain.surface;
  out.set.input_location = plain.input_location;
  out.set.base = plain.base;
  out.set.ucs_layers = set.ucs_layers;
  topology::HomologyBasis b = set.bases.at(index);
  b.loops = plain.loops;
  out.frame_classes = set.bases.at(0).classes;
  out.own_classes = b.classes;
  out.set.bases = {b};
  const Mesh& s = out.set.mesh;
  out.blocked.assign(s.number_of_vertices(), 0);
  for (const topology::Loop& l : out.set.bases.at(0).loops)
    for (Halfedge h : l) {
      const std::size_t v = s.source(h).idx();
      if (v < on_tree.size() && on_tree[v]) throw FeatureError("the canonical basis could not be routed clear of the features");
      out.blocked[v] = 1;
    }
  for (const topology::Loop& p : tree.paths) {
    topology::Loop q;
    for (Halfedge h : p) {
      const Halfedge g = s.halfedge(m.source(h), m.target(h));
      if (g == Mesh::null_halfedge()) throw FeatureError("the canonical basis could not be routed clear of the features");
      q.push_back(g);
    }
    out.tree_paths.push_back(q);
  }
  for (const auto& [u, w] : tree.chords)
    if (s.halfedge(u, w) == Mesh::null_halfedge()) throw FeatureError("the canonical basis crossed a closed curve's closing edge");
  out.chords = tree.chords;
  for (Vertex v : m.vertices())
    if (on_tree[v.idx()]) out.blocked[v.idx()] = 1;  // the tree, point features included
  // Per corner of the polygon (a copy of the base in the cut disk): the free vertices one edge
  // from the base inside that corner.
  const Mesh& disk = plain.disk.mesh;
  for (const param::DiskSide& side : plain.sides) {
    const Vertex corner = side.vertices.front();
    std::vector<Vertex> steps;
    for (Halfedge in : disk.halfedges_around_target(disk.halfedge(corner))) {
      if (disk.is_border(disk.edge(in))) continue;
      const Vertex w = plain.disk.original_vertex[disk.source(in).idx()];
      if (w.idx() < s.number_of_vertices() && !out.blocked[w.idx()] && s.halfedge(out.set.base, w) != Mesh::null_halfedge())
        steps.push_back(w);
    }
    out.first_steps.push_back(steps);
  }
  return out;
}

// T0 from the base, leaving it inside `corner`, to the start of the first feature; false if the
// loops and features wall that corner off. The cut graph's loops are the basis' own, or `loops`
// (the same curves relabelled by a rotation tau).
bool attach_tree(BasisCut& c, std::size_t corner, Vertex first_feature, const std::vector<topology::Loop>* loops = nullptr) {
  const Mesh& s = c.set.mesh;
  const std::optional<topology::Loop> rest = shortest_path(s, c.first_steps.at(corner), first_feature, c.blocked);
  if (!rest || rest->empty()) return false;
  topology::Loop t0{s.halfedge(c.set.base, s.source(rest->front()))};
  t0.insert(t0.end(), rest->begin(), rest->end());
  c.paths = loops ? *loops : c.set.bases.at(0).loops;
  c.paths.push_back(t0);
  c.paths.insert(c.paths.end(), c.tree_paths.begin(), c.tree_paths.end());
  return true;
}


// Midpoint subdivision (every edge split, every triangle in four; geometry unchanged), for
// surfaces too coarse for the basis loops, the tether and the features to pass each other.
// Vertices keep their numbers; the midpoint of edge e is vertex V + e.
struct Refined {
  Mesh mesh;
  std::vector<topology::InputLocation> location;  // per vertex, over the unrefined mesh's vertices
};

Refined refine_midpoints(const Mesh& m) {
  const std::uint32_t n = static_cast<std::uint32_t>(m.number_of_vertices());
  std::vector<mesh::Point3> points;
  Refined r;
  for (Vertex v : m.vertices()) {
    points.push_back(m.point(v));
    r.location.push_back({{v, 1.0}});
  }
  for (mesh::Edge e : m.edges()) {
    const Halfedge h = m.halfedge(e);
    const mesh::Point3 &a = m.point(m.source(h)), &b = m.point(m.target(h));
    points.emplace_back(0.5 * (a.x() + b.x()), 0.5 * (a.y() + b.y()), 0.5 * (a.z() + b.z()));
    r.location.push_back({{m.source(h), 0.5}, {m.target(h), 0.5}});
  }
  std::vector<std::array<std::uint32_t, 3>> triangles;
  for (mesh::Face f : m.faces()) {
    std::array<std::uint32_t, 3> c{}, mid{};
    int k = 0;
    for (Halfedge h : m.halfedges_around_face(m.halfedge(f))) {
      c[static_cast<std::size_t>(k)] = m.source(h).idx();
      mid[static_cast<std::size_t>(k)] = n + m.edge(h).idx();
      ++k;
    }
    triangles.push_back({c[0], mid[0], mid[2]});
    triangles.push_back({mid[0], c[1], mid[1]});
    triangles.push_back({mid[2], mid[1], c[2]});
    triangles.push_back({mid[0], mid[1], mid[2]});
  }
  mesh::BuiltMesh built = mesh::build_manifold_mesh(points, triangles);
  if (!built.ok()) throw std::logic_error("refine_midpoints: " + built.problem);
  r.mesh = std::move(built.mesh);
  return r;
}

std::vector<FeatureCurve> refine_curves(const Mesh& m, const Refined& r, const std::vector<FeatureCurve>& curves) {
  const std::uint32_t n = static_cast<std::uint32_t>(m.number_of_vertices());
  std::vector<FeatureCurve> out;
  for (const FeatureCurve& c : curves) {
    FeatureCurve d;
    d.name = c.name;
    d.vertices.push_back(c.vertices.front());
    for (Halfedge h : c.path) {
      const Vertex mid(n + m.edge(h).idx());
      d.vertices.push_back(mid);
      d.vertices.push_back(m.target(h));
      d.path.push_back(r.mesh.halfedge(m.source(h), mid));
      d.path.push_back(r.mesh.halfedge(mid, m.target(h)));
    }
    if (c.closed) {  // the closing edge's first half joins the path; its second half closes it
      const auto [u, w] = c.closing();
      const Vertex mid(n + m.edge(m.halfedge(u, w)).idx());
      d.path.push_back(r.mesh.halfedge(u, mid));
      d.vertices.push_back(mid);
      d.closed = true;
    }
    out.push_back(std::move(d));
  }
  return out;
}

// Locations over a mesh's vertices rewritten over the vertices it was refined from.
void compose(std::vector<topology::InputLocation>& at, const std::vector<topology::InputLocation>& through) {
  for (topology::InputLocation& loc : at) {
    std::map<std::size_t, double> w;
    for (const auto& [v, x] : loc)
      for (const auto& [u, y] : through[v.idx()]) w[u.idx()] += x * y;
    loc.clear();
    for (const auto& [u, x] : w) loc.emplace_back(Vertex(static_cast<Mesh::size_type>(u)), x);
  }
}

}  // namespace

FeatureCutGraph feature_cut_graph(const Mesh& mesh, const std::vector<FeatureCurve>& curves, const std::vector<Vertex>& markers) {
  const mesh::TopologyReport r = mesh::compute_topology_report(mesh);
  if (r.genus != 0 && !r.boundary_loops.empty())
    throw FeatureError("feature cuts of genus-" + std::to_string(r.genus) + " surfaces with boundary are not supported yet");
  FeatureCutGraph out;
  out.doubled_genus = doubled_genus(mesh, curves);
  const CutTree tree = cut_tree(mesh, curves, markers);
  auto tree_labels = [&] {
    std::vector<std::string> l;
    std::size_t tethers = r.genus == 0 ? 0 : 1;
    for (int role : tree.role) l.push_back(role >= 0 ? curves[static_cast<std::size_t>(role)].name : "tether " + std::to_string(tethers++));
    return l;
  };
  if (r.genus == 0) {
    out.mesh = mesh;
    out.paths = tree.paths;
    out.labels = tree_labels();
    out.word = param::slice_along_paths(mesh, identity_locations(mesh), tree.paths, tree.boundaries, tree.chords).word;
    return out;
  }
  BasisCut c = cut_of(mesh, tree, curves, bases_clear_of(mesh, tree, curves, 1), 0);
  bool attached = false;
  for (std::size_t corner = 0; corner < c.first_steps.size() && !attached; ++corner)
    attached = !c.first_steps[corner].empty() && attach_tree(c, corner, curves.front().vertices.front());
  if (!attached) throw FeatureError("no corner of the basis' polygon reaches the first feature clear of the basis loops");
  out.mesh = c.set.mesh;
  out.paths = c.paths;
  for (int i = 1; i <= r.genus; ++i) {
    out.labels.push_back("a" + std::to_string(i));
    out.labels.push_back("b" + std::to_string(i));
  }
  out.labels.push_back("tether 0");
  for (const std::string& l : tree_labels()) out.labels.push_back(l);
  out.word = param::slice_along_paths(c.set.mesh, c.set.input_location, c.paths, {}, c.chords).word;
  return out;
}

namespace {

// A disc without features: where its boundary starts on the target is free. Eight starts
// spread along the target's boundary are mapped, then halfway to the best's neighbours three
// times, and the least distorted map is kept (the source's boundary starts at its first
// boundary vertex), then relaxed: the boundary slides from there.
FeatureMap map_disc_searching_start(const Mesh& source, const Mesh& target, const std::vector<FeatureCurve>& sc,
                                    const std::vector<FeatureCurve>& tc, const FeatureMapOptions& options) {
  constexpr std::size_t kDiscStarts = 8;
  auto first_rim_vertex = [](const Mesh& m) {
    for (Vertex v : m.vertices())
      if (m.is_border(v)) return v;
    return Mesh::null_vertex();
  };
  const topology::Loop rim = boundary_walk(target, first_rim_vertex(target));
  std::vector<double> run{0};
  for (Halfedge h : rim) run.push_back(run.back() + std::sqrt(CGAL::squared_distance(target.point(target.source(h)), target.point(target.target(h)))));
  std::optional<FeatureMap> best;
  FeatureMapOptions raw = options;  // the starts are compared unrelaxed, the best one relaxed
  raw.relax = false;
  std::vector<double> energies;
  std::vector<Vertex> starts;
  std::size_t chosen = 0;
  double chosen_at = 0;
  // the start at arc-length share t of the target's boundary (its nearest vertex), if not tried yet
  auto try_start = [&](double t) {
    t -= std::floor(t);
    std::size_t i = 0;
    while (i + 1 < rim.size() && run[i + 1] <= t * run.back()) ++i;
    if (i + 1 < rim.size() && run[i + 1] - t * run.back() < t * run.back() - run[i]) ++i;
    const Vertex v = target.source(rim[i]);
    if (std::find(starts.begin(), starts.end(), v) != starts.end()) return;
    starts.push_back(v);
    FeatureMap candidate = map_with_features(source, target, sc, tc, {first_rim_vertex(source)}, {v}, raw);
    energies.push_back(candidate.map.certificate.valid() ? candidate.map.distortion.symmetric_dirichlet.mean : std::numeric_limits<double>::infinity());
    if (!best || energies.back() < energies[chosen]) {
      best = std::move(candidate);
      chosen = energies.size() - 1;
      chosen_at = t;
    }
  };
  for (std::size_t k = 0; k < kDiscStarts; ++k) try_start(static_cast<double>(k) / kDiscStarts);
  for (double step = 0.5 / kDiscStarts; step > 1.0 / (16 * kDiscStarts); step /= 2) {
    const double around = chosen_at;
    try_start(around - step);
    try_start(around + step);
  }
  if (!best) throw FeatureError("the target's boundary has no vertex to start from");
  if (options.relax) {
    FeatureMap relaxed = map_with_features(source, target, sc, tc, {first_rim_vertex(source)}, {starts[chosen]}, options);
    if (relaxed.map.certificate.valid() || !best->map.certificate.valid()) best = std::move(relaxed);
  }
  best->features.start_energies = energies;
  best->features.boundary_start = starts[chosen];
  return std::move(*best);
}

// Closed genus 0 with only point features, on the sphere with the points pinned
// (relax/sphere_map.h): true when out was filled so; false with out.sphere_status saying why
// (the cut tree instead).
bool map_points_on_sphere(const Mesh& source, const Mesh& target, const std::vector<FeatureCurve>& sc, const std::vector<FeatureCurve>& tc,
                          const FeatureMapOptions& options, double resolving, FeatureMap& out) {
  FeatureAlignment& fa = out.features;
  map::MapOptions mo;
  mo.embed = options.embed;
  mo.preview = options.preview;
  mo.relax = options.relax ? map::MapOptions::Relax::Always : map::MapOptions::Relax::Never;
  for (std::size_t i = 0; i < sc.size(); ++i) mo.pins.emplace_back(sc[i].vertices.front(), tc[i].vertices.front());
  try {
    out.map = map::map_surfaces(source, target, mo);
    out.map.timings.features = resolving;
  } catch (const std::runtime_error& e) {
    if (sc.size() == 1) throw;
    out.sphere_status = e.what();  // the cut tree instead
  }
  if (out.sphere_status.empty()) {
    map::SurfaceMap& m = out.map;
    m.certificate.features_requested = true;
    if (options.preview) return true;
    bool all = m.certificate.metamesh_manifold;
    for (std::size_t i = 0; i < sc.size(); ++i) {
      const bool ok = all && m.meta.source_vertex_at[sc[i].vertices.front().idx()] == m.meta.target_vertex_at[tc[i].vertices.front().idx()];
      fa.aligned.push_back(ok);
      all = all && ok;
    }
    m.certificate.features_aligned = all;
    if (!all && m.certificate.problem.empty()) m.certificate.problem = "a point feature is not mapped onto its partner";
    return true;
  }
  return false;
}

// The map the target's tethers follow (genus 0, relaxing): one made without the cut tree, so
// that its images of the source's tethers are where the target's should run. A disc: the
// featureless disc map (its boundary's start searched, relaxed); closed: the sphere map with
// the features as landmarks (each point, each curve's ends and quarters), made between coarse
// copies of both meshes when both are large (the guide only steers shortest paths; at full size
// it took 70 s of the 90 s a 26k + 25k pair with 8 curves took). nullopt, `why` saying so, when
// there is none or it failed: the tethers are then shortest paths on each side alone.
struct Guide {
  map::SurfaceMap map;
  std::optional<relax::CoarseMesh> source_coarse;  // the map's source is this copy of the source (else the source)
  std::array<std::size_t, 2> vertices{0, 0};        // of the meshes the map was made between
};

std::optional<Guide> guide_map(const Mesh& source, const Mesh& target, const std::vector<FeatureCurve>& sc,
                               const std::vector<FeatureCurve>& tc, std::size_t boundaries, const FeatureMapOptions& options,
                               std::string& why);

// Per tether of `tree` (on the source), the polyline its vertices' images under `guide` make on
// the target (near it, where the guide is coarse: a vertex off the coarse source is located on
// it, its image the mean of its face's corners' images by its weights there).
TetherGuide tether_images(const Mesh& source, const CutTree& tree, const Guide& guide) {
  const map::SurfaceMap& g = guide.map;
  const Mesh& on = guide.source_coarse ? guide.source_coarse->mesh : source;
  // the guide's surface may have more vertices than its input (cuts, refinement): each input
  // vertex is the surface vertex located at it alone
  std::vector<std::uint32_t> surface_vertex(on.number_of_vertices(), UINT32_MAX);
  for (std::size_t s = 0; s < g.source_input.size(); ++s)
    if (g.source_input[s].size() == 1 && g.source_input[s].front().second == 1.0)
      surface_vertex.at(g.source_input[s].front().first.idx()) = static_cast<std::uint32_t>(s);
  auto image_of = [&](std::uint32_t v) {
    const std::uint32_t s = surface_vertex.at(v);
    if (s == UINT32_MAX || s >= g.meta.source_vertex_at.size()) throw std::logic_error("tether_images: an input vertex is no surface vertex");
    return g.meta.target_position[g.meta.source_vertex_at[s].idx()];
  };
  using Tree = CGAL::AABB_tree<CGAL::AABB_traits<mesh::Kernel, CGAL::AABB_face_graph_triangle_primitive<Mesh>>>;
  std::unique_ptr<Tree> tree_of_coarse;
  std::vector<std::uint32_t> coarse_of;  // per source vertex, the coarse vertex it is (UINT32_MAX: none)
  if (guide.source_coarse) {
    tree_of_coarse = std::make_unique<Tree>();
    CGAL::Polygon_mesh_processing::build_AABB_tree(on, *tree_of_coarse);
    coarse_of.assign(source.number_of_vertices(), UINT32_MAX);
    for (std::size_t i = 0; i < guide.source_coarse->original.size(); ++i) coarse_of.at(guide.source_coarse->original[i]) = static_cast<std::uint32_t>(i);
  }
  auto image = [&](Vertex v) -> Point3 {
    if (!guide.source_coarse) return image_of(v.idx());
    if (coarse_of[v.idx()] != UINT32_MAX) return image_of(coarse_of[v.idx()]);
    const auto at = CGAL::Polygon_mesh_processing::locate_with_AABB_tree(source.point(v), *tree_of_coarse, on);
    const mesh::Halfedge h = on.halfedge(at.first);
    const std::array<Vertex, 3> corner{on.source(h), on.target(h), on.target(on.next(h))};
    double x = 0, y = 0, z = 0;
    for (std::size_t k = 0; k < 3; ++k) {
      const Point3 p = image_of(corner[k].idx());
      x += at.second[k] * p.x();
      y += at.second[k] * p.y();
      z += at.second[k] * p.z();
    }
    return {x, y, z};
  };
  TetherGuide out;
  for (std::size_t i = 0; i < tree.paths.size(); ++i) {
    if (tree.role[i] >= 0) continue;
    std::vector<Point3> line{image(source.source(tree.paths[i].front()))};
    for (Halfedge h : tree.paths[i]) line.push_back(image(source.target(h)));
    out.push_back(std::move(line));
  }
  if (tree.split && out.size() == 2) {  // routed as one path
    out[0].insert(out[0].end(), out[1].begin() + 1, out[1].end());
    out.pop_back();
  }
  return out;
}

std::optional<Guide> guide_map(const Mesh& source, const Mesh& target, const std::vector<FeatureCurve>& sc,
                               const std::vector<FeatureCurve>& tc, std::size_t boundaries, const FeatureMapOptions& options,
                               std::string& why) {
  try {
    Guide out;
    out.vertices = {source.number_of_vertices(), target.number_of_vertices()};
    if (boundaries == 1) {
      out.map = map_disc_searching_start(source, target, {}, {}, options).map;
    } else if (boundaries == 0) {
      map::MapOptions mo;
      mo.embed = options.embed;
      // the vertex at arc-length share t of a curve
      auto at_share = [](const Mesh& m, const FeatureCurve& c, double t) {
        std::vector<double> run{0};
        for (std::size_t k = 0; k + 1 < c.vertices.size(); ++k)
          run.push_back(run.back() + std::sqrt(CGAL::squared_distance(m.point(c.vertices[k]), m.point(c.vertices[k + 1]))));
        std::size_t k = 0;
        while (k + 1 < run.size() && std::abs(run[k + 1] - t * run.back()) <= std::abs(run[k] - t * run.back())) ++k;
        return c.vertices[k];
      };
      std::vector<relax::Landmark> landmarks;
      for (std::size_t i = 0; i < sc.size(); ++i) {
        const int samples = sc[i].is_point() ? 1 : 5;
        for (int k = 0; k < samples; ++k) {
          const double t = samples == 1 ? 0.0 : static_cast<double>(k) / (samples - 1);
          landmarks.push_back({at_share(source, sc[i], t), at_share(target, tc[i], t)});
        }
      }
      if (source.number_of_vertices() > options.coarse_guide_above && target.number_of_vertices() > options.coarse_guide_above) {
        // coarse copies keeping every landmark, which is renumbered onto them
        auto coarse = [&](const Mesh& m, const std::vector<Vertex>& keep) {
          std::vector<char> flag(m.number_of_vertices(), 0);
          for (Vertex v : keep) flag[v.idx()] = 1;
          std::optional<relax::CoarseMesh> c = relax::coarsen(m, options.guide_vertices, flag);
          if (!c) throw std::runtime_error("the mesh could not be coarsened");
          return std::move(*c);
        };
        std::vector<Vertex> ks, kt;
        for (const relax::Landmark& l : landmarks) {
          ks.push_back(l.source);
          kt.push_back(l.target);
        }
        relax::CoarseMesh cs = coarse(source, ks), ct = coarse(target, kt);
        auto renumber = [](const relax::CoarseMesh& c, Vertex v) {
          const auto it = std::find(c.original.begin(), c.original.end(), v.idx());
          if (it == c.original.end()) throw std::logic_error("guide_map: a landmark was collapsed");
          return Vertex(static_cast<Mesh::size_type>(it - c.original.begin()));
        };
        for (relax::Landmark& l : landmarks) l = {renumber(cs, l.source), renumber(ct, l.target)};
        mo.relaxation.landmarks = landmarks;
        out.map = map::map_surfaces(cs.mesh, ct.mesh, mo);
        out.vertices = {cs.mesh.number_of_vertices(), ct.mesh.number_of_vertices()};
        out.source_coarse = std::move(cs);
      } else {
        mo.relaxation.landmarks = landmarks;
        out.map = map::map_surfaces(source, target, mo);
      }
    } else {
      why = "no guide for " + std::to_string(boundaries) + " boundary loops";
      return std::nullopt;
    }
    if (!out.map.certificate.valid()) {
      why = "the guide map did not certify: " + out.map.certificate.problem;
      return std::nullopt;
    }
    return out;
  } catch (const std::exception& e) {
    why = std::string("the guide map failed: ") + e.what();
    return std::nullopt;
  }
}

// Everything but the features moves: both disks evened out, then the target over the source,
// side vertices sliding along their sides (relax/disk_relax.h), certified again. The relaxed
// map is kept only if its meta-mesh is less distorted than the raw map's (the relaxation
// lowers an estimate, the energy of the target's triangles against their corners' images,
// blind to the overlay cells inside a triangle); else the raw map, and the report says so.
// Returns the glued overlay of the map kept.
std::unique_ptr<map::GluedOverlay> relax_and_overlay(map::SurfaceMap& m, const FeatureMapOptions& options, std::size_t boundaries) {
  std::optional<map::SurfaceMap> raw;
  if (options.relax) {
    const auto t0 = std::chrono::steady_clock::now();
    if (auto relaxed = relax::relax_disk_map(m.source, m.target, options.relaxation, m.relaxation)) {
      raw = m;
      m.source = std::move(relaxed->source);
      m.target = std::move(relaxed->target);
      m.certificate.source_embedding_injective = m.source.certificate.valid();
      m.certificate.target_embedding_injective = m.target.certificate.valid();
    }
    m.timings.relax = seconds_since(t0);
  }
  auto glued = std::make_unique<map::GluedOverlay>();
  const bool overlaid = map::overlay_and_glue(m, *glued, boundaries);
  if (raw) {
    auto raw_glued = std::make_unique<map::GluedOverlay>();
    const double relaxed_energy = overlaid ? m.distortion.symmetric_dirichlet.mean : std::numeric_limits<double>::infinity();
    if (map::overlay_and_glue(*raw, *raw_glued, boundaries) && !(relaxed_energy < raw->distortion.symmetric_dirichlet.mean)) {
      raw->relaxation = m.relaxation;
      raw->relaxation.relaxed = false;
      raw->relaxation.status = "not relaxed: the relaxed map's meta-mesh measured a mean symmetric Dirichlet energy of " +
                               std::to_string(relaxed_energy) + ", the raw map's " + std::to_string(raw->distortion.symmetric_dirichlet.mean);
      raw->timings.relax = m.timings.relax;
      m = std::move(*raw);
      glued = std::move(raw_glued);
    } else {
      m.timings.overlay += raw->timings.overlay;
      m.timings.metamesh += raw->timings.metamesh;
    }
  }
  return glued;
}

// The map along one cut tree per surface (ts on the source, tt on the target; genus >= 1 builds
// its own with the bases), certified; `out` comes with the features' counts filled in.
FeatureMap map_along_trees(const Mesh& source, const Mesh& target, const std::vector<FeatureCurve>& sc, const std::vector<FeatureCurve>& tc,
                           const std::vector<Vertex>& sb, const std::vector<Vertex>& tb, const mesh::TopologyReport& rs, const CutTree& ts,
                           const CutTree& tt, const FeatureMapOptions& options, FeatureMap out,
                           std::chrono::steady_clock::time_point t_start) {
  FeatureAlignment& fa = out.features;
  if (ts.role != tt.role) throw std::logic_error("map_with_features: the two cut trees differ in shape");
  for (int r : ts.role) fa.tethers += r < 0 ? 1 : 0;
  fa.source_tether_edges = ts.tether_edges;
  fa.target_tether_edges = tt.tether_edges;

  std::vector<FeatureCurve> align_s = sc, align_t = tc;  // the curves on the surfaces actually cut
  map::SurfaceMap& m = out.map;
  m.genus = static_cast<int>(rs.genus);
  m.certificate.features_requested = true;
  m.timings.features = seconds_since(t_start);

  auto t0 = std::chrono::steady_clock::now();
  std::optional<BasisCut> bs, bt;
  map::Matrix predicted_own;
  if (rs.genus == 0) {
    m.source = param::embed_side(0, param::slice_along_paths(source, identity_locations(source), ts.paths, ts.boundaries, ts.chords), options.embed);
    m.target = param::embed_side(1, param::slice_along_paths(target, identity_locations(target), tt.paths, tt.boundaries, tt.chords), options.embed);
  } else {
    // Genus >= 1: the canonical basis (clear of the features) joined to the feature tree by T0;
    // on meshes too coarse for that, both are refined at edge midpoints first (up to twice).
    Mesh surf[2] = {source, target};
    std::vector<topology::InputLocation> loc[2] = {identity_locations(source), identity_locations(target)};
    // The bases the map is made of: asked for, or (--homology) searched for.
    map::Choice choice{options.source_basis, options.target_basis, options.rotate};
    const std::size_t count_s = options.homology ? kFeatureHomologyBases : options.source_basis + 1;
    const std::size_t count_t = options.homology ? kFeatureHomologyBases : options.target_basis + 1;
    for (int level = 0;; ++level) {
      const CutTree tree_s = cut_tree(surf[0], align_s), tree_t = cut_tree(surf[1], align_t);
      bool attached = false;
      std::string why = "no corner of the basis' polygon reaches the first feature on both surfaces clear of the basis loops";
      std::optional<topology::BasisSet> set_s, set_t;
      try {
        set_s = bases_clear_of(surf[0], tree_s, align_s, count_s);
        set_t = bases_clear_of(surf[1], tree_t, align_t, count_t);
      } catch (const FeatureError& e) {
        why = e.what();
      }
      bs.reset();
      bt.reset();
      if (set_s && set_t) {
        if (options.homology) {
          // The first bases clear of the features, every rotation, in increasing i + j then tau;
          // not found, the search goes twice as deep, up to kFeatureHomologyMaxBases (basis 0,
          // the frame, stays the same).
          std::optional<map::Choice> c = map::realize_homology(*set_s, *set_t, *options.homology);
          std::size_t searched = count_s;
          while (!c && searched < kFeatureHomologyMaxBases) {
            const std::size_t deeper = std::min(2 * searched, kFeatureHomologyMaxBases);
            try {
              topology::BasisSet more_s = bases_clear_of(surf[0], tree_s, align_s, deeper), more_t = bases_clear_of(surf[1], tree_t, align_t, deeper);
              set_s = std::move(more_s);
              set_t = std::move(more_t);
            } catch (const FeatureError&) {
              break;  // (no further bases clear of the features)
            }
            searched = deeper;
            c = map::realize_homology(*set_s, *set_t, *options.homology);
          }
          if (!c)
            throw FeatureError("--homology: that class is not among the maps made of the first " + std::to_string(searched) +
                               " bases routed clear of the features on each side at any rotation tau (--source-basis, --target-basis and --rotate choose among those)");
          choice = *c;
        }
        try {  // (the routed loops can still touch the tree where the mesh is coarse)
          bs = cut_of(surf[0], tree_s, align_s, *set_s, choice.source_basis);
          bt = cut_of(surf[1], tree_t, align_t, *set_t, choice.target_basis);
        } catch (const FeatureError& e) {
          bs.reset();
          why = e.what();
        }
      }
      // The tree hangs from the same corner of both polygons: the first one from which T0
      // reaches the first feature on both surfaces. tau relabels the target's loops, which
      // renumbers its corners: the rotated polygon's corner c is the basis' corner c + shift
      // (a1 of the rotation starts where b1 did for a quarter turn of the torus, where a_{1+K}
      // did for g >= 2).
      std::vector<topology::Loop> rotated;
      std::size_t shift = 0;
      if (bs && bt) {
        rotated = map::rotate_loops(bt->set.mesh, bt->set.bases.at(0).loops, choice.rotate);
        shift = static_cast<std::size_t>(rs.genus == 1 ? choice.rotate : 4 * choice.rotate);
      }
      for (std::size_t corner = 0; bs && bt && corner < bs->first_steps.size() && !attached; ++corner) {
        const std::size_t target_corner = (corner + shift) % bt->first_steps.size();
        if (bs->first_steps[corner].empty() || bt->first_steps[target_corner].empty()) continue;
        attached = attach_tree(*bs, corner, align_s.front().vertices.front()) &&
                   attach_tree(*bt, target_corner, align_t.front().vertices.front(), &rotated);
      }
      if (attached) {
        fa.source_tether_edges = tree_s.tether_edges + bs->paths[2 * rs.genus].size();
        fa.target_tether_edges = tree_t.tether_edges + bt->paths[2 * rs.genus].size();
        fa.refinements = static_cast<std::size_t>(level);
        break;
      }
      if (level == 2) throw FeatureError(why + " (also after refining both meshes twice)");
      std::vector<FeatureCurve>* curves[2] = {&align_s, &align_t};
      for (int i = 0; i < 2; ++i) {
        Refined r = refine_midpoints(surf[i]);
        *curves[i] = refine_curves(surf[i], r, *curves[i]);
        compose(r.location, loc[i]);
        loc[i] = std::move(r.location);
        surf[i] = std::move(r.mesh);
      }
    }
    m.timings.bases = seconds_since(t0);
    t0 = std::chrono::steady_clock::now();
    m.source = param::embed_side(0, param::slice_along_paths(bs->set.mesh, bs->set.input_location, bs->paths, {}, bs->chords), options.embed);
    m.target = param::embed_side(1, param::slice_along_paths(bt->set.mesh, bt->set.input_location, bt->paths, {}, bt->chords), options.embed);
    compose(m.source.sliced.input_location, loc[0]);
    compose(m.target.sliced.input_location, loc[1]);
    fa.tethers += 1;
    // f* in the bases the cut is made of (map::measure_homology measures in those), reported in
    // the frame bases (each side's first basis clear of the features).
    predicted_own = map::predicted_homology(bs->set, bt->set, 0, 0, choice.rotate);
    m.predicted = map::in_frame_bases(predicted_own, bs->frame_classes, bs->own_classes, bt->own_classes, bt->frame_classes);
    m.rotate = choice.rotate;
    m.source_basis = choice.source_basis;
    m.target_basis = choice.target_basis;
  }
  if (m.source.sliced.word != m.target.sliced.word)
    throw FeatureError("the feature tree meets the two polygons at different corners; not supported for this pair yet");
  // A closed curve's closing edge is a chord between two corners; they are the same corners on
  // both sides unless the tree reaches the curve from its left on one surface and from its right
  // on the other: then the features lie on different sides of it.
  for (std::size_t k = 0, i = 0; k < m.source.sliced.chord_corners.size(); ++k, ++i) {
    while (!sc[i].closed) ++i;
    if (m.source.sliced.chord_corners[k] != m.target.sliced.chord_corners[k])
      throw FeatureError(describe(i, sc[i].name) + " is a closed curve with the other features on its left (as it runs) on one surface and on its right on the "
                         "other: it is given in opposite directions on the two, or features lie across it on one");
  }
  fa.word = m.source.sliced.word;
  m.source_input = m.source.sliced.input_location;
  m.target_input = m.target.sliced.input_location;
  m.certificate.source_embedding_injective = m.source.certificate.valid();
  m.certificate.target_embedding_injective = m.target.certificate.valid();
  m.timings.embeddings = seconds_since(t0);
  if (options.preview) return out;
  const std::unique_ptr<map::GluedOverlay> glued = relax_and_overlay(m, options, fa.boundaries);
  if (!m.certificate.overlay_valid || !m.certificate.metamesh_manifold || !m.certificate.contains_every_vertex) return out;

  if (rs.genus == 0) {
    // H1 of a genus-0 surface is trivial: the induced map is the empty matrix, and the meta-mesh
    // just certified as genus 0 is what makes that so.
    m.certificate.homology_matches_prediction = m.certificate.metamesh_manifold;
  } else {
    const map::Matrix predicted = m.predicted;
    m.predicted = predicted_own;
    map::measure_homology(m, *glued, bs->set, bt->set);
    m.predicted = predicted;
    m.computed = map::in_frame_bases(m.computed, bs->frame_classes, bs->own_classes, bt->own_classes, bt->frame_classes);
  }

  t0 = std::chrono::steady_clock::now();
  const std::vector<std::set<EdgeKey>> a = meta_edges_along(m, *glued, true, align_s), b = meta_edges_along(m, *glued, false, align_t);
  bool all = true;
  for (std::size_t i = 0; i < sc.size(); ++i) {
    auto meta = [&](const std::vector<Vertex>& at, Vertex v) { return at[v.idx()]; };
    // (a closed curve's one fixed point is its start: its last vertex is one of the loop's,
    // inside a side once the meshes were refined)
    bool ok = meta(m.meta.source_vertex_at, sc[i].vertices.front()) == meta(m.meta.target_vertex_at, tc[i].vertices.front()) &&
              (sc[i].closed || meta(m.meta.source_vertex_at, sc[i].vertices.back()) == meta(m.meta.target_vertex_at, tc[i].vertices.back()));
    if (!sc[i].is_point()) ok = ok && !a[i].empty() && a[i] == b[i];
    fa.aligned.push_back(ok);
    all = all && ok;
  }
  // Boundaries are features too: the meta-edges along each source boundary loop are exactly
  // those along the target loop it was paired with (the marker order; the only loop when there
  // is one and no marker).
  auto loop_curve = [](const Mesh& mesh, const std::vector<Vertex>& markers, std::size_t i) {
    FeatureCurve c;
    Vertex x = markers.empty() ? Mesh::null_vertex() : markers[i];
    if (x == Mesh::null_vertex())
      for (Vertex v : mesh.vertices())
        if (mesh.is_border(v)) {
          x = v;
          break;
        }
    for (Halfedge h : boundary_walk(mesh, x)) c.vertices.push_back(mesh.source(h));
    c.vertices.push_back(x);  // closed: the last edge back to x
    return c;
  };
  std::vector<FeatureCurve> rims_s, rims_t;
  for (std::size_t i = 0; i < fa.boundaries; ++i) {
    rims_s.push_back(loop_curve(source, sb, i));
    rims_t.push_back(loop_curve(target, tb, i));
  }
  const std::vector<std::set<EdgeKey>> ra = meta_edges_along(m, *glued, true, rims_s), rb = meta_edges_along(m, *glued, false, rims_t);
  for (std::size_t i = 0; i < fa.boundaries; ++i) {
    const bool ok = !ra[i].empty() && ra[i] == rb[i] &&
                    m.meta.source_vertex_at[rims_s[i].vertices.front().idx()] != Mesh::null_vertex();
    fa.boundaries_aligned.push_back(ok);
    all = all && ok;
  }
  m.certificate.features_aligned = all;
  if (!all && m.certificate.problem.empty()) m.certificate.problem = "a feature curve is not mapped onto its partner";
  m.timings.homology += seconds_since(t0);
  return out;
}

}  // namespace

FeatureMap map_with_features(const Mesh& source, const Mesh& target, const std::vector<FeatureCurve>& sc,
                             const std::vector<FeatureCurve>& tc, const FeatureMapOptions& options) {
  return map_with_features(source, target, sc, tc, {}, {}, options);
}

FeatureMap map_with_features(const Mesh& source, const Mesh& target, const std::vector<FeatureCurve>& given_sc,
                             const std::vector<FeatureCurve>& given_tc, const std::vector<Vertex>& sb, const std::vector<Vertex>& tb,
                             const FeatureMapOptions& options) {
  const auto t_start = std::chrono::steady_clock::now();
  std::vector<FeatureCurve> sc = given_sc, tc = given_tc;  // (closed ones may be walked the other way below)
  const mesh::TopologyReport rs = mesh::compute_topology_report(source), rt = mesh::compute_topology_report(target);
  if (rs.genus != rt.genus)
    throw FeatureError("genus differs: source " + std::to_string(rs.genus) + ", target " + std::to_string(rt.genus));
  if (options.rotate != 0 && rs.genus == 0) throw FeatureError("a rotation tau needs genus >= 1 (genus-0 feature maps have no polygon to rotate)");
  if ((options.source_basis != 0 || options.target_basis != 0 || options.homology) && rs.genus == 0)
    throw FeatureError("basis choices and --homology need genus >= 1 (a genus-0 surface has no homology basis)");
  if (rs.genus != 0 && !rs.boundary_loops.empty())
    throw FeatureError("feature maps of genus-" + std::to_string(rs.genus) +
                       " surfaces with boundary are not supported yet (genus 0 with one boundary, and closed surfaces, are)");
  if (rs.boundary_loops.size() != rt.boundary_loops.size())
    throw FeatureError("boundary loops differ: source " + std::to_string(rs.boundary_loops.size()) + ", target " +
                       std::to_string(rt.boundary_loops.size()));
  if (sc.size() != tc.size()) throw FeatureError("unequal numbers of feature curves on the two sides");
  for (std::size_t i = 0; i < sc.size(); ++i)
    if (sc[i].is_point() != tc[i].is_point())
      throw FeatureError(describe(i, sc[i].name) + " is a " +
                         (sc[i].is_point() ? "point" : "curve") + " on the source but a " + (tc[i].is_point() ? "point" : "curve") +
                         " on the target");
  for (std::size_t i = 0; i < sc.size(); ++i) {
    const std::string what = describe(i, sc[i].name);
    if (sc[i].closed != tc[i].closed)
      throw FeatureError(what + " is a " + (sc[i].closed ? "closed" : "open") + " curve on the source but " + (tc[i].closed ? "closed" : "open") +
                         " on the target (a closed curve's list ends at its first vertex again)");
    if (sc[i].closed && rs.genus > 0)
      for (int side = 0; side < 2; ++side)
        if (!disc_side(side == 0 ? source : target, side == 0 ? sc[i] : tc[i]))
          throw FeatureError(what + " is a closed curve that bounds no disc on the " + (side == 0 ? "source" : "target") +
                             " (it runs round a handle, or has handles on both sides): on genus >= 1 a closed curve must bound a disc; "
                             "give it open (without its last vertex)");
  }

  FeatureMap out;
  out.source_curves = sc;
  out.target_curves = tc;
  // The tree joins a closed curve at its first vertex and leaves it from its last; where that
  // cannot be routed on one of the surfaces, both walk their closed curves the other way from
  // the same start (v0, vk, ..., v1), which leaves each from its second vertex instead.
  std::optional<CutTree> source_tree;  // (the routable one's, used below)
  if (std::any_of(sc.begin(), sc.end(), [](const FeatureCurve& c) { return c.closed; })) {
    auto routable = [&](const std::vector<FeatureCurve>& a, const std::vector<FeatureCurve>& b) {
      try {
        CutTree t = cut_tree(source, a, sb);
        cut_tree(target, b, tb);
        source_tree = std::move(t);
        return true;
      } catch (const FeatureError&) {
        return false;
      }
    };
    if (!routable(sc, tc)) {
      std::vector<FeatureCurve> back_s = walked_back(source, sc), back_t = walked_back(target, tc);
      if (routable(back_s, back_t)) {
        sc = std::move(back_s);
        tc = std::move(back_t);
      }
    }
  }
  FeatureAlignment& fa = out.features;
  for (const FeatureCurve& c : sc) (c.is_point() ? fa.points : fa.curves) += 1;
  fa.boundaries = rs.boundary_loops.size();
  // (points add no handle: with no curve and no boundary the surface is not doubled, g' = g)
  fa.expected_doubled_genus = fa.curves + fa.boundaries == 0 ? rs.genus : 2 * rs.genus + static_cast<long>(fa.curves + fa.boundaries) - 1;
  fa.doubled_genus_source = doubled_genus(source, sc);
  fa.doubled_genus_target = doubled_genus(target, tc);
  if (sb.size() != tb.size()) throw FeatureError("unequal numbers of boundary markers on the two sides");
  if (sc.empty() && fa.boundaries == 1 && sb.empty() && !options.preview) return map_disc_searching_start(source, target, sc, tc, options);
  // Closed genus 0 with only point features: mapped on the sphere with the points pinned
  // (relax/sphere_map.h), relaxed; the cut tree only where that is asked for (--no-relax with
  // two or more points, the paper's construction) or the sphere fails.
  const bool only_points = std::all_of(sc.begin(), sc.end(), [](const FeatureCurve& c) { return c.is_point(); });
  if (rs.genus == 0 && fa.boundaries == 0 && only_points && !sc.empty() && (options.relax || sc.size() == 1) &&
      map_points_on_sphere(source, target, sc, tc, options, seconds_since(t_start), out))
    return out;
  const CutTree ts = source_tree ? std::move(*source_tree) : cut_tree(source, sc, sb);
  // Relaxing genus 0: the target's tethers follow the source's images under a map made without
  // the tree (the tree's sides only slide while relaxing, so tethers chosen on each side alone
  // would force one shortest path onto another).
  std::optional<TetherGuide> guide;
  if (rs.genus == 0 && options.relax && !options.preview && ts.tether_count() > 0) {
    const auto tg = std::chrono::steady_clock::now();
    if (const std::optional<Guide> g = guide_map(source, target, sc, tc, fa.boundaries, options, fa.guide_status))
      try {
        fa.guide_vertices = g->vertices;
        fa.guide_energy = g->map.distortion.symmetric_dirichlet.mean;
        guide = tether_images(source, ts, *g);
      } catch (const std::logic_error& e) {
        fa.guide_status = e.what();
      }
    fa.guide_seconds = seconds_since(tg);
  }
  // Both trees' maps are made (the guide can be poor where its own map is) and the less
  // distorted kept.
  const CutTree tt = cut_tree(target, tc, tb, ts.disc_corners);
  FeatureMap plain = map_along_trees(source, target, sc, tc, sb, tb, rs, ts, tt, options, out, t_start);
  if (!guide) return plain;
  auto energy = [](const FeatureMap& f) {
    return f.map.certificate.valid() ? f.map.distortion.symmetric_dirichlet.mean : std::numeric_limits<double>::infinity();
  };
  std::optional<FeatureMap> guided;
  std::size_t unguided = 0;
  try {
    // the guided routing can still leave a later tether no way through (where the plain path
    // for that tether walls it off too)
    const CutTree tg = cut_tree(target, tc, tb, ts.disc_corners, &*guide);
    unguided = tg.unguided_tethers;
    guided = tg.paths == tt.paths ? plain : map_along_trees(source, target, sc, tc, sb, tb, rs, ts, tg, options, out, t_start);
  } catch (const std::exception& e) {
    plain.features.guide_status = std::string("the guided tethers failed: ") + e.what();
    return plain;
  }
  const double e_plain = energy(plain), e_guided = energy(*guided);
  plain.features.unguided_tethers = guided->features.unguided_tethers = unguided;
  FeatureMap& kept = e_guided <= e_plain ? *guided : plain;
  kept.features.tethers_guided = &kept == &*guided;
  kept.features.tether_energies = {e_plain, e_guided};
  return std::move(kept);
}

}  // namespace topomap::features
