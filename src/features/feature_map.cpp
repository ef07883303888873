#include "features/feature_map.h"

#include "mesh/topology_report.h"
#include "param/slice_basis.h"

#include <chrono>
#include <map>
#include <set>

namespace topomap::features {
namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::vector<topology::InputLocation> identity_locations(const Mesh& m) {
  std::vector<topology::InputLocation> at;
  at.reserve(m.number_of_vertices());
  for (Vertex v : m.vertices()) at.push_back({{v, 1.0}});
  return at;
}

using EdgeKey = std::pair<std::uint32_t, std::uint32_t>;
EdgeKey key(std::uint32_t a, std::uint32_t b) { return {std::min(a, b), std::max(a, b)}; }

// Per feature: the glued meta-mesh edges carried by that feature's edges of one input.
std::vector<std::set<EdgeKey>> meta_edges_along(const map::SurfaceMap& m, const map::GluedOverlay& g, bool of_source,
                                               const std::vector<FeatureCurve>& curves) {
  std::map<EdgeKey, std::size_t> feature_of;  // surface edge -> feature (input vertices keep their numbers)
  for (std::size_t i = 0; i < curves.size(); ++i)
    for (std::size_t k = 0; k + 1 < curves[i].vertices.size(); ++k)
      feature_of[key(curves[i].vertices[k].idx(), curves[i].vertices[k + 1].idx())] = i;
  const param::DiskEmbedding& e = of_source ? m.source : m.target;
  const exact::TriangulationTopology& topo = of_source ? *g.ta : *g.tb;
  std::vector<std::set<EdgeKey>> along(curves.size());
  for (const exact::MetaEdge& me : m.overlay.edges) {
    const exact::Support& s = of_source ? me.a : me.b;
    if (s.kind != exact::Support::Edge) continue;
    const auto& ends = topo.edge_vertices(s.id);
    const auto it = feature_of.find(key(e.sliced.disk.original_vertex[ends[0]].idx(), e.sliced.disk.original_vertex[ends[1]].idx()));
    if (it == feature_of.end()) continue;
    along[it->second].insert(key(m.meta.glued_from[me.v0], m.meta.glued_from[me.v1]));
  }
  return along;
}

}  // namespace

FeatureMap map_with_features(const Mesh& source, const Mesh& target, const std::vector<FeatureCurve>& sc,
                             const std::vector<FeatureCurve>& tc, const FeatureMapOptions& options) {
  const auto t_start = std::chrono::steady_clock::now();
  const mesh::TopologyReport rs = mesh::compute_topology_report(source), rt = mesh::compute_topology_report(target);
  if (rs.genus != rt.genus)
    throw FeatureError("genus differs: source " + std::to_string(rs.genus) + ", target " + std::to_string(rt.genus));
  if (rs.genus != 0)
    throw FeatureError("feature maps of genus-" + std::to_string(rs.genus) +
                       " surfaces are not supported yet (genus 0, closed or with one boundary, is)");
  if (rs.boundary_loops.size() != rt.boundary_loops.size())
    throw FeatureError("boundary loops differ: source " + std::to_string(rs.boundary_loops.size()) + ", target " +
                       std::to_string(rt.boundary_loops.size()));
  if (sc.size() != tc.size()) throw FeatureError("unequal numbers of feature curves on the two sides");
  for (std::size_t i = 0; i < sc.size(); ++i)
    if (sc[i].is_point() != tc[i].is_point())
      throw FeatureError("feature " + std::to_string(i + 1) + (sc[i].name.empty() ? "" : " ('" + sc[i].name + "')") + " is a " +
                         (sc[i].is_point() ? "point" : "curve") + " on the source but a " + (tc[i].is_point() ? "point" : "curve") +
                         " on the target");

  FeatureMap out;
  out.source_curves = sc;
  out.target_curves = tc;
  FeatureAlignment& fa = out.features;
  for (const FeatureCurve& c : sc) (c.is_point() ? fa.points : fa.curves) += 1;
  fa.boundaries = rs.boundary_loops.size();
  fa.expected_doubled_genus = 2 * rs.genus + static_cast<long>(fa.curves + fa.boundaries) - 1;
  fa.doubled_genus_source = doubled_genus(source, sc);
  fa.doubled_genus_target = doubled_genus(target, tc);
  const CutTree ts = cut_tree(source, sc), tt = cut_tree(target, tc);
  if (ts.role != tt.role) throw std::logic_error("map_with_features: the two cut trees differ in shape");
  for (int r : ts.role) fa.tethers += r < 0 ? 1 : 0;
  fa.source_tether_edges = ts.tether_edges;
  fa.target_tether_edges = tt.tether_edges;

  map::SurfaceMap& m = out.map;
  m.genus = 0;
  m.certificate.features_requested = true;
  m.timings.features = seconds_since(t_start);

  auto t0 = std::chrono::steady_clock::now();
  m.source = param::embed_disk(param::slice_along_paths(source, identity_locations(source), ts.paths, ts.boundaries), options.embed);
  m.target = param::embed_disk(param::slice_along_paths(target, identity_locations(target), tt.paths, tt.boundaries), options.embed);
  if (m.source.sliced.word != m.target.sliced.word) throw std::logic_error("map_with_features: the two polygons' words differ");
  fa.word = m.source.sliced.word;
  m.source_input = m.source.sliced.input_location;
  m.target_input = m.target.sliced.input_location;
  m.certificate.source_embedding_injective = m.source.certificate.valid();
  m.certificate.target_embedding_injective = m.target.certificate.valid();
  m.timings.embeddings = seconds_since(t0);
  if (options.preview) return out;

  map::GluedOverlay glued;
  if (!map::overlay_and_glue(m, glued, fa.boundaries)) return out;
  // H1 of a genus-0 surface is trivial: the induced map is the empty matrix, and the meta-mesh
  // just certified as genus 0 is what makes that so.
  m.certificate.homology_matches_prediction = m.certificate.metamesh_manifold;

  t0 = std::chrono::steady_clock::now();
  const std::vector<std::set<EdgeKey>> a = meta_edges_along(m, glued, true, sc), b = meta_edges_along(m, glued, false, tc);
  bool all = true;
  for (std::size_t i = 0; i < sc.size(); ++i) {
    auto meta = [&](const std::vector<Vertex>& at, Vertex v) { return at[v.idx()]; };
    bool ok = meta(m.meta.source_vertex_at, sc[i].vertices.front()) == meta(m.meta.target_vertex_at, tc[i].vertices.front()) &&
              meta(m.meta.source_vertex_at, sc[i].vertices.back()) == meta(m.meta.target_vertex_at, tc[i].vertices.back());
    if (!sc[i].is_point()) ok = ok && !a[i].empty() && a[i] == b[i];
    fa.aligned.push_back(ok);
    all = all && ok;
  }
  m.certificate.features_aligned = all;
  if (!all && m.certificate.problem.empty()) m.certificate.problem = "a feature curve is not mapped onto its partner";
  m.timings.homology = seconds_since(t0);
  return out;
}

}  // namespace topomap::features
