#pragma once
// Surface maps with exact feature alignment (the paper's section 3.4 and the feature part of
// section 4): genus-0 surfaces, closed or with boundary loops, and closed surfaces of genus
// g >= 1.
//
// The paper turns each feature curve into a handle (cut along the curves, glue a mirrored copy:
// genus g' = 2g + n - 1) and maps the doubled surfaces with canonical bases whose loops run round
// the feature handles. A one-base canonical system on the doubled surface cannot contain the
// seams themselves (its loops meet only at the base, while the seams are disjoint and separate
// the two copies), so feature alignment there is up to homotopy. topomap aligns exactly by taking
// what that construction does on one copy directly: every surface is cut along one tree made of
// the feature curves joined in the user's order by tethers (shortest paths avoiding the other
// features; a first tether to the boundary loop, which is itself a feature; relaxing genus 0,
// the target's tethers also routed beside the images of the source's under a map made without
// the tree, and the less distorted of the two maps kept), which opens it into
// a disk whose boundary reads C1 T1 C2 ... Cn Cn^-1 ... T1^-1 C1^-1 (plus one unpaired boundary
// side). Both surfaces go onto the same regular polygon for that word (param::word_domain) with
// matching letters, are overlaid exactly and glued back along partner sides, which sews every
// cut closed again. Each feature curve then lies on the same two polygon sides in both
// embeddings, so the meta-mesh edges along the source curve are exactly those along the target
// curve: checked combinatorially, not assumed. g' is still reported, measured on the double cover
// (features::doubled_genus) of each surface. A closed curve is cut along all but its closing
// edge, in two halves; that edge stays whole, a chord between the same two corners of both
// polygons (features::cut_tree), so it is aligned exactly too, and checked with the rest.
//
// For g >= 1 the cut graph is a canonical basis a1 b1 ... ag bg whose loops keep clear of the
// feature tree (the routing treats the tree's edges as cut), a tether T0 from the base into one
// corner of the 4g-gon (the same corner on both surfaces) to the first feature, and the tree:
// the polygon reads the canonical word with the tree's word inserted at that corner. f* is
// predicted from the bases and measured on the meta-mesh as for topomap map (rotation 0, basis
// 0). Meshes too coarse for loops, tether and features to pass each other are refined at edge
// midpoints (geometry unchanged) up to twice; where the routing still finds no room the pair is
// refused with FeatureError.
#include "features/feature_curves.h"
#include "map/surface_map.h"

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace topomap::features {

struct FeatureMapOptions {
  param::EmbedOptions embed;
  bool preview = false;  // stop after the embeddings
  // Relax: closed genus 0 with only point features is mapped on the sphere with the points
  // pinned (relax/sphere_map.h); every other pair is relaxed in its cut disk, features held and
  // boundaries sliding (relax/disk_relax.h). false: the paper's cut tree as is (one point still
  // goes on the sphere, unrelaxed: a cut tree needs two features).
  bool relax = true;
  relax::RelaxOptions relaxation;  // every other feature map: the target relaxed over the source in the cut disk (relax/disk_relax.h)
  // Closed genus >= 1: tau, the rotation of the target's polygon (map::rotate_loops; 0..3 for the
  // torus, 0..g-1 otherwise): the feature tree hangs from corresponding corners of the two
  // polygons, so the map's homotopy class is the one of that rotation of the clear bases.
  int rotate = 0;
  // Closed genus >= 1: which of the canonical bases routed clear of the features (their
  // enumeration's order, topology::canonical_bases) each cut is made of. f* is given in the
  // coordinates of each side's basis 0 of that enumeration, whichever bases are used.
  std::size_t source_basis = 0, target_basis = 0;
  // Closed genus >= 1: the class asked for (rows: images of the source frame basis' classes, in
  // the target frame basis' coordinates), searched for among the first kFeatureHomologyBases
  // bases of each side and every rotation, then twice as many while not found, up to
  // kFeatureHomologyMaxBases (then source_basis, target_basis and rotate are not read).
  // FeatureError when it is not among them.
  std::optional<map::Matrix> homology;
  // Closed genus 0, relaxed: the map that guides the target's tethers is made between coarse
  // copies of guide_vertices vertices a side when both meshes have more than coarse_guide_above
  // (at 26k + 25k the full-size guide took 70 s; the copies 4.4 s).
  std::size_t coarse_guide_above = 8000, guide_vertices = 1500;
};
inline constexpr std::size_t kFeatureHomologyBases = 3;
// --homology with features: the search goes twice as deep while the class is not found, up to
// this many bases a side.
inline constexpr std::size_t kFeatureHomologyMaxBases = 12;

struct FeatureAlignment {
  std::size_t curves = 0, points = 0;      // feature curves and point features
  std::size_t boundaries = 0;              // boundary loops of each surface (features too)
  long expected_doubled_genus = 0;         // 2g + n + b - 1 (n curves, b boundaries)
  std::optional<long> doubled_genus_source, doubled_genus_target;  // measured on each double cover
  std::size_t tethers = 0, source_tether_edges = 0, target_tether_edges = 0;
  // Genus 0, relaxed: the target's tethers routed beside the source's images under a map made
  // without the tree as well as on their own, the map with the lower mean symmetric Dirichlet
  // kept: whether that was the guided one, both energies (unguided, guided; infinite: not
  // certified), why there was no guide (empty: there was one, or none was tried) and its time.
  bool tethers_guided = false;
  std::vector<double> tether_energies;
  std::string guide_status;
  double guide_seconds = 0;
  // The guide map's mesh sizes (source, target): the inputs', or their coarse copies' for large
  // closed pairs (0: no guide made); and the target tethers routed plain in the guided tree
  // because following the guide walled off a later tether's end.
  std::array<std::size_t, 2> guide_vertices{0, 0};
  double guide_energy = 0;  // the guide map's mean symmetric Dirichlet (on its meta-mesh)
  std::size_t unguided_tethers = 0;
  std::vector<int> word;                   // the polygon's side letters
  std::size_t refinements = 0;             // midpoint refinements the genus >= 1 cut needed
  std::vector<bool> aligned;               // per feature
  std::vector<bool> boundaries_aligned;    // per boundary loop (in the markers' order)
  // A disc without features or markers: the target vertex its boundary was found to start from
  // (the source's starts at its first boundary vertex), and each start's mean symmetric Dirichlet.
  std::optional<mesh::Vertex> boundary_start;
  std::vector<double> start_energies;
};

struct FeatureMap {
  map::SurfaceMap map;  // genus 0; certificate.features_requested set
  FeatureAlignment features;
  std::vector<FeatureCurve> source_curves, target_curves;
  // Points only on closed genus 0: empty when the map was made on the sphere, else why not
  // (the cut tree was used instead).
  std::string sphere_status;
  bool on_sphere() const { return map.sphere.has_value() && sphere_status.empty(); }
};

// The cut graph one surface gets from its features on its own (topomap basis --features): the
// cut tree, and for genus >= 1 the canonical basis kept clear of it with T0 into the first corner
// that reaches it. Slicing along `paths` gives one disk with polygon word `word`.
struct FeatureCutGraph {
  mesh::Mesh mesh;                     // the surface the paths live on (input, or subdivided by the basis)
  std::vector<topology::Loop> paths;
  std::vector<std::string> labels;     // per path: "a1", "b1", ..., "T0", a feature's name, "tether k"
  std::vector<int> word;
  std::optional<long> doubled_genus;   // g', measured (features::doubled_genus)
};
// \pre mesh valid and connected; curves from resolve_curves on it. Throws FeatureError as
// map_with_features does.
FeatureCutGraph feature_cut_graph(const mesh::Mesh& mesh, const std::vector<FeatureCurve>& curves,
                                  const std::vector<mesh::Vertex>& boundary_markers = {});

// \pre both meshes valid and connected; curves from resolve_curves on each (same specs). Throws
// FeatureError for what it cannot map (unequal genus or boundaries, more than one boundary,
// genus >= 1 with a boundary, a feature that is a point on one side and a curve on the other,
// too few features, no room to route the basis clear of the features) and std::runtime_error
// when a stage fails.
FeatureMap map_with_features(const mesh::Mesh& source, const mesh::Mesh& target, const std::vector<FeatureCurve>& source_curves,
                             const std::vector<FeatureCurve>& target_curves, const FeatureMapOptions& options = {});
// The same with boundary markers (resolve_boundaries on each side): boundary i of the source
// onto boundary i of the target; needed where the surfaces have two or more boundary loops.
FeatureMap map_with_features(const mesh::Mesh& source, const mesh::Mesh& target, const std::vector<FeatureCurve>& source_curves,
                             const std::vector<FeatureCurve>& target_curves, const std::vector<mesh::Vertex>& source_boundaries,
                             const std::vector<mesh::Vertex>& target_boundaries, const FeatureMapOptions& options = {});

}  // namespace topomap::features
