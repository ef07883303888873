#pragma once
// The canonical fundamental domain of one surface: its disk, cut along a canonical basis,
// embedded in the canonical 4g-gon (the paper's section 3.3, "Planar Parameterization").
//
// The border is fixed exactly (every boundary vertex at its side's dyadic parameter, exact
// doubles, side pairing exact), the interior is the harmonic map of harmonic_map.h, and the
// result is certified by exact/embedding_certificate.h: every triangle strictly positive by
// exact orientation, boundary exactly on the polygon and in order, areas summing exactly to the
// polygon's. If the double solve leaves triangles flipped or flat, two repairs run in turn:
// global iterative refinement with exact residuals (when the factorization lost accuracy), then
// high-precision (MPFR) solves of growing regions around what still fails, the rest held fixed
// (when it lost more than refinement can recover). When even the exact harmonic positions are
// not representable in double (features far below the precision of their coordinates), the
// failing region is re-placed by Tutte's uniform-weight map, which keeps multi-scale features
// far larger; the report says how many vertices that moved. If the certificate still fails,
// embed_disk throws EmbeddingError and returns nothing.
#include "exact/embedding_certificate.h"
#include "param/harmonic_map.h"
#include "param/polygon_domain.h"
#include "param/slice_basis.h"

#include <stdexcept>

namespace topomap::param {

// Where a disk vertex sits on the border: side k at parameter j / 2^30 (a corner is the start
// of its side, j = 0), or side == -1 in the interior.
struct BoundaryPlace {
  int side = -1;
  std::int64_t parameter = 0;
  bool on_border() const { return side >= 0; }
  exact::Rational exact_parameter() const;
};

struct EmbeddingReport {
  Weights weights = Weights::MeanValue;
  LinearSolver solver = LinearSolver::Automatic;  // the one used
  std::size_t free_vertices = 0, negative_weights = 0;
  bool solver_fallback = false;              // the first solver's factorization failed; the other was used
  std::size_t failed_before_refinement = 0;  // triangles the double solve left flipped or flat
  std::size_t refinement_steps = 0;          // global iterative refinement steps (exact residuals)
  std::size_t failed_after_refinement = 0;   // triangles still failing after them
  std::size_t precise_solves = 0;            // local high-precision solves around what still failed
  std::size_t precise_vertices = 0;          // vertices in the last of them
  std::size_t uniform_vertices = 0;          // vertices finally re-placed with uniform weights (0: the map is harmonic)
  HarmonicTimings timings;
  double refinement_seconds = 0, certificate_seconds = 0;
};

struct DiskEmbedding {
  SlicedSurface sliced;                // surface, loops, the cut disk and its sides
  PolygonDomain domain;
  std::vector<exact::Point2> uv;       // per disk vertex (sliced.disk.mesh)
  std::vector<BoundaryPlace> border;   // per disk vertex
  exact::EmbeddingCertificate certificate;
  EmbeddingReport report;

  // The embedded disk as a planar triangulation (vertices and faces numbered as in the disk).
  exact::PlanarTriangulation planar() const;
};

struct EmbedOptions {
  HarmonicOptions harmonic;
  std::size_t max_refinement_steps = 12;
  std::size_t max_precise_vertices = 800;  // largest region re-solved in high precision
  int precise_bits = 256;
  bool uniform_fallback = true;
};

class EmbeddingError : public std::runtime_error {
 public:
  EmbeddingError(const std::string& what, exact::EmbeddingCertificate c) : std::runtime_error(what), certificate(std::move(c)) {}
  exact::EmbeddingCertificate certificate;
  int side = -1;  // of a map, as embed_side sets it: 0 the source, 1 the target; -1 not known
};

// Exact border positions (the corners and every side vertex) of a sliced surface.
std::vector<BoundaryPlace> border_places(const SlicedSurface& s);
// The boundary constraints in the certificate's format, counter-clockwise from corner 0.
std::vector<exact::BoundaryConstraint> boundary_constraints(const SlicedSurface& s);

// \pre s as slice_along_loops returns it. Throws EmbeddingError if no certified embedding was
// found, std::runtime_error if the solver failed.
DiskEmbedding embed_disk(SlicedSurface s, const EmbedOptions& options = {});
// embed_disk for side `side` of a map (0 the source, 1 the target): an EmbeddingError it throws
// names that side, so that the error can name the mesh's file.
DiskEmbedding embed_side(int side, SlicedSurface s, const EmbedOptions& options = {});

}  // namespace topomap::param
