#define BOOST_TEST_MODULE disk_embedding
#include <boost/test/data/monomorphic.hpp>
#include <boost/test/data/test_case.hpp>
#include <boost/test/unit_test.hpp>

#include "mesh/load_mesh.h"
#include "mesh/validate_soup.h"
#include "param/disk_embedding.h"
#include "param_fixtures.h"

#include <map>

using namespace topomap;
using namespace topomap::param;
using exact::Rational;
using exact::RationalPoint2;
namespace bdata = boost::unit_test::data;

namespace {

RationalPoint2 exact_point(const exact::Point2& p) { return {exact::to_rational(p.x), exact::to_rational(p.y)}; }

std::array<mesh::Vertex, 3> corners_of(const mesh::Mesh& m, mesh::Face f) {
  std::array<mesh::Vertex, 3> c;
  int i = 0;
  for (auto v : m.vertices_around_face(m.halfedge(f))) c[i++] = v;
  return c;
}

// Checks made here with rational arithmetic only, independently of the certificate's code.
void check_embedding(const DiskEmbedding& e, int genus) {
  const mesh::Mesh& d = e.sliced.disk.mesh;
  const PolygonDomain& dom = e.domain;
  BOOST_TEST_REQUIRE(e.certificate.valid(), e.certificate.describe());
  BOOST_TEST_REQUIRE(e.uv.size() == d.number_of_vertices());
  // (a) Every triangle strictly counter-clockwise: rational orientation, and the exact areas
  //     add up to the polygon's area.
  std::vector<RationalPoint2> uv;
  for (const auto& p : e.uv) uv.push_back(exact_point(p));
  Rational sum = 0;
  for (auto f : d.faces()) {
    const auto c = corners_of(d, f);
    const Rational a = exact::twice_signed_area(uv[c[0].idx()], uv[c[1].idx()], uv[c[2].idx()]);
    BOOST_TEST_REQUIRE(a > 0, "face " << f.idx());
    sum += a;
  }
  Rational polygon = 0;
  for (std::size_t k = 0; k < dom.sides(); ++k) {
    const RationalPoint2 p = exact_point(dom.corner(k)), q = exact_point(dom.corner(k + 1));
    polygon += p.x * q.y - p.y * q.x;
  }
  BOOST_TEST(sum == polygon);
  // (b) Every boundary vertex exactly on its side at its parameter; corners exactly at corners.
  std::size_t on_border = 0;
  for (auto v : d.vertices()) {
    const BoundaryPlace& b = e.border[v.idx()];
    BOOST_TEST_REQUIRE(b.on_border() == d.is_border(v), "vertex " << v.idx());
    if (!b.on_border()) continue;
    ++on_border;
    const RationalPoint2 p = exact_point(dom.corner(b.side)), q = exact_point(dom.corner(b.side + 1));
    const Rational t = b.exact_parameter();
    BOOST_TEST_REQUIRE((uv[v.idx()].x == p.x + t * (q.x - p.x) && uv[v.idx()].y == p.y + t * (q.y - p.y)));
    BOOST_TEST_REQUIRE((exact::orient2d(p, q, uv[v.idx()]) == exact::Sign::Zero));
    if (b.parameter == 0) BOOST_TEST_REQUIRE((e.uv[v.idx()].x == dom.corner(b.side).x && e.uv[v.idx()].y == dom.corner(b.side).y));
  }
  BOOST_TEST(on_border == e.sliced.disk.boundary.size());
  // (c) Side pairing: the two copies of every seam vertex correspond exactly under the affine
  //     map that sends side k onto its partner reversed (t -> 1 - t).
  std::size_t seam = 0;
  for (std::size_t k = 0; k < dom.sides(); ++k) {
    const DiskSide& side = e.sliced.sides[k];
    const DiskSide& partner = e.sliced.sides[dom.partner(k)];
    const std::size_t n = side.vertices.size() - 1;
    const RationalPoint2 p = exact_point(dom.corner(k)), q = exact_point(dom.corner(k + 1));
    const RationalPoint2 pp = exact_point(dom.corner(dom.partner(k))), pq = exact_point(dom.corner(dom.partner(k) + 1));
    for (std::size_t i = 1; i < n; ++i) {
      const RationalPoint2& x = uv[side.vertices[i].idx()];
      const RationalPoint2& y = uv[partner.vertices[n - i].idx()];
      // t of x on side k, then the partner point at 1 - t.
      const Rational t = q.x != p.x ? (x.x - p.x) / (q.x - p.x) : (x.y - p.y) / (q.y - p.y);
      const Rational s = 1 - t;
      BOOST_TEST_REQUIRE((y.x == pp.x + s * (pq.x - pp.x) && y.y == pp.y + s * (pq.y - pp.y)), "side " << k << " vertex " << i);
      BOOST_TEST_REQUIRE((e.sliced.disk.original_vertex[side.vertices[i].idx()] ==
                          e.sliced.disk.original_vertex[partner.vertices[n - i].idx()]));
      ++seam;
    }
  }
  BOOST_TEST(seam > 0u);
  // (d) The boundary runs once around the polygon: corner copies of the base at the corners.
  std::size_t base_copies = 0;
  for (auto v : d.vertices())
    if (e.sliced.disk.original_vertex[v.idx()] == e.sliced.base) {
      ++base_copies;
      BOOST_TEST(e.border[v.idx()].parameter == 0);
    }
  BOOST_TEST(base_copies == 4u * static_cast<std::size_t>(genus));
}

// The surface with face f replaced by `levels` nested copies of itself shrunk by `ratio`
// around its point p, the whole mesh translated so that p is the origin (the nested vertices
// are then exact doubles far below the mesh's scale). The loops are kept.
SlicedSurface nest(const SlicedSurface& s, mesh::Face f, const mesh::Point3& p, int levels, double ratio) {
  const mesh::Mesh& m = s.surface;
  mesh::PolygonSoup soup;
  for (auto v : m.vertices()) soup.points.push_back({m.point(v).x() - p.x(), m.point(v).y() - p.y(), m.point(v).z() - p.z()});
  std::vector<topology::InputLocation> loc = s.input_location;
  for (auto g : m.faces())
    if (g != f) {
      const auto c = corners_of(m, g);
      soup.polygons.push_back({c[0].idx(), c[1].idx(), c[2].idx()});
    }
  const auto c = corners_of(m, f);
  std::vector<std::size_t> outer = {c[0].idx(), c[1].idx(), c[2].idx()};
  double scale = 0.5;
  for (int k = 0; k < levels; ++k, scale *= ratio) {
    std::vector<std::size_t> inner;
    for (int i = 0; i < 3; ++i) {
      const exact::Point3 q = soup.points[c[i].idx()];
      inner.push_back(soup.points.size());
      soup.points.push_back({scale * q[0], scale * q[1], scale * q[2]});
      loc.push_back(loc[c[i].idx()]);  // approximate: the test does not map back
    }
    for (int i = 0; i < 3; ++i) {
      soup.polygons.push_back({outer[i], outer[(i + 1) % 3], inner[(i + 1) % 3]});
      soup.polygons.push_back({outer[i], inner[(i + 1) % 3], inner[i]});
    }
    outer = inner;
  }
  const std::size_t centre = soup.points.size();
  soup.points.push_back({0, 0, 0});
  loc.push_back(loc[c[0].idx()]);
  for (int i = 0; i < 3; ++i) soup.polygons.push_back({outer[i], outer[(i + 1) % 3], centre});
  const mesh::ValidationResult valid = mesh::validate_soup(soup);
  BOOST_TEST_REQUIRE(valid.ok(), (valid.ok() ? "" : valid.errors.front().describe()));
  const mesh::Mesh nested = mesh::mesh_from_valid_soup(soup);
  std::vector<topology::Loop> loops;
  for (const auto& l : s.loops) {
    topology::Loop moved;
    for (auto h : l) moved.push_back(nested.halfedge(m.source(h), m.target(h)));
    loops.push_back(moved);
  }
  return slice_along_loops(nested, loc, s.base, loops);
}

}  // namespace

BOOST_AUTO_TEST_SUITE(disk_embedding_suite)

BOOST_DATA_TEST_CASE(real_meshes_embed_injectively_with_exact_borders, bdata::make(fixtures::kParamMeshes), f) {
  const topology::BasisSet set = fixtures::two_bases(f);
  BOOST_TEST_REQUIRE(set.bases.size() == 2u);
  for (std::size_t b = 0; b < 2; ++b)
    for (LinearSolver solver : {LinearSolver::Cholmod, LinearSolver::SimplicialLDLT}) {
      EmbedOptions o;
      o.harmonic.solver = solver;
      const DiskEmbedding e = embed_disk(slice_along_basis(set, b), o);
      BOOST_TEST_MESSAGE(f.file << " basis " << b << " " << to_string(solver) << ": " << e.certificate.describe() << "; "
                                << e.report.failed_before_refinement << " triangles needed repair");
      check_embedding(e, f.genus);
      BOOST_TEST(e.report.uniform_vertices == 0u, "the map is harmonic everywhere");
    }
}

BOOST_AUTO_TEST_CASE(uniform_and_cotangent_weights) {
  const topology::BasisSet set = fixtures::two_bases({"double_torus.off", false, 2});
  EmbedOptions o;
  o.harmonic.weights = Weights::Uniform;
  check_embedding(embed_disk(slice_along_basis(set, 0), o), 2);
  // Cotangent weights may be negative and may fold; then the result is an error, never an
  // uncertified embedding.
  o.harmonic.weights = Weights::Cotangent;
  try {
    const DiskEmbedding e = embed_disk(slice_along_basis(set, 0), o);
    check_embedding(e, 2);
    BOOST_TEST_MESSAGE("cotan: certified, " << e.report.negative_weights << " negative weights");
  } catch (const EmbeddingError& err) {
    BOOST_TEST(!err.certificate.valid());
    BOOST_TEST_MESSAGE("cotan: " << err.what());
  }
}

// Nested triangles shrinking towards the point that maps near the domain's centre, down to the
// resolution of double coordinates there: the double solve leaves triangles flipped or flat
// (shown for each such case by solving again). Every case must end either certified or with
// EmbeddingError; over the scan, some cases must be repaired by global refinement and some by
// the high-precision harmonic solve (others need the uniform-weight fallback: their exact
// harmonic positions are not representable in double).
BOOST_AUTO_TEST_CASE(double_precision_failures_are_repaired_or_reported) {
  const topology::BasisSet set = fixtures::two_bases({"double_torus.off", false, 2});
  const SlicedSurface s = slice_along_basis(set, 0);
  const DiskEmbedding plain = embed_disk(s);
  // The surface point mapped to the polygon's centre.
  const mesh::Mesh& d = plain.sliced.disk.mesh;
  mesh::Face face;
  mesh::Point3 centre;
  for (auto f : d.faces()) {
    const auto c = corners_of(d, f);
    const exact::Point2 a = plain.uv[c[0].idx()], b = plain.uv[c[1].idx()], q = plain.uv[c[2].idx()], o{0, 0};
    using exact::Sign;
    if (exact::orient2d(a, b, o) != Sign::Positive || exact::orient2d(b, q, o) != Sign::Positive ||
        exact::orient2d(q, a, o) != Sign::Positive)
      continue;
    const double area = (b.x - a.x) * (q.y - a.y) - (b.y - a.y) * (q.x - a.x);
    const double la = (b.x * q.y - b.y * q.x) / area, lb = (q.x * a.y - q.y * a.x) / area, lc = 1 - la - lb;
    const auto &pa = d.point(c[0]), &pb = d.point(c[1]), &pc = d.point(c[2]);
    centre = mesh::Point3(la * pa.x() + lb * pb.x() + lc * pc.x(), la * pa.y() + lb * pb.y() + lc * pc.y(),
                          la * pa.z() + lb * pb.z() + lc * pc.z());
    face = mesh::Face(f.idx());
  }
  BOOST_TEST_REQUIRE(face.is_valid());
  std::size_t failed_in_double = 0, refined = 0, precise = 0, uniform = 0, reported = 0;
  for (int levels = 9; levels <= 13; ++levels) {
    for (double ratio = 0.05; ratio < 0.1325; ratio += 0.005) {
      const SlicedSurface nested = nest(s, face, centre, levels, ratio);
      try {
        const DiskEmbedding e = embed_disk(nested);
        check_embedding(e, 2);
        const EmbeddingReport& r = e.report;
        if (r.failed_before_refinement == 0) continue;
        ++failed_in_double;
        // Shown here: the double solve alone fails the exact orientation test.
        std::vector<char> fixed;
        for (const auto& b : e.border) fixed.push_back(b.on_border());
        const HarmonicSolver solver(e.sliced.disk.mesh, fixed, {.weights = r.weights, .solver = r.solver});
        exact::PlanarTriangulation t = e.planar();
        t.points = solver.solve(e.uv);
        BOOST_TEST(!exact::non_positive_triangles(t).empty());
        (r.failed_after_refinement == 0 ? refined : r.uniform_vertices == 0 ? precise : uniform)++;
        BOOST_TEST_MESSAGE(levels << " levels, ratio " << ratio << ": " << r.failed_before_refinement << " triangles failed in double, "
                                  << r.refinement_steps << " refinement steps, then " << r.failed_after_refinement << " -> "
                                  << r.precise_solves << " high-precision solves (" << r.precise_vertices << " vertices, "
                                  << r.uniform_vertices << " uniform)");
      } catch (const EmbeddingError& err) {
        ++reported;
        BOOST_TEST(!err.certificate.valid());
        BOOST_TEST_MESSAGE(levels << " levels, ratio " << ratio << ": " << err.what());
      }
    }
  }
  BOOST_TEST_MESSAGE(failed_in_double << " cases failed in double: " << refined << " repaired by refinement, " << precise
                                      << " by high precision, " << uniform << " by uniform weights; " << reported << " reported");
  BOOST_TEST(failed_in_double > 0u);
  BOOST_TEST(refined > 0u);
  BOOST_TEST(precise > 0u);
}

// An embedding that fails names the side of the map it was made for, so that the command can
// name that side's file (the target's failure was reported against the source's file). The
// nested triangles above, without any repair, fail in double.
BOOST_AUTO_TEST_CASE(a_failed_embedding_names_its_side) {
  const topology::BasisSet set = fixtures::two_bases({"double_torus.off", false, 2});
  const SlicedSurface s = slice_along_basis(set, 0);
  EmbedOptions bare;
  bare.max_refinement_steps = 0;
  bare.max_precise_vertices = 0;
  bare.uniform_fallback = false;
  std::size_t failed = 0;
  for (mesh::Face f : s.surface.faces()) {
    if (failed >= 2) break;
    const auto c = corners_of(s.surface, f);
    const mesh::Point3 centre = CGAL::centroid(s.surface.point(c[0]), s.surface.point(c[1]), s.surface.point(c[2]));
    const SlicedSurface nested = nest(s, f, centre, 13, 0.05);
    for (int side : {0, 1}) {
      try {
        embed_side(side, nested, bare);
      } catch (const EmbeddingError& err) {
        BOOST_TEST(err.side == side);
        BOOST_TEST(!err.certificate.valid());
        ++failed;
      }
    }
    try {
      embed_disk(nested, bare);
    } catch (const EmbeddingError& err) {
      BOOST_TEST(err.side == -1);  // made for no map
    }
  }
  BOOST_TEST(failed >= 2u);  // both sides seen failing
}

BOOST_AUTO_TEST_SUITE_END()
