#pragma once
// The surface map rho = phi1^-1 o tau o phi2 between two closed meshes of one genus (the paper's
// equation (2), sections 3.3 and 5), materialized as a closed meta-mesh carrying both geometries.
//
// Both meshes get canonical bases (the ones the user picks), are sliced along them and embedded
// in the same canonical polygon (param/disk_embedding.h, certified). tau is a rotation of the
// target's polygon, realized exactly by relabelling the target's loops (handle i -> i + K for
// g >= 2; (a, b) -> (b, a^-1) per quarter turn for the torus), so no coordinate is rounded. The
// two embeddings are overlaid exactly (exact/overlay.h), the meta-faces triangulated, and the
// partner sides glued back by their exact dyadic side parameters (t on side k is 1 - t on its
// partner), giving one closed meta-mesh M^ that contains every vertex of both surfaces.
//
// The induced map on homology is predicted from the bases' classes and, independently,
// computed on M^ itself: the source's own tree-cotree generator loops (not the loops the map was
// built from) and target basis 0 are pushed onto M^ edge by edge, and their algebraic
// intersection numbers on M^ give f* in the coordinates of source basis 0 and target basis 0.
#include "exact/overlay.h"
#include "mesh/distortion.h"
#include "param/disk_embedding.h"
#include "relax/relax_map.h"
#include "relax/sphere_map.h"

#include <array>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace topomap::map {

using Matrix = std::vector<std::vector<long>>;

struct MapOptions {
  int rotate = 0;                   // K: 0..g-1 (g >= 2), 0..3 (torus)
  std::size_t source_basis = 0, target_basis = 0;
  param::EmbedOptions embed;
  bool preview = false;             // stop after the embeddings: vertex correspondence only
  // Relax the map over the glued polygon (relax/relax_map.h), by default; Never: the paper's
  // map as is.
  enum class Relax { Always, Never } relax = Relax::Always;
  relax::RelaxOptions relaxation;   // on the torus, relaxation.torus_class also sets the class
  // relaxation.landmarks (relax/landmarks.h), at any genus: with homotopy_auto they choose the
  // class (the least landmark error measured on the meta-mesh, energy between near ties), in a
  // given class the placement (torus) or rotation (sphere); they pull the map while it relaxes.
  // Choose the homotopy class too: on the torus among the flat tori's automorphisms whose
  // metrics and area fields match best, for g >= 2 among the rotations; the least energy
  // (relaxed where the map is relaxed) is kept, every candidate listed in SurfaceMap::candidates.
  bool homotopy_auto = false;
  // Start the target's canonical loops at this vertex instead of the default one (a candidate of
  // homotopy_auto, say); f* is still reported in the default bases' coordinates.
  std::optional<mesh::Vertex> target_base;
  // Genus 0: (source vertex, target vertex) pairs matched exactly (point features; relax/sphere_map.h).
  std::vector<std::pair<mesh::Vertex, mesh::Vertex>> pins;
};

struct ClassCandidate {
  std::vector<std::vector<long>> homology;  // its f*, in source/target basis 0 coordinates
  double energy = 0;                        // the relaxed map's (relax/relax_map.h), or the raw map's
  bool relaxed = false;
  std::uint32_t target_base = kDefaultBase; // g >= 2: the target vertex its loops start from (map/base_search.h)
  int rotate = 0;                           // with that base
  bool carried = false;                     // its target basis was routed in the classes the shapes'
                                            // pose carries across (map/shape_alignment.h): only
                                            // --homotopy auto builds it, not --target-base
  double landmark_error = std::numeric_limits<double>::quiet_NaN();  // mean, over a diagonal: the mapped
                                            // map's on its meta-mesh (target), else the relaxation's estimate (source)
  static constexpr std::uint32_t kDefaultBase = UINT32_MAX;  // the default bases'
};

struct MetaMesh {
  mesh::Mesh mesh;                             // closed, oriented; points are positions on the source
  std::vector<mesh::Point3> target_position;   // per vertex, on the target
  std::vector<exact::MetaVertexKind> kind;     // per vertex, how it arose (of one of its copies)
  std::vector<std::uint32_t> source_face;      // per vertex: a source disk (= surface) triangle containing it
  std::vector<std::array<double, 3>> source_bary;  // its weights of that triangle's vertices
  std::vector<std::uint32_t> glued_from;       // per overlay meta-vertex: its vertex of `mesh`
  std::vector<mesh::Vertex> source_vertex_at;  // per source surface vertex: its vertex of `mesh`
  std::vector<mesh::Vertex> target_vertex_at;  // per target surface vertex: its vertex of `mesh`
};

struct MapCertificate {
  bool source_embedding_injective = false, target_embedding_injective = false;
  bool overlay_valid = false;
  bool metamesh_manifold = false;  // validated as an oriented, connected surface of genus g with the inputs' boundary loops
  bool contains_every_vertex = false;     // every vertex of both (subdivided) surfaces is one meta-vertex
  bool homology_matches_prediction = false;
  bool features_requested = false;  // a feature map: then features_aligned is part of validity
  bool features_aligned = false;    // every source feature's meta-edges are exactly its target curve's
  std::string problem;
  bool valid() const {
    return source_embedding_injective && target_embedding_injective && overlay_valid && metamesh_manifold &&
           contains_every_vertex && homology_matches_prediction && (!features_requested || features_aligned);
  }
};

struct MapTimings {
  double bases = 0, embeddings = 0, relax = 0, overlay = 0, metamesh = 0, homology = 0;
  double features = 0;  // resolving feature curves, cut trees, double covers (feature maps)
};

struct SurfaceMap {
  int genus = 0;
  int rotate = 0;
  std::size_t source_basis = 0, target_basis = 0;
  param::DiskEmbedding source, target;  // the target's loops already relabelled by tau
  std::vector<topology::InputLocation> source_input, target_input;  // surface vertex -> input mesh
  exact::Overlay overlay;
  MetaMesh meta;
  Matrix predicted;  // f*: rows = images of source basis 0 classes, in target basis 0 coordinates
  Matrix computed;   // the same, measured on the meta-mesh (empty in preview)
  MapCertificate certificate;
  MapTimings timings;
  relax::RelaxReport relaxation;  // relaxation.relaxed: `source` and `target` are the relaxed embeddings
  std::optional<relax::SphereReport> sphere;  // genus 0: the map was made on the sphere (relax/sphere_map.h)
  std::vector<ClassCandidate> candidates;  // with homotopy_auto: the classes tried
  mesh::Distortion distortion;    // of the map source -> target, measured on the meta-mesh
  // Per landmark (options.relaxation.landmarks): the distance from the map's image of its source
  // vertex to its target vertex, over the target's bounding-box diagonal, measured on the meta-mesh.
  std::vector<double> landmark_error;
  double landmark_mean() const;   // NaN without landmarks
  // The target vertex the target's loops start from, when searched for (homotopy_auto, g >= 2);
  // f* (predicted, computed, candidates) is in the default bases' coordinates all the same.
  std::uint32_t target_base = ClassCandidate::kDefaultBase;
};

// The target loops relabelled by the rotation tau_K. \pre 0 <= K < (g >= 2 ? g : 4)
std::vector<topology::Loop> rotate_loops(const mesh::Mesh& m, const std::vector<topology::Loop>& loops, int k);
// Symplectic check of a 2g x 2g integer matrix in the paper's form (rows a1, b1, ...): F J F^T = J.
// A matrix with an entry beyond +-kMaxSymplecticEntry is refused (false), so nothing overflows.
inline constexpr long kMaxSymplecticEntry = 1L << 20;
bool is_symplectic(const Matrix& f);

// \pre both closed, connected, oriented, same genus. Genus 0 is mapped on the sphere
// (relax/sphere_map.h: no bases, no rotation, f* empty; options.relax Never skips relaxing
// the map itself: the two evened sphere embeddings turned into place). Throws std::invalid_argument for
// unequal genus or a bad rotation, std::runtime_error when a stage fails (with its reason).
SurfaceMap map_surfaces(const mesh::Mesh& source, const mesh::Mesh& target, const MapOptions& options = {});

// The same from bases computed beforehand. \pre source has basis options.source_basis and
// basis 0, target has basis 0 and options.target_basis.
SurfaceMap map_surfaces(const topology::BasisSet& source, const topology::BasisSet& target, const MapOptions& options);

// Stages 3 and 4 for two embeddings on one domain (out.source, out.target, out.genus set): the
// exact overlay and its certificate, the meta-mesh triangulated, lifted to both surfaces and
// glued along partner sides, certified as a connected oriented surface of out.genus with
// `boundaries` boundary loops containing every vertex of both surfaces. Fills out.overlay,
// out.meta, out.distortion and those certificate fields; false (with
// certificate.problem) when one fails.
struct GluedOverlay {
  exact::PlanarTriangulation pa, pb;                        // the two embeddings
  std::unique_ptr<exact::TriangulationTopology> ta, tb;     // over pa, pb (so GluedOverlay stays put)
  std::vector<std::uint32_t> meta_of_a, meta_of_b;          // per disk vertex: its overlay meta-vertex
  GluedOverlay() = default;
  GluedOverlay(const GluedOverlay&) = delete;
  GluedOverlay& operator=(const GluedOverlay&) = delete;
};
bool overlay_and_glue(SurfaceMap& out, GluedOverlay& glued, std::size_t boundaries);

// Stage 5: f* measured on the glued meta-mesh (out.computed, the certificate's
// homology_matches_prediction against out.predicted). `source` and `target` are the basis sets
// out.source and out.target were sliced from (their meshes are the sliced surfaces' before
// chord splitting): the source's tree-cotree generator loops and target basis 0 are pushed
// onto the meta-mesh and intersected there.
void measure_homology(SurfaceMap& out, const GluedOverlay& glued, const topology::BasisSet& source, const topology::BasisSet& target);

// Fills m.landmark_error from the meta-mesh (empty when `landmarks` is; NaN for one whose vertex
// is not on the map's surfaces).
void measure_landmarks(SurfaceMap& m, const std::vector<relax::Landmark>& landmarks);

// Where meta-vertex v lies on the source input mesh: weights of input vertices (the source disk
// triangle holding it, each corner's own place on the input). Colours, texture coordinates or
// any per-vertex field of the source interpolate with these.
topology::InputLocation source_input_location(const SurfaceMap& m, mesh::Vertex v);

// The bases both meshes get by default: through a vertex of highest valence, `count` of them.
topology::BasisSet default_bases(const mesh::Mesh& m, std::size_t count);

// f* of the map built from source basis i, target basis j and rotation k, in the coordinates of
// source basis 0 and target basis 0 (rows: images of a1, b1, ...).
Matrix predicted_homology(const topology::BasisSet& source, const topology::BasisSet& target, std::size_t i, std::size_t j, int k);

// f* given in the coordinates of source basis i and target basis j (rows: images of basis i's
// classes), in those of source basis 0 and target basis 0: S0 Si^-1 F Tj T0^-1 (rows of each:
// one basis' classes, in the same generator coordinates).
Matrix in_frame_bases(const Matrix& f, const Matrix& s0, const Matrix& si, const Matrix& tj, const Matrix& t0);

// The (i, j, k) with i, j < the bases available and k a valid rotation whose predicted f* is
// `wanted`, searched in increasing i + j, then k; nullopt if none.
struct Choice {
  std::size_t source_basis = 0, target_basis = 0;
  int rotate = 0;
};
std::optional<Choice> realize_homology(const topology::BasisSet& source, const topology::BasisSet& target, const Matrix& wanted);

// The map whose induced map is `wanted` (2g x 2g, in source/target basis 0 coordinates; \pre
// symplectic): on the torus, relaxed (unless options say never, or preview), every class is a
// linear automorphism of the flat torus applied to the target, realized exactly; otherwise the
// bases (kHomologySearchBases per mesh) and rotations are searched for it. Throws
// std::invalid_argument when the class is not reached (naming why).
constexpr std::size_t kHomologySearchBases = 3;
SurfaceMap map_in_class(const mesh::Mesh& source, const mesh::Mesh& target, MapOptions options, const Matrix& wanted);

}  // namespace topomap::map
