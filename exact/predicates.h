#pragma once
// Exact geometric predicates on double and rational inputs.
//
// Every function here returns the sign of the exact real value of its determinant for the given
// inputs (doubles are taken as the exact binary rationals they are), never a rounded one.
// Double versions use CGAL's filtered Epick predicates (interval filter, exact fallback); the
// rational versions evaluate in GMP rationals. This header is exact and includes no CGAL header.
#include <array>
#include <gmpxx.h>

namespace topomap::exact {

enum class Sign : int { Negative = -1, Zero = 0, Positive = 1 };

struct Point2 {
  double x = 0, y = 0;
};
using Point3 = std::array<double, 3>;

using Rational = mpq_class;
struct RationalPoint2 {
  Rational x, y;
};

// Sign of the signed area of triangle (a, b, c): Positive when counter-clockwise.
Sign orient2d(const Point2& a, const Point2& b, const Point2& c);
Sign orient2d(const RationalPoint2& a, const RationalPoint2& b, const RationalPoint2& c);

// True when the three points lie on one line (the triangle they span has zero area), decided
// exactly. Used to reject zero-area faces of input meshes.
bool collinear3(const Point3& a, const Point3& b, const Point3& c);

// Twice the signed area of (a, b, c), exactly.
Rational twice_signed_area(const RationalPoint2& a, const RationalPoint2& b,
                           const RationalPoint2& c);

// The exact rational value of a finite double. \pre std::isfinite(d)
Rational to_rational(double d);

}  // namespace topomap::exact
