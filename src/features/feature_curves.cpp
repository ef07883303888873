#include "features/feature_curves.h"

#include "mesh/build_mesh.h"
#include "mesh/topology_report.h"
#include "topology/cut_mesh.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <queue>
#include <sstream>

namespace topomap::features {
std::string describe(std::size_t index, const std::string& name) {
  return "feature " + std::to_string(index + 1) + (name.empty() ? std::string() : " ('" + name + "')");
}

namespace {

using nlohmann::json;

CurveSpec parse_curve(const json& c, const std::string& where) {
  CurveSpec s;
  if (!c.is_object()) throw FeatureError(where + " must be {\"vertices\": [...]} or {\"points\": [[x, y, z], ...]}");
  const bool has_v = c.contains("vertices"), has_p = c.contains("points");
  if (has_v == has_p) throw FeatureError(where + " must have exactly one of \"vertices\" and \"points\"");
  const json& list = has_v ? c["vertices"] : c["points"];
  if (!list.is_array() || list.empty()) throw FeatureError(where + ": \"" + (has_v ? "vertices" : "points") + "\" must be a non-empty list");
  for (std::size_t k = 0; k < list.size(); ++k) {
    const json& x = list[k];
    if (has_v) {
      if (!x.is_number_integer() || x.get<long long>() < 0)
        throw FeatureError(where + ": vertex " + std::to_string(k + 1) + " of the list is not a non-negative integer");
      s.vertices.push_back(x.get<std::size_t>());
    } else {
      if (!x.is_array() || x.size() != 3 || !x[0].is_number() || !x[1].is_number() || !x[2].is_number())
        throw FeatureError(where + ": point " + std::to_string(k + 1) + " is not [x, y, z]");
      const std::array<double, 3> p{x[0].get<double>(), x[1].get<double>(), x[2].get<double>()};
      if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
        throw FeatureError(where + ": point " + std::to_string(k + 1) + " is not finite");
      s.points.push_back(p);
    }
  }
  return s;
}

double edge_length(const Mesh& m, Halfedge h) {
  return std::sqrt(CGAL::squared_distance(m.point(m.source(h)), m.point(m.target(h))));
}

bool on_boundary(const Mesh& m, Vertex v) { return m.is_border(v); }

double bbox_diagonal(const Mesh& m) {
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  for (Vertex v : m.vertices())
    for (int i = 0; i < 3; ++i) {
      lo[i] = std::min(lo[i], m.point(v)[i]);
      hi[i] = std::max(hi[i], m.point(v)[i]);
    }
  double s = 0;
  for (int i = 0; i < 3; ++i) s += (hi[i] - lo[i]) * (hi[i] - lo[i]);
  return std::sqrt(s);
}

// Distance from p to the surface (every triangle; feature files hold few points).
double distance_to_surface(const Mesh& m, const mesh::Point3& p) {
  double best = 1e300;
  for (mesh::Face f : m.faces()) {
    const Halfedge h = m.halfedge(f);
    const mesh::Kernel::Triangle_3 t(m.point(m.source(h)), m.point(m.target(h)), m.point(m.target(m.next(h))));
    best = std::min(best, CGAL::squared_distance(p, t));
  }
  return std::sqrt(best);
}

Vertex nearest_vertex(const Mesh& m, const mesh::Point3& p) {
  Vertex best(0);
  double d = 1e300;
  for (Vertex v : m.vertices()) {
    const double e = CGAL::squared_distance(p, m.point(v));
    if (e < d) {
      d = e;
      best = v;
    }
  }
  return best;
}

// The "source" and "target" of a pair of single points (a boundary marker, a landmark), or a
// FeatureError at `where` saying `what` they must be.
void parse_point_pair(const json& f, const std::string& where, const std::string& what, FeatureSpec& s) {
  s.source = parse_curve(f["source"], where + " source");
  s.target = parse_curve(f["target"], where + " target");
  if (s.source.vertices.size() + s.source.points.size() != 1 || s.target.vertices.size() + s.target.points.size() != 1)
    throw FeatureError(where + ": " + what);
}

// The text of a feature or landmark file (`kind`), or a FeatureError naming it.
std::string read_json_text(const std::filesystem::path& file, const std::string& kind) {
  std::ifstream in(file);
  if (!in) throw FeatureError(file.string() + ": cannot read the " + kind + " file");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

std::vector<FeatureSpec> parse_features(const std::string& text, const std::string& file) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {  // a syntax error, or a number beyond double's range (out_of_range 406)
    throw FeatureError(file + ": not valid JSON (" + std::string(e.what()) + ")");
  }
  if (!j.is_object() || !j.contains("features") || !j["features"].is_array())
    throw FeatureError(file + ": expected {\"features\": [{\"name\": ..., \"source\": ..., \"target\": ...}, ...]}");
  std::vector<FeatureSpec> out;
  std::size_t sources = 0, targets = 0;
  for (std::size_t i = 0; i < j["features"].size(); ++i) {
    const json& f = j["features"][i];
    if (!f.is_object()) throw FeatureError(file + ": " + describe(i, "") + " is not an object");
    sources += f.contains("source") ? 1 : 0;
    targets += f.contains("target") ? 1 : 0;
  }
  if (sources != targets || sources != j["features"].size())
    throw FeatureError(file + ": unequal numbers of curves on the two sides (" + std::to_string(sources) + " source, " +
                       std::to_string(targets) + " target curves in " + std::to_string(j["features"].size()) +
                       " features): every feature needs a \"source\" and a \"target\" curve");
  for (std::size_t i = 0; i < j["features"].size(); ++i) {
    const json& f = j["features"][i];
    FeatureSpec s;
    if (f.contains("name")) {
      if (!f["name"].is_string()) throw FeatureError(file + ": " + describe(i, "") + ": \"name\" must be a string");
      s.name = f["name"].get<std::string>();
    }
    const std::string where = file + ": " + describe(i, s.name);
    s.source = parse_curve(f["source"], where + " source");
    s.target = parse_curve(f["target"], where + " target");
    out.push_back(std::move(s));
  }
  if (out.empty() && (!j.contains("boundaries") || !j["boundaries"].is_array() || j["boundaries"].empty()))
    throw FeatureError(file + ": the feature list is empty (and no \"boundaries\" list pairs boundary loops)");
  if (j.contains("boundaries")) {
    const json& list = j["boundaries"];
    if (!list.is_array()) throw FeatureError(file + ": \"boundaries\" must be a list of {\"name\", \"source\", \"target\"}");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const json& f = list[i];
      FeatureSpec s;
      s.boundary = true;
      const std::string head = "boundary " + std::to_string(i + 1);
      if (!f.is_object() || !f.contains("source") || !f.contains("target"))
        throw FeatureError(file + ": " + head + " needs a \"source\" and a \"target\" marker");
      if (f.contains("name") && f["name"].is_string()) s.name = f["name"].get<std::string>();
      const std::string where = file + ": " + head + (s.name.empty() ? "" : " ('" + s.name + "')");
      parse_point_pair(f, where, "a boundary marker is one vertex or one point", s);
      out.push_back(std::move(s));
    }
  }
  return out;
}

std::vector<Vertex> resolve_boundaries(const Mesh& m, const std::vector<FeatureSpec>& specs, bool source,
                                       const std::vector<std::size_t>& file_vertex, const SnapOptions& options) {
  const std::string side = source ? "source" : "target";
  // Which boundary loop each border vertex is on.
  std::vector<int> loop_of(m.number_of_vertices(), -1);
  int loops = 0;
  for (Halfedge h : m.halfedges()) {
    if (!m.is_border(h) || loop_of[m.target(h).idx()] >= 0) continue;
    for (Halfedge c = h;;) {
      loop_of[m.target(c).idx()] = loops;
      c = m.next(c);
      if (c == h) break;
    }
    ++loops;
  }
  std::map<std::size_t, Vertex> by_file;
  for (Vertex v : m.vertices()) by_file[file_vertex.empty() ? v.idx() : file_vertex[v.idx()]] = v;
  const double diagonal = bbox_diagonal(m);
  std::vector<Vertex> out;
  std::vector<std::string> named(static_cast<std::size_t>(loops));
  std::size_t k = 0;
  for (const FeatureSpec& f : specs) {
    if (!f.boundary) continue;
    const std::string where = "boundary " + std::to_string(++k) + (f.name.empty() ? "" : " ('" + f.name + "')") + " (" + side + ")";
    const CurveSpec& c = source ? f.source : f.target;
    Vertex v;
    if (!c.by_points()) {
      const auto it = by_file.find(c.vertices.front());
      if (it == by_file.end()) throw FeatureError(where + ": vertex " + std::to_string(c.vertices.front()) + " is not a vertex of the mesh");
      v = it->second;
      if (loop_of[v.idx()] < 0) throw FeatureError(where + ": vertex " + std::to_string(c.vertices.front()) + " is not on a boundary");
    } else {
      const mesh::Point3 p(c.points[0][0], c.points[0][1], c.points[0][2]);
      double best = 1e300;
      for (Vertex w : m.vertices())
        if (loop_of[w.idx()] >= 0 && CGAL::squared_distance(p, m.point(w)) < best) {
          best = CGAL::squared_distance(p, m.point(w));
          v = w;
        }
      if (loops == 0 || std::sqrt(best) > options.max_distance * diagonal)
        throw FeatureError(where + ": the point is not within " + std::to_string(options.max_distance * 100) + "% of the diagonal of a boundary");
    }
    std::string& owner = named[static_cast<std::size_t>(loop_of[v.idx()])];
    if (!owner.empty()) throw FeatureError(where + " is on the same boundary loop as " + owner);
    owner = where;
    out.push_back(v);
  }
  if (!out.empty() && out.size() != static_cast<std::size_t>(loops))
    throw FeatureError("the feature file names " + std::to_string(out.size()) + " boundaries, the " + side + " has " + std::to_string(loops) +
                       " boundary loops: name every one");
  return out;
}

std::vector<FeatureSpec> parse_landmarks(const std::string& text, const std::string& file) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    throw FeatureError(file + ": not valid JSON (" + std::string(e.what()) + ")");
  }
  if (!j.is_object() || !j.contains("landmarks") || !j["landmarks"].is_array())
    throw FeatureError(file + ": expected {\"landmarks\": [{\"name\": ..., \"source\": ..., \"target\": ...}, ...]}");
  const json& list = j["landmarks"];
  if (list.empty()) throw FeatureError(file + ": the landmark list is empty");
  std::vector<FeatureSpec> out;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const json& f = list[i];
    FeatureSpec s;
    std::string where = file + ": landmark " + std::to_string(i + 1);
    if (!f.is_object()) throw FeatureError(where + " is not an object");
    if (f.contains("name")) {
      if (!f["name"].is_string()) throw FeatureError(where + ": \"name\" must be a string");
      s.name = f["name"].get<std::string>();
      where += " ('" + s.name + "')";
    }
    if (!f.contains("source") || !f.contains("target")) throw FeatureError(where + " needs a \"source\" and a \"target\" point");
    parse_point_pair(f, where, "a landmark is one vertex or one point per side", s);
    out.push_back(std::move(s));
  }
  return out;
}

std::vector<FeatureSpec> read_landmark_file(const std::filesystem::path& file) { return parse_landmarks(read_json_text(file, "landmark"), file.string()); }

std::vector<Vertex> resolve_landmarks(const Mesh& m, const std::vector<FeatureSpec>& specs, bool source, const std::vector<std::size_t>& file_vertex,
                                      const SnapOptions& options) {
  const std::string side = source ? "source" : "target";
  std::map<std::size_t, Vertex> by_file;
  for (Vertex v : m.vertices()) by_file[file_vertex.empty() ? v.idx() : file_vertex[v.idx()]] = v;
  const double diagonal = bbox_diagonal(m);
  std::vector<Vertex> out;
  for (std::size_t i = 0; i < specs.size(); ++i) {
    const std::string where = "landmark " + std::to_string(i + 1) + (specs[i].name.empty() ? "" : " ('" + specs[i].name + "')") + " (" + side + ")";
    const CurveSpec& c = source ? specs[i].source : specs[i].target;
    if (!c.by_points()) {
      const auto it = by_file.find(c.vertices.front());
      if (it == by_file.end()) throw FeatureError(where + ": vertex " + std::to_string(c.vertices.front()) + " is not a vertex of the mesh");
      out.push_back(it->second);
      continue;
    }
    const mesh::Point3 p(c.points[0][0], c.points[0][1], c.points[0][2]);
    if (const double d = distance_to_surface(m, p); d > options.max_distance * diagonal) {
      std::ostringstream o;
      o << where << ": the point is " << d << " from the surface (more than " << options.max_distance * 100 << "% of the diagonal)";
      throw FeatureError(o.str());
    }
    out.push_back(nearest_vertex(m, p));
  }
  return out;
}

std::vector<FeatureSpec> read_feature_file(const std::filesystem::path& file) { return parse_features(read_json_text(file, "feature"), file.string()); }

std::optional<topology::Loop> shortest_path(const Mesh& m, const std::vector<Vertex>& from, Vertex to, const std::vector<char>& blocked,
                                            const std::vector<double>* penalty) {
  const std::size_t n = m.number_of_vertices();
  std::vector<double> dist(n, 1e300);
  std::vector<Halfedge> via(n, Mesh::null_halfedge());
  using Item = std::pair<double, std::uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  for (Vertex s : from) {
    dist[s.idx()] = 0;
    queue.emplace(0.0, s.idx());
  }
  while (!queue.empty()) {
    const auto [d, u] = queue.top();
    queue.pop();
    if (d > dist[u]) continue;
    if (u == to.idx()) break;
    const Vertex uv(u);
    if (blocked[u] && d > 0) continue;  // a blocked vertex is only ever a start
    for (Halfedge in : m.halfedges_around_target(m.halfedge(uv))) {
      const Halfedge h = m.opposite(in);  // u -> w
      const Vertex w = m.target(h);
      if (blocked[w.idx()] && w != to) continue;
      const double e = d + edge_length(m, h) * (penalty ? 1 + ((*penalty)[u] + (*penalty)[w.idx()]) / 2 : 1.0);
      if (e < dist[w.idx()]) {
        dist[w.idx()] = e;
        via[w.idx()] = h;
        queue.emplace(e, w.idx());
      }
    }
  }
  if (dist[to.idx()] >= 1e300) return std::nullopt;
  topology::Loop path;
  for (Vertex v = to; via[v.idx()] != Mesh::null_halfedge(); v = m.source(via[v.idx()])) path.push_back(via[v.idx()]);
  std::reverse(path.begin(), path.end());
  return path;
}

std::vector<FeatureCurve> resolve_curves(const Mesh& m, const std::vector<FeatureSpec>& specs, bool source,
                                         const std::vector<std::size_t>& file_vertex, const SnapOptions& options) {
  const std::string side = source ? "source" : "target";
  std::map<std::size_t, Vertex> by_file;
  for (Vertex v : m.vertices()) by_file[file_vertex.empty() ? v.idx() : file_vertex[v.idx()]] = v;
  const double diagonal = bbox_diagonal(m);
  std::vector<FeatureCurve> curves;
  std::vector<int> owner(m.number_of_vertices(), -1);  // feature using each vertex
  for (std::size_t i = 0; i < specs.size(); ++i) {
    if (specs[i].boundary) continue;  // resolve_boundaries
    const CurveSpec& spec = source ? specs[i].source : specs[i].target;
    const std::string where = describe(i, specs[i].name) + " (" + side + ")";
    FeatureCurve c;
    c.name = specs[i].name;
    std::vector<char> used(m.number_of_vertices(), 0);
    auto file_index = [&](Vertex v) { return std::to_string(file_vertex.empty() ? v.idx() : file_vertex[v.idx()]); };
    auto append = [&](Vertex v) {
      if (used[v.idx()]) throw FeatureError(where + " is self-intersecting: it passes vertex " + file_index(v) + " twice");
      used[v.idx()] = 1;
      c.vertices.push_back(v);
    };
    // The list's last vertex is its first again: a closed curve, whose last edge is its closing
    // edge (not in c.path).
    auto close = [&](Vertex v) {
      if (c.vertices.size() < 3)
        throw FeatureError(where + " returns to vertex " + file_index(v) + " after " + std::to_string(c.vertices.size()) +
                           " vertices: a closed curve needs three at least");
      c.closed = true;
    };
    if (!spec.by_points()) {
      for (std::size_t k = 0; k < spec.vertices.size(); ++k) {
        const auto it = by_file.find(spec.vertices[k]);
        if (it == by_file.end())
          throw FeatureError(where + ": vertex " + std::to_string(spec.vertices[k]) + " is not a vertex of the mesh");
        if (!c.vertices.empty()) {
          const Halfedge h = m.halfedge(c.vertices.back(), it->second);
          if (h == Mesh::null_halfedge())
            throw FeatureError(where + " is not an edge path: vertices " + std::to_string(spec.vertices[k - 1]) + " and " +
                               std::to_string(spec.vertices[k]) + " are not joined by an edge");
          if (k + 1 == spec.vertices.size() && it->second == c.vertices.front() && c.vertices.size() > 1) {
            close(it->second);
            break;
          }
          c.path.push_back(h);
        }
        append(it->second);
      }
    } else {
      for (std::size_t k = 0; k < spec.points.size(); ++k) {
        const mesh::Point3 p(spec.points[k][0], spec.points[k][1], spec.points[k][2]);
        const double d = distance_to_surface(m, p);
        if (d > options.max_distance * diagonal) {
          std::ostringstream o;
          o << where << ": point " << (k + 1) << " is " << d << " from the surface (more than " << options.max_distance * 100
            << "% of the bounding-box diagonal " << diagonal << ")";
          throw FeatureError(o.str());
        }
        const Vertex v = nearest_vertex(m, p);
        if (c.vertices.empty()) {
          append(v);
          continue;
        }
        if (v == c.vertices.back()) continue;  // two points snapped to one vertex
        const bool closing = k + 1 == spec.points.size() && v == c.vertices.front() && c.vertices.size() > 1;
        if (used[v.idx()] && !closing) append(v);  // reports the self-intersection
        std::vector<char> blocked = used;
        const std::optional<topology::Loop> p2 = shortest_path(m, {c.vertices.back()}, v, blocked);
        if (!p2) throw FeatureError(where + ": points " + std::to_string(k) + " and " + std::to_string(k + 1) + " cannot be joined without crossing the curve");
        for (std::size_t j = 0; j < p2->size(); ++j) {
          if (closing && j + 1 == p2->size()) {
            close(v);
            break;
          }
          c.path.push_back((*p2)[j]);
          append(m.target((*p2)[j]));
        }
      }
    }
    for (Vertex v : c.vertices) {
      if (on_boundary(m, v))
        throw FeatureError(where + " is on a boundary of the surface (vertex " + file_index(v) +
                           "): boundaries are features already");
      if (owner[v.idx()] >= 0)
        throw FeatureError(where + " touches or crosses " + describe(static_cast<std::size_t>(owner[v.idx()]), specs[static_cast<std::size_t>(owner[v.idx()])].name) +
                           " at vertex " + file_index(v));
    }
    for (Vertex v : c.vertices) owner[v.idx()] = static_cast<int>(i);
    curves.push_back(std::move(c));
  }
  return curves;
}

topology::Loop boundary_walk(const Mesh& m, Vertex x) {
  Halfedge b0 = Mesh::null_halfedge();
  for (Halfedge h : m.halfedges_around_target(m.halfedge(x)))
    if (m.is_border(h)) b0 = h;  // border halfedge arriving at x; its opposite leaves x inside
  if (b0 == Mesh::null_halfedge()) throw std::logic_error("boundary_walk: the vertex is not on the boundary");
  topology::Loop loop;
  for (Halfedge c = b0;;) {
    loop.push_back(m.opposite(c));
    c = m.prev(c);
    if (c == b0) break;
  }
  return loop;
}

namespace {

// How hard a guided tether is held to its polyline: an edge a mean edge length off costs
// 1 + kGuidePull times its length.
constexpr double kGuidePull = 4.0;

// Per vertex: kGuidePull (distance to the polyline / scale)^2.
std::vector<double> polyline_penalty(const Mesh& m, const std::vector<Point3>& line, double scale) {
  std::vector<double> out(m.number_of_vertices(), 0.0);
  if (line.empty()) return out;
  for (Vertex v : m.vertices()) {
    const Point3& p = m.point(v);
    double best = CGAL::squared_distance(p, line.front());
    for (std::size_t i = 0; i + 1 < line.size(); ++i)
      if (line[i] != line[i + 1]) best = std::min(best, CGAL::squared_distance(p, mesh::Kernel::Segment_3(line[i], line[i + 1])));
    out[v.idx()] = kGuidePull * best / (scale * scale);
  }
  return out;
}

// A tether to route: from any of `from` to `to`; `what` names the two it joins.
struct Join {
  std::vector<Vertex> from;
  Vertex to;
  std::string what;
};

// Whether each of joins[first..] still has an edge path through unblocked vertices once `path`
// is blocked too.
bool later_joinable(const Mesh& m, const std::vector<char>& blocked, const topology::Loop& path, const std::vector<Join>& joins,
                    std::size_t first) {
  if (first >= joins.size()) return true;
  std::vector<char> wall = blocked;
  for (Halfedge h : path) wall[m.source(h).idx()] = wall[m.target(h).idx()] = 1;
  std::vector<std::uint32_t> component(m.number_of_vertices(), UINT32_MAX);
  std::uint32_t count = 0;
  std::vector<std::uint32_t> stack;
  for (Vertex v : m.vertices()) {
    if (wall[v.idx()] || component[v.idx()] != UINT32_MAX) continue;
    component[v.idx()] = count;
    stack.push_back(v.idx());
    while (!stack.empty()) {
      const Vertex u(stack.back());
      stack.pop_back();
      for (Vertex w : m.vertices_around_target(m.halfedge(u)))
        if (!wall[w.idx()] && component[w.idx()] == UINT32_MAX) {
          component[w.idx()] = count;
          stack.push_back(w.idx());
        }
    }
    ++count;
  }
  // the regions next to a vertex (a blocked one joins only through its unblocked neighbours)
  auto regions = [&](Vertex v, std::set<std::uint32_t>& out) {
    for (Vertex w : m.vertices_around_target(m.halfedge(v)))
      if (component[w.idx()] != UINT32_MAX) out.insert(component[w.idx()]);
  };
  for (std::size_t j = first; j < joins.size(); ++j) {
    const Join& join = joins[j];
    bool adjacent = false;
    std::set<std::uint32_t> a, b;
    for (Vertex f : join.from) {
      regions(f, a);
      for (Vertex w : m.vertices_around_target(m.halfedge(f))) adjacent = adjacent || w == join.to;
    }
    regions(join.to, b);
    bool meet = adjacent;
    for (std::uint32_t c : a) meet = meet || b.count(c);
    if (!meet) return false;
  }
  return true;
}

double mean_edge_length(const Mesh& m) {
  double sum = 0;
  for (auto e : m.edges()) sum += edge_length(m, m.halfedge(e));
  return m.number_of_edges() ? sum / static_cast<double>(m.number_of_edges()) : 1.0;
}

}  // namespace

CutTree cut_tree(const Mesh& m, const std::vector<FeatureCurve>& curves, const std::vector<Vertex>& markers, const std::vector<double>& disc_corners,
                 const TetherGuide* guide) {
  const mesh::TopologyReport report = mesh::compute_topology_report(m);
  const std::size_t b = report.boundary_loops.size();
  if (curves.empty() && b == 0) throw FeatureError("no feature curves");
  if (b > 1 && markers.size() != b)
    throw FeatureError("the surface has " + std::to_string(b) +
                       " boundary loops: pair them with a feature file's \"boundaries\" list (--features FILE) naming a vertex on each, in matching order");
  if (!markers.empty() && markers.size() != b)
    throw FeatureError(std::to_string(markers.size()) + " boundary markers for " + std::to_string(b) + " boundary loops");
  const bool closed = b == 0;
  if (closed && report.genus == 0 && curves.size() < 2 && !(curves.size() == 1 && curves[0].closed))
    throw FeatureError("a closed genus-0 surface needs at least two features for a curve (got " + std::to_string(curves.size()) +
                       "): one open curve alone does not open it into a polygon; add another feature (a point will do)");
  std::vector<char> blocked(m.number_of_vertices(), 0);
  for (const FeatureCurve& c : curves)
    for (Vertex v : c.vertices) blocked[v.idx()] = 1;
  std::vector<Vertex> rim;
  for (Vertex v : m.vertices())
    if (on_boundary(m, v)) {
      blocked[v.idx()] = 1;
      rim.push_back(v);
    }
  CutTree t;
  const double scale = guide ? mean_edge_length(m) : 1.0;
  auto rim_from = [&](Vertex x) { return boundary_walk(m, x); };
  auto name = [&](std::size_t i) { return describe(i, curves[i].name); };
  // The tethers, in the order routed below: on a surface with boundary first from the first
  // boundary to the first feature, then from each feature to the next, then from the last
  // feature to each further boundary's marker (a middle boundary is left from another of its
  // vertices, which splits it into two sides).
  std::vector<Join> joins;
  if (!closed && !curves.empty()) joins.push_back({markers.empty() ? rim : std::vector<Vertex>{markers[0]}, curves[0].vertices.front(), "the boundary and " + name(0)});
  // (a closed curve is joined at its first vertex and left from its last, which then need a free
  // neighbour on the side the next feature is; map_with_features walks it the other way, from the
  // same start, where that fails)
  auto hint = [&](std::size_t i) {
    return curves[i].closed ? " (" + name(i) + " is closed: it is joined at its first vertex and left from its last, or walked the other way its second; start it elsewhere if those have no free neighbour towards the other feature)" : std::string();
  };
  for (std::size_t i = 1; i < curves.size(); ++i)
    joins.push_back({{curves[i - 1].vertices.back()}, curves[i].vertices.front(), name(i - 1) + " and " + name(i) + hint(i - 1) + hint(i)});
  for (std::size_t j = 1; j < b; ++j) {
    std::vector<Vertex> from;
    if (j == 1) {
      from = {curves.empty() ? markers[0] : curves.back().vertices.back()};
    } else {
      for (Halfedge h : rim_from(markers[j - 1]))
        if (m.source(h) != markers[j - 1]) from.push_back(m.source(h));
    }
    joins.push_back({from, markers[j], (j == 1 && !curves.empty() ? name(curves.size() - 1) : "boundary " + std::to_string(j)) + " and boundary " + std::to_string(j + 1)});
  }
  // Routes the next of `joins`.
  auto add_tether = [&] {
    const std::size_t k = t.tether_count();
    const auto& [from, to, what] = joins.at(k);
    std::vector<double> penalty;
    if (guide && k < guide->size()) penalty = polyline_penalty(m, (*guide)[k], scale);
    std::optional<topology::Loop> p = shortest_path(m, from, to, blocked, penalty.empty() ? nullptr : &penalty);
    if (p && !penalty.empty() && !later_joinable(m, blocked, *p, joins, k + 1)) {
      // The guided path runs along another one and walls off a later tether's end (the plain
      // path, shortest, seldom does): this tether is routed plain if that leaves them joinable.
      if (std::optional<topology::Loop> plain = shortest_path(m, from, to, blocked); plain && later_joinable(m, blocked, *plain, joins, k + 1)) {
        p = std::move(plain);
        ++t.unguided_tethers;
      }
    }
    if (!p || p->empty()) throw FeatureError("cannot join " + what + " by an edge path that avoids the other features");
    for (Halfedge h : *p) blocked[m.target(h).idx()] = 1;
    blocked[m.source(p->front()).idx()] = 1;
    t.tether_edges += p->size();
    t.paths.push_back(*p);
    t.role.push_back(-1);
  };
  if (!closed && curves.empty()) {
    const Vertex start = markers.empty() ? rim.front() : markers[0];
    if (b == 1) {
      // A disc with no feature: no tree; its boundary from the marker, in three sides (a polygon
      // needs three) cut at the vertices nearest the given shares of its length (a third and two
      // thirds when none are given; the partner's shares keep the two surfaces' corners alike).
      const topology::Loop whole = rim_from(start);
      if (whole.size() < 3) throw FeatureError("the boundary has fewer than three edges");
      std::vector<double> run{0};
      for (Halfedge h : whole) run.push_back(run.back() + std::sqrt(CGAL::squared_distance(m.point(m.source(h)), m.point(m.target(h)))));
      const std::size_t n = whole.size();
      const double shares[2] = {disc_corners.size() == 2 ? disc_corners[0] : 1.0 / 3, disc_corners.size() == 2 ? disc_corners[1] : 2.0 / 3};
      std::size_t cut[4] = {0, 1, 2, n};
      for (std::size_t k = 1; k <= 2; ++k) {  // each side one edge at least
        const double at = shares[k - 1] * run.back();
        std::size_t i = cut[k - 1] + 1;
        const std::size_t last = n - (3 - k);
        while (i < last && std::abs(run[i + 1] - at) < std::abs(run[i] - at)) ++i;
        cut[k] = i;
        t.disc_corners.push_back(run[i] / run.back());
      }
      for (std::size_t k = 0; k < 3; ++k)
        t.boundaries.emplace_back(whole.begin() + static_cast<std::ptrdiff_t>(cut[k]), whole.begin() + static_cast<std::ptrdiff_t>(cut[k + 1]));
      return t;
    }
    t.boundaries.push_back(rim_from(start));
  } else if (!closed) {
    add_tether();
    t.boundaries.push_back(rim_from(m.source(t.paths.front().front())));
  }
  for (std::size_t i = 0; i < curves.size(); ++i) {
    if (i > 0) add_tether();
    if (curves[i].is_point()) continue;
    if (!curves[i].closed) {
      t.paths.push_back(curves[i].path);
      t.role.push_back(static_cast<int>(i));
      continue;
    }
    // A closed curve: cut along its path in two halves, split at the vertex nearest half its
    // length; its closing edge stays whole. That edge then joins two polygon corners with the
    // two halves' copies between them on one hand and at least two sides on the other, so it is
    // a chord straight in both disks between the same two corners: aligned exactly.
    const topology::Loop& whole = curves[i].path;
    std::vector<double> run{0};
    for (Halfedge h : whole) run.push_back(run.back() + edge_length(m, h));
    std::size_t mid = 1;
    while (mid + 1 < whole.size() && std::abs(run[mid + 1] - run.back() / 2) < std::abs(run[mid] - run.back() / 2)) ++mid;
    t.paths.emplace_back(whole.begin(), whole.begin() + static_cast<std::ptrdiff_t>(mid));
    t.paths.emplace_back(whole.begin() + static_cast<std::ptrdiff_t>(mid), whole.end());
    t.role.push_back(static_cast<int>(i));
    t.role.push_back(static_cast<int>(i));
    t.chords.push_back(curves[i].closing());
  }
  // Further boundaries chained after the last feature; a middle one split where its tether left.
  for (std::size_t j = 1; j < b; ++j) {
    add_tether();
    if (j >= 2) {
      const Vertex y = m.source(t.paths.back().front());
      const topology::Loop whole = rim_from(markers[j - 1]);
      std::size_t k = 0;
      while (m.source(whole[k]) != y) ++k;
      t.boundaries.emplace_back(whole.begin(), whole.begin() + static_cast<std::ptrdiff_t>(k));
      t.boundaries.emplace_back(whole.begin() + static_cast<std::ptrdiff_t>(k), whole.end());
    }
  }
  if (b >= 2) t.boundaries.push_back(rim_from(markers[b - 1]));
  if (closed && report.genus == 0 && t.paths.size() == 1) {
    // Two sides cannot make a polygon: split the lone path at its middle vertex.
    const topology::Loop whole = t.paths.front();
    if (whole.size() < 2) throw FeatureError("the two features are neighbouring vertices: too close to cut the surface open between them");
    const auto mid = whole.begin() + static_cast<std::ptrdiff_t>(whole.size() / 2);
    t.paths = {topology::Loop(whole.begin(), mid), topology::Loop(mid, whole.end())};
    t.role = {t.role.front(), t.role.front()};
    t.split = true;
  }
  return t;
}

std::optional<long> doubled_genus(const Mesh& input, const std::vector<FeatureCurve>& curves) {
  bool any = false;
  for (Halfedge h : input.halfedges()) any = any || input.is_border(h);
  for (const FeatureCurve& c : curves) any = any || !c.path.empty();
  if (!any) return std::nullopt;
  // A curve of one edge has no inner vertex to split, so cutting would not open it: such edges
  // get a midpoint first (the two faces beside each split in two).
  std::vector<mesh::Point3> points;
  for (Vertex v : input.vertices()) points.push_back(input.point(v));
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> midpoint;  // directed edge -> midpoint
  for (const FeatureCurve& c : curves)
    if (c.path.size() == 1) {
      const std::uint32_t u = input.source(c.path[0]).idx(), w = input.target(c.path[0]).idx();
      const auto& p = points[u];
      const auto& q = points[w];
      midpoint[{u, w}] = midpoint[{w, u}] = static_cast<std::uint32_t>(points.size());
      points.emplace_back(0.5 * (p.x() + q.x()), 0.5 * (p.y() + q.y()), 0.5 * (p.z() + q.z()));
    }
  std::vector<std::array<std::uint32_t, 3>> triangles;
  for (mesh::Face f : input.faces()) {
    std::array<std::uint32_t, 3> t{};
    int k = 0;
    for (Vertex v : input.vertices_around_face(input.halfedge(f))) t[static_cast<std::size_t>(k++)] = v.idx();
    bool split = false;
    for (std::size_t i = 0; i < 3 && !split; ++i) {
      const auto it = midpoint.find({t[i], t[(i + 1) % 3]});
      if (it == midpoint.end()) continue;
      triangles.push_back({t[i], it->second, t[(i + 2) % 3]});
      triangles.push_back({it->second, t[(i + 1) % 3], t[(i + 2) % 3]});
      split = true;
    }
    if (!split) triangles.push_back(t);
  }
  const mesh::BuiltMesh refined = mesh::build_manifold_mesh(points, triangles);
  if (!refined.ok()) throw std::logic_error("doubled_genus: splitting one-edge curves failed: " + refined.problem);
  const Mesh& m = refined.mesh;
  std::vector<char> cut(m.number_of_edges(), 0);
  auto mark = [&](std::uint32_t u, std::uint32_t w) {
    const Halfedge h = m.halfedge(Vertex(u), Vertex(w));
    if (h == Mesh::null_halfedge()) throw std::logic_error("doubled_genus: a curve edge is missing");
    cut[m.edge(h).idx()] = 1;
  };
  for (const FeatureCurve& c : curves)
    for (Halfedge h : c.path) {
      const std::uint32_t u = input.source(h).idx(), w = input.target(h).idx();
      const auto it = midpoint.find({u, w});
      if (it == midpoint.end()) {
        mark(u, w);
      } else {
        mark(u, it->second);
        mark(it->second, w);
      }
    }
  const topology::CutMesh open = topology::cut_along_edges(m, cut);
  // The double cover glues the cut surface to its mirror image along every boundary edge: its
  // V, E, F are 2V - V_boundary, 2E - E_boundary, 2F, and on boundary loops V = E, so its Euler
  // characteristic is twice the cut surface's. The cut surface is counted, not predicted.
  const mesh::TopologyReport r = mesh::compute_topology_report(open.mesh);
  if (r.components != 1) throw std::logic_error("doubled_genus: the feature curves disconnect the surface");
  std::size_t rim_vertices = 0, rim_edges = 0;
  for (Vertex v : open.mesh.vertices()) rim_vertices += open.mesh.is_border(v) ? 1 : 0;
  for (Halfedge h : open.mesh.halfedges()) rim_edges += open.mesh.is_border(h) ? 1 : 0;
  const long chi = 2 * static_cast<long>(r.vertices) - static_cast<long>(rim_vertices) -
                   (2 * static_cast<long>(r.edges) - static_cast<long>(rim_edges)) + 2 * static_cast<long>(r.faces);
  return (2 - chi) / 2;
}

}  // namespace topomap::features
