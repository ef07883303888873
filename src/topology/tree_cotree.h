#pragma once
// Tree-cotree decomposition and the greedy system of loops through a base vertex (the first
// step of the paper's section 3.2: an irregular cut graph that opens the surface to one disk).
//
// T is a shortest-path tree from the base vertex (Euclidean edge lengths); C is a maximum
// spanning tree of the dual graph on the edges not in T, weighted by the length of the loop
// each edge closes with T (Erickson-Whittlesey, "Greedy optimal homotopy and homology
// generators", SODA 2005). The 2g edges in neither give the loops
// loop(e) = T-path(base -> u) + (u -> w) + T-path(w -> base), a basis of the fundamental
// group; they overlap along shared tree prefixes and are not in canonical order (see
// ../shared/notes/canonical-basis.md). Closed, connected, oriented meshes only.
#include "mesh/mesh_types.h"

#include <vector>

namespace topomap::topology {

using mesh::Edge;
using mesh::Face;
using mesh::Halfedge;
using mesh::Mesh;
using mesh::Vertex;

// A closed walk: consecutive halfedges, target of one = source of the next, last ends at the
// source of the first.
using Loop = std::vector<Halfedge>;

struct TreeCotree {
  Vertex base;
  std::vector<Halfedge> parent;   // per vertex: the tree halfedge from its parent to it (null at base)
  std::vector<double> distance;   // per vertex: length of its tree path from the base
  std::vector<char> in_tree;      // per edge
  std::vector<char> in_cotree;    // per edge (its dual is in C)
  std::vector<Edge> generators;   // the 2g edges in neither, by increasing loop length
};

// \pre mesh is closed, connected and oriented (as load_mesh returns it) and base is a vertex.
// Throws std::invalid_argument for a mesh with boundary.
TreeCotree tree_cotree(const Mesh& mesh, Vertex base);

// The loop of a generator edge (oriented from the smaller-index endpoint's side, i.e. along
// mesh.halfedge(e)), starting and ending at the base.
Loop generator_loop(const Mesh& mesh, const TreeCotree& tc, Edge e);

// Total Euclidean length of a walk.
double length(const Mesh& mesh, const Loop& loop);

// True when consecutive halfedges connect and the walk is closed.
bool is_closed_walk(const Mesh& mesh, const Loop& loop);

}  // namespace topomap::topology
