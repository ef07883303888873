#pragma once
// Candidate loops for a homology basis: the shortest loop through the base vertex in each
// homology class, found by Dijkstra in the homology (abelian) cover, sorted by length
// (the paper's section 3.2, steps 3-6, with sheets of the cover indexed by H1 classes).
//
// A state is a vertex together with the class of the path that reached it; walking halfedge h
// adds the generator cocycles' value on h (HomologyCoordinates), so the preimages of the base
// are the states (base, c), and the shortest path to (base, c) projects to the shortest loop
// through the base in class c. The search meets in the middle: it runs only to half a loop's
// length and joins two half paths across an edge, exactly. Sheets are explored up to `layers`
// in every coordinate from either end (the paper finds 2-3 layers enough; the classes kept
// are within `layers` too), and loops up to `length_factor` times the longest greedy
// generator loop. Only primitive classes (gcd 1: the classes of simple non-separating curves)
// are kept, one of c and -c.
#include "topology/homology.h"

#include <vector>

namespace topomap::topology {

struct CandidateLoop {
  Loop loop;                  // from the base to the base
  std::vector<long> homology; // in the basis of the generator loops
  double length = 0;
  int layer = 0;              // the largest |coordinate| of its class: the sheet it ends on
};

struct CoverOptions {
  int layers = 2;
  double length_factor = 2.0;
  std::size_t max_candidates = 500;
};

struct CoverSearch {
  std::vector<CandidateLoop> candidates;  // by increasing length
  std::size_t states_explored = 0;
  int layers_used = 0;                    // the largest layer of any candidate
};

CoverSearch shortest_loops_by_class(const Mesh& mesh, const TreeCotree& tc, const HomologyCoordinates& h,
                                    const CoverOptions& options = {});

}  // namespace topomap::topology
