#pragma once
// Certificate that a triangulated disk embedded in the plane is injective onto a convex polygon
// (the check the paper's section 3.3 parameterization must pass before any overlay).
//
// Checked exactly on the double coordinates as given:
//  - combinatorics: each directed edge used once, every vertex's triangles form one fan, the
//    edges used in one direction only form a single cycle equal to the boundary passed in, and
//    V - E + F = 1 (a disk);
//  - orientation: every triangle strictly counter-clockwise (exact orient2d);
//  - boundary: each boundary vertex is exactly the point corner[k] + t (corner[k+1] - corner[k])
//    of its side k with its rational parameter t, exactly collinear with the side, and the
//    boundary cycle runs through the sides in order with t strictly increasing on each side,
//    every side starting at its corner (t = 0);
//  - area: the triangles' exact signed areas (rational) sum to the polygon's area.
// Together these prove the piecewise-linear map is a homeomorphism onto the polygon: it is
// locally orientation preserving, and it maps the boundary circle monotonically onto the convex
// polygon's boundary, so every point of the polygon has exactly one preimage.
// This header is exact.
#include "exact/planar_triangulation.h"

#include <string>
#include <vector>

namespace topomap::exact {

struct BoundaryConstraint {
  std::uint32_t vertex = 0;
  std::uint32_t side = 0;  // runs corner[side] -> corner[side + 1]
  Rational t;              // in [0, 1)
};

struct EmbeddingCertificate {
  std::size_t vertices = 0, triangles = 0;
  std::size_t flipped = 0;          // negatively oriented triangles
  std::size_t degenerate = 0;       // zero-area triangles
  std::size_t off_polygon = 0;      // boundary vertices not exactly at their side point
  std::size_t boundary_order = 0;   // breaks in the boundary cycle's order (sides, parameters, corners)
  bool disk = false;                // combinatorics as above
  bool area_matches = false;
  Rational twice_area_sum, twice_polygon_area;
  std::vector<std::uint32_t> bad_triangles;  // flipped or degenerate, up to 100
  std::string combinatorial_problem;         // empty when disk

  bool valid() const {
    return disk && flipped == 0 && degenerate == 0 && off_polygon == 0 && boundary_order == 0 && area_matches;
  }
  std::string describe() const;  // one line
};

// \pre polygon strictly convex, counter-clockwise; boundary in counter-clockwise order, starting
// at corner 0.
EmbeddingCertificate certify_embedding(const PlanarTriangulation& t, const std::vector<Point2>& polygon,
                                       const std::vector<BoundaryConstraint>& boundary);

// Orientation only: the triangles not strictly counter-clockwise (exact), all of them.
std::vector<std::uint32_t> non_positive_triangles(const PlanarTriangulation& t);

}  // namespace topomap::exact
