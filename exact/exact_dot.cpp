#include "exact/exact_dot.h"

#include "exact/predicates.h"

#include <cmath>
#include <stdexcept>
#include <vector>

namespace topomap::exact {
namespace {

// Knuth's TwoSum: s + e == a + b exactly.
inline void two_sum(double a, double b, double& s, double& e) {
  s = a + b;
  const double bv = s - a;
  e = (a - (s - bv)) + (b - bv);
}

// Adds b to the nonoverlapping expansion e (components by increasing magnitude), dropping zeros.
void grow(std::vector<double>& e, double b) {
  std::size_t out = 0;
  double q = b;
  for (double c : e) {
    double s, err;
    two_sum(q, c, s, err);
    q = s;
    if (err != 0) e[out++] = err;
  }
  e.resize(out);
  if (q != 0) e.push_back(q);
}

double rational_dot(std::span<const double> a, std::span<const double> b) {
  Rational s = 0;
  for (std::size_t k = 0; k < a.size(); ++k) s += to_rational(a[k]) * to_rational(b[k]);
  return s.get_d();
}

}  // namespace

double rounded_dot(std::span<const double> a, std::span<const double> b) {
  if (a.size() != b.size()) throw std::invalid_argument("rounded_dot: lengths differ");
  constexpr double kTiny = 0x1p-960, kHuge = 0x1p960;
  std::vector<double> e;
  e.reserve(2 * a.size() + 2);
  for (std::size_t k = 0; k < a.size(); ++k) {
    const double p = a[k] * b[k];
    if (p == 0 && a[k] != 0 && b[k] != 0) return rational_dot(a, b);  // underflowed to zero
    const double mag = std::fabs(p);
    if (mag != 0 && (mag < kTiny || mag > kHuge)) return rational_dot(a, b);
    grow(e, p);
    grow(e, std::fma(a[k], b[k], -p));
  }
  // Components increase in magnitude and do not overlap: summing from the smallest is within
  // a few ulps of the exact sum and has its sign.
  double s = 0;
  for (double c : e) s += c;
  return s;
}

}  // namespace topomap::exact
