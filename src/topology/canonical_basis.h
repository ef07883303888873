#pragma once
// A canonical homology basis {a1, b1, ..., ag, bg} through one base vertex (the paper's section
// 3.2, with the cut-and-paste normalization of ../shared/notes/canonical-basis.md):
//
// 1. 2g simple loops through the base, pairwise disjoint there only, are routed one at a time
//    through the faces of the surface cut along the loops so far, each in a prescribed homology
//    class (a Z-basis of H1 chosen from the shortest loop per class, so the cut is one disk);
// 2. the cut disk's boundary word is normalized by cut-and-paste, each move routed as a new loop
//    inside the current disk between two copies of the base, replacing one loop.
// Routing subdivides the mesh locally: a loop crosses an edge at its midpoint (the edge is
// split) and runs straight through each face (the face is split), so the geometry is unchanged.
// The result lives on the subdivided mesh, with every vertex's position in the input.
//
// The cut disk's boundary, read in the direction `counter_clockwise` says (interior on the left
// when true), is a1 b1 a1^-1 b1^-1 ... ag bg ag^-1 bg^-1, and iota(ai, bi) = +1 (the paper's
// convention); the loops leave the base in the cyclic order this requires.
#include "topology/homology_cover.h"
#include "topology/polygon_schema.h"

#include <utility>
#include <vector>

namespace topomap::topology {

// Where a vertex of the subdivided mesh lies on the input: weights of input vertices (sum 1).
using InputLocation = std::vector<std::pair<Vertex, double>>;

struct HomologyBasis {
  std::vector<Loop> loops;                 // a1, b1, ..., ag, bg, each from base to base
  std::vector<double> lengths;
  std::vector<std::vector<long>> classes;  // in the basis of the input's tree-cotree generators
  std::size_t routed_loops = 0;            // loops routed (initial system plus moves)
  bool counter_clockwise = true;           // the boundary reading that gives the canonical word
  // Step 1's system, before the cut-and-paste moves: 2g simple loops through the base, disjoint
  // elsewhere, cutting the surface to one disk, in the order routed; a homology basis, canonical
  // only when no move was needed. initial_word: its cut disk's boundary word (interior on the
  // left; letters 1-based in that order).
  std::vector<Loop> initial;
  Word initial_word;
};

// Bases computed one after another on one mesh, subdivided as they need.
struct BasisSet {
  Mesh mesh;                                  // the (possibly subdivided) mesh all loops live on
  std::vector<InputLocation> input_location;  // per vertex of `mesh`
  Vertex base;
  int ucs_layers = 0;                         // sheet layers of the cover the candidates came from
  std::vector<HomologyBasis> bases;
};

// How a system of loops through one base vertex sits there: for each loop k >= 1 (0-based), the
// ends of loops 0..k-1 just clockwise of its out-end and of its in-end, i.e. the sectors of the
// earlier loops it leaves and reaches the base in. Letters are 1-based loop numbers; `out` tells
// a loop's first halfedge from its last. The arrangement decides how the cut disk's word is
// read, so two systems with equal classes and equal arrangements read out as equal bases.
struct EndAtBase {
  int letter = 0;
  bool out = true;
  bool operator==(const EndAtBase&) const = default;
};
using Arrangement = std::vector<std::pair<EndAtBase, EndAtBase>>;  // entry k - 1 for loop k
Arrangement arrangement_at_base(const Mesh& mesh, Vertex base, const std::vector<Loop>& loops);

struct BasisOptions {
  // The candidate search that supplies the initial classes: it stops at max_candidates, so
  // only the shortest classes are explored.
  CoverOptions cover{.layers = 2, .length_factor = 1.5, .max_candidates = 16};
  std::size_t count = 1;    // how many bases to return (distinct sets of classes)
  // Edges (vertex pairs of the input) no loop may cross or run along, e.g. feature curves: the
  // routing treats them like loops already cut. They stay intact unless the routing has to
  // subdivide the whole mesh (callers check).
  std::vector<std::pair<Vertex, Vertex>> keep_clear;
  // Closed walks on the mesh (2g of them, in the order a1, b1, ..., ag, bg) whose classes the
  // first basis' initial system is routed in, before the search of shortest classes: e.g. another
  // surface's basis carried across by a correspondence (map/shape_alignment.h). Ignored when their
  // classes are not a Z-basis of H1 or cannot be routed; normalization may still change them.
  std::vector<Loop> preferred_classes;
  // With preferred_classes: the arrangement at the base those loops should be routed in (e.g.
  // the other surface's basis', so that both bases read out alike); followed where a route in
  // the class exists there.
  Arrangement preferred_arrangement;
};

// The highest genus the basis search supports (its routes track 2g <= 32 crossing counts).
// Above kMaxCoverGenus the homology cover's candidate search (2g <= 12 classes packed in one
// word) is skipped: the initial classes are then the tree-cotree generators' own, and further
// bases come from Dehn twists.
inline constexpr long kMaxBasisGenus = 16;
inline constexpr long kMaxCoverGenus = 6;
// The most bases one call enumerates: each subdivides the mesh further where its loops need
// room (the bundled torus' 30th basis leaves 72k vertices of its 2.7k), so a count without a
// bound would run out of memory rather than fail.
inline constexpr std::size_t kMaxBases = 64;

// \pre mesh closed, connected, oriented, 1 <= genus <= kMaxBasisGenus, options.count <= kMaxBases. Throws
// std::invalid_argument otherwise, std::runtime_error if fewer than `count` bases were found
// within the candidate search (a set of classes that cannot be routed is skipped; if none can,
// the first reason is thrown).
BasisSet canonical_bases(const Mesh& mesh, Vertex base, const BasisOptions& options = {});

}  // namespace topomap::topology
