#define BOOST_TEST_MODULE distortion
#include <boost/test/unit_test.hpp>

#include "mesh/distortion.h"

#include <cmath>

using namespace topomap;
using mesh::Point3;

namespace {
// Two triangles of a unit square, and the same under x -> (a x, b y) (then scaled anyway).
std::vector<Point3> square(double a, double b) { return {Point3(0, 0, 0), Point3(a, 0, 0), Point3(a, b, 0), Point3(0, b, 0)}; }
const std::vector<std::array<std::uint32_t, 3>> kFaces = {{0, 1, 2}, {0, 2, 3}};
}  // namespace

BOOST_AUTO_TEST_SUITE(distortion_suite)

BOOST_AUTO_TEST_CASE(an_isometry_and_a_similarity_measure_one) {
  for (double s : {1.0, 3.5}) {
    std::vector<Point3> t = square(s, s);
    for (auto& p : t) p = Point3(p.x() + 2, p.z() - 1, p.y());  // moved and turned in space
    const mesh::Distortion d = mesh::measure_distortion(square(1, 1), t, kFaces);
    BOOST_TEST(std::abs(d.symmetric_dirichlet.mean - 1) < 1e-12);
    BOOST_TEST(std::abs(d.symmetric_dirichlet.max - 1) < 1e-12);
    BOOST_TEST(std::abs(d.conformal.p95 - 1) < 1e-12);
    BOOST_TEST(std::abs(d.area.max) < 1e-12);
    BOOST_TEST(d.collapsed == 0u);
  }
}

BOOST_AUTO_TEST_CASE(a_stretch_measures_its_singular_values) {
  // x twice as long, y half: area kept, s1 = 2, s2 = 1/2.
  const mesh::Distortion d = mesh::measure_distortion(square(1, 1), square(2, 0.5), kFaces);
  BOOST_TEST(std::abs(d.symmetric_dirichlet.mean - (4 + 0.25 + 0.25 + 4) / 4) < 1e-12);
  BOOST_TEST(std::abs(d.conformal.mean - 4) < 1e-12);
  BOOST_TEST(std::abs(d.area.mean) < 1e-12);
}

BOOST_AUTO_TEST_CASE(area_weights_and_collapses) {
  // Source: two triangles of areas 1/2 and 1/2; the target squeezes the second to a third of
  // its area and keeps the first: after scaling both to unit area the first grows.
  std::vector<Point3> s = {Point3(0, 0, 0), Point3(1, 0, 0), Point3(1, 1, 0), Point3(0, 1, 0), Point3(-1, 0, 0)};
  std::vector<Point3> t = s;
  const std::vector<std::array<std::uint32_t, 3>> f = {{0, 1, 2}, {0, 2, 3}, {0, 3, 4}};
  t[4] = Point3(-1.0 / 3, 0, 0);
  const mesh::Distortion d = mesh::measure_distortion(s, t, f);
  BOOST_TEST(d.area.max > 0.5);
  BOOST_TEST(d.area.max > d.area.mean);
  t[4] = Point3(0, 0.5, 0);  // on the edge (0, 3): that triangle collapses
  const mesh::Distortion c = mesh::measure_distortion(s, t, f);
  BOOST_TEST(c.collapsed == 1u);
  BOOST_TEST(std::isfinite(c.symmetric_dirichlet.max));
}

BOOST_AUTO_TEST_SUITE_END()
