#pragma once
// Ground-truth error of a map of A onto its deformed copy (support/deformed_copy.h), over A's
// bounding-box diagonal: each B vertex is a meta-vertex; its place on A against its true preimage.
#include "map/surface_map.h"
#include "mesh/topology_report.h"
#include "support/deformed_copy.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace topomap::fixtures {

// (mean, max) over B's vertices.
inline std::pair<double, double> ground_truth_error(const map::SurfaceMap& m, const mesh::Mesh& a, const DeformedCopy& c) {
  const std::uint32_t n = static_cast<std::uint32_t>(a.number_of_vertices());
  const double diag = mesh::compute_topology_report(a).bbox_diagonal;
  double mean = 0, worst = 0;
  for (std::uint32_t i = 0; i < n; ++i) {
    const mesh::Vertex mv = m.meta.target_vertex_at[i];
    const double e = std::sqrt(CGAL::squared_distance(m.meta.mesh.point(mv), a.point(mesh::Vertex(c.order[i])))) / diag;
    mean += e / n;
    worst = std::max(worst, e);
  }
  return {mean, worst};
}

}  // namespace topomap::fixtures
