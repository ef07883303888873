#pragma once
// Feature curves (the paper's section 3.4): matched edge paths on the source and the target that
// the map must carry exactly onto each other, read from a JSON file, resolved on a mesh and
// validated, and joined into one cut tree.
//
// File format (README, "Feature curves"):
//   {"features": [{"name": "left ear", "source": C, "target": C}, ...]}
// with C either {"vertices": [i, j, ...]} (an edge path, vertex indices as numbered in the mesh
// file) or {"points": [[x, y, z], ...]} (each point snapped to its nearest vertex, consecutive
// ones joined by shortest edge paths). A curve of one vertex or one point is a point feature: the
// map sends that vertex exactly onto its partner. A list that ends where it starts (its first
// vertex or point again, three vertices at least between) is a closed curve: an eye rim, a neck
// line; its partner must be closed too, and the map sends the loop onto it, start onto start.
//
// Everything here is combinatorial except snapping (nearest vertex, distance to the surface) and
// the choice of shortest paths (edge lengths); neither decides topology.
#include "mesh/mesh_types.h"
#include "topology/tree_cotree.h"

#include <algorithm>
#include <array>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace topomap::features {

using mesh::Halfedge;
using mesh::Mesh;
using mesh::Point3;
using mesh::Vertex;

// How messages name feature `index` (0-based): "feature 2 ('nose')", "feature 3".
std::string describe(std::size_t index, const std::string& name);

// A feature file or a curve that cannot be used; what() is one line naming the curve.
class FeatureError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct CurveSpec {
  std::vector<std::size_t> vertices;                 // file vertex indices, when given so
  std::vector<std::array<double, 3>> points;         // else points to snap
  bool by_points() const { return vertices.empty(); }
};

struct FeatureSpec {
  std::string name;
  CurveSpec source, target;
  bool boundary = false;  // a boundary marker: one vertex (or point) on a boundary loop per side
};

// Parses a feature file. An optional top-level "boundaries" list pairs the surfaces' boundary
// loops: [{"name": "neck", "source": C, "target": C}, ...], each C one vertex (or point) on a
// boundary loop; it comes back after the features, with FeatureSpec::boundary set. Surfaces with
// two or more boundary loops need it (every loop once); the markers are also where the cut tree
// meets each boundary. Throws FeatureError ("FILE: feature 2 ('nose'): ...") for unreadable
// JSON, a missing or malformed curve, or an entry with a source curve but no target curve.
std::vector<FeatureSpec> read_feature_file(const std::filesystem::path& file);
std::vector<FeatureSpec> parse_features(const std::string& json_text, const std::string& file_name = "features");

// Landmarks (`topomap map --landmarks FILE`, relax/landmarks.h): corresponding points, soft.
//   {"landmarks": [{"name": "nose", "source": C, "target": C}, ...]}
// each C one vertex ({"vertices": [i]}) or one point ({"points": [[x, y, z]]}, snapped to its
// nearest vertex). Throws FeatureError ("FILE: landmark 2 ('nose'): ...") for unreadable JSON,
// a missing list, an entry without both sides, or a side that is not exactly one vertex or point.
std::vector<FeatureSpec> parse_landmarks(const std::string& json_text, const std::string& file_name = "landmarks");
std::vector<FeatureSpec> read_landmark_file(const std::filesystem::path& file);

struct SnapOptions {
  double max_distance = 0.01;  // of the bounding-box diagonal: points farther from the surface are refused
};

// A feature curve on one mesh: its vertices in order (one for a point feature) and its edges.
// A closed curve keeps its vertices once each; its last edge, from vertices.back() back to
// vertices.front(), is not in `path` (the cut tree cuts along `path` only and keeps that edge
// whole as a chord of the polygon, see cut_tree).
struct FeatureCurve {
  std::string name;
  std::vector<Vertex> vertices;
  topology::Loop path;  // vertices.size() - 1 halfedges
  bool closed = false;
  bool is_point() const { return vertices.size() == 1; }
  // The closing edge's ends (back, front) of a closed curve.
  std::pair<Vertex, Vertex> closing() const { return {vertices.back(), vertices.front()}; }
};

// Resolves the `side` ("source" or "target") curves of `specs` on `mesh` and validates them
// together. `file_vertex` is mesh vertex -> file vertex index (LoadedMesh::input_vertex; empty:
// the identity). Throws FeatureError naming the curve: a vertex index not in the mesh, not an
// edge path, self-intersecting (a vertex twice, but for a closed curve's last, which is its first),
// a closed curve of fewer than three vertices, touching or crossing another feature
// (sharing a vertex), on a boundary of the surface, a point too far from the surface.
std::vector<FeatureCurve> resolve_curves(const Mesh& mesh, const std::vector<FeatureSpec>& specs, bool source,
                                         const std::vector<std::size_t>& file_vertex = {}, const SnapOptions& options = {});

// The landmarks' vertices on one side (`source` or target) of `mesh`, in the file's order.
// Throws FeatureError naming the landmark: a vertex index not in the mesh, a point farther from
// the surface than SnapOptions allows.
std::vector<Vertex> resolve_landmarks(const Mesh& mesh, const std::vector<FeatureSpec>& specs, bool source,
                                      const std::vector<std::size_t>& file_vertex = {}, const SnapOptions& options = {});

// The boundary markers of `specs` on `mesh`: one vertex per listed boundary, in the file's order.
// Throws FeatureError naming the marker: a vertex not in the mesh or not on a boundary, a point
// farther from the boundary than SnapOptions allows, two markers on one loop, or a list that
// does not name every boundary loop of the surface.
std::vector<Vertex> resolve_boundaries(const Mesh& mesh, const std::vector<FeatureSpec>& specs, bool source,
                                       const std::vector<std::size_t>& file_vertex = {}, const SnapOptions& options = {});

// The shortest edge path (by edge length) from any vertex of `from` to `to` through vertices not
// `blocked` (the ends may be blocked); nullopt if there is none. With `penalty` (per vertex, >= 0)
// an edge u w costs its length times 1 + (penalty[u] + penalty[w]) / 2.
std::optional<topology::Loop> shortest_path(const Mesh& mesh, const std::vector<Vertex>& from, Vertex to,
                                            const std::vector<char>& blocked, const std::vector<double>* penalty = nullptr);

// The boundary loop through boundary vertex x as a walk of interior halfedges from x round to x
// (interior on the left). \pre x on the boundary; throws std::logic_error otherwise.
topology::Loop boundary_walk(const Mesh& mesh, Vertex x);

// One cut tree through all feature curves: C1, tether T1 (end of C1 to start of C2), C2, ..., Cn;
// on a surface with boundary a first tether T0 from the first boundary (its marker, or without
// markers its nearest vertex) to the start of C1, and after Cn a tether to each further boundary
// in the markers' order (arriving at its marker, leaving the middle ones from another of their
// vertices), so that cutting along the tree leaves one disk (param::slice_along_paths). The
// tethers are shortest paths that avoid every other feature and tether vertex and the boundary.
struct CutTree {
  std::vector<topology::Loop> paths;    // in order, each a simple edge path; point features are no path
  std::vector<int> role;                // per path: feature index (0-based) or -1 for a tether
  // The boundary sides the cut leaves, as walks of interior halfedges: the first and last
  // boundary whole (from where the tree meets them), a middle one in two pieces.
  std::vector<topology::Loop> boundaries;
  std::size_t tether_edges = 0;
  // Two features on a closed genus-0 surface: the one tether between them split at its middle
  // vertex into two paths (a polygon needs three sides); it was routed (and guided) as one.
  bool split = false;
  // Guided (below): the tethers routed plain, their guided path having walled off a later
  // tether's end where the plain path did not.
  std::size_t unguided_tethers = 0;
  std::size_t tether_count() const { return static_cast<std::size_t>(std::count(role.begin(), role.end(), -1)); }
  std::vector<double> disc_corners;     // a disc without features: where its sides meet, as shares of its boundary's length
  // Per closed curve, its closing edge (ends as FeatureCurve::closing): not cut, a chord of the
  // polygon between two corners (the curve's path is two paths here, split near its middle).
  std::vector<std::pair<Vertex, Vertex>> chords;
};

// \pre curves validated by resolve_curves, markers by resolve_boundaries, on `mesh`; mesh
// connected. Throws FeatureError when two consecutive pieces cannot be joined, when a surface
// with two or more boundary loops has no markers, or when the tree would not cut a closed
// surface into a polygon (fewer than two features on a closed genus-0 surface, unless the one
// feature is a closed curve).
// A disc without features (one boundary, no curve) is no tree: its boundary, from the marker,
// in three sides cut near `disc_corners` (shares of its length; thirds when empty).
//
// `guide`: per tether routed (in the tree's order; a split tether is one), a polyline on `mesh` the tether should follow
// (the image of the partner surface's tether under a map made without the tree): each tether is
// then the shortest path under lengths that grow with the squared distance from its polyline, in
// units of the mean edge length, so it runs beside the polyline wherever the other features
// leave room, unless that walls off the end of a later tether (no edge path left between its
// ends) where the plain path does not: then that tether is the plain one. The
// tree's shape and validity are those of the unguided tree.
using TetherGuide = std::vector<std::vector<Point3>>;
CutTree cut_tree(const Mesh& mesh, const std::vector<FeatureCurve>& curves, const std::vector<Vertex>& boundary_markers = {},
                 const std::vector<double>& disc_corners = {}, const TetherGuide* guide = nullptr);

// The genus of the double cover the paper builds (section 3.4): the surface cut along every
// feature curve (point features excepted), glued to its mirror image along all boundaries. For a
// genus-g surface with n curves and b boundary loops it is 2g + n + b - 1; measured here by
// cutting the surface and counting the double cover's vertices, edges and faces, not by the
// formula. nullopt when n + b = 0 (point features
// on a closed surface: nothing to double along).
std::optional<long> doubled_genus(const Mesh& mesh, const std::vector<FeatureCurve>& curves);

}  // namespace topomap::features
