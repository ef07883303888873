#include "param/slice_basis.h"

#include "mesh/load_mesh.h"
#include "mesh/topology_report.h"
#include "mesh/build_mesh.h"
#include "mesh/validate_soup.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>

namespace topomap::param {
namespace {

using topology::InputLocation;
using topology::Loop;

InputLocation midpoint_location(const InputLocation& a, const InputLocation& b) {
  std::map<std::size_t, double> w;
  for (const auto& [v, x] : a) w[v.idx()] += 0.5 * x;
  for (const auto& [v, x] : b) w[v.idx()] += 0.5 * x;
  InputLocation out;
  for (const auto& [v, x] : w) out.emplace_back(Vertex(static_cast<Mesh::size_type>(v)), x);
  return out;
}

struct Subdivided {
  Mesh mesh;
  std::vector<InputLocation> input_location;
  std::vector<Loop> loops;
  std::size_t chords = 0;
};

// Splits every chord (an edge off the loops with both ends on loops) at its midpoint; faces that
// lose an edge are re-triangulated by cutting off each corner between two midpoints, then
// fanning from a midpoint. Vertices keep their numbers; loops are re-found by vertex pairs.
// Edges in `kept` (vertex pairs) are left whole.
Subdivided split_chords(const Mesh& m, const std::vector<InputLocation>& location, const std::vector<Loop>& loops,
                        const std::vector<std::pair<Vertex, Vertex>>& kept = {}) {
  std::vector<char> on_loop(m.number_of_vertices(), 0), loop_edge(m.number_of_edges(), 0);
  for (const Loop& l : loops)
    for (Halfedge h : l) {  // both ends: an open path's last vertex is no edge's source
      on_loop[m.source(h).idx()] = on_loop[m.target(h).idx()] = 1;
      loop_edge[m.edge(h).idx()] = 1;
    }
  for (const auto& [u, w] : kept) {
    const Halfedge h = m.halfedge(u, w);
    if (h == Mesh::null_halfedge()) throw std::invalid_argument("slice_along_paths: a chord to keep is not an edge");
    loop_edge[m.edge(h).idx()] = 1;  // not split (and not cut: only the loops are)
  }
  mesh::PolygonSoup soup;
  for (Vertex v : m.vertices()) {
    const auto& p = m.point(v);
    soup.points.push_back({p.x(), p.y(), p.z()});
  }
  Subdivided out;
  out.input_location = location;
  std::vector<std::size_t> midpoint(m.number_of_edges(), SIZE_MAX);
  for (auto e : m.edges()) {
    const Halfedge h = m.halfedge(e, 0);
    const Vertex u = m.source(h), w = m.target(h);
    if (loop_edge[e.idx()] || !on_loop[u.idx()] || !on_loop[w.idx()]) continue;
    midpoint[e.idx()] = soup.points.size();
    const auto &p = soup.points[u.idx()], &q = soup.points[w.idx()];
    soup.points.push_back({0.5 * (p[0] + q[0]), 0.5 * (p[1] + q[1]), 0.5 * (p[2] + q[2])});
    out.input_location.push_back(midpoint_location(location[u.idx()], location[w.idx()]));
    ++out.chords;
  }
  const std::size_t originals = m.number_of_vertices();
  for (auto f : m.faces()) {
    std::vector<std::size_t> poly;
    for (Halfedge h : m.halfedges_around_face(m.halfedge(f))) {
      poly.push_back(m.source(h).idx());
      if (midpoint[m.edge(h).idx()] != SIZE_MAX) poly.push_back(midpoint[m.edge(h).idx()]);
    }
    auto is_mid = [&](std::size_t v) { return v >= originals; };
    for (bool cut = true; cut && poly.size() > 3;) {
      cut = false;
      for (std::size_t i = 0; i < poly.size() && poly.size() > 3; ++i) {
        const std::size_t a = poly[(i + poly.size() - 1) % poly.size()], v = poly[i], b = poly[(i + 1) % poly.size()];
        if (!is_mid(v) && is_mid(a) && is_mid(b)) {
          soup.polygons.push_back({a, v, b});
          poly.erase(poly.begin() + static_cast<std::ptrdiff_t>(i));
          cut = true;
        }
      }
    }
    if (poly.size() == 3) {
      soup.polygons.push_back(poly);
      continue;
    }
    const auto mid = std::find_if(poly.begin(), poly.end(), is_mid);
    std::rotate(poly.begin(), mid, poly.end());
    for (std::size_t i = 1; i + 1 < poly.size(); ++i) soup.polygons.push_back({poly[0], poly[i], poly[i + 1]});
  }
  std::vector<mesh::Point3> points;
  points.reserve(soup.points.size());
  for (const auto& p : soup.points) points.emplace_back(p[0], p[1], p[2]);
  std::vector<std::array<std::uint32_t, 3>> triangles;
  triangles.reserve(soup.polygons.size());
  for (const auto& t : soup.polygons)
    triangles.push_back({static_cast<std::uint32_t>(t[0]), static_cast<std::uint32_t>(t[1]), static_cast<std::uint32_t>(t[2])});
  mesh::BuiltMesh built = mesh::build_manifold_mesh(points, triangles);
  if (!built.ok()) throw std::logic_error("slice_along_loops: splitting chords gave an invalid mesh: " + built.problem);
  out.mesh = std::move(built.mesh);
  for (const Loop& l : loops) {
    Loop moved;
    for (Halfedge h : l) {
      const Halfedge g = out.mesh.halfedge(m.source(h), m.target(h));
      if (g == Mesh::null_halfedge()) throw std::logic_error("slice_along_loops: a loop edge was lost splitting chords");
      moved.push_back(g);
    }
    out.loops.push_back(moved);
  }
  return out;
}

double edge_length(const Mesh& m, Halfedge h) {
  return std::sqrt(CGAL::squared_distance(m.point(m.source(h)), m.point(m.target(h))));
}

// Parameters j / 2^30 along a loop by normalized arc length: 0 at the start, 2^30 at the end,
// strictly increasing (rounding ties are pushed apart).
std::vector<std::int64_t> loop_parameters(const Mesh& m, const Loop& l) {
  const std::size_t n = l.size();
  if (n >= static_cast<std::size_t>(kParameterOne)) throw std::invalid_argument("slice_along_loops: a loop has more than 2^30 edges");
  std::vector<double> s(n + 1, 0.0);
  for (std::size_t i = 0; i < n; ++i) s[i + 1] = s[i] + edge_length(m, l[i]);
  std::vector<std::int64_t> j(n + 1);
  for (std::size_t i = 0; i <= n; ++i) j[i] = std::llround(s[i] / s[n] * static_cast<double>(kParameterOne));
  j[0] = 0;
  j[n] = kParameterOne;
  for (std::size_t i = 1; i < n; ++i) j[i] = std::max(j[i], j[i - 1] + 1);
  for (std::size_t i = n - 1; i >= 1; --i) j[i] = std::min(j[i], j[i + 1] - 1);
  return j;
}

// Cuts out.surface along out.loops (loop i's halfedges get letter i + 1, their opposites -(i + 1);
// the halfedges of rims[i], sides on the surface's own boundary, kBoundaryLetter + i) into
// out.disk, and checks that the result is one disk. Returns the letters by surface halfedge.
std::map<std::size_t, int> cut_to_one_disk(SlicedSurface& out, const std::vector<Loop>& rims, const std::string& who,
                                           const std::string& what) {
  const Mesh& m = out.surface;
  std::vector<char> cut(m.number_of_edges(), 0);
  std::map<std::size_t, int> letter;
  for (std::size_t i = 0; i < out.loops.size(); ++i)
    for (Halfedge h : out.loops[i]) {
      if (cut[m.edge(h).idx()]) throw std::invalid_argument(who + ": " + what + " share an edge or run twice along one");
      cut[m.edge(h).idx()] = 1;
      letter[h.idx()] = static_cast<int>(i + 1);
      letter[m.opposite(h).idx()] = -static_cast<int>(i + 1);
    }
  for (std::size_t i = 0; i < rims.size(); ++i)
    for (Halfedge h : rims[i]) letter[h.idx()] = kBoundaryLetter + static_cast<int>(i);
  out.disk = topology::cut_along_edges(m, cut);
  const mesh::TopologyReport report = mesh::compute_topology_report(out.disk.mesh);
  if (report.euler_characteristic != 1 || report.boundary_loops.size() != 1 || report.components != 1)
    throw std::invalid_argument(who + ": cutting along the " + what + " does not give one disk (chi = " +
                                std::to_string(report.euler_characteristic) + ", " + std::to_string(report.boundary_loops.size()) +
                                " boundary loops)");
  return letter;
}

}  // namespace

SlicedSurface slice_along_loops(const Mesh& mesh, const std::vector<InputLocation>& input_location, Vertex base,
                                const std::vector<Loop>& loops) {
  if (loops.empty() || loops.size() % 2 != 0) throw std::invalid_argument("slice_along_loops: need 2g loops, got " + std::to_string(loops.size()));
  if (input_location.size() != mesh.number_of_vertices()) throw std::invalid_argument("slice_along_loops: one input location per vertex");
  const int genus = static_cast<int>(loops.size() / 2);
  for (std::size_t i = 0; i < loops.size(); ++i) {
    const Loop& l = loops[i];
    if (l.empty() || mesh.source(l.front()) != base || mesh.target(l.back()) != base)
      throw std::invalid_argument("slice_along_loops: loop " + std::to_string(i) + " does not start and end at the base");
    for (std::size_t k = 0; k + 1 < l.size(); ++k)
      if (mesh.target(l[k]) != mesh.source(l[k + 1])) throw std::invalid_argument("slice_along_loops: loop " + std::to_string(i) + " is not a walk");
  }
  Subdivided sub = split_chords(mesh, input_location, loops);
  SlicedSurface out;
  out.split_chords = sub.chords;
  out.surface = std::move(sub.mesh);
  out.input_location = std::move(sub.input_location);
  out.loops = std::move(sub.loops);
  out.base = base;
  const Mesh& m = out.surface;
  const std::map<std::size_t, int> letter = cut_to_one_disk(out, {}, "slice_along_loops", "loops");
  const topology::CutMesh& d = out.disk;
  std::vector<std::size_t> corners;  // boundary positions at copies of the base
  for (std::size_t k = 0; k < d.boundary.size(); ++k)
    if (d.original_vertex[d.boundary_vertices[k].idx()] == base) corners.push_back(k);
  if (corners.size() != 4 * static_cast<std::size_t>(genus))
    throw std::invalid_argument("slice_along_loops: the base has " + std::to_string(corners.size()) + " copies on the disk, not 4g = " +
                                std::to_string(4 * genus));
  // Read the sides between consecutive corners; each must be one whole loop.
  const std::size_t nb = d.boundary.size(), nc = corners.size();
  std::vector<DiskSide> sides;
  for (std::size_t c = 0; c < nc; ++c) {
    DiskSide s;
    const std::size_t from = corners[c], to = c + 1 < nc ? corners[c + 1] : corners[0] + nb;
    s.letter = letter.at(d.boundary[from].idx());
    s.loop = static_cast<std::size_t>(std::abs(s.letter) - 1);
    s.forward = s.letter > 0;
    for (std::size_t k = from; k < to; ++k) {
      if (letter.at(d.boundary[k % nb].idx()) != s.letter)
        throw std::invalid_argument("slice_along_loops: a side of the disk is not one whole loop");
      s.vertices.push_back(d.boundary_vertices[k % nb]);
    }
    s.vertices.push_back(d.boundary_vertices[to % nb]);
    if (s.vertices.size() != out.loops[s.loop].size() + 1) throw std::invalid_argument("slice_along_loops: a side of the disk is not one whole loop");
    sides.push_back(std::move(s));
  }
  // Rotate to the corner where the canonical word starts.
  const std::vector<int> word = canonical_letters(genus);
  std::size_t start = nc;
  for (std::size_t r = 0; r < nc && start == nc; ++r) {
    bool same = true;
    for (std::size_t k = 0; k < nc && same; ++k) same = sides[(r + k) % nc].letter == word[k];
    if (same) start = r;
  }
  if (start == nc) throw std::invalid_argument("slice_along_loops: the disk's boundary does not read a1 b1 a1^-1 b1^-1 ... counter-clockwise");
  std::rotate(sides.begin(), sides.begin() + static_cast<std::ptrdiff_t>(start), sides.end());
  std::vector<std::vector<std::int64_t>> params;
  for (const Loop& l : out.loops) params.push_back(loop_parameters(m, l));
  for (DiskSide& s : sides) {
    const Loop& l = out.loops[s.loop];
    const std::vector<std::int64_t>& j = params[s.loop];
    const std::size_t n = l.size();
    for (std::size_t k = 0; k <= n; ++k) {
      // Forward: vertex k of the side is vertex k of the loop; backward: vertex n - k.
      const std::size_t at = s.forward ? k : n - k;
      const Vertex expected = at < n ? m.source(l[at]) : m.target(l[n - 1]);
      if (d.original_vertex[s.vertices[k].idx()] != expected) throw std::logic_error("slice_along_loops: side and loop disagree");
      s.parameters.push_back(s.forward ? j[k] : kParameterOne - j[n - k]);
    }
  }
  out.sides = std::move(sides);
  out.word = word;
  return out;
}

SlicedSurface slice_along_paths(const Mesh& mesh, const std::vector<InputLocation>& input_location, const std::vector<Loop>& paths,
                                const std::vector<Loop>& boundaries, const std::vector<std::pair<Vertex, Vertex>>& kept_chords) {
  if (paths.empty() && boundaries.size() < 3) throw std::invalid_argument("slice_along_paths: no paths, and fewer than three boundary sides");
  if (input_location.size() != mesh.number_of_vertices()) throw std::invalid_argument("slice_along_paths: one input location per vertex");
  std::size_t border_edges = 0, boundary_edges = 0;
  for (Halfedge h : mesh.halfedges()) border_edges += mesh.is_border(h) ? 1 : 0;
  auto check_walk = [&](const Loop& l, const std::string& what, bool closed, bool rim) {
    if (l.empty()) throw std::invalid_argument("slice_along_paths: " + what + " is empty");
    for (std::size_t k = 0; k < l.size(); ++k) {
      if (mesh.is_border(l[k]) || (!rim && mesh.is_border(mesh.edge(l[k]))))
        throw std::invalid_argument("slice_along_paths: " + what + " runs along or outside the boundary");
      if ((k + 1 < l.size() || closed) && mesh.target(l[k]) != mesh.source(l[(k + 1) % l.size()]))
        throw std::invalid_argument("slice_along_paths: " + what + " is not a walk");
    }
  };
  for (std::size_t i = 0; i < paths.size(); ++i) check_walk(paths[i], "path " + std::to_string(i + 1), false, false);
  for (std::size_t i = 0; i < boundaries.size(); ++i) {
    const Loop& r = boundaries[i];
    check_walk(r, "boundary " + std::to_string(i + 1), !r.empty() && mesh.source(r.front()) == mesh.target(r.back()), true);
    for (Halfedge h : boundaries[i])
      if (!mesh.is_border(mesh.opposite(h))) throw std::invalid_argument("slice_along_paths: boundary " + std::to_string(i + 1) + " leaves the boundary");
    boundary_edges += boundaries[i].size();
  }
  if (boundary_edges != border_edges) throw std::invalid_argument("slice_along_paths: the boundaries given are not all of the surface's boundary");
  // Chords are split against the paths and the boundaries alike; they come back in that order.
  std::vector<Loop> all = paths;
  all.insert(all.end(), boundaries.begin(), boundaries.end());
  Subdivided sub = split_chords(mesh, input_location, all, kept_chords);
  SlicedSurface out;
  out.split_chords = sub.chords;
  out.surface = std::move(sub.mesh);
  out.input_location = std::move(sub.input_location);
  out.loops.assign(sub.loops.begin(), sub.loops.begin() + static_cast<std::ptrdiff_t>(paths.size()));
  const std::vector<Loop> rims(sub.loops.begin() + static_cast<std::ptrdiff_t>(paths.size()), sub.loops.end());
  const Mesh& m = out.surface;
  out.base = m.source(out.loops.empty() ? rims.front().front() : out.loops.front().front());
  const std::map<std::size_t, int> letter = cut_to_one_disk(out, rims, "slice_along_paths", "paths");
  const topology::CutMesh& d = out.disk;
  // Corners: where the boundary passes from one path (or boundary) to another, or turns round at
  // a leaf.
  const std::size_t nb = d.boundary.size();
  std::vector<std::size_t> corners;
  for (std::size_t k = 0; k < nb; ++k)
    if (letter.at(d.boundary[k].idx()) != letter.at(d.boundary[(k + nb - 1) % nb].idx())) corners.push_back(k);
  if (corners.size() != 2 * out.loops.size() + rims.size())
    throw std::invalid_argument("slice_along_paths: the disk has " + std::to_string(corners.size()) + " sides, not twice the " +
                                std::to_string(out.loops.size()) + " paths and once the " + std::to_string(rims.size()) + " boundaries");
  const std::size_t nc = corners.size();
  std::vector<std::vector<std::int64_t>> params;
  for (const Loop& l : out.loops) params.push_back(loop_parameters(m, l));
  std::vector<DiskSide> sides;
  for (std::size_t c = 0; c < nc; ++c) {
    DiskSide s;
    const std::size_t from = corners[c], to = c + 1 < nc ? corners[c + 1] : corners[0] + nb;
    s.letter = letter.at(d.boundary[from].idx());
    for (std::size_t k = from; k <= to; ++k) s.vertices.push_back(d.boundary_vertices[k % nb]);
    if (is_boundary_letter(s.letter)) {
      // A boundary of the surface: parameters by arc length along the disk's side.
      const Loop& rim = rims[static_cast<std::size_t>(s.letter - kBoundaryLetter)];
      if (to - from != rim.size()) throw std::invalid_argument("slice_along_paths: a boundary side is not one whole given boundary walk");
      Loop along;
      for (std::size_t k = from; k < to; ++k) along.push_back(d.boundary[k % nb]);
      s.loop = out.loops.size() + static_cast<std::size_t>(s.letter - kBoundaryLetter);
      s.forward = true;
      s.parameters = loop_parameters(m, along);
      sides.push_back(std::move(s));
      continue;
    }
    s.loop = static_cast<std::size_t>(std::abs(s.letter) - 1);
    s.forward = s.letter > 0;
    const Loop& l = out.loops[s.loop];
    if (s.vertices.size() != l.size() + 1) throw std::invalid_argument("slice_along_paths: a side of the disk is not one whole path");
    const std::vector<std::int64_t>& j = params[s.loop];
    const std::size_t n = l.size();
    for (std::size_t k = 0; k <= n; ++k) {
      const std::size_t at = s.forward ? k : n - k;
      const Vertex expected = at < n ? m.source(l[at]) : m.target(l[n - 1]);
      if (d.original_vertex[s.vertices[k].idx()] != expected) throw std::logic_error("slice_along_paths: side and path disagree");
      s.parameters.push_back(s.forward ? j[k] : kParameterOne - j[n - k]);
    }
    sides.push_back(std::move(s));
  }
  // (from path 1 forward; with no path, from the first boundary side)
  const int start = out.loops.empty() ? kBoundaryLetter : 1;
  const auto first = std::find_if(sides.begin(), sides.end(), [&](const DiskSide& s) { return s.letter == start; });
  std::rotate(sides.begin(), first, sides.end());
  for (const DiskSide& s : sides) out.word.push_back(s.letter);
  out.sides = std::move(sides);
  // Each kept chord joins two corners that no one side joins (else its triangles would lie
  // along that side in a convex map).
  std::map<std::uint32_t, std::size_t> corner_at;  // disk vertex -> corner
  for (std::size_t k = 0; k < out.sides.size(); ++k) corner_at[out.sides[k].vertices.front().idx()] = k;
  for (const auto& [u, w] : kept_chords) {
    std::optional<std::array<std::size_t, 2>> found;
    for (Halfedge h : d.mesh.halfedges()) {
      if (d.mesh.is_border(d.mesh.edge(h)) || d.original_vertex[d.mesh.source(h).idx()] != u || d.original_vertex[d.mesh.target(h).idx()] != w)
        continue;
      const auto a = corner_at.find(d.mesh.source(h).idx()), b = corner_at.find(d.mesh.target(h).idx());
      if (a == corner_at.end() || b == corner_at.end()) throw std::invalid_argument("slice_along_paths: a kept chord does not join two corners");
      found = std::array<std::size_t, 2>{a->second, b->second};
    }
    if (!found) throw std::invalid_argument("slice_along_paths: a kept chord is not an edge inside the disk");
    const std::size_t n = out.sides.size(), gap = ((*found)[1] + n - (*found)[0]) % n;
    if (gap < 2 || gap > n - 2) throw std::invalid_argument("slice_along_paths: a kept chord joins the two ends of one side");
    out.chord_corners.push_back(*found);
  }
  return out;
}

SlicedSurface slice_along_basis(const topology::BasisSet& set, std::size_t index) {
  if (index >= set.bases.size()) throw std::invalid_argument("slice_along_basis: no basis " + std::to_string(index));
  if (!set.bases[index].counter_clockwise)
    throw std::invalid_argument("slice_along_basis: the basis reads canonically only clockwise (reversed orientation)");
  return slice_along_loops(set.mesh, set.input_location, set.base, set.bases[index].loops);
}

}  // namespace topomap::param
