#include "mesh/distortion.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace topomap::mesh {
namespace {

double twice_area(const Point3& a, const Point3& b, const Point3& c) {
  return std::sqrt(CGAL::cross_product(b - a, c - a).squared_length());
}

DistortionSummary summarize(std::vector<std::pair<double, double>>& value_weight) {
  DistortionSummary s;
  double total = 0;
  for (const auto& [v, w] : value_weight) {
    s.mean += v * w;
    total += w;
    s.max = std::max(s.max, v);
  }
  if (total <= 0) return s;
  s.mean /= total;
  std::sort(value_weight.begin(), value_weight.end());
  double acc = 0;
  for (const auto& [v, w] : value_weight) {
    acc += w;
    s.p95 = v;
    if (acc >= 0.95 * total) break;
  }
  return s;
}

}  // namespace

std::array<double, 2> stretch_invariants(const Vector3& e1, const Vector3& e2, const Vector3& f1, const Vector3& f2) {
  const double a = e1 * e1, b = e1 * e2, c = e2 * e2;  // G_e
  const double p = f1 * f1, q = f1 * f2, r = f2 * f2;  // G_f
  const double det_e = a * c - b * b, det_f = p * r - q * q;
  // trace(G_e^-1 G_f) with G_e^-1 = [c -b; -b a] / det_e
  const double trace = (c * p - 2 * b * q + a * r) / det_e;
  return {trace, det_f / det_e};
}

double symmetric_dirichlet(const std::array<double, 2>& inv) {
  if (!(inv[1] > 0)) return std::numeric_limits<double>::infinity();
  return (inv[0] + inv[0] / inv[1]) / 4;
}

Distortion measure_distortion(const std::vector<Point3>& source, const std::vector<Point3>& target,
                              const std::vector<std::array<std::uint32_t, 3>>& triangles) {
  Distortion d;
  d.triangles = triangles.size();
  double area_s = 0, area_t = 0;
  for (const auto& t : triangles) {
    area_s += twice_area(source[t[0]], source[t[1]], source[t[2]]);
    area_t += twice_area(target[t[0]], target[t[1]], target[t[2]]);
  }
  if (!(area_s > 0) || !(area_t > 0)) return d;
  const double ss = 1 / std::sqrt(area_s / 2), st = 1 / std::sqrt(area_t / 2);  // to unit area
  std::vector<std::pair<double, double>> sd, conformal, area;
  sd.reserve(triangles.size());
  conformal.reserve(triangles.size());
  area.reserve(triangles.size());
  for (const auto& t : triangles) {
    const Vector3 e1 = (source[t[1]] - source[t[0]]) * ss, e2 = (source[t[2]] - source[t[0]]) * ss;
    const Vector3 f1 = (target[t[1]] - target[t[0]]) * st, f2 = (target[t[2]] - target[t[0]]) * st;
    const double weight = std::sqrt(CGAL::cross_product(e1, e2).squared_length());
    if (!(weight > 0)) continue;
    const std::array<double, 2> inv = stretch_invariants(e1, e2, f1, f2);
    if (!(inv[1] > 0) || !std::isfinite(inv[0])) {
      ++d.collapsed;
      continue;
    }
    // s1^2, s2^2 are the roots of x^2 - trace x + det.
    const double disc = std::sqrt(std::max(0.0, inv[0] * inv[0] - 4 * inv[1]));
    const double s1sq = (inv[0] + disc) / 2, s2sq = std::max(inv[1] / s1sq, 0.0);
    sd.emplace_back(symmetric_dirichlet(inv), weight);
    conformal.emplace_back(s2sq > 0 ? std::sqrt(s1sq / s2sq) : std::numeric_limits<double>::infinity(), weight);
    area.emplace_back(std::abs(0.5 * std::log(inv[1])), weight);
  }
  d.symmetric_dirichlet = summarize(sd);
  d.conformal = summarize(conformal);
  d.area = summarize(area);
  return d;
}

}  // namespace topomap::mesh
