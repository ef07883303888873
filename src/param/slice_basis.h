#pragma once
// Slicing a closed surface along a canonical homology basis into the disk whose boundary is the
// canonical 4g-gon's (the paper's section 3.3, "Planar Parameterization", and Figure 4 step 5).
//
// The base vertex becomes 4g corner copies, every other loop vertex two copies, all other
// vertices one. Each side of the disk is one whole loop, read counter-clockwise as
// a1 b1 a1^-1 b1^-1 ... ; its vertices get exact dyadic parameters (multiples of 2^-30) by
// normalized arc length, and the partner side gets the mirrored parameters 1 - t, so both copies
// of a seam vertex correspond exactly under the side pairing.
//
// Before cutting, every chord is split at its midpoint: an edge off the loops whose two ends lie
// on loops. On the disk such an edge would join two boundary vertices, which is what makes a
// triangle degenerate by construction in a convex fixed-border map (an edge along one side, or
// a triangle with no interior vertex). The split leaves the geometry unchanged.
#include "param/polygon_domain.h"
#include "topology/canonical_basis.h"
#include "topology/cut_mesh.h"

#include <array>
#include <cstdint>
#include <vector>

namespace topomap::param {

using mesh::Halfedge;
using mesh::Mesh;
using mesh::Vertex;

struct DiskSide {
  int letter = 0;                         // as PolygonDomain::letters
  std::size_t loop = 0;                   // index into SlicedSurface::loops
  bool forward = true;                    // the side runs along its loop (true) or against it
  std::vector<Vertex> vertices;           // disk vertices from corner k to corner k + 1, both included
  std::vector<std::int64_t> parameters;   // per vertex j, the side parameter j / 2^30: 0 ... 2^30, increasing
};

struct SlicedSurface {
  Mesh surface;                                         // closed: the basis mesh with its chords split
  std::vector<topology::InputLocation> input_location;  // per surface vertex, on the original input
  Vertex base;
  std::vector<topology::Loop> loops;                    // a1, b1, ..., on `surface`
  topology::CutMesh disk;                               // `surface` cut along the loops; faces keep their numbers
  std::vector<DiskSide> sides;                          // 4g, counter-clockwise from the corner where a1 starts
  std::size_t split_chords = 0;
  std::vector<int> word;                                // the sides' letters (canonical for a basis)
  // Per chord kept whole (slice_along_paths' kept_chords, in order): the corners its two ends
  // are, as indices into `sides` (side k starts at corner k).
  std::vector<std::array<std::size_t, 2>> chord_corners;
};

// \pre the loops are a canonical basis through `base` on `mesh`, as canonical_bases returns
// them (disjoint except at the base, boundary word canonical counter-clockwise). Checks what it
// relies on and throws std::invalid_argument naming what does not hold: the cut is not one disk,
// the base has not 4g copies, or the boundary word is not a1 b1 a1^-1 b1^-1 ...
SlicedSurface slice_along_loops(const Mesh& mesh, const std::vector<topology::InputLocation>& input_location, Vertex base,
                                const std::vector<topology::Loop>& loops);

// Slicing a surface along open edge paths that form a tree (each path a simple walk between two
// vertices, paths meeting only at their ends, the tree meeting each boundary loop of the surface
// at exactly one vertex): the disk's boundary runs round the tree, each path once forward (letter
// +i) and once backward (-i), and round each boundary loop once (letter kBoundaryLetter + i, a
// side without partner). `boundaries[i]` is a boundary side: the walk of interior halfedges
// along a boundary loop between two vertices the tree meets (the whole loop, closed, where the
// tree meets it once); together they cover every boundary edge once. The sides start at
// the corner where path 1 runs forward; `loops` holds the paths (boundary sides refer to loop
// index paths + i); `base` is the start of path 1. Throws std::invalid_argument naming what does
// not hold (not a walk, paths sharing an edge, the cut not one disk, a side not one whole path).
// `kept_chords` (vertex pairs joined by an edge off the paths, each from u to w): edges not split
// although both ends are on the cut (a closed feature curve's closing edge). Each must join two
// corners of the disk, not the two ends of one side (else std::invalid_argument); where
// they land is SlicedSurface::chord_corners.
SlicedSurface slice_along_paths(const Mesh& mesh, const std::vector<topology::InputLocation>& input_location,
                                const std::vector<topology::Loop>& paths, const std::vector<topology::Loop>& boundaries = {},
                                const std::vector<std::pair<Vertex, Vertex>>& kept_chords = {});

// The basis `index` of a BasisSet. \pre index < set.bases.size()
SlicedSurface slice_along_basis(const topology::BasisSet& set, std::size_t index);

}  // namespace topomap::param
