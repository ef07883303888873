#pragma once
// Planar triangulations of convex polygons for the overlay tests and benchmark: grids,
// Delaunay triangulations of random (lattice) points, fans, perturbed and rescaled copies.
// Every generator is deterministic in its seed.
#include "exact/planar_triangulation.h"

#include <cstdint>
#include <vector>

namespace topomap::fixtures {

using exact::PlanarTriangulation;
using exact::Point2;

// nx x ny cells over [x0, x1] x [y0, y1]; each cell split along the (flip ? anti : main) diagonal.
PlanarTriangulation grid(int nx, int ny, double x0 = 0, double y0 = 0, double x1 = 1, double y1 = 1, bool flip = false);
// A grid over the unit square whose interior lines sit half a cell off those of grid(n, n):
// x lines at 0, h/2, 3h/2, ..., 1 (and y lines too when both_axes).
PlanarTriangulation half_shifted_grid(int n, bool both_axes);
// Delaunay triangulation of the given points (their convex hull must be the intended polygon).
PlanarTriangulation delaunay(const std::vector<Point2>& points);
// Random points in the unit square: the corners, `boundary` points on the sides and `interior`
// inside, all on the lattice of spacing 1/lattice (lattice 0: arbitrary doubles).
std::vector<Point2> random_square_points(std::uint32_t seed, int interior, int boundary, int lattice);
// The convex octagon with corners (1,0) (3,0) (4,1) (4,3) (3,4) (1,4) (0,3) (0,1) and random
// points on its sides (dyadic parameters, so exactly on them) and inside.
std::vector<Point2> random_octagon_points(std::uint32_t seed, int interior, int boundary);
// Interior vertices moved by up to `amount` (relative), each move kept only if no triangle flips.
PlanarTriangulation perturb_interior(const PlanarTriangulation& t, std::uint32_t seed, double amount);
// Every coordinate multiplied by 2^exponent (exact).
PlanarTriangulation scaled(const PlanarTriangulation& t, int exponent);
// Coordinates rounded to multiples of 2^-bits (points must stay distinct and triangles ccw; the
// result is re-triangulated by Delaunay to guarantee that).
PlanarTriangulation snapped(const std::vector<Point2>& points, int bits);
// The unit square fanned from corner (0,0) (or (1,1) when from_far_corner) to k points on each
// of the two opposite sides: that corner has valence 2k + 1.
PlanarTriangulation corner_fan(int k, bool from_far_corner);

}  // namespace topomap::fixtures
