#pragma once
// Relaxation of a map between two disks embedded on the same polygon whose sides stay where
// they are on the surfaces: the feature maps' cut trees (feature curves, tethers, boundary
// loops) and, for genus >= 1 with features, the canonical loops joined to them.
//
// The raw map sends each target disk vertex to the source point at the same place of the
// polygon, both disks harmonic with their borders fixed by arc length. Here the target moves
// over the source, minimizing the same symmetric Dirichlet energy as relax/relax_map.h (each
// target triangle against the triangle its vertices' images span on the source, both at unit
// area, plus a small share of the target's own parameterization energy as a barrier), by
// local-global steps (relax/local_global.h) with a line search that stops short of the first
// disk triangle to flip and accepts a step only when the energy goes down:
//   - an interior vertex moves freely in the polygon;
//   - a vertex on a side slides along it, its copy on the partner side with it (parameter t
//     on one side is 1 - t on the other), never past its neighbours or the side's ends: a
//     feature curve still runs along the same two sides, so it still maps onto its partner
//     curve exactly, and a boundary loop onto its partner loop, only the parametrization along
//     them changes;
//   - polygon corners (feature end points, point features, branch points of the tree, the
//     corners a disc's boundary is split at) do not move.
// The parameterizations are first evened out each on its own the same way (their own
// symmetric Dirichlet energy on the polygon), so that the map's chords see how it bends. The
// results keep their sliced surfaces; their side vertices get the dyadic side
// parameters nearest to where they slid, their interior vertices their double positions, and
// they are certified again (exact/embedding_certificate.h). Floating point: nothing here decides
// topology.
#include "param/disk_embedding.h"
#include "relax/relax_map.h"

#include <optional>

namespace topomap::relax {

// \pre source and target embedded (certified) on the same polygon (same word), the source's
// sides on the source surface's copies of what the target's sides are on the target's. First
// evens out each parameterization on its own (same rules: the sides' vertices slide), then
// relaxes the map. Returns both certified embeddings (the source's raw one if it could not be
// evened out), or nullopt (report.status says why) when the relaxed map's energy is not below
// the raw map's or the result failed its certificate: the caller keeps the raw map. Fills
// report.relaxed, status, energy_before, energy_after, the iteration counts, source_relaxed,
// source_status and seconds.
std::optional<RelaxedMap> relax_disk_map(const param::DiskEmbedding& source, const param::DiskEmbedding& target, const RelaxOptions& options,
                                         RelaxReport& report);

}  // namespace topomap::relax
