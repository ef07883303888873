#include "exact/point_locator.h"

#include <algorithm>
#include <cmath>

namespace topomap::exact {

std::size_t PointLocator::cell_of(double v, double origin, std::size_t n) const {
  const double c = std::floor((v - origin) / cell_);
  return c < 0 ? 0 : std::min(n - 1, static_cast<std::size_t>(c));
}

PointLocator::PointLocator(const exact::PlanarTriangulation& t) : t_(&t) {
  if (t.points.empty()) return;
  double x1 = t.points[0].x, y1 = t.points[0].y;
  x0_ = x1;
  y0_ = y1;
  for (const auto& p : t.points) {
    x0_ = std::min(x0_, p.x), y0_ = std::min(y0_, p.y);
    x1 = std::max(x1, p.x), y1 = std::max(y1, p.y);
  }
  const double side = std::max(x1 - x0_, y1 - y0_);
  const double n = std::max(1.0, std::sqrt(static_cast<double>(t.triangles.size())));
  cell_ = side > 0 ? side / n : 1;
  nx_ = static_cast<std::size_t>((x1 - x0_) / cell_) + 1;
  ny_ = static_cast<std::size_t>((y1 - y0_) / cell_) + 1;
  cells_.resize(nx_ * ny_);
  for (std::uint32_t f = 0; f < t.triangles.size(); ++f) {
    double lx = 1e300, ly = 1e300, hx = -1e300, hy = -1e300;
    for (std::uint32_t v : t.triangles[f]) {
      lx = std::min(lx, t.points[v].x), ly = std::min(ly, t.points[v].y);
      hx = std::max(hx, t.points[v].x), hy = std::max(hy, t.points[v].y);
    }
    for (std::size_t i = cell_of(lx, x0_, nx_); i <= cell_of(hx, x0_, nx_); ++i)
      for (std::size_t j = cell_of(ly, y0_, ny_); j <= cell_of(hy, y0_, ny_); ++j) cells_[j * nx_ + i].push_back(f);
  }
}

std::optional<Location> PointLocator::locate(const exact::Point2& p) const {
  if (cells_.empty()) return std::nullopt;
  const auto& cell = cells_[cell_of(p.y, y0_, ny_) * nx_ + cell_of(p.x, x0_, nx_)];
  for (std::uint32_t f : cell) {
    const auto& tri = t_->triangles[f];
    const exact::Point2 &a = t_->points[tri[0]], &b = t_->points[tri[1]], &c = t_->points[tri[2]];
    using exact::Sign;
    if (exact::orient2d(a, b, p) == Sign::Negative || exact::orient2d(b, c, p) == Sign::Negative ||
        exact::orient2d(c, a, p) == Sign::Negative)
      continue;
    const double area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
    const double la = ((b.x - p.x) * (c.y - p.y) - (b.y - p.y) * (c.x - p.x)) / area;
    const double lb = ((c.x - p.x) * (a.y - p.y) - (c.y - p.y) * (a.x - p.x)) / area;
    return Location{f, {la, lb, 1 - la - lb}};
  }
  return std::nullopt;
}

}  // namespace topomap::exact
