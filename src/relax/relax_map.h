#pragma once
// Relaxation of a surface map in its homotopy class (between param and map in the pipeline).
//
// The raw map sends the target's canonical loops onto the source's: both disks are mapped
// harmonically with their borders fixed on the same polygon. Here both meshes move over the
// polygon seen as the closed surface its side pairings glue, where the seams are invisible: the
// flat torus (unit square, translations) for genus 1; for g >= 2 the regular 4g-gon of angle
// 2 pi / 4g in Klein's model of the hyperbolic plane, glued by its Fuchsian group's isometries
// (projective maps of the disk, so straight triangles stay straight), a closed hyperbolic
// surface with no cone point. A vertex may cross a side: it re-enters through the partner side.
// Each triangle keeps one chart (its corners' positions are those of their vertices moved by
// deck motions), and every vertex moves, the base included. The polygon's own energy is
// measured in its metric: Euclidean on the torus, hyperbolic for g >= 2 (each triangle moved
// by the boost that takes it to the disk's centre, where Klein's metric is Euclidean to first
// order), so no chart and no seam is preferred.
//
// Four stages, each minimizing a symmetric Dirichlet energy by local-global steps (Rabinovich
// et al., "Scalable locally injective mappings", 2017) with a line search that stops short of
// the first chart triangle to flip (Smith and Schaefer 2015) and accepts a step only when the
// energy goes down: the source's parameterization onto the polygon is evened out, then the
// target's, then the map itself (each target triangle against the triangle its vertices' images
// span on the source, both at unit area, the images found by point location in the source's
// embedding, plus a small share of the target parameterization's energy as a barrier against
// chart triangles the chords do not see flatten), then the same map from the other side: the
// source moves against the relaxed target, each source triangle against its vertices' images
// there. The target's triangles see the map only at the target's vertices; between them the
// source's parameterization bends it, which the source's triangles see. The last stage is kept
// when the mean of both sides' energies (symmetric_energy) goes down, and both maps are handed
// back for the caller to measure on their meta-meshes. Floating point: nothing here decides
// topology.
//
// The results are cut again along the polygon's sides: every edge the seams cross gets a vertex
// there (on the edge, so the geometry is unchanged), the polygon's corner point becomes a vertex
// inside the triangle that holds it (the refined mesh's new base), seam vertices get exact dyadic
// side parameters, the refined meshes are sliced along the seams and their disks certified as
// any embedding is (exact/embedding_certificate.h). The group acts on the unrounded polygon; the
// embeddings' corners are rounded to the 2^-20 grid, and the two are matched by a map affine on
// each triangle of the fan from the centre (side parameters unchanged). The caller overlays them exactly, as the raw map.
// The homotopy class is kept (every vertex moves continuously, no triangle folds) unless a torus
// class is applied on purpose; map/ measures f* on the meta-mesh again.
#include "param/disk_embedding.h"
#include "relax/landmarks.h"

#include <array>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace topomap::relax {

struct RelaxOptions {
  int max_iterations = 200;  // per stage (source, target, map)
  double tolerance = 1e-4;   // stop a stage when an iteration lowers the energy by less than this fraction
  // Genus 1: the target is first composed with the automorphism x -> A x of the flat torus
  // (A = {a, b, c, d} row by row, integral, det 1), which changes the homotopy class by A.
  std::array<long, 4> torus_class{1, 0, 0, 1};
  // Genus 1: instead, try the class_candidates matrices A whose linear maps between the two
  // surfaces' best-fitting flat metrics distort least, relax each, keep the least energy.
  bool choose_torus_class = false;
  int class_candidates = 4;
  int trial_iterations = 12;  // per candidate before the best goes on
  bool move_source_back = true;  // stage 4 (above); off: the map as the target's relaxation leaves it
  // Soft correspondences (above): on the torus they also place the target (the translation of
  // the flat torus, which keeps the class) and, when the class is chosen, rank the candidates.
  std::vector<Landmark> landmarks;
};

struct RelaxReport {
  bool relaxed = false;          // relaxed, certified embeddings were returned
  std::string status;            // why not, when not
  double energy_before = 0;      // symmetric Dirichlet of the raw map (target triangles against their images' chords on the source)
  double energy_after = 0;       // the same for the relaxed map
  int source_iterations = 0, target_iterations = 0, iterations = 0;  // source evened, target evened, map relaxed
  int back_iterations = 0;       // the source relaxed against the relaxed target
  bool source_moved = false;     // ... and kept
  std::string back_status;       // why not, when not
  double energy_symmetric_before = 0, energy_symmetric_after = 0;  // symmetric_energy before and after that
  bool source_relaxed = false;   // the source's embedding was evened out (else the raw one is used)
  std::string source_status;     // why not, when not
  std::size_t source_seam_crossings = 0, seam_crossings = 0;  // edges split where the seams now cross them
  double seconds = 0;
  std::array<long, 4> torus_class{1, 0, 0, 1};  // genus 1: the automorphism applied (identity: none)
  struct Candidate {
    std::array<long, 4> torus_class;
    double estimate;   // symmetric Dirichlet of the linear map between the flat metrics (NaN when given)
    double energy;     // after relaxing in that class
    int iterations;
    double landmark_error = std::numeric_limits<double>::quiet_NaN();  // mean, over the source's diagonal (NaN: no landmarks)
  };
  std::vector<Candidate> candidates;  // the classes tried, in order
  double landmark_error = std::numeric_limits<double>::quiet_NaN();  // of the map returned (mean, over the source's diagonal)
};

struct RelaxedMap {
  param::DiskEmbedding source, target;
  // When stage 4 moved the source: the source as it was before (evened, or the raw one), for
  // the caller to measure both on their meta-meshes (the energies here see the map at vertices).
  std::optional<param::DiskEmbedding> unmoved_source;
};

// \pre source and target embedded (certified) on the same canonical polygon of genus >= 1, both
// bases at the corners. First evens out the source's own embedding over the glued polygon (its
// parameterization's symmetric Dirichlet energy), then the target's, then relaxes the map. Returns
// both certified embeddings (the source's raw one if it could not be evened out), or nullopt
// (report.status says why) when relaxing did not lower the energy or the target failed its
// certificate: the caller keeps the raw map.
std::optional<RelaxedMap> relax_map(const param::DiskEmbedding& source, const param::DiskEmbedding& target, const RelaxOptions& options,
                                    RelaxReport& report);

// The energy above of a map as it stands (the target's embedding against the source's, both
// unchanged), or NaN when a target vertex cannot be placed on the source.
double map_energy(const param::DiskEmbedding& source, const param::DiskEmbedding& target);

// The mean of map_energy both ways: the target's triangles against their images on the source,
// and the source's against theirs on the target.
double symmetric_energy(const param::DiskEmbedding& source, const param::DiskEmbedding& target);

// The same, and the landmarks' mean error: each target landmark's image on the source against
// its partner, over the source's bounding-box diagonal (NaN without landmarks, or when one is not
// a vertex of both surfaces).
struct MapMeasure {
  double energy = std::numeric_limits<double>::quiet_NaN();
  double landmark_error = std::numeric_limits<double>::quiet_NaN();
};
MapMeasure measure_map(const param::DiskEmbedding& source, const param::DiskEmbedding& target, const std::vector<Landmark>& landmarks);

// The vertex of an embedded surface that is input vertex `input` itself (not a point between
// input vertices), or nullopt.
std::optional<mesh::Vertex> vertex_of_input(const std::vector<topology::InputLocation>& location, mesh::Vertex input);

}  // namespace topomap::relax
