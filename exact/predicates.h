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

// Sign of the signed area of triangle (a, b, c): Positive when counter-clockwise. Inline:
// a floating-point filter with Shewchuk's error bound decides almost every call; overflow,
// underflow and near-degenerate inputs go to the exact evaluation.
Sign orient2d_exact(const Point2& a, const Point2& b, const Point2& c);
inline Sign orient2d(const Point2& a, const Point2& b, const Point2& c) {
  const double left = (a.x - c.x) * (b.y - c.y), right = (a.y - c.y) * (b.x - c.x);
  const double det = left - right;
  const double sum = (left < 0 ? -left : left) + (right < 0 ? -right : right);
  constexpr double kEps = 1.1102230246251565e-16;            // 2^-53
  constexpr double kBound = (3.0 + 16.0 * kEps) * kEps;      // Shewchuk's ccwerrboundA
  constexpr double kSafeMin = 1.0e-280;                      // below it products may have underflowed
  if (sum >= kSafeMin && sum <= 1.0e300) {
    const double err = kBound * sum;
    if (det > err) return Sign::Positive;
    if (-det > err) return Sign::Negative;
  }
  return orient2d_exact(a, b, c);
}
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
