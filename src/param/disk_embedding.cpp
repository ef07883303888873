#include "param/disk_embedding.h"

#include "mesh/triangle_indices.h"
#include "mesh/interrupt.h"

#include <algorithm>
#include <chrono>
#include <memory>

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
  return {uv, mesh::triangle_indices(sliced.disk.mesh)};
}

namespace {

std::vector<std::uint32_t> vertices_of(const exact::PlanarTriangulation& t, const std::vector<std::uint32_t>& triangles) {
  std::vector<std::uint32_t> v;
  for (std::uint32_t f : triangles)
    for (std::uint32_t x : t.triangles[f]) v.push_back(x);
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

}  // namespace

DiskEmbedding embed_disk(SlicedSurface s, const EmbedOptions& options) {
  mesh::check_interrupt();
  DiskEmbedding e;
  const int genus = static_cast<int>(s.loops.size() / 2);
  e.domain = s.word == canonical_letters(genus) ? polygon_domain(genus) : word_domain(s.word);
  e.border = border_places(s);
  const mesh::Mesh& disk = s.disk.mesh;
  std::vector<char> fixed(disk.number_of_vertices(), 0);
  std::vector<exact::Point2> border(disk.number_of_vertices());
  for (std::size_t v = 0; v < e.border.size(); ++v)
    if (e.border[v].on_border()) {
      fixed[v] = 1;
      border[v] = e.domain.side_point(static_cast<std::size_t>(e.border[v].side), e.border[v].parameter);
    }
  HarmonicOptions harmonic = options.harmonic;
  std::unique_ptr<HarmonicSolver> solver;
  try {
    solver = std::make_unique<HarmonicSolver>(disk, fixed, harmonic);
  } catch (const std::runtime_error&) {
    // A numerically indefinite factorization (tiny pivots of multi-scale meshes; CHOLMOD's LLT
    // rejects them, LDL^T may not): try the other solver before giving up.
    const auto free = static_cast<std::size_t>(std::count(fixed.begin(), fixed.end(), 0));
    harmonic.solver = resolve_solver(harmonic.solver, free) == LinearSolver::Cholmod ? LinearSolver::SimplicialLDLT : LinearSolver::Cholmod;
    solver = std::make_unique<HarmonicSolver>(disk, fixed, harmonic);
    e.report.solver_fallback = true;
  }
  e.uv = solver->solve(border);
  e.sliced = std::move(s);
  e.report.weights = harmonic.weights;
  e.report.solver = solver->solver();
  e.report.free_vertices = solver->free_vertices();
  e.report.negative_weights = solver->negative_weights();
  e.report.timings = solver->timings();
  exact::PlanarTriangulation planar = e.planar();
  std::vector<std::uint32_t> bad = exact::non_positive_triangles(planar);
  e.report.failed_before_refinement = bad.size();
  const auto t0 = std::chrono::steady_clock::now();
  // 1. Global refinement, keeping the best iterate; stop when it stalls.
  std::vector<exact::Point2> best = e.uv;
  std::size_t best_bad = bad.size(), stalled = 0;
  while (!bad.empty() && e.report.refinement_steps < options.max_refinement_steps && stalled < 2) {
    const double change = solver->refine(e.uv);
    ++e.report.refinement_steps;
    planar.points = e.uv;
    bad = exact::non_positive_triangles(planar);
    if (bad.size() < best_bad) {
      best = e.uv;
      best_bad = bad.size();
      stalled = 0;
    } else {
      ++stalled;
    }
    if (change == 0) break;
  }
  e.uv = std::move(best);
  planar.points = e.uv;
  bad = exact::non_positive_triangles(planar);
  e.report.failed_after_refinement = bad.size();
  // 2. High-precision solves of growing regions around the failures; then, if allowed, the same
  //    with uniform weights.
  for (bool uniform : {false, true}) {
    if (uniform && !options.uniform_fallback) break;
    for (int rings = 2; !bad.empty() && rings <= 1 << 12; rings *= 2) {
      const std::vector<std::uint32_t> region = solver->grow_region(vertices_of(planar, bad), rings);
      if (region.size() > options.max_precise_vertices) break;
      solver->solve_region_precisely(e.uv, region, options.precise_bits, uniform);
      ++e.report.precise_solves;
      e.report.precise_vertices = region.size();
      if (uniform) e.report.uniform_vertices = region.size();
      planar.points = e.uv;
      bad = exact::non_positive_triangles(planar);
    }
  }
  e.report.refinement_seconds = seconds_since(t0);
  const auto t1 = std::chrono::steady_clock::now();
  e.certificate = exact::certify_embedding(planar, e.domain.corners, boundary_constraints(e.sliced));
  e.report.certificate_seconds = seconds_since(t1);
  if (!e.certificate.valid()) {
    std::string what = "no certified embedding";
    if (e.report.failed_before_refinement > 0)
      what += " after " + std::to_string(e.report.refinement_steps) + " refinement steps and " +
              std::to_string(e.report.precise_solves) + " high-precision solves";
    if (e.report.negative_weights > 0) what += " (" + std::to_string(e.report.negative_weights) + " negative weights)";
    throw EmbeddingError(what + ": " + e.certificate.describe(), e.certificate);
  }
  return e;
}

DiskEmbedding embed_side(int side, SlicedSurface s, const EmbedOptions& options) {
  try {
    return embed_disk(std::move(s), options);
  } catch (EmbeddingError& e) {
    e.side = side;
    throw;
  }
}

}  // namespace topomap::param
