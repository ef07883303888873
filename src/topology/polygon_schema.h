#pragma once
// One-vertex polygonal schemata and their normalization by cut-and-paste (Brahana 1921; see
// ../shared/notes/canonical-basis.md): the combinatorial core of turning any system of 2g loops
// through one vertex into a canonical one, a1 b1 a1^-1 b1^-1 ... ag bg ag^-1 bg^-1.
//
// A word is the cyclic boundary of the disk cut along the loops: letter k > 0 is loop k-1
// forwards, -k backwards. cut_paste cuts the polygon along a diagonal between two corners (the
// diagonal becomes a new loop, homotopic to the sides it cuts off) and pastes the two pieces
// back along a side pair (that loop leaves the system). Two moves make one handle canonical.
#include <cstddef>
#include <string>
#include <vector>

namespace topomap::topology {

using Word = std::vector<int>;

// Every letter that appears does so exactly twice, once with each sign (orientable, one vertex).
bool is_one_vertex_orientable(const Word& w);
// Up to rotation, a product of commutators x y x^-1 y^-1 of distinct letters.
bool is_canonical(const Word& w);
std::string to_string(const Word& w);

struct CutPasteMove {
  std::size_t from, to;  // corners: corner k is just before w[k]
  int paste;             // the letter glued back along (it leaves the system)
  int created;           // the new letter (the diagonal, from corner `from` to corner `to`)
};

// The word after one move. The diagonal's letter is `created` (not yet in w).
Word cut_paste(const Word& w, const CutPasteMove& m);

struct Normalization {
  Word word;                               // canonical
  std::vector<CutPasteMove> moves;         // in order, applied to the input word
  // Homology class of every letter id (1..max) as a vector over the input's letters 1..n:
  // an input letter is its unit vector; a created one sums the sides it cuts off.
  std::vector<std::vector<long>> classes;  // index = letter id
  // The canonical word's handles in order: (x, y) with the block x y x^-1 y^-1, as signed letters.
  std::vector<std::pair<int, int>> handles;
};

// \pre is_one_vertex_orientable(w) with letters 1..n. Uses 2 moves per handle not yet canonical.
Normalization normalize(const Word& w);

// The two moves that make one handle canonical, for callers that carry them out themselves
// (each on the word as it is then, corners relative to that word, no rotation):
// first_handle_move picks x outside every block and y linked with it in
// w = x A y B x^-1 C y^-1 D and cuts from before x to after x^-1, pasting along y; after it the
// word reads x A D d C B x^-1 d^-1 and second_handle_move cuts from after d to before x,
// pasting along x^-1. Returns false when w is canonical already.
bool first_handle_move(const Word& w, int created, CutPasteMove& move, int& x);
CutPasteMove second_handle_move(const Word& w, int x, int d, int created);
// Two cyclic words equal up to rotation.
bool same_cyclic_word(const Word& a, const Word& b);

}  // namespace topomap::topology
