#pragma once
// Homology coordinates and algebraic intersection numbers of closed walks, both combinatorial.
//
// HomologyCoordinates: the cocycles dual to the tree-cotree generator loops (weight e_i on
// generator i, 0 on tree edges, cotree edges solved leaf-first so that every face sums to 0).
// Summing them along any closed walk gives its class in H1(M; Z) in the basis of the
// generator loops: exact integers, no geometry.
//
// algebraic_intersection(a, b): push b off to its right inside the faces; each edge that the
// push-off crosses right-to-left counts +1 for a walk along it. Summed along a this is the
// algebraic intersection number, +1 where a crosses b from b's left to its right, i.e. where
// (t_a x t_b) . n > 0 (the paper's convention, n from the faces' orientation). Decided from
// the cyclic order of edges at b's vertices only; valid for any closed walks, overlapping or not.
#include "topology/tree_cotree.h"

#include <vector>

namespace topomap::topology {

class HomologyCoordinates {
 public:
  HomologyCoordinates(const Mesh& mesh, const TreeCotree& tc);
  std::size_t rank() const { return rank_; }  // 2g
  std::vector<long> of(const Loop& loop) const;
  // The class a walk along h adds (rank() entries).
  const int* weight(Halfedge h) const { return weight_.data() + h.idx() * rank_; }

 private:
  std::size_t rank_;
  std::vector<int> weight_;  // rank_ entries per halfedge
};

int algebraic_intersection(const Mesh& mesh, const Loop& a, const Loop& b);

// The matrix of algebraic intersection numbers of a list of loops.
std::vector<std::vector<int>> intersection_matrix(const Mesh& mesh, const std::vector<Loop>& loops);

}  // namespace topomap::topology
