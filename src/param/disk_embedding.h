#pragma once
// The canonical fundamental domain of one surface: its disk, cut along a canonical basis,
// embedded in the canonical 4g-gon (the paper's section 3.3, "Planar Parameterization").
//
// The border is fixed exactly (every boundary vertex at its side's dyadic parameter, exact
// doubles, side pairing exact), the interior is the harmonic map of harmonic_map.h, and the
// result is certified by exact/embedding_certificate.h: every triangle strictly positive by
// exact orientation, boundary exactly on the polygon and in order, areas summing exactly to the
// polygon's. If the double solve fails the certificate, iterative refinement with exact residuals
// runs until it holds; if it still fails, embed_disk throws EmbeddingError and returns nothing.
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
  LinearSolver solver = LinearSolver::Cholmod;
  std::size_t free_vertices = 0, negative_weights = 0;
  std::size_t failed_before_refinement = 0;  // triangles the double solve left flipped or flat
  std::size_t refinement_steps = 0;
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
};

class EmbeddingError : public std::runtime_error {
 public:
  EmbeddingError(const std::string& what, exact::EmbeddingCertificate c) : std::runtime_error(what), certificate(std::move(c)) {}
  exact::EmbeddingCertificate certificate;
};

// Exact border positions (the corners and every side vertex) of a sliced surface.
std::vector<BoundaryPlace> border_places(const SlicedSurface& s);
// The boundary constraints in the certificate's format, counter-clockwise from corner 0.
std::vector<exact::BoundaryConstraint> boundary_constraints(const SlicedSurface& s);

// \pre s as slice_along_loops returns it. Throws EmbeddingError if no certified embedding was
// found, std::runtime_error if the solver failed.
DiskEmbedding embed_disk(SlicedSurface s, const EmbedOptions& options = {});

}  // namespace topomap::param
