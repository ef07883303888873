// The fast overlay: every edge of each triangulation is walked through the other with exact
// orientation predicates (a "straight walk" that handles vertices hit exactly and edges run
// along), from a shared polygon corner outwards. Walking both ways gives, for every edge, the
// ordered list of what it meets, so crossings never need to be sorted numerically, and every
// crossing is found twice, which is checked. Faces are traced from the rotation at each
// meta-vertex, ordered by exact orientation of input points only.
#include "exact/overlay.h"

#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <unordered_map>

namespace topomap::exact {

std::string_view name(MetaVertexKind k) {
  switch (k) {
    case MetaVertexKind::Both: return "both";
    case MetaVertexKind::AVertexInBFace: return "a_vertex_in_b_face";
    case MetaVertexKind::BVertexInAFace: return "b_vertex_in_a_face";
    case MetaVertexKind::AVertexOnBEdge: return "a_vertex_on_b_edge";
    case MetaVertexKind::BVertexOnAEdge: return "b_vertex_on_a_edge";
    case MetaVertexKind::Crossing: return "crossing";
  }
  return "unknown";
}

namespace {

using Topo = TriangulationTopology;

[[noreturn]] void contract_violation(const std::string& why) {
  throw std::invalid_argument("overlay: " + why);
}

// Where a point of one triangulation lies in the other.
struct Location {
  enum Kind : std::uint8_t { Unknown, Vertex, Edge, Face } kind = Unknown;
  std::uint32_t id = kNone;  // vertex, edge or triangle
  friend bool operator==(const Location&, const Location&) = default;
};

// What a walked segment meets strictly between its endpoints, in order, and what carries each
// piece between consecutive stations (a triangle, or an edge run along, with its direction).
struct Station {
  enum Kind : std::uint8_t { Vertex, Crossing } kind;
  std::uint32_t id;  // vertex or edge of the walked-in triangulation
};
struct Piece {
  enum Kind : std::uint8_t { Face, EdgeForward, EdgeBackward } kind;  // along edge_vertices [0]->[1] or back
  std::uint32_t id;
};

bool same_direction(const Point2& o, const Point2& q, const Point2& a) {  // o, q, a collinear
  auto sgn = [](double d) { return (d > 0) - (d < 0); };
  return sgn(a.x - o.x) == sgn(q.x - o.x) && sgn(a.y - o.y) == sgn(q.y - o.y);
}
// o, q, w collinear, q and w on the same side of o: is q strictly closer to o than w?
bool strictly_before(const Point2& o, const Point2& q, const Point2& w) {
  if (w.x != o.x) return w.x > o.x ? q.x < w.x : q.x > w.x;
  return w.y > o.y ? q.y < w.y : q.y > w.y;
}

class Walker {
 public:
  explicit Walker(const Topo& m) : m_(m) {}

  // Walks p -> q starting where p lies; appends stations and pieces (one more piece than
  // stations) and returns where q lies.
  Location walk(const Point2& p, const Point2& q, Location from, std::vector<Station>& stations,
                std::vector<Piece>& pieces) const {
    enum { AtVertex, InTriangle } state;
    std::uint32_t cur = from.id;
    if (from.kind == Location::Vertex) {
      state = AtVertex;
    } else if (from.kind == Location::Face) {
      state = InTriangle;
    } else {
      // p inside edge `cur`: into one of its triangles, or along it.
      const auto [x, y] = m_.edge_vertices(cur);
      const Sign o = orient2d(m_.point(x), m_.point(y), q);
      const std::uint32_t fwd = halfedge(cur, true), bwd = halfedge(cur, false);
      if (o != Sign::Zero) {
        const std::uint32_t h = o == Sign::Positive ? fwd : bwd;
        if (h == kNone) contract_violation("a segment leaves the polygon across its boundary");
        state = InTriangle;
        cur = m_.face(h);
      } else {
        const bool to_y = same_direction(p, q, m_.point(y));
        const std::uint32_t w = to_y ? y : x;
        pieces.push_back({to_y ? Piece::EdgeForward : Piece::EdgeBackward, cur});
        if (m_.point(w).x == q.x && m_.point(w).y == q.y) return {Location::Vertex, w};
        if (strictly_before(p, q, m_.point(w))) return {Location::Edge, cur};
        stations.push_back({Station::Vertex, w});
        state = AtVertex;
        cur = w;
      }
    }
    for (std::size_t guard = 0; guard <= 4ull * m_.halfedges() + 8; ++guard) {
      if (state == AtVertex) {
        const std::uint32_t u = cur;
        const Point2& pu = m_.point(u);
        bool moved = false;
        for (std::uint32_t h = m_.first_out(u); h != kNone;) {
          const std::uint32_t a = m_.target(h), b = m_.target(m_.next(h));
          const Sign oa = orient2d(pu, q, m_.point(a)), ob = orient2d(pu, q, m_.point(b));
          std::uint32_t along = kNone, along_vertex = kNone;
          if (oa == Sign::Zero && same_direction(pu, q, m_.point(a))) {
            along = m_.edge(h);
            along_vertex = a;
          } else if (ob == Sign::Zero && same_direction(pu, q, m_.point(b))) {
            along = m_.edge(m_.prev(h));
            along_vertex = b;
          }
          if (along != kNone) {
            pieces.push_back({m_.edge_vertices(along)[1] == along_vertex ? Piece::EdgeForward : Piece::EdgeBackward,
                              along});
            const Point2& pw = m_.point(along_vertex);
            if (pw.x == q.x && pw.y == q.y) return {Location::Vertex, along_vertex};
            if (strictly_before(pu, q, pw)) return {Location::Edge, along};
            stations.push_back({Station::Vertex, along_vertex});
            cur = along_vertex;
            moved = true;
            break;
          }
          if (oa == Sign::Negative && ob == Sign::Positive) {
            state = InTriangle;
            cur = m_.face(h);
            moved = true;
            break;
          }
          h = m_.ccw_out(h);
          if (h == m_.first_out(u)) break;
        }
        if (!moved) contract_violation("a segment leaves the polygon at vertex " + std::to_string(u));
        continue;
      }
      // InTriangle: the segment passes through the interior of triangle cur.
      const std::uint32_t t = cur;
      const auto& tri = m_.triangulation().triangles[t];
      const Point2* v[3] = {&m_.point(tri[0]), &m_.point(tri[1]), &m_.point(tri[2])};
      const Sign s[3] = {orient2d(*v[0], *v[1], q), orient2d(*v[1], *v[2], q), orient2d(*v[2], *v[0], q)};
      pieces.push_back({Piece::Face, t});
      if (s[0] != Sign::Negative && s[1] != Sign::Negative && s[2] != Sign::Negative) {
        const int zeros = (s[0] == Sign::Zero) + (s[1] == Sign::Zero) + (s[2] == Sign::Zero);
        if (zeros == 0) return {Location::Face, t};
        if (zeros == 2) {  // q is the vertex opposite the one edge it is not on
          const int k = s[0] != Sign::Zero ? 0 : s[1] != Sign::Zero ? 1 : 2;
          return {Location::Vertex, tri[(k + 2) % 3]};
        }
        const int i = s[0] == Sign::Zero ? 0 : s[1] == Sign::Zero ? 1 : 2;
        return {Location::Edge, m_.edge(3 * t + i)};
      }
      const Sign o[3] = {orient2d(p, q, *v[0]), orient2d(p, q, *v[1]), orient2d(p, q, *v[2])};
      bool moved = false;
      for (int i = 0; i < 3 && !moved; ++i) {
        const int prev = (i + 2) % 3, next = (i + 1) % 3;
        if (o[i] == Sign::Zero && o[prev] == Sign::Negative && o[next] == Sign::Positive) {
          stations.push_back({Station::Vertex, tri[i]});
          state = AtVertex;
          cur = tri[i];
          moved = true;
        } else if (o[i] == Sign::Negative && o[next] == Sign::Positive) {
          const std::uint32_t h = 3 * t + i;
          stations.push_back({Station::Crossing, m_.edge(h)});
          if (m_.opposite(h) == kNone) contract_violation("a segment leaves the polygon across its boundary");
          cur = m_.face(m_.opposite(h));
          moved = true;
        }
      }
      if (!moved) throw std::logic_error("overlay: walk found no exit from triangle " + std::to_string(t));
    }
    throw std::logic_error("overlay: walk did not terminate");
  }

  // The halfedge of edge e running along edge_vertices [0] -> [1] (forward) or back; kNone for
  // the polygon's outside.
  std::uint32_t halfedge(std::uint32_t e, bool forward) const {
    const std::uint32_t h = m_.edge_halfedge(e);
    const bool h_forward = m_.source(h) == m_.edge_vertices(e)[0];
    return h_forward == forward ? h : m_.opposite(h);
  }

 private:
  const Topo& m_;
};

// All edges of `src` walked through `dst`, breadth-first from a vertex whose location is known.
struct EdgeTraces {
  std::vector<Location> vertex_location;  // src vertex -> where it lies in dst
  std::vector<std::uint32_t> trace_of;    // src edge -> its trace (traces are in walk order)
  std::vector<std::uint32_t> station_begin, piece_begin;  // per trace, into the arrays below (+1 end)
  std::vector<Station> stations;  // along edge_vertices [0] -> [1]
  std::vector<Piece> pieces;

  std::uint32_t stations_of(std::uint32_t e, std::uint32_t& end) const {
    end = station_begin[trace_of[e] + 1];
    return station_begin[trace_of[e]];
  }
  std::uint32_t first_piece(std::uint32_t e) const { return piece_begin[trace_of[e]]; }
  std::uint32_t piece_count(std::uint32_t e) const { return piece_begin[trace_of[e] + 1] - piece_begin[trace_of[e]]; }
};

void reverse_range(std::vector<Station>& s, std::size_t b, std::size_t e) { std::reverse(s.begin() + b, s.begin() + e); }
void reverse_pieces(std::vector<Piece>& p, std::size_t b, std::size_t e) {
  std::reverse(p.begin() + b, p.begin() + e);
  for (std::size_t i = b; i < e; ++i)
    if (p[i].kind != Piece::Face) p[i].kind = p[i].kind == Piece::EdgeForward ? Piece::EdgeBackward : Piece::EdgeForward;
}

EdgeTraces trace_edges(const Topo& src, const Topo& dst, std::uint32_t seed, Location seed_location) {
  EdgeTraces out;
  const Walker walker(dst);
  out.vertex_location.assign(src.vertices(), Location{});
  out.vertex_location[seed] = seed_location;
  out.trace_of.assign(src.edges(), kNone);
  out.station_begin.reserve(src.edges() + 1);
  out.piece_begin.reserve(src.edges() + 1);
  out.stations.reserve(4 * std::size_t(src.edges()));
  out.pieces.reserve(5 * std::size_t(src.edges()));
  std::vector<std::uint32_t> queue{seed};
  queue.reserve(src.vertices());
  std::uint32_t traced = 0;
  for (std::size_t qi = 0; qi < queue.size(); ++qi) {
    const std::uint32_t u = queue[qi];
    auto visit = [&](std::uint32_t e, std::uint32_t w) {
      if (out.trace_of[e] != kNone) return;
      out.trace_of[e] = traced++;
      const std::size_t s0 = out.stations.size(), p0 = out.pieces.size();
      out.station_begin.push_back(static_cast<std::uint32_t>(s0));
      out.piece_begin.push_back(static_cast<std::uint32_t>(p0));
      const Location end = walker.walk(src.point(u), src.point(w), out.vertex_location[u], out.stations, out.pieces);
      if (src.edge_vertices(e)[0] != u) {  // store every trace along edge_vertices [0] -> [1]
        reverse_range(out.stations, s0, out.stations.size());
        reverse_pieces(out.pieces, p0, out.pieces.size());
      }
      Location& lw = out.vertex_location[w];
      if (lw.kind == Location::Unknown) {
        lw = end;
        queue.push_back(w);
      } else if (!(lw == end)) {
        throw std::logic_error("overlay: two walks disagree on where vertex " + std::to_string(w) + " lies");
      }
    };
    for (std::uint32_t h = src.first_out(u); h != kNone;) {
      visit(src.edge(h), src.target(h));
      const std::uint32_t in = src.prev(h);  // the edge clockwise-last in the fan (boundary)
      if (src.opposite(in) == kNone) visit(src.edge(in), src.source(in));
      h = src.ccw_out(h);
      if (h == src.first_out(u)) break;
    }
  }
  if (traced != src.edges()) throw std::logic_error("overlay: triangulation is not connected");
  out.station_begin.push_back(static_cast<std::uint32_t>(out.stations.size()));
  out.piece_begin.push_back(static_cast<std::uint32_t>(out.pieces.size()));
  return out;
}

std::uint32_t lexicographic_min(const Topo& t) {
  std::uint32_t best = 0;
  for (std::uint32_t v = 1; v < t.vertices(); ++v) {
    const Point2 &p = t.point(v), &b = t.point(best);
    if (p.x < b.x || (p.x == b.x && p.y < b.y)) best = v;
  }
  return best;
}

std::uint64_t pair_key(std::uint32_t a, std::uint32_t b) { return std::uint64_t(a) << 32 | b; }

// Angular order around a centre c of directions towards input points, exactly: first the half
// plane (angle in [0, pi) or [pi, 2 pi)), then orientation.
bool angle_less(const Point2& c, const Point2& x, const Point2& y) {
  auto upper = [&](const Point2& p) { return p.y > c.y || (p.y == c.y && p.x > c.x); };
  const bool ux = upper(x), uy = upper(y);
  if (ux != uy) return ux;
  return orient2d(c, x, y) == Sign::Positive;
}

}  // namespace

const Point2& heading(const Overlay& o, std::uint32_t h, const TriangulationTopology& a, const TriangulationTopology& b) {
  const MetaEdge& e = o.edges[h / 2];
  const bool rev = h % 2;
  if (e.a.kind == Support::Edge) return a.point(a.edge_vertices(e.a.id)[(e.a_forward != rev) ? 1 : 0]);
  return b.point(b.edge_vertices(e.b.id)[(e.b_forward != rev) ? 1 : 0]);
}

const Point2& input_point(const MetaVertex& v, const TriangulationTopology& a, const TriangulationTopology& b) {
  switch (v.kind) {
    case MetaVertexKind::BVertexInAFace:
    case MetaVertexKind::BVertexOnAEdge: return b.point(v.b);
    case MetaVertexKind::Crossing: throw std::logic_error("input_point: a crossing is not an input point");
    default: return a.point(v.a);
  }
}

Overlay overlay(const PlanarTriangulation& a_in, const PlanarTriangulation& b_in) {
  const Topo A(a_in), B(b_in);
  const std::uint32_t ca = lexicographic_min(A), cb = lexicographic_min(B);
  if (A.point(ca).x != B.point(cb).x || A.point(ca).y != B.point(cb).y)
    contract_violation("the two triangulations do not share their lowest-leftmost polygon corner");
  const EdgeTraces ta = trace_edges(A, B, ca, {Location::Vertex, cb});  // A edges through B
  const EdgeTraces tb = trace_edges(B, A, cb, {Location::Vertex, ca});  // B edges through A

  Overlay o;
  // Meta-vertices: A vertices, then B vertices not coinciding with one, then crossings.
  std::vector<std::uint32_t> meta_of_a(A.vertices()), meta_of_b(B.vertices(), kNone);
  o.vertices.reserve(A.vertices() + B.vertices() + ta.stations.size());
  for (std::uint32_t i = 0; i < A.vertices(); ++i) {
    const Location& l = ta.vertex_location[i];
    const MetaVertexKind k = l.kind == Location::Vertex ? MetaVertexKind::Both
                             : l.kind == Location::Edge ? MetaVertexKind::AVertexOnBEdge
                                                        : MetaVertexKind::AVertexInBFace;
    meta_of_a[i] = static_cast<std::uint32_t>(o.vertices.size());
    o.vertices.push_back({k, i, l.id});
    if (k == MetaVertexKind::Both) meta_of_b[l.id] = meta_of_a[i];
  }
  for (std::uint32_t j = 0; j < B.vertices(); ++j) {
    const Location& l = tb.vertex_location[j];
    if (l.kind == Location::Vertex) {
      if (meta_of_b[j] != meta_of_a[l.id]) throw std::logic_error("overlay: coincident vertices disagree");
      continue;
    }
    if (meta_of_b[j] != kNone) throw std::logic_error("overlay: coincident vertices disagree");
    meta_of_b[j] = static_cast<std::uint32_t>(o.vertices.size());
    o.vertices.push_back({l.kind == Location::Edge ? MetaVertexKind::BVertexOnAEdge : MetaVertexKind::BVertexInAFace,
                          l.id, j});
  }
  // Crossings get their numbers from the B walks; the A walks find them again through a table
  // bucketed by A edge (each bucket holds the few B edges crossing that A edge).
  std::vector<std::uint32_t> bucket(A.edges() + 1, 0);
  for (std::uint32_t eb = 0; eb < B.edges(); ++eb) {
    std::uint32_t se;
    for (std::uint32_t s = tb.stations_of(eb, se); s < se; ++s)
      if (tb.stations[s].kind == Station::Crossing) ++bucket[tb.stations[s].id + 1];
  }
  std::partial_sum(bucket.begin(), bucket.end(), bucket.begin());
  const std::uint32_t crossings = bucket.back();
  std::vector<std::pair<std::uint32_t, std::uint32_t>> crossing_of(crossings);  // (B edge, meta-vertex)
  {
    std::vector<std::uint32_t> fill(bucket.begin(), bucket.end() - 1);
    for (std::uint32_t eb = 0; eb < B.edges(); ++eb) {
      std::uint32_t se;
      for (std::uint32_t s = tb.stations_of(eb, se); s < se; ++s)
        if (tb.stations[s].kind == Station::Crossing) {
          crossing_of[fill[tb.stations[s].id]++] = {eb, static_cast<std::uint32_t>(o.vertices.size())};
          o.vertices.push_back({MetaVertexKind::Crossing, tb.stations[s].id, eb});
        }
    }
  }
  auto find_crossing = [&](std::uint32_t ea, std::uint32_t eb) {
    for (std::uint32_t i = bucket[ea]; i < bucket[ea + 1]; ++i)
      if (crossing_of[i].first == eb) return crossing_of[i].second;
    throw std::logic_error("overlay: a crossing was found by one walk only");
  };

  // Meta-edges: the pieces of every walk. A piece running along both an A edge and a B edge
  // (collinear overlap) is found by both walks: kept once, the two checked against each other.
  o.edges.reserve(ta.pieces.size() + tb.pieces.size());
  std::unordered_map<std::uint64_t, std::uint32_t> overlap_edge;
  std::size_t crossings_from_a = 0;
  auto add_walk_edges = [&](bool walking_a, std::uint32_t e, const EdgeTraces& tr, const Topo& src) {
    const auto [s, t] = src.edge_vertices(e);
    const auto& meta_src = walking_a ? meta_of_a : meta_of_b;
    std::uint32_t prev = meta_src[s];
    std::uint32_t se;
    const std::uint32_t sb = tr.stations_of(e, se), pb = tr.first_piece(e);
    if (tr.piece_count(e) != se - sb + 1) throw std::logic_error("overlay: walk pieces and stations disagree");
    for (std::uint32_t k = 0; k <= se - sb; ++k) {
      std::uint32_t next;
      if (sb + k == se) {
        next = meta_src[t];
      } else {
        const Station& st = tr.stations[sb + k];
        if (st.kind == Station::Vertex) {
          next = walking_a ? meta_of_b[st.id] : meta_of_a[st.id];
          const MetaVertex& mv = o.vertices[next];
          const MetaVertexKind want = walking_a ? MetaVertexKind::BVertexOnAEdge : MetaVertexKind::AVertexOnBEdge;
          if (mv.kind != want || (walking_a ? mv.a : mv.b) != e)
            throw std::logic_error("overlay: a walk met a vertex the other walk did not place on its edge");
        } else if (walking_a) {
          next = find_crossing(e, st.id);
          ++crossings_from_a;
        } else {
          next = find_crossing(st.id, e);
        }
      }
      const Piece& pc = tr.pieces[pb + k];
      const Support own{Support::Edge, e};
      const Support other{pc.kind == Piece::Face ? Support::Face : Support::Edge, pc.id};
      MetaEdge me{prev, next, walking_a ? own : other, walking_a ? other : own};
      (walking_a ? me.a_forward : me.b_forward) = 1;
      (walking_a ? me.b_forward : me.a_forward) = pc.kind == Piece::EdgeForward;
      if (pc.kind == Piece::Face) {
        o.edges.push_back(me);
      } else {
        const std::uint64_t key = pair_key(std::min(prev, next), std::max(prev, next));
        auto [it, inserted] = overlap_edge.emplace(key, static_cast<std::uint32_t>(o.edges.size()));
        if (inserted != walking_a) throw std::logic_error("overlay: an overlapping edge was found by one walk only");
        if (inserted) {
          o.edges.push_back(me);
        } else {
          const MetaEdge& old = o.edges[it->second];
          const bool flipped = old.v0 != me.v0;
          const std::uint8_t fa = flipped ? !me.a_forward : me.a_forward, fb = flipped ? !me.b_forward : me.b_forward;
          if (!(old.a == me.a) || !(old.b == me.b) || old.a_forward != fa || old.b_forward != fb)
            throw std::logic_error("overlay: the two walks disagree on an overlapping edge");
        }
      }
      prev = next;
    }
  };
  for (std::uint32_t e = 0; e < A.edges(); ++e) add_walk_edges(true, e, ta, A);
  for (std::uint32_t e = 0; e < B.edges(); ++e) add_walk_edges(false, e, tb, B);
  if (crossings_from_a != crossings) throw std::logic_error("overlay: the walks found different crossings");

  // Rotation at every meta-vertex. Halfedge 2k runs v0 -> v1 of edge k, 2k+1 back.
  const std::uint32_t nv = static_cast<std::uint32_t>(o.vertices.size());
  const std::uint32_t nh = 2 * static_cast<std::uint32_t>(o.edges.size());
  std::vector<std::uint32_t> out_begin(nv + 1, 0), out_list(nh), pos_in_list(nh);
  for (const MetaEdge& e : o.edges) {
    ++out_begin[e.v0 + 1];
    ++out_begin[e.v1 + 1];
  }
  std::partial_sum(out_begin.begin(), out_begin.end(), out_begin.begin());
  {
    std::vector<std::uint32_t> fill(out_begin.begin(), out_begin.end() - 1);
    for (std::uint32_t h = 0; h < nh; ++h) {
      const MetaEdge& e = o.edges[h / 2];
      out_list[fill[h % 2 ? e.v1 : e.v0]++] = h;
    }
  }
  // The input point a halfedge heads towards, along the A or B edge that carries it.
  auto head_point = [&](std::uint32_t h) -> const Point2& { return heading(o, h, A, B); };
  for (std::uint32_t v = 0; v < nv; ++v) {
    auto first = out_list.begin() + out_begin[v], last = out_list.begin() + out_begin[v + 1];
    if (o.vertices[v].kind == MetaVertexKind::Crossing) {
      // Four pieces: towards a1, then the B end left of a0->a1, a0, the other B end.
      if (last - first != 4) throw std::logic_error("overlay: a crossing does not have four pieces");
      const auto [a0, a1] = A.edge_vertices(o.vertices[v].a);
      const auto [b0, b1] = B.edge_vertices(o.vertices[v].b);
      const bool b1_left = orient2d(A.point(a0), A.point(a1), B.point(b1)) == Sign::Positive;
      auto rank = [&](std::uint32_t h) {
        const Point2& p = head_point(h);
        auto is = [&](const Point2& q) { return p.x == q.x && p.y == q.y; };
        if (o.edges[h / 2].a.kind == Support::Edge) return is(A.point(a1)) ? 0 : 2;
        return is(B.point(b1)) == b1_left ? 1 : 3;
      };
      std::sort(first, last, [&](std::uint32_t x, std::uint32_t y) { return rank(x) < rank(y); });
    } else {
      const Point2& c = input_point(o.vertices[v], A, B);
      std::sort(first, last, [&](std::uint32_t x, std::uint32_t y) { return angle_less(c, head_point(x), head_point(y)); });
    }
    for (auto it = first; it != last; ++it) pos_in_list[*it] = static_cast<std::uint32_t>(it - out_list.begin());
  }

  const Walker wa(A), wb(B);
  // Faces: next(h) is the outgoing halfedge just clockwise of h's twin at h's head.
  auto head = [&](std::uint32_t h) { return h % 2 ? o.edges[h / 2].v0 : o.edges[h / 2].v1; };
  auto next_of = [&](std::uint32_t h) {
    const std::uint32_t twin = h ^ 1u, v = head(h);
    const std::uint32_t p = pos_in_list[twin];
    return out_list[p == out_begin[v] ? out_begin[v + 1] - 1 : p - 1];
  };
  // The A and B triangles to the left of a halfedge (kNone outside the polygon).
  auto left_face = [&](std::uint32_t h, bool of_a) {
    const MetaEdge& e = o.edges[h / 2];
    const Support& s = of_a ? e.a : e.b;
    if (s.kind == Support::Face) return s.id;
    const bool fwd = (of_a ? e.a_forward : e.b_forward) != (h % 2);
    const Walker& w = of_a ? wa : wb;
    const std::uint32_t he = w.halfedge(s.id, fwd);
    return he == kNone ? kNone : he / 3;
  };
  std::vector<std::uint8_t> done(nh, 0);
  o.face_vertices.reserve(nh);
  o.faces.reserve(o.edges.size() - o.vertices.size() + 2);
  std::size_t outer = 0;
  for (std::uint32_t h0 = 0; h0 < nh; ++h0) {
    if (done[h0]) continue;
    MetaFace f{left_face(h0, true), left_face(h0, false), static_cast<std::uint32_t>(o.face_vertices.size()), 0};
    std::uint32_t h = h0;
    do {
      done[h] = 1;
      o.face_vertices.push_back(h % 2 ? o.edges[h / 2].v1 : o.edges[h / 2].v0);
      ++f.size;
      h = next_of(h);
    } while (h != h0 && f.size <= nh);
    if (f.a_face == kNone || f.b_face == kNone) {
      if (f.a_face != f.b_face) throw std::logic_error("overlay: the polygon boundaries of A and B differ");
      o.face_vertices.resize(f.first);  // the outer face is not stored
      ++outer;
      continue;
    }
    o.faces.push_back(f);
  }
  if (outer != 1) contract_violation("the union of the triangles is not one polygon (" + std::to_string(outer) + " outer faces)");
  return o;
}

}  // namespace topomap::exact
