#pragma once
// Maps between two closed genus-0 surfaces with no feature to constrain them: both meshes move
// on the unit sphere, where nothing is cut, and the map between them is relaxed there.
//
// 1. Each mesh gets a bijective embedding on the sphere, built coarse to fine
//    (relax/progressive_sphere.h): simplified by edge collapses to a tetrahedron, the
//    tetrahedron on the sphere, the collapses undone one by one, each restored vertex placed
//    inside its star's kernel, every level evened out as in 2 (long protrusions open up before
//    their fine vertices arrive). Where that finds no place for a vertex, the older way: without
//    the star of one vertex (the pole), the mesh is mapped into the unit disk with positive
//    weights, reweighted a few times by each edge's area on the sphere against the surface's,
//    and sent onto the sphere by inverse stereographic projection (several poles tried; the
//    triangles the projection turns over repaired locally). That way crowds long protrusions
//    exponentially, beyond double precision on libcgal-demo's cow remeshed.
// 2. Each embedding is evened out: its own symmetric Dirichlet energy (mesh triangle against
//    its gnomonic image on the plane tangent at its centroid, which flattens exactly when the
//    triangle turns over on the sphere: a barrier a chord triangle lacks) is lowered by the local-global steps of
//    relax/local_global.h, every vertex moving in its tangent plane, with a line search that
//    stops short of the first triangle to turn over on the sphere. Even embeddings leave only
//    the sphere's rotations free (the energy pays for the Moebius stretch).
// 3. The rotation: the target's sphere is turned by the rotations of a fixed set covering
//    SO(3), each judged by the map's energy on sampled target triangles (each against the
//    triangle its corners' images span on the source, capped), the best few refined, relaxed
//    briefly, and the best relaxed on.
//    Relaxing, a second start: the target built up coarse to fine again, evened on its own up
//    to 1000 vertices, its rotation chosen there the same way, and every finer level relaxed as
//    a map onto the source as in 4 (large moves, a leg of one onto a leg of the other, made while
//    few vertices take part). Both starts get the same few full-level steps and are judged by the
//    mean of the map's energy and its inverse's (each source triangle against its corners' images
//    on the target, which sees a protrusion swallowed inside one target triangle); the lower goes
//    on, or, within 5% of each other, both are relaxed to the end and the lower kept. The first
//    start is the better where both spheres even out alike (homer), the second where they settle
//    in different minima (libcgal-demo's cow against its remeshed copy: 8.9% -> 1.1% of the
//    diagonal from the truth).
// 4. The map is relaxed: the target's vertices move on the source's sphere, each target
//    triangle measured against its images' chord triangle on the source (both at unit area),
//    plus a small share of its own sphere energy as a barrier, never letting a triangle turn.
// 5. Both results are cut along one regular tetrahedron's edges, seen from the centre (the
//    same for both; turned until no vertex lies near them): every edge they cross gets a
//    vertex there (on the edge, geometry unchanged), its corners become vertices inside the
//    triangles that hold them, the three edges from one corner are the seams, and the four
//    faces go onto the hexagon again. Each triangle then lies in one face, where the central
//    projection is projective, so it stays straight; seam vertices get exact dyadic side
//    parameters, and each disk is certified as any embedding (exact/embedding_certificate.h).
//    The caller overlays them exactly.
// Landmarks (soft) choose the rotation and pull the same way, and are not put in place.
// Pinned points (point features): pairs of a source and a target vertex the map must match
// exactly. They choose the rotation (one pin: the turns about it that put it onto its partner;
// more: their least-squares fit, refined by energy plus misfit), pull their target vertices
// onto their partners' places during the relaxation (a quadratic term in the same local-global
// step, raised tenfold per round until each is there to rounding), are then put there exactly
// (only if no triangle turns over), and in the cut each target pin gets its partner's hexagon
// point bit for bit, so the exact overlay makes them one meta-vertex.
// Floating point throughout: the certificates decide.
#include "param/disk_embedding.h"
#include "relax/landmarks.h"

#include <array>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace topomap::relax {

struct SphereOptions {
  bool relax = true;          // false: the evened embeddings turned into place, the map not relaxed (stage 4 skipped)
  int max_iterations = 200;   // per stage
  double tolerance = 1e-4;    // stop a stage when an iteration lowers the energy by less than this fraction
  int rotation_candidates = 3;
  int trial_iterations = 8;   // per candidate before the best goes on
  // (source vertex, target vertex) pairs matched exactly; honoured also when relax is false
  // (one pin needs no relaxing; more are pulled into place by the map's relaxation).
  std::vector<std::pair<mesh::Vertex, mesh::Vertex>> pins;
  // Soft correspondences (relax/landmarks.h), when there are no pins: they choose the rotation
  // (their least-squares fit, as pins do) and pull their target vertices while the map relaxes,
  // but are not dragged or put onto their partners.
  std::vector<Landmark> landmarks;
};

struct SphereReport {
  bool relaxed = false;
  int source_iterations = 0, target_iterations = 0, iterations = 0;  // evening out each, relaxing the map
  double energy_before = 0;   // the map's, at the rotation chosen, before relaxing it
  double energy_after = 0;
  int pin_rounds = 0;         // drags that took the pins to their partners
  double pin_residual = 0;    // the largest angle (on the sphere) from a pin to its partner before it was put there
  // The start the map was relaxed from: "own sphere" (the target's evened sphere turned into
  // place) or "coarse to fine" (the target built up as a map onto the source), each one's energy
  // after the same few steps (the mean of the map's and its inverse's symmetric Dirichlet; NaN
  // for both when only one start was made: not relaxing, or a target too small), and whether both were relaxed to the end (they were that close; the lower final
  // energy kept).
  std::string start = "own sphere";
  struct {
    double own = std::numeric_limits<double>::quiet_NaN(), coarse_to_fine = std::numeric_limits<double>::quiet_NaN();
    bool both_relaxed = false;
  } start_energies;
  double seconds = 0;
};

struct SphereMap {
  param::DiskEmbedding source, target;  // on the same hexagon; input_location onto each input mesh
};

// A mesh that cannot be embedded on the sphere: `side` 0 is the source, 1 the target.
class SphereError : public std::runtime_error {
 public:
  SphereError(const std::string& what, int side_) : std::runtime_error(what), side(side_) {}
  int side;
};

// \pre both closed, connected, oriented, genus 0. Throws SphereError when one mesh has no
// embedding, std::runtime_error naming the stage that failed otherwise.
SphereMap map_spheres(const mesh::Mesh& source, const mesh::Mesh& target, const SphereOptions& options, SphereReport& report);

// Stage 1 alone: a mesh's bijective embedding on the unit sphere, one unit vector per vertex,
// every triangle positively oriented (det > 0), before evening out. \pre closed, connected,
// oriented, genus 0. Throws SphereError (side 0) when none is found.
std::vector<std::array<double, 3>> sphere_embedding(const mesh::Mesh& m);

}  // namespace topomap::relax
