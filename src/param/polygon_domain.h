#pragma once
// The canonical fundamental domain M* as a polygon in the plane (the paper's section 3.3): the
// unit square for genus 1, a regular 4g-gon of circumradius 1 for genus g >= 2, its sides read
// counter-clockwise as a1 b1 a1^-1 b1^-1 ... ag bg ag^-1 bg^-1.
//
// Exactness: corners are multiples of 2^-20 (the regular polygon's corners rounded to that grid,
// at most 2^-21 away), so they are exact doubles and the polygon is exactly the same for every
// mesh of one genus. A point on a side is given by a dyadic parameter t = j / 2^30 from the
// side's first corner; its coordinates are then exact doubles too (at most 53 significant bits),
// which is what lets a double embedding put boundary vertices exactly on the polygon. Side k and
// its partner carry one loop in opposite directions; the side pairing sends parameter t on one
// to 1 - t on the other, exactly.
#include "exact/predicates.h"

#include <cstdint>
#include <vector>

namespace topomap::param {

inline constexpr int kCornerBits = 20;     // corners are multiples of 2^-kCornerBits
inline constexpr int kParameterBits = 30;  // side parameters are multiples of 2^-kParameterBits
inline constexpr std::int64_t kParameterOne = std::int64_t{1} << kParameterBits;
// Letters from kBoundaryLetter up name sides that lie on a boundary of the surface (boundary i
// is kBoundaryLetter + i): they have no partner.
inline constexpr int kBoundaryLetter = 1 << 20;
inline constexpr bool is_boundary_letter(int letter) { return letter >= kBoundaryLetter; }

struct PolygonDomain {
  static constexpr std::size_t kNoPartner = static_cast<std::size_t>(-1);
  int genus = 0;                       // of the surface the side pairing glues
  std::size_t boundaries = 0;          // its boundary loops (chains of boundary sides)
  std::vector<exact::Point2> corners;  // counter-clockwise; side k runs corners[k] -> corners[k+1]
  std::vector<int> letters;            // side k's letter: +i for loop i (1-based, a1 = 1, b1 = 2, ...), -i its inverse
  std::vector<std::size_t> partners;   // per side: the side carrying the inverse letter, or kNoPartner
  std::vector<std::size_t> corner_class;  // per corner: which point of the glued surface it is (0, 1, ...)

  std::size_t sides() const { return corners.size(); }
  const exact::Point2& corner(std::size_t k) const { return corners[k % corners.size()]; }
  // The side carrying the inverse letter of side k (kNoPartner for a boundary side).
  std::size_t partner(std::size_t k) const { return partners[k % partners.size()]; }
  // The point at parameter j / 2^30 along side k (j in [0, 2^30]): exact.
  exact::Point2 side_point(std::size_t k, std::int64_t j) const;
  exact::RationalPoint2 exact_side_point(std::size_t k, const exact::Rational& t) const;
  // Twice the polygon's signed area, exactly.
  exact::Rational twice_area() const;
};

// \pre genus >= 1. Throws std::invalid_argument otherwise.
PolygonDomain polygon_domain(int genus);

// A regular polygon (corners on the same 2^-20 grid) for any side word in which every letter
// occurs exactly once with each sign, and each boundary letter once, e.g. the word of a surface
// cut along a tree of feature curves. Corners glued by the pairing (start of side k = end of side
// partner(k)) share a class. \pre at least 3 sides, a valid pairing; throws std::invalid_argument otherwise.
PolygonDomain word_domain(const std::vector<int>& letters);

// The canonical word a1 b1 a1^-1 b1^-1 ... of genus g, letters as in PolygonDomain::letters.
std::vector<int> canonical_letters(int genus);

}  // namespace topomap::param
