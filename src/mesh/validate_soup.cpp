#include "mesh/validate_soup.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <unordered_map>

namespace topomap::mesh {
namespace {

std::string face_text(std::size_t f, const std::vector<std::size_t>& poly) {
  std::string s = "face " + std::to_string(f) + " (vertices";
  for (std::size_t i = 0; i < poly.size(); ++i) s += (i ? ", " : " ") + std::to_string(poly[i]);
  return s + ")";
}

class UnionFind {
 public:
  explicit UnionFind(std::size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0); }
  std::size_t find(std::size_t x) {
    while (parent_[x] != x) x = parent_[x] = parent_[parent_[x]];
    return x;
  }
  void unite(std::size_t a, std::size_t b) { parent_[find(a)] = find(b); }

 private:
  std::vector<std::size_t> parent_;
};

struct EdgeKeyHash {
  std::size_t operator()(const std::pair<std::size_t, std::size_t>& e) const noexcept {
    return std::hash<std::size_t>()(e.first * 0x9E3779B97F4A7C15ull ^ e.second);
  }
};

// One use of an undirected edge by a face, with the direction the face traverses it.
struct EdgeUse {
  std::size_t face;
  bool forward;  // face goes from the smaller to the larger vertex index
};
using EdgeMap =
    std::unordered_map<std::pair<std::size_t, std::size_t>, std::vector<EdgeUse>, EdgeKeyHash>;

// Input vertex numbers for messages, whatever compaction or triangulation happened.
struct Numbering {
  const std::vector<std::size_t>& input_vertex;
  const std::vector<std::size_t>& input_face;
  std::string vertex(std::size_t v) const { return "vertex " + std::to_string(input_vertex[v]); }
  std::string edge(const std::pair<std::size_t, std::size_t>& e) const {
    return "edge (" + std::to_string(input_vertex[e.first]) + ", " +
           std::to_string(input_vertex[e.second]) + ")";
  }
};

void check_manifold_and_orientation(const PolygonSoup& soup, const Numbering& num,
                                    ValidationResult& out) {
  const auto& polys = soup.polygons;
  EdgeMap edges;
  edges.reserve(polys.size() * 2);
  for (std::size_t f = 0; f < polys.size(); ++f) {
    for (std::size_t i = 0; i < 3; ++i) {
      const std::size_t a = polys[f][i], b = polys[f][(i + 1) % 3];
      edges[{std::min(a, b), std::max(a, b)}].push_back({f, a < b});
    }
  }
  out.edges = edges.size();

  // Non-manifold edges: report the one whose first face comes first.
  std::size_t worst_face = polys.size();
  std::pair<std::size_t, std::size_t> worst_edge{};
  for (const auto& [e, uses] : edges) {
    if (uses.size() > 2 && std::pair(uses.front().face, e) < std::pair(worst_face, worst_edge)) {
      worst_face = uses.front().face;
      worst_edge = e;
    }
  }
  if (worst_face < polys.size()) {
    out.errors.push_back({Status::NonManifoldEdge,
                          num.edge(worst_edge) + " is shared by " +
                              std::to_string(edges[worst_edge].size()) + " faces"});
    return;
  }

  // Non-manifold vertices: the faces around a vertex must form one fan (connected through the
  // edges incident to the vertex).
  std::vector<std::vector<std::size_t>> faces_at(soup.points.size());
  for (std::size_t f = 0; f < polys.size(); ++f)
    for (std::size_t v : polys[f]) faces_at[v].push_back(f);
  for (std::size_t v = 0; v < faces_at.size(); ++v) {
    const auto& fs = faces_at[v];
    if (fs.size() < 2) continue;
    std::unordered_map<std::size_t, std::size_t> slot;  // face -> position in fs
    for (std::size_t i = 0; i < fs.size(); ++i) slot[fs[i]] = i;
    UnionFind fans(fs.size());
    for (std::size_t f : fs) {
      for (std::size_t w : polys[f]) {
        if (w == v) continue;
        for (const EdgeUse& u : edges[{std::min(v, w), std::max(v, w)}])
          fans.unite(slot[f], slot[u.face]);
      }
    }
    std::size_t roots = 0;
    for (std::size_t i = 0; i < fs.size(); ++i) roots += fans.find(i) == i;
    if (roots > 1) {
      out.errors.push_back({Status::NonManifoldVertex,
                            num.vertex(v) + " joins " + std::to_string(roots) + " separate fans"});
      return;
    }
  }

  // Orientation: faces sharing an edge must traverse it in opposite directions. Propagate a
  // flip bit through the dual graph; a contradiction means no orientation exists at all.
  std::size_t first_bad_face = polys.size();
  std::pair<std::size_t, std::size_t> first_bad_edge{};
  for (const auto& [e, uses] : edges) {
    if (uses.size() == 2 && uses[0].forward == uses[1].forward) {
      const std::size_t f = std::max(uses[0].face, uses[1].face);
      if (std::pair(f, e) < std::pair(first_bad_face, first_bad_edge)) {  // deterministic pick
        first_bad_face = f;
        first_bad_edge = e;
      }
    }
  }
  if (first_bad_face == polys.size()) return;
  std::vector<int> flip(polys.size(), -1);
  bool orientable = true;
  for (std::size_t seed = 0; seed < polys.size() && orientable; ++seed) {
    if (flip[seed] >= 0) continue;
    flip[seed] = 0;
    std::vector<std::size_t> stack{seed};
    while (!stack.empty() && orientable) {
      const std::size_t f = stack.back();
      stack.pop_back();
      for (std::size_t i = 0; i < 3 && orientable; ++i) {
        const std::size_t a = polys[f][i], b = polys[f][(i + 1) % 3];
        const auto& uses = edges[{std::min(a, b), std::max(a, b)}];
        if (uses.size() != 2) continue;
        const EdgeUse& mine = uses[0].face == f ? uses[0] : uses[1];
        const EdgeUse& other = uses[0].face == f ? uses[1] : uses[0];
        const int want = flip[f] ^ (mine.forward == other.forward ? 1 : 0);
        if (flip[other.face] < 0) {
          flip[other.face] = want;
          stack.push_back(other.face);
        } else if (flip[other.face] != want) {
          orientable = false;
        }
      }
    }
  }
  if (!orientable) {
    out.errors.push_back({Status::NonOrientable, "no consistent orientation exists"});
  } else {
    out.errors.push_back({Status::InconsistentOrientation,
                          "face " + std::to_string(num.input_face[first_bad_face]) +
                              " traverses " + num.edge(first_bad_edge) +
                              " in the same direction as its neighbour"});
  }
}

}  // namespace

ValidationResult validate_soup(PolygonSoup soup, const ValidationOptions& options) {
  ValidationResult out;
  auto& pts = soup.points;
  auto& polys = soup.polygons;

  if (polys.empty()) {
    out.errors.push_back({Status::NoFaces, std::to_string(pts.size()) + " vertices, 0 faces"});
    return out;
  }
  for (std::size_t f = 0; f < polys.size(); ++f) {
    for (std::size_t v : polys[f]) {
      if (v >= pts.size()) {
        out.errors.push_back({Status::InvalidVertexIndex,
                              "face " + std::to_string(f) + " uses vertex " + std::to_string(v) +
                                  " but there are " + std::to_string(pts.size()) + " vertices"});
        return out;
      }
    }
  }

  bool geometry_ok = true;
  for (std::size_t v = 0; v < pts.size(); ++v) {
    if (!std::isfinite(pts[v][0]) || !std::isfinite(pts[v][1]) || !std::isfinite(pts[v][2])) {
      out.errors.push_back({Status::NonFiniteCoordinate, "vertex " + std::to_string(v)});
      geometry_ok = false;
      break;
    }
  }

  // Polygon sizes and repeated vertices, in the file's face numbering.
  std::size_t non_triangles = 0, first_non_triangle = 0;
  for (std::size_t f = 0; f < polys.size(); ++f) {
    const auto& p = polys[f];
    if (p.size() < 3) {
      out.errors.push_back({Status::DegeneratePolygon, face_text(f, p)});
      return out;
    }
    std::vector<std::size_t> sorted = p;
    std::sort(sorted.begin(), sorted.end());
    if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) {
      out.errors.push_back({Status::RepeatedVertexInFace, face_text(f, p)});
      return out;
    }
    if (p.size() > 3 && non_triangles++ == 0) first_non_triangle = f;
  }
  std::vector<std::size_t> input_face;  // triangle -> face index in the file
  if (non_triangles > 0 && !options.triangulate) {
    out.errors.push_back(
        {Status::NonTriangleFaces, std::to_string(non_triangles) + " of " +
                                       std::to_string(polys.size()) + " faces; first is " +
                                       face_text(first_non_triangle, polys[first_non_triangle])});
    return out;
  }
  {
    std::vector<std::vector<std::size_t>> tris;
    tris.reserve(polys.size() + 2 * non_triangles);
    for (std::size_t f = 0; f < polys.size(); ++f) {
      const auto& p = polys[f];
      for (std::size_t i = 1; i + 1 < p.size(); ++i) {
        tris.push_back({p[0], p[i], p[i + 1]});
        input_face.push_back(f);
      }
    }
    polys = std::move(tris);
  }

  if (geometry_ok && options.reject_zero_area) {
    for (std::size_t f = 0; f < polys.size(); ++f) {
      const auto& t = polys[f];
      if (exact::collinear3(pts[t[0]], pts[t[1]], pts[t[2]])) {
        out.errors.push_back({Status::ZeroAreaFace,
                              "face " + std::to_string(input_face[f]) + " (vertices " +
                                  std::to_string(t[0]) + ", " + std::to_string(t[1]) + ", " +
                                  std::to_string(t[2]) + ")"});
        break;
      }
    }
  }

  {
    std::unordered_map<std::array<std::size_t, 3>, std::size_t,
                       decltype([](const std::array<std::size_t, 3>& k) {
                         return std::hash<std::size_t>()((k[0] * 0x9E3779B97F4A7C15ull ^ k[1]) *
                                                             0xC2B2AE3D27D4EB4Full ^
                                                         k[2]);
                       })>
        seen;
    seen.reserve(polys.size());
    for (std::size_t f = 0; f < polys.size(); ++f) {
      std::array<std::size_t, 3> key{polys[f][0], polys[f][1], polys[f][2]};
      std::sort(key.begin(), key.end());
      auto [it, inserted] = seen.emplace(key, f);
      if (!inserted) {
        out.errors.push_back({Status::DuplicateFace,
                              "faces " + std::to_string(input_face[it->second]) + " and " +
                                  std::to_string(input_face[f]) + " both use vertices " +
                                  std::to_string(key[0]) + ", " + std::to_string(key[1]) + ", " +
                                  std::to_string(key[2])});
        return out;  // duplicate faces also make edges non-manifold: do not report twice
      }
    }
  }

  // Isolated vertices are dropped and the rest renumbered; messages keep the file's numbers.
  std::vector<char> used(pts.size(), 0);
  for (const auto& t : polys)
    for (std::size_t v : t) used[v] = 1;
  std::vector<std::size_t> new_index(pts.size(), 0);
  std::vector<exact::Point3> kept;
  kept.reserve(pts.size());
  std::size_t dropped = 0, first_dropped = 0;
  for (std::size_t v = 0; v < pts.size(); ++v) {
    if (!used[v]) {
      if (dropped++ == 0) first_dropped = v;
      continue;
    }
    new_index[v] = kept.size();
    out.input_vertex.push_back(v);
    kept.push_back(pts[v]);
  }
  if (dropped > 0) {
    out.warnings.push_back("dropped " + std::to_string(dropped) +
                           " isolated vertices (first: vertex " + std::to_string(first_dropped) +
                           ")");
    pts = std::move(kept);
    for (auto& t : polys)
      for (std::size_t& v : t) v = new_index[v];
  }

  const Numbering num{out.input_vertex, input_face};
  check_manifold_and_orientation(soup, num, out);

  UnionFind comps(pts.size());
  for (const auto& t : polys) {
    comps.unite(t[0], t[1]);
    comps.unite(t[1], t[2]);
  }
  for (std::size_t v = 0; v < pts.size(); ++v) out.components += comps.find(v) == v;
  if (out.components > 1) {
    // The first vertex outside vertex 0's component names the second component.
    std::size_t other = 0;
    while (comps.find(other) == comps.find(0)) ++other;
    out.errors.push_back({Status::MultipleComponents,
                          std::to_string(out.components) + " components; " + num.vertex(other) +
                              " is not connected to " + num.vertex(0)});
  }
  out.soup = std::move(soup);
  return out;
}

}  // namespace topomap::mesh
