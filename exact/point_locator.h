#pragma once
// Point location in a planar triangulation (an embedded disk): a uniform grid of triangle
// bounding boxes, containment decided by exact orient2d. Used by the relaxation (where a target
// vertex lands on the source's domain) and by the quick vertex-to-vertex correspondence of
// `topomap map --preview` (the paper's section 4), without the overlay.
#include "exact/planar_triangulation.h"

#include <array>
#include <optional>
#include <vector>

namespace topomap::exact {

struct Location {
  std::uint32_t triangle;
  std::array<double, 3> barycentric;  // of the triangle's vertices, in its order (rounded)
};

class PointLocator {
 public:
  explicit PointLocator(const PlanarTriangulation& t);
  // A triangle containing p (on its boundary counts), or nullopt outside the triangulation.
  std::optional<Location> locate(const Point2& p) const;

 private:
  const PlanarTriangulation* t_;
  double x0_ = 0, y0_ = 0, cell_ = 1;
  std::size_t nx_ = 1, ny_ = 1;
  std::vector<std::vector<std::uint32_t>> cells_;
  std::size_t cell_of(double v, double origin, std::size_t n) const;
};

}  // namespace topomap::exact
