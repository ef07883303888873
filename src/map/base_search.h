#pragma once
// Choosing where the target's canonical loops start, for `--homotopy auto` on genus >= 2.
//
// The raw map sends the target's base vertex onto the source's and each canonical loop onto its
// namesake. Both bases are built the same way (shortest loops per class through the base, then
// normalized), so when the two base vertices correspond on two alike shapes, so do the loops,
// and the raw map is in the class a user means; when they do not, it is in some other class
// that no relaxation can leave. So the target's base is searched for: target vertices whose
// intrinsic picture of the surface (the area-weighted distribution of geodesic distances to all
// of it, at unit area) matches the source base's best are tried, each with every rotation, and
// judged by their raw maps' energy (relax/relax_map.h).
//
// A class found from another base is reported in the coordinates of the default bases, so that
// `--homology` can ask for it again: the candidate basis' loops, pushed onto edge walks of the
// input mesh, are measured by the default base's homology coordinates.
#include "topology/canonical_basis.h"
#include "topology/homology.h"

#include <vector>

namespace topomap::map {

// Per vertex a third of its faces' areas; the total in `total`.
std::vector<double> vertex_areas(const mesh::Mesh& m, double& total);

// The area-weighted cumulative distribution of edge-graph geodesic distances from v, at unit
// total area, sampled at `bins` distances evenly spaced in [0, 2]: a signature of v that
// isometries keep.
std::vector<double> distance_signature(const mesh::Mesh& m, mesh::Vertex v, std::size_t bins = 40);

// Up to `count` target vertices, best first, whose signatures are nearest (L1) to the source
// base's, among `samples` spread over the target by farthest-point sampling.
std::vector<mesh::Vertex> matching_bases(const mesh::Mesh& source, mesh::Vertex source_base, const mesh::Mesh& target, std::size_t count,
                                         std::size_t samples = 192);

// The classes of basis i of `set` (its loops live on set.mesh, a subdivision of `input`), in
// the coordinates `hc` of `input`: each loop pushed to the input vertex of largest weight at
// each of its vertices, consecutive ones joined by the input edge of their common face.
std::vector<std::vector<long>> classes_on_input(const mesh::Mesh& input, const topology::HomologyCoordinates& hc, const topology::BasisSet& set,
                                                std::size_t i);

}  // namespace topomap::map
