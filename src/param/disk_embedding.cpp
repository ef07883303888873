#include "param/disk_embedding.h"

#include <chrono>

namespace topomap::param {
namespace {
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

exact::Rational BoundaryPlace::exact_parameter() const {
  exact::Rational t(static_cast<long>(parameter));
  mpq_div_2exp(t.get_mpq_t(), t.get_mpq_t(), kParameterBits);
  return t;
}

std::vector<BoundaryPlace> border_places(const SlicedSurface& s) {
  std::vector<BoundaryPlace> places(s.disk.mesh.number_of_vertices());
  for (std::size_t k = 0; k < s.sides.size(); ++k) {
    const DiskSide& side = s.sides[k];
    for (std::size_t i = 0; i + 1 < side.vertices.size(); ++i)  // the last is the next side's corner
      places[side.vertices[i].idx()] = {static_cast<int>(k), side.parameters[i]};
  }
  return places;
}

std::vector<exact::BoundaryConstraint> boundary_constraints(const SlicedSurface& s) {
  std::vector<exact::BoundaryConstraint> out;
  for (std::size_t k = 0; k < s.sides.size(); ++k) {
    const DiskSide& side = s.sides[k];
    for (std::size_t i = 0; i + 1 < side.vertices.size(); ++i) {
      const BoundaryPlace p{static_cast<int>(k), side.parameters[i]};
      out.push_back({static_cast<std::uint32_t>(side.vertices[i].idx()), static_cast<std::uint32_t>(k), p.exact_parameter()});
    }
  }
  return out;
}

exact::PlanarTriangulation DiskEmbedding::planar() const {
  exact::PlanarTriangulation t;
  t.points = uv;
  const mesh::Mesh& m = sliced.disk.mesh;
  t.triangles.reserve(m.number_of_faces());
  for (auto f : m.faces()) {
    std::array<std::uint32_t, 3> tri{};
    int i = 0;
    for (auto v : m.vertices_around_face(m.halfedge(f))) tri[i++] = v.idx();
    t.triangles.push_back(tri);
  }
  return t;
}

DiskEmbedding embed_disk(SlicedSurface s, const EmbedOptions& options) {
  DiskEmbedding e;
  e.domain = polygon_domain(static_cast<int>(s.loops.size() / 2));
  e.border = border_places(s);
  const mesh::Mesh& disk = s.disk.mesh;
  std::vector<char> fixed(disk.number_of_vertices(), 0);
  std::vector<exact::Point2> border(disk.number_of_vertices());
  for (std::size_t v = 0; v < e.border.size(); ++v)
    if (e.border[v].on_border()) {
      fixed[v] = 1;
      border[v] = e.domain.side_point(static_cast<std::size_t>(e.border[v].side), e.border[v].parameter);
    }
  const HarmonicSolver solver(disk, fixed, options.harmonic);
  e.uv = solver.solve(border);
  e.sliced = std::move(s);
  e.report.weights = options.harmonic.weights;
  e.report.solver = options.harmonic.solver;
  e.report.free_vertices = solver.free_vertices();
  e.report.negative_weights = solver.negative_weights();
  e.report.timings = solver.timings();
  exact::PlanarTriangulation planar = e.planar();
  std::vector<std::uint32_t> bad = exact::non_positive_triangles(planar);
  e.report.failed_before_refinement = bad.size();
  const auto t0 = std::chrono::steady_clock::now();
  while (!bad.empty() && e.report.refinement_steps < options.max_refinement_steps) {
    const double change = solver.refine(e.uv);
    ++e.report.refinement_steps;
    planar.points = e.uv;
    bad = exact::non_positive_triangles(planar);
    if (change == 0) break;  // the solution no longer moves: refinement has converged
  }
  e.report.refinement_seconds = seconds_since(t0);
  const auto t1 = std::chrono::steady_clock::now();
  e.certificate = exact::certify_embedding(planar, e.domain.corners, boundary_constraints(e.sliced));
  e.report.certificate_seconds = seconds_since(t1);
  if (!e.certificate.valid()) {
    std::string what = "no certified embedding";
    if (e.report.refinement_steps > 0)
      what += " after " + std::to_string(e.report.refinement_steps) + " refinement steps";
    if (e.report.negative_weights > 0) what += " (" + std::to_string(e.report.negative_weights) + " negative weights)";
    throw EmbeddingError(what + ": " + e.certificate.describe(), e.certificate);
  }
  return e;
}

}  // namespace topomap::param
