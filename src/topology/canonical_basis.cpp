#include "topology/canonical_basis.h"

#include "topology/flat_map.h"
#include "topology/polygon_schema.h"

#include <CGAL/boost/graph/Euler_operations.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <functional>
#include <numeric>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <unordered_map>

namespace topomap::topology {
namespace {

// A mesh being subdivided, with loops kept up to date through every split.
class Surgery {
 public:
  explicit Surgery(const Mesh& input) : m_(input) {
    for (Vertex v : m_.vertices()) location_.push_back({{v, 1.0}});
  }
  Mesh& mesh() { return m_; }
  const Mesh& mesh() const { return m_; }
  std::vector<InputLocation>& locations() { return location_; }

  std::size_t track(Loop l) {
    loops_.push_back(std::move(l));
    return loops_.size() - 1;
  }
  Loop& loop(std::size_t id) { return loops_[id]; }

  // Splits the edge of g at its midpoint (or at fraction t from g's source): g then runs from
  // the new vertex. Tracked loops that walked g or its opposite walk both halves.
  Vertex split_edge(Halfedge g, double t = 0.5) {
    const Vertex a = m_.source(g), b = m_.target(g);
    const auto pa = m_.point(a), pb = m_.point(b);
    const Halfedge hnew = CGAL::Euler::split_edge(g, m_);  // a -> w, then g: w -> b
    const Vertex w = m_.target(hnew);
    m_.point(w) = t == 0.5 ? CGAL::midpoint(pa, pb) : pa + t * (pb - pa);
    InputLocation l;
    for (const auto& [v, s] : location_[a.idx()]) add(l, v, s * (1 - t));
    for (const auto& [v, s] : location_[b.idx()]) add(l, v, s * t);
    if (location_.size() <= w.idx()) location_.resize(w.idx() + 1);
    location_[w.idx()] = l;
    const Halfedge og = m_.opposite(g), ohnew = m_.opposite(hnew);  // b -> w, w -> a
    for (Loop& loop : loops_) {
      Loop out;
      out.reserve(loop.size() + 2);
      for (Halfedge h : loop) {
        if (h == g) {
          out.push_back(hnew);
          out.push_back(g);
        } else if (h == og) {
          out.push_back(og);
          out.push_back(ohnew);
        } else {
          out.push_back(h);
        }
      }
      loop = std::move(out);
    }
    return w;
  }

  // 1-to-4 subdivision of every face (edges split at midpoints, midpoints joined): gives
  // routes room where the mesh is too coarse around the loops. Geometry unchanged.
  void subdivide() {
    std::vector<Edge> edges(m_.edges().begin(), m_.edges().end());
    std::vector<char> is_mid;
    for (Edge e : edges) {
      const Vertex w = split_edge(m_.halfedge(e, 0));
      if (is_mid.size() <= w.idx()) is_mid.resize(w.idx() + 1, 0);
      is_mid[w.idx()] = 1;
    }
    auto mid = [&](Vertex v) { return v.idx() < is_mid.size() && is_mid[v.idx()]; };
    std::vector<Face> faces(m_.faces().begin(), m_.faces().end());
    for (Face f : faces) {
      // The face is now a hexagon corner, mid, corner, mid, ...: cut off its three corners. The
      // face keeps its index on the side of the halfedge passed first, the larger part.
      for (int k = 0; k < 3; ++k) {
        Halfedge h = m_.halfedge(f);
        for (int guard = 0; guard < 6 && !(mid(m_.target(h)) && !mid(m_.target(m_.next(h))) &&
                                           mid(m_.target(m_.next(m_.next(h)))));
             ++guard)
          h = m_.next(h);
        CGAL::Euler::split_face(h, m_.next(m_.next(h)), m_);
      }
    }
  }

  // Joins vertices a and b of face f by a new edge inside it; returns the halfedge a -> b.
  Halfedge connect(Face f, Vertex a, Vertex b) {
    Halfedge ha, hb;
    for (Halfedge h : m_.halfedges_around_face(m_.halfedge(f))) {
      if (m_.target(h) == a) ha = h;
      if (m_.target(h) == b) hb = h;
    }
    if (ha == Halfedge() || hb == Halfedge() || m_.next(ha) == hb || m_.next(hb) == ha)
      throw std::logic_error("canonical_basis: cannot connect two vertices of a face");
    return CGAL::Euler::split_face(ha, hb, m_);
  }

  // Splits the given faces, while they have more than three vertices, by diagonals that are not
  // edges yet. They are convex pieces of input triangles with no three collinear corners.
  void triangulate(std::vector<Face> faces) {
    while (!faces.empty()) {
      const Face f = faces.back();
      faces.pop_back();
      std::vector<Halfedge> hs;
      for (Halfedge h : m_.halfedges_around_face(m_.halfedge(f))) hs.push_back(h);
      if (hs.size() <= 3) continue;
      bool split = false;
      for (std::size_t i = 0; i < hs.size() && !split; ++i) {
        const std::size_t j = (i + 2) % hs.size();
        if (CGAL::halfedge(m_.target(hs[i]), m_.target(hs[j]), m_).second) continue;
        const Halfedge h3 = CGAL::Euler::split_face(hs[i], hs[j], m_);
        faces.push_back(m_.face(h3));
        faces.push_back(m_.face(m_.opposite(h3)));
        split = true;
      }
      if (!split) throw std::logic_error("canonical_basis: a face cannot be triangulated");
    }
  }

 private:
  static void add(InputLocation& l, Vertex v, double t) {
    for (auto& [u, s] : l)
      if (u == v) {
        s += t;
        return;
      }
    l.push_back({v, t});
  }
  Mesh m_;
  std::vector<InputLocation> location_;
  std::vector<Loop> loops_;
};

Halfedge ccw_next_out(const Mesh& m, Halfedge h) { return m.opposite(m.prev(h)); }

std::vector<Halfedge> outgoing_ccw(const Mesh& m, Vertex v) {
  std::vector<Halfedge> out;
  const Halfedge start = m.opposite(m.halfedge(v));
  for (Halfedge h = start;;) {
    out.push_back(h);
    h = ccw_next_out(m, h);
    if (h == start) break;
  }
  return out;
}

// The system of loops through the base and how its ends sit in the rotation there.
struct Rotation {
  std::vector<Halfedge> out;            // outgoing halfedges of the base, counter-clockwise
  std::vector<std::pair<int, bool>> at;  // per position: (letter, is out-end) or (0, _)
  std::vector<std::size_t> ends;        // positions of loop ends, increasing
};

Rotation rotation(const Mesh& m, Vertex base, const std::map<int, Loop>& system) {
  Rotation r;
  r.out = outgoing_ccw(m, base);
  r.at.assign(r.out.size(), {0, false});
  std::unordered_map<std::size_t, std::size_t> pos;
  for (std::size_t i = 0; i < r.out.size(); ++i) pos[r.out[i].idx()] = i;
  for (const auto& [letter, loop] : system) {
    const std::size_t po = pos.at(loop.front().idx()), pi = pos.at(m.opposite(loop.back()).idx());
    if (r.at[po].first != 0 || r.at[pi].first != 0) throw std::logic_error("canonical_basis: loops share an edge at the base");
    r.at[po] = {letter, true};
    r.at[pi] = {letter, false};
  }
  for (std::size_t i = 0; i < r.at.size(); ++i)
    if (r.at[i].first != 0) r.ends.push_back(i);
  return r;
}

// The cut disk's boundary word (interior on the left) and, per corner, the sector it passes:
// the slots (outgoing halfedges whose face lies in it) of the base's rotation.
struct BoundaryWord {
  Word word;
  std::vector<std::vector<Halfedge>> corner_slots;
};

// The boundary components of the surface cut along the system, as lists of the slots of the
// sectors (copies of the base) on each: cycles of the walk sector -> leave along its end ->
// arrive along the loop's other end -> the sector clockwise of that end.
std::vector<std::vector<Halfedge>> boundary_components(const Rotation& r) {
  const std::size_t e = r.ends.size();
  std::map<std::pair<int, bool>, std::size_t> end_index;
  for (std::size_t k = 0; k < e; ++k) end_index[r.at[r.ends[k]]] = k;
  std::vector<char> seen(e, 0);
  std::vector<std::vector<Halfedge>> out;
  for (std::size_t k0 = 0; k0 < e; ++k0) {
    if (seen[k0]) continue;
    std::vector<Halfedge> slots;
    for (std::size_t k = k0; !seen[k];) {
      seen[k] = 1;
      for (std::size_t p = r.ends[k]; p != r.ends[(k + 1) % e]; p = (p + 1) % r.out.size()) slots.push_back(r.out[p]);
      const auto [letter, is_out] = r.at[r.ends[k]];
      k = (end_index.at({letter, !is_out}) + e - 1) % e;
    }
    out.push_back(slots);
  }
  return out;
}

BoundaryWord boundary_word(const Mesh& m, const Rotation& r) {
  // Sector k lies counter-clockwise after end k; the boundary passing it leaves along end k.
  const std::size_t e = r.ends.size();
  std::map<std::pair<int, bool>, std::size_t> end_index;
  for (std::size_t k = 0; k < e; ++k) end_index[r.at[r.ends[k]]] = k;
  BoundaryWord b;
  std::size_t k = 0;
  for (std::size_t step = 0; step < e; ++step) {
    std::vector<Halfedge> slots;
    for (std::size_t p = r.ends[k]; p != r.ends[(k + 1) % e]; p = (p + 1) % r.out.size()) slots.push_back(r.out[p]);
    b.corner_slots.push_back(slots);
    const auto [letter, is_out] = r.at[r.ends[k]];
    b.word.push_back(is_out ? letter : -letter);
    const std::size_t arrive = end_index.at({letter, !is_out});
    k = (arrive + e - 1) % e;  // the sector clockwise of the end we arrive along
  }
  (void)m;
  if (k != 0) throw std::logic_error("canonical_basis: the cut along the loops is not one disk");
  return b;
}

// Where each greedy loop's ends sit relative to a slot: 1 if the slot lies counter-clockwise
// from the loop's out-end to its in-end, else 0 (interleaving with a new loop's two ends gives
// its intersection at the base: side(end slot) - side(start slot)).
std::vector<int> sides(const Rotation& r, const std::vector<std::pair<std::size_t, std::size_t>>& ends, std::size_t slot) {
  std::vector<int> s;
  const std::size_t n = r.out.size();
  for (const auto& [po, pi] : ends) {
    // slot sits just after position `slot`; on the arc po -> pi (ccw) iff (slot - po) mod n < (pi - po) mod n
    s.push_back(((slot + n - po) % n) < ((pi + n - po) % n) ? 1 : 0);
  }
  return s;
}

struct Route {
  Halfedge start_slot, end_slot;
  std::vector<Halfedge> crossed;  // in order; crossed[i] belongs to the face before it
  // Where the loop crosses each crossed[i], as a fraction from its source; empty: at the
  // midpoints (a route through distinct faces).
  std::vector<double> at;
};

// A route through some faces more than once (a winding route, e.g. one that runs out along a
// corridor and back): it is realized as a simple loop when its passes through every edge can be
// ordered so that no two of its arcs in a face cross. Passes through one edge are ordered by
// following them on (two passes entering a face through the same halfedge keep their order until
// they leave it through different sides: the one leaving nearer the halfedge's target is nearer
// it); then every face's arcs are checked not to interleave on its boundary. Returns the
// crossings' fractions (Route::at), or nothing when the passes must cross (the faces concerned
// then go to `tangled`).
std::optional<std::vector<double>> untangle(const Mesh& m, Halfedge start_slot, const std::vector<Halfedge>& crossed,
                                            std::vector<Face>& tangled) {
  const std::size_t n = crossed.size();  // passes 1..n cross crossed[i - 1]
  if (n == 0) return std::nullopt;
  // A strand walking the route: pass i in direction d enters a face through entry(i, d).
  auto entry = [&](std::size_t i, int d) { return d > 0 ? m.opposite(crossed[i - 1]) : crossed[i - 1]; };
  // Where it leaves that face relative to the halfedge e it entered through: 2 through next(e),
  // 0 through prev(e), 1 at the base (opposite e).
  auto exit_rank = [&](std::size_t i, int d, Halfedge e) -> int {
    if ((d > 0 && i == n) || (d < 0 && i == 1)) return 1;
    const Halfedge x = d > 0 ? crossed[i] : m.opposite(crossed[i - 2]);
    return x == m.next(e) ? 2 : x == m.prev(e) ? 0 : -1;
  };
  // Whether strand (i, di) lies nearer the target of the halfedge both enter through than (j, dj);
  // nullopt when the two cannot be told apart (the route then is not a simple loop).
  auto nearer_target = [&](std::size_t i, int di, std::size_t j, int dj) -> std::optional<bool> {
    for (std::size_t step = 0; step <= n; ++step) {
      const Halfedge e = entry(i, di);
      const int ri = exit_rank(i, di, e), rj = exit_rank(j, dj, e);
      if (ri < 0 || rj < 0) return std::nullopt;
      if (ri != rj) return ri > rj;
      if (ri == 1) return std::nullopt;
      i = di > 0 ? i + 1 : i - 1;
      j = dj > 0 ? j + 1 : j - 1;
      // both now enter the next face through the same halfedge; "nearer the target" carries over
    }
    return std::nullopt;
  };
  // Passes per edge, ordered from the source of the first pass' crossed halfedge.
  std::map<std::size_t, std::vector<std::size_t>> by_edge;
  for (std::size_t i = 1; i <= n; ++i) by_edge[m.edge(crossed[i - 1]).idx()].push_back(i);
  std::vector<double> at(n, 0.5);
  for (auto& [edge, passes] : by_edge) {
    (void)edge;
    if (passes.size() == 1) continue;
    const Halfedge along = crossed[passes.front() - 1];  // fractions from its source
    // Strands entering through opposite(along): forward passes crossing along, backward ones
    // crossing its opposite. Nearer target(opposite(along)) = nearer source(along).
    auto strand = [&](std::size_t i) { return std::pair{i, crossed[i - 1] == along ? 1 : -1}; };
    bool ok = true;
    auto before = [&](std::size_t a, std::size_t b) {  // a nearer along's source than b
      const auto [ia, da] = strand(a);
      const auto [ib, db] = strand(b);
      const std::optional<bool> r = nearer_target(ia, da, ib, db);
      if (!r) ok = false;
      return r.value_or(false);
    };
    std::vector<std::size_t> order = passes;
    for (std::size_t x = 1; x < order.size(); ++x)  // insertion sort: the comparison is checked below
      for (std::size_t y = x; y > 0 && before(order[y], order[y - 1]); --y) std::swap(order[y], order[y - 1]);
    for (std::size_t x = 0; x < order.size() && ok; ++x)
      for (std::size_t y = x + 1; y < order.size() && ok; ++y)
        if (!before(order[x], order[y]) || before(order[y], order[x])) ok = false;
    if (!ok) {
      tangled.push_back(m.face(along));
      tangled.push_back(m.face(m.opposite(along)));
      return std::nullopt;
    }
    const double k = static_cast<double>(order.size());
    for (std::size_t x = 0; x < order.size(); ++x) {
      const double t = static_cast<double>(x + 1) / (k + 1);
      at[order[x] - 1] = crossed[order[x] - 1] == along ? t : 1 - t;
    }
  }
  // Every face's arcs, as pairs of places on its boundary (halfedge k of the face at fraction t
  // from its source: k + t; a corner: the index of the halfedge leaving it), must not interleave.
  std::map<std::size_t, std::vector<std::pair<double, double>>> arcs;
  auto place = [&](Halfedge in_face, double t) {
    double k = 0;
    for (Halfedge h = m.halfedge(m.face(in_face)); h != in_face; h = m.next(h)) k += 1;
    return k + t;
  };
  for (std::size_t i = 0; i <= n; ++i) {
    const Halfedge in = i == 0 ? start_slot : m.opposite(crossed[i - 1]);
    const Halfedge out = i == n ? Halfedge() : crossed[i];
    // The corner at the base: the start slot leaves it in the first face; in the last face the
    // base is opposite the halfedge entered through.
    const double a = i == 0 ? place(start_slot, 0) : place(in, 1 - at[i - 1]);
    const double b = i == n ? place(m.next(m.next(in)), 0) : place(out, at[i]);
    arcs[m.face(in).idx()].push_back({std::min(a, b), std::max(a, b)});
  }
  for (const auto& [face, list] : arcs) {
    for (std::size_t x = 0; x < list.size(); ++x)
      for (std::size_t y = x + 1; y < list.size(); ++y) {
        const auto [a, b] = list[x];
        const auto [c, d] = list[y];
        auto inside = [&](double v) { return a < v && v < b; };
        if (a == c || a == d || b == c || b == d || inside(c) != inside(d)) {  // two arcs at one corner, or crossing
          tangled.push_back(Face(static_cast<std::uint32_t>(face)));
          return std::nullopt;
        }
      }
  }
  return at;
}

// Breadth-first search for a path through faces from a start slot at the base to an end slot,
// crossing no blocked edge and never leaving a start or end face through an edge at the base.
// With a target, the crossings of the reference loops must add up to it.
using Accept = std::function<bool(const std::vector<long>&)>;
constexpr std::size_t kMaxReferences = 2 * kMaxBasisGenus;
constexpr std::uint32_t kNone = 0xffffffffu;

// How the search tells its states apart and which routes it takes.
struct SearchMode {
  // One state per face (the class is carried along the first path that reaches a face but does
  // not tell states apart): cheap, for predicates that many classes satisfy.
  bool by_face = false;
  // With masks, one state per face and parity pattern: bit i is the parity of the crossings of
  // the references picked by parity_masks[i] (bit j: reference j), with no bound on the counts.
  // Complete for predicates that only depend on those parities.
  std::vector<std::uint32_t> parity_masks{};
  // Otherwise partial counts are kept within [-3, 3]; wide: within as many bits per reference as
  // the 64-bit key has beside the face index, 3 to 8 (up to [-127, 127]), for classes far from the
  // generators' (Dehn twists). Slower where no route exists: the search runs to its budget.
  bool wide_counts = false;
  std::size_t max_states = 4000000;
  // A route through some faces more than once is also taken when untangle realizes it as a
  // simple loop; the faces where its passes would have to cross are added to *winding.
  std::vector<Face>* winding = nullptr;
};

bool find_route(const Mesh& m, Vertex base, const std::vector<Halfedge>& start_slots, const std::vector<Halfedge>& end_slots,
                const std::vector<char>& blocked, const std::vector<const Loop*>& reference, const Accept& accept,
                const Rotation& rot, Route& route, const SearchMode& mode = {}) {
  const bool by_face = mode.by_face;
  const bool by_parity = !mode.parity_masks.empty();
  const bool unbounded = by_face || by_parity;
  const bool target = static_cast<bool>(accept);
  const std::size_t r = target ? reference.size() : 0;
  if (r > kMaxReferences) throw std::invalid_argument("canonical_basis: supports genus up to " + std::to_string(kMaxBasisGenus));
  // 16 bits per count (a route is pruned before it crosses one reference 30000 times net).
  using Counts = std::array<std::int16_t, kMaxReferences>;
  constexpr int kCountLimit = 30000;
  // Per halfedge that a reference loop walks (either way): the change of the partial
  // intersection counts when a route crosses it, h -> opposite(h).
  std::vector<std::uint32_t> change_of(target ? m.number_of_halfedges() : 0, kNone);
  std::vector<Counts> changes;
  for (std::size_t j = 0; j < reference.size() && target; ++j)
    for (Halfedge h : *reference[j])
      for (const auto& [x, sign] : {std::pair{h, 1}, std::pair{m.opposite(h), -1}}) {
        if (change_of[x.idx()] == kNone) {
          change_of[x.idx()] = static_cast<std::uint32_t>(changes.size());
          changes.push_back(Counts{});
        }
        changes[change_of[x.idx()]][j] += sign;
      }
  std::vector<std::pair<std::size_t, std::size_t>> ref_ends;
  if (target) {
    std::unordered_map<std::size_t, std::size_t> pos;
    for (std::size_t i = 0; i < rot.out.size(); ++i) pos[rot.out[i].idx()] = i;
    for (const Loop* l : reference) ref_ends.push_back({pos.at(l->front().idx()), pos.at(m.opposite(l->back()).idx())});
  }
  std::unordered_map<std::size_t, std::size_t> slot_pos;
  for (std::size_t i = 0; i < rot.out.size(); ++i) slot_pos[rot.out[i].idx()] = i;
  std::vector<char> end_ok(m.number_of_halfedges(), 0);
  for (Halfedge h : end_slots) end_ok[h.idx()] = 1;
  auto as_vector = [&](const Counts& c) { return std::vector<long>(c.begin(), c.begin() + static_cast<long>(r)); };

  struct State {
    Face face;
    std::uint32_t parent;
    Halfedge via;        // crossed into this face
    Halfedge start;      // the start slot of this branch
    Counts c;
  };
  constexpr std::uint32_t kRoot = kNone;
  std::vector<State> states;
  // Partial intersection counts stay within [-kBound, kBound] (SearchMode::wide_counts).
  const int face_bits = std::bit_width(static_cast<std::uint64_t>(m.number_of_faces()));
  const int count_bits = !mode.wide_counts || r == 0 ? 3 : std::clamp((64 - face_bits) / static_cast<int>(r), 3, 8);
  const int kBound = (1 << (count_bits - 1)) - 1;
  // States are told apart by their packed (face, counts) when that fits 64 bits, else by a 64-bit
  // hash of it (high genus): two states meeting in one hash would merge, a route possibly missed,
  // never a wrong one taken (every route's class is measured again on the mesh).
  const std::size_t key_bits = static_cast<std::size_t>(face_bits) +
                               (by_face ? 0 : by_parity ? mode.parity_masks.size() : static_cast<std::size_t>(count_bits) * r);
  auto parity = [&](std::uint32_t mask, const Counts& c) {
    int p = 0;
    for (std::size_t j = 0; j < r; ++j)
      if (mask >> j & 1u) p ^= c[j] & 1;
    return static_cast<std::uint64_t>(p);
  };
  auto key = [&](Face f, const Counts& c) {
    std::uint64_t k = f.idx();
    if (by_face) return k;
    if (key_bits > 64) {
      const internal::Mix64 mix;
      std::uint64_t h = mix(k + 0x632BE59BD9B4E019ull);
      if (by_parity)
        for (const std::uint32_t mask : mode.parity_masks) h = mix(h ^ (parity(mask, c) + 1));
      else
        for (std::size_t j = 0; j < r; ++j) h = mix(h ^ static_cast<std::uint64_t>(c[j] + 65536));
      return h;
    }
    if (by_parity) {
      for (const std::uint32_t mask : mode.parity_masks) k = k << 1 | parity(mask, c);
      return k;
    }
    for (std::size_t j = 0; j < r; ++j) k = k << count_bits | static_cast<std::uint64_t>(c[j] + kBound);
    return k;
  };
  internal::FlatMap<std::uint64_t, internal::Mix64> seen;
  std::vector<std::uint32_t> queue;
  for (Halfedge s : start_slots) {
    Counts c{};
    if (target) {
      const auto sd = sides(rot, ref_ends, slot_pos.at(s.idx()));
      for (std::size_t j = 0; j < r; ++j) c[j] = -sd[j];
    }
    const Face f = m.face(s);
    if (seen.emplace(key(f, c), static_cast<std::uint32_t>(states.size())).second) {
      states.push_back({f, kRoot, Halfedge(), s, c});
      queue.push_back(static_cast<std::uint32_t>(states.size() - 1));
    }
  }
  for (std::size_t qi = 0; qi < queue.size() && qi < mode.max_states; ++qi) {
    const State st = states[queue[qi]];
    const bool at_start = st.parent == kRoot;
    for (Halfedge h : m.halfedges_around_face(m.halfedge(st.face))) {
      if (h == st.via) continue;  // the edge we came in through
      if (at_start && (m.source(h) == base || m.target(h) == base)) continue;
      if (blocked[m.edge(h).idx()]) continue;
      const Halfedge g = m.opposite(h);  // now in the next face
      const Face nf = m.face(g);
      Counts c = st.c;
      if (target && change_of[h.idx()] != kNone) {
        const Counts& dc = changes[change_of[h.idx()]];
        bool inside = true;
        for (std::size_t j = 0; j < r; ++j) {
          c[j] = static_cast<std::int16_t>(c[j] + dc[j]);
          inside = inside && std::abs(c[j]) <= (unbounded ? kCountLimit : kBound);
        }
        if (!inside) continue;
      }
      // Arrived in nf through g: the base opposite g closes the loop there.
      const Halfedge slot = m.next(m.next(g));
      const bool closes = m.target(m.next(g)) == base && end_ok[slot.idx()];
      if (closes && nf != m.face(st.start)) {
        bool hit = true;
        if (target) {
          const auto sd = sides(rot, ref_ends, slot_pos.at(slot.idx()));
          std::vector<long> total = as_vector(c);
          for (std::size_t j = 0; j < r; ++j) total[j] += sd[j];
          hit = accept(total);
        }
        if (hit) {
          // Reconstruct; accept only paths through distinct faces.
          std::vector<Halfedge> crossed{h};
          std::set<std::size_t> faces{nf.idx()};
          std::uint32_t s = queue[qi];
          bool simple = true;
          for (; states[s].parent != kRoot; s = states[s].parent) {
            crossed.push_back(m.opposite(states[s].via));
            simple = simple && faces.insert(states[s].face.idx()).second;
          }
          simple = simple && faces.insert(states[s].face.idx()).second;
          std::reverse(crossed.begin(), crossed.end());
          if (simple) {
            route = {st.start, slot, crossed, {}};
            return true;
          }
          if (mode.winding)
            if (auto at = untangle(m, st.start, crossed, *mode.winding)) {
              route = {st.start, slot, crossed, std::move(*at)};
              return true;
            }
        }
      }
      if (closes && !target) continue;
      if (seen.emplace(key(nf, c), static_cast<std::uint32_t>(states.size())).second) {
        states.push_back({nf, queue[qi], g, st.start, c});
        queue.push_back(static_cast<std::uint32_t>(states.size() - 1));
      }
    }
  }
  return false;
}

// The new loop, tracked, with the faces on both of its sides triangulated.
Loop track_and_triangulate(Surgery& s, const Loop& loop) {
  Mesh& m = s.mesh();
  const std::size_t id = s.track(loop);
  std::vector<Face> touched;
  for (Halfedge h : loop) {
    touched.push_back(m.face(h));
    touched.push_back(m.face(m.opposite(h)));
  }
  s.triangulate(touched);
  return s.loop(id);
}

// Splits the face of the slot (an outgoing halfedge at the base) in two by a new edge from the
// base to the midpoint of its far edge, and the face across that edge likewise from its own
// opposite corner: one more slot in that sector, no flat triangle.
void widen_sector(Surgery& s, Vertex base, Halfedge slot) {
  Mesh& m = s.mesh();
  const Face f = m.face(slot);
  const Halfedge far = m.next(slot);
  const Vertex across = m.target(m.next(m.opposite(far)));
  const Face other = m.face(m.opposite(far));
  const Vertex w = s.split_edge(far);
  s.connect(f, base, w);
  s.connect(other, w, across);
}

// Joins a and b by a new edge inside the face (a piece of a face the route crosses) that has both.
Halfedge connect_in_face(Surgery& s, Vertex a, Vertex b) {
  Mesh& m = s.mesh();
  for (Halfedge h : m.halfedges_around_target(m.halfedge(a))) {
    const Face f = m.face(h);
    if (f == Mesh::null_face()) continue;
    bool has = false, adjacent = false;
    for (Halfedge g : m.halfedges_around_face(m.halfedge(f))) {
      has = has || m.target(g) == b;
      adjacent = adjacent || (m.source(g) == a && m.target(g) == b) || (m.source(g) == b && m.target(g) == a);
    }
    if (has && !adjacent) return s.connect(f, a, b);
  }
  throw std::logic_error("canonical_basis: a winding route's arc has no face");
}

// A winding route (Route::at set by untangle): every crossed edge split at its passes' fractions,
// the arcs joined face piece by face piece, the pieces triangulated.
Loop materialize_winding(Surgery& s, Vertex base, const Route& route) {
  Mesh& m = s.mesh();
  const std::size_t n = route.crossed.size();
  std::map<std::size_t, std::vector<std::size_t>> by_edge;
  for (std::size_t i = 0; i < n; ++i) by_edge[m.edge(route.crossed[i]).idx()].push_back(i);
  std::vector<Vertex> point(n);
  for (const auto& [edge, passes] : by_edge) {
    (void)edge;
    Halfedge g = route.crossed[passes.front()];
    std::vector<std::pair<double, std::size_t>> along;  // fraction from g's source, pass
    for (std::size_t i : passes) along.push_back({route.crossed[i] == g ? route.at[i] : 1 - route.at[i], i});
    std::sort(along.begin(), along.end());
    double done = 0;
    for (const auto& [t, i] : along) {
      point[i] = s.split_edge(g, (t - done) / (1 - done));  // g now runs from the new vertex on
      done = t;
    }
  }
  Loop loop;
  loop.push_back(connect_in_face(s, point.front(), base));
  loop.back() = m.opposite(loop.back());
  for (std::size_t i = 0; i + 1 < n; ++i) loop.push_back(connect_in_face(s, point[i], point[i + 1]));
  loop.push_back(connect_in_face(s, point.back(), base));
  std::set<std::size_t> visited{base.idx()};
  for (std::size_t i = 0; i + 1 < loop.size(); ++i)
    if (m.target(loop[i]) != m.source(loop[i + 1]) || !visited.insert(m.target(loop[i]).idx()).second)
      throw std::logic_error("canonical_basis: a winding route did not give a simple loop");
  return track_and_triangulate(s, loop);
}

// Builds the loop of a route: the crossed edges are split at their midpoints, the faces joined
// straight through, and the pieces triangulated.
Loop materialize(Surgery& s, Vertex base, const Route& route) {
  if (!route.at.empty()) return materialize_winding(s, base, route);
  Mesh& m = s.mesh();
  std::vector<Face> faces{m.face(route.start_slot)};
  for (Halfedge h : route.crossed) faces.push_back(m.face(m.opposite(h)));
  std::vector<Vertex> mids;
  for (Halfedge h : route.crossed) mids.push_back(s.split_edge(h));
  Loop loop;
  loop.push_back(s.connect(faces.front(), base, mids.front()));
  for (std::size_t i = 0; i + 1 < mids.size(); ++i) loop.push_back(s.connect(faces[i + 1], mids[i], mids[i + 1]));
  loop.push_back(s.connect(faces.back(), mids.back(), base));
  return track_and_triangulate(s, loop);
}

std::vector<char> edges_of(const Mesh& m, const std::map<int, Loop>& system) {
  std::vector<char> blocked(m.number_of_edges(), 0);
  for (const auto& [letter, loop] : system)
    for (Halfedge h : loop) blocked[m.edge(h).idx()] = 1;
  return blocked;
}

long determinant(std::vector<std::vector<long>> a);

std::vector<std::vector<long>> preferred_classes_of(const BasisOptions& o, const HomologyCoordinates& h) {
  std::vector<std::vector<long>> out;
  for (const Loop& l : o.preferred_classes) out.push_back(h.of(l));
  return out;
}

// (Q^T)^-1 for the unimodular intersection matrix Q of the generators, by adjugate.
std::vector<std::vector<long>> inverse_transpose(const std::vector<std::vector<int>>& q) {
  const std::size_t n = q.size();
  std::vector<std::vector<long>> qt(n, std::vector<long>(n));
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) qt[i][j] = q[j][i];
  const long det = determinant(qt);
  if (std::abs(det) != 1) throw std::logic_error("canonical_basis: the generators' intersection form is not unimodular");
  std::vector<std::vector<long>> inv(n, std::vector<long>(n));
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) {
      std::vector<std::vector<long>> minor;
      for (std::size_t r = 0; r < n; ++r) {
        if (r == j) continue;
        std::vector<long> row;
        for (std::size_t c = 0; c < n; ++c)
          if (c != i) row.push_back(qt[r][c]);
        minor.push_back(row);
      }
      const long cof = ((i + j) % 2 ? -1 : 1) * (minor.empty() ? 1 : determinant(minor));
      inv[i][j] = cof * det;  // det = +-1, so 1/det = det
    }
  return inv;
}

std::vector<long> times(const std::vector<std::vector<long>>& a, const std::vector<long>& v) {
  std::vector<long> out(a.size(), 0);
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < v.size(); ++j) out[i] += a[i][j] * v[j];
  return out;
}

// Whether integer rows extend to a basis of Z^n: the gcd of their maximal minors is 1. That gcd
// is kept by unimodular row and column operations, and for a diagonal matrix it is the product
// of the diagonal: so the rows are diagonalized (Euclid on rows and columns) and every pivot
// must be +-1. Polynomial in the size (the minors themselves are C(n, k) determinants).
bool extends_to_basis(const std::vector<std::vector<long>>& rows) {
  const std::size_t k = rows.size(), n = rows.empty() ? 0 : rows[0].size();
  if (k == 0 || k > n) return false;
  std::vector<std::vector<long>> a = rows;
  for (std::size_t t = 0; t < k; ++t) {
    for (;;) {
      // The smallest nonzero entry of the remaining block as pivot.
      std::size_t pi = k, pj = n;
      for (std::size_t i = t; i < k; ++i)
        for (std::size_t j = t; j < n; ++j)
          if (a[i][j] != 0 && (pi == k || std::abs(a[i][j]) < std::abs(a[pi][pj]))) {
            pi = i;
            pj = j;
          }
      if (pi == k) return false;  // rank below k
      std::swap(a[t], a[pi]);
      for (auto& row : a) std::swap(row[t], row[pj]);
      bool clear = true;
      for (std::size_t i = t + 1; i < k; ++i) {
        const long f = a[i][t] / a[t][t];
        for (std::size_t j = t; j < n; ++j) a[i][j] -= f * a[t][j];
        clear = clear && a[i][t] == 0;
      }
      for (std::size_t j = t + 1; j < n; ++j) {
        const long f = a[t][j] / a[t][t];
        for (std::size_t i = t; i < k; ++i) a[i][j] -= f * a[i][t];
        clear = clear && a[t][j] == 0;
      }
      if (clear) break;
    }
    if (std::abs(a[t][t]) != 1) return false;
  }
  return true;
}

// A basis of the masks w in Z2^n with w . v = 0 (mod 2) for every row v: a vector x lies in the
// rows' span mod 2 exactly when w . x is even for all of them.
std::vector<std::uint32_t> annihilator_mod2(const std::vector<std::vector<long>>& rows, std::size_t n) {
  std::vector<std::uint32_t> reduced;  // row echelon form, pivot = lowest set bit
  std::vector<int> pivot_of;
  for (const auto& row : rows) {
    std::uint32_t x = 0;
    for (std::size_t j = 0; j < n; ++j)
      if (row[j] & 1) x |= 1u << j;
    for (std::size_t i = 0; i < reduced.size(); ++i)
      if (x >> pivot_of[i] & 1u) x ^= reduced[i];
    if (x == 0) continue;
    const int p = std::countr_zero(x);
    for (std::uint32_t& y : reduced)  // keep it reduced: no other row has a bit at the pivot
      if (y >> p & 1u) y ^= x;
    reduced.push_back(x);
    pivot_of.push_back(p);
  }
  std::vector<std::uint32_t> out;
  for (std::size_t f = 0; f < n; ++f) {
    if (std::find(pivot_of.begin(), pivot_of.end(), static_cast<int>(f)) != pivot_of.end()) continue;
    // x_f = 1, the other free variables 0, each pivot variable solved from its row.
    std::uint32_t w = 1u << f;
    for (std::size_t i = 0; i < reduced.size(); ++i)
      if (reduced[i] >> f & 1u) w |= 1u << pivot_of[i];
    out.push_back(w);
  }
  return out;
}

// The slots of sector j of the rotation (counter-clockwise from end j to end j + 1).
std::vector<Halfedge> sector_slots(const Rotation& r, std::size_t j) {
  std::vector<Halfedge> out;
  const std::size_t e = r.ends.size();
  for (std::size_t p = r.ends[j % e]; p != r.ends[(j + 1) % e]; p = (p + 1) % r.out.size()) out.push_back(r.out[p]);
  return out;
}

// The sector of the rotation that outgoing halfedge h at the base lies in (the one counter-
// clockwise after it when h is a loop's end), or none.
std::optional<std::size_t> sector_of(const Rotation& r, Halfedge h) {
  const std::size_t e = r.ends.size();
  std::size_t p = r.out.size();
  for (std::size_t i = 0; i < r.out.size(); ++i)
    if (r.out[i] == h) p = i;
  if (e == 0 || p == r.out.size()) return std::nullopt;
  if (e == 1) return 0;
  const std::size_t n = r.out.size();
  for (std::size_t j = 0; j < e; ++j) {
    const std::size_t from = r.ends[j], to = r.ends[(j + 1) % e];
    if ((p + n - from) % n < (to + n - from) % n) return j;
  }
  return std::nullopt;
}

// Blocks every edge of the given faces.
void block_faces(const Mesh& m, const std::vector<Face>& faces, std::vector<char>& blocked) {
  for (Face f : faces)
    for (Halfedge h : m.halfedges_around_face(m.halfedge(f))) blocked[m.edge(h).idx()] = 1;
}

// Blocks every edge of the faces more than `radius` faces (across edges) from the faces around
// the walk's vertices.
void block_outside_corridor(const Mesh& m, const Loop& walk, int radius, std::vector<char>& blocked) {
  std::vector<int> d(m.number_of_faces(), -1);
  std::vector<Face> front;
  for (Halfedge e : walk)
    for (Face f : CGAL::faces_around_target(e, m))
      if (f != Mesh::null_face() && d[f.idx()] < 0) {
        d[f.idx()] = 0;
        front.push_back(f);
      }
  for (int r = 0; r < radius && !front.empty(); ++r) {
    std::vector<Face> next;
    for (Face f : front)
      for (Halfedge h : m.halfedges_around_face(m.halfedge(f))) {
        const Face g = m.face(m.opposite(h));
        if (g != Mesh::null_face() && d[g.idx()] < 0) {
          d[g.idx()] = r + 1;
          next.push_back(g);
        }
      }
    front = std::move(next);
  }
  std::vector<Face> outside;
  for (Face f : m.faces())
    if (d[f.idx()] < 0) outside.push_back(f);
  block_faces(m, outside, blocked);
}

// The search for a loop in the class asked for: its budget of states, and whether its counts
// are wide (SearchMode::wide_counts).
struct ExactSearch {
  std::size_t states = 200000;
  bool wide_counts = false;
};

// One canonical basis, preferring an initial system with the given classes. Works on the shared
// surgery; the loops it returns are tracked there (ids in `kept`), so later bases keep them up to
// date. ref_ids: the input's generator loops, tracked.
// guides (tracked, one per target class, through the base): walks the routes should follow.
HomologyBasis build(Surgery& s, Vertex base, const std::vector<std::vector<long>>& targets,
                    const std::vector<std::size_t>& ref_ids, const std::vector<std::vector<int>>& q,
                    std::vector<std::size_t>& kept, const std::vector<std::pair<Vertex, Vertex>>& keep_clear,
                    const ExactSearch& exact_search = {}, const Arrangement& arrangement = {},
                    const std::vector<std::size_t>& guides = {}) {
  const std::size_t n = targets.size();
  // Edges of the loops so far, and the edges the caller wants no loop to cross.
  auto blocked_edges = [&](const std::map<int, Loop>& sys) {
    std::vector<char> b = edges_of(s.mesh(), sys);
    for (const auto& [u, w] : keep_clear) {
      const Halfedge h = s.mesh().halfedge(u, w);
      if (h != Mesh::null_halfedge()) b[s.mesh().edge(h).idx()] = 1;
    }
    return b;
  };
  std::map<int, std::size_t> system_ids;  // letter -> tracked loop
  auto system = [&] {
    std::map<int, Loop> sys;
    for (const auto& [letter, id] : system_ids) sys[letter] = s.loop(id);
    return sys;
  };
  auto references = [&] {
    std::vector<const Loop*> refs;
    for (std::size_t id : ref_ids) refs.push_back(&s.loop(id));
    return refs;
  };
  std::size_t routed = 0;
  // 1. The initial system, loop by loop: first in the class asked for (targets[k]: meeting
  //    generator j algebraically targets[k]^T Q e_j times), else in any class that keeps the
  //    classes so far part of a Z-basis (then the loops cut the surface to one disk). Loops
  //    routed in the surface cut along earlier ones can only meet them at the base, so not
  //    every class is available.
  const auto q_inverse_t = inverse_transpose(q);
  std::vector<std::vector<long>> chosen;  // classes of the loops so far
  std::map<int, std::vector<long>> cls;   // letter -> class over the input generators
  // A class' algebraic crossings with each generator: c^T Q.
  auto crossings = [&](const std::vector<long>& c) {
    std::vector<long> v(n, 0);
    for (std::size_t j = 0; j < n; ++j)
      for (std::size_t i = 0; i < n; ++i) v[j] += c[i] * q[i][j];
    return v;
  };
  for (std::size_t k = 0; k < n; ++k) {
    const std::vector<long> want = crossings(targets[k]);
    const Accept primitive = [&](const std::vector<long>& v) {
      std::vector<std::vector<long>> rows = chosen;
      rows.push_back(times(q_inverse_t, v));
      return extends_to_basis(rows);
    };
    // The class asked for, if it still extends the loops so far (an earlier loop may have taken
    // another class, this one's even: routing it then would separate the surface).
    const bool want_extends = primitive(want);
    const Accept exact = [&](const std::vector<long>& v) { return want_extends && v == want; };
    Route route;
    bool found = false;
    // Attempts: the class asked for; an arc between two different boundary components of the
    // cut surface (never separating, so its class always extends the set); any good class
    // along one path per face; any good class over all paths; then again, subdivided.
    for (int attempt = 0; attempt < 8 && !found; ++attempt) {
      if (attempt == 4) s.subdivide();
      const auto sys = system();
      const Rotation rot = rotation(s.mesh(), base, sys);
      const auto blocked = blocked_edges(sys);
      switch (attempt % 4) {
        case 0: {
          // Bounded: where the class is not available the search would otherwise exhaust itself.
          // With an arrangement to follow, the loop leaves and reaches the base in the sectors
          // it names (the system's arrangement decides how the canonical word reads); anywhere
          // if no route in the class exists there. With a guide (a walk in the class through
          // the base), first inside ever wider corridors around it: a route that follows the
          // guide keeps the guides' mutual position, so the later loops' classes stay available
          // beside it in their sectors.
          const std::size_t budget = std::max<std::size_t>(exact_search.states, 4 * s.mesh().number_of_faces());
          std::vector<int> radii;
          if (k < guides.size()) radii = {2, 6, 16};
          radii.push_back(-1);  // anywhere
          for (const int radius : radii) {
            if (found) break;
            // Searches from starts to ends in the class; a winding route may be taken, and where
            // its passes would have to cross, those faces are kept out of the next search.
            auto search = [&](const std::vector<Halfedge>& starts, const std::vector<Halfedge>& ends, std::vector<char> b,
                              const Rotation& r, int tries) {
              for (int retry = 0; retry < tries && !found; ++retry) {
                std::vector<Face> tangled;
                found = find_route(s.mesh(), base, starts, ends, b, references(), exact, r, route,
                                   {.wide_counts = exact_search.wide_counts, .max_states = budget,
                                    .winding = arrangement.empty() ? nullptr : &tangled});
                if (tangled.empty()) break;
                block_faces(s.mesh(), tangled, b);
              }
            };
            Rotation r = rotation(s.mesh(), base, system());
            std::optional<std::size_t> so, si;
            if (k >= 1 && k - 1 < arrangement.size()) {
              auto sector_after = [&](const EndAtBase& end) -> std::optional<std::size_t> {
                for (std::size_t j = 0; j < r.ends.size(); ++j)
                  if (r.at[r.ends[j]] == std::pair<int, bool>{end.letter, end.out}) return j;
                return std::nullopt;
              };
              so = sector_after(arrangement[k - 1].first);
              si = sector_after(arrangement[k - 1].second);
              // A loop leaving and reaching the base in one sector needs two faces there.
              if (so && si && *so == *si && sector_slots(r, *so).size() < 2) {
                widen_sector(s, base, sector_slots(r, *so).front());
                r = rotation(s.mesh(), base, system());
              }
            }
            std::vector<char> b = blocked_edges(system());
            if (radius >= 0) block_outside_corridor(s.mesh(), s.loop(guides[k]), radius, b);
            if (so && si) search(sector_slots(r, *so), sector_slots(r, *si), b, r, 8);
            // Following an arrangement (the classes carried from another surface), the route
            // may wind anywhere too: a loop in a class far from the base runs out and back along
            // one corridor.
            if (!found) search(r.out, r.out, b, r, arrangement.empty() ? 1 : 8);
          }
          break;
        }
        case 1: {
          const auto components = rot.ends.empty() ? std::vector<std::vector<Halfedge>>{} : boundary_components(rot);
          for (std::size_t a = 0; a < components.size() && !found; ++a)
            for (std::size_t b = a + 1; b < components.size() && !found; ++b)
              found = find_route(s.mesh(), base, components[a], components[b], blocked, references(), primitive, rot,
                                 route, {.by_face = true});
          break;
        }
        case 2: {
          found = find_route(s.mesh(), base, rot.out, rot.out, blocked, references(), primitive, rot, route, {.by_face = true});
          // Complete for the loop's existence: a class extends the loops so far exactly when it
          // lies outside their span mod 2 (simple loops through the base, disjoint elsewhere,
          // cut the surface connected exactly then). So states need only the parities of the
          // crossings that tell it, one per mask of the span's annihilator (at most 2^(2g - k)
          // states per face, counts unbounded); the shortest such route may run out along a
          // corridor and back round a handle, so winding routes are taken where they untangle.
          std::vector<std::vector<long>> rows;
          for (const auto& c : chosen) rows.push_back(crossings(c));
          const std::vector<std::uint32_t> masks = annihilator_mod2(rows, n);
          std::vector<char> b = blocked;
          for (int retry = 0; retry < 8 && !found; ++retry) {
            std::vector<Face> tangled;
            found = find_route(s.mesh(), base, rot.out, rot.out, b, references(), primitive, rot, route,
                               {.parity_masks = masks, .winding = &tangled});
            if (tangled.empty()) break;
            block_faces(s.mesh(), tangled, b);
          }
          break;
        }
        default:
          found = find_route(s.mesh(), base, rot.out, rot.out, blocked, references(), primitive, rot, route);
      }
    }
    if (!found) throw std::runtime_error("canonical_basis: no route for initial loop " + std::to_string(k + 1));
    const Loop l = materialize(s, base, route);
    std::vector<long> v(n, 0);
    for (std::size_t j = 0; j < n; ++j) v[j] = algebraic_intersection(s.mesh(), l, s.loop(ref_ids[j]));
    const std::vector<long> c = times(q_inverse_t, v);
    chosen.push_back(c);
    cls[static_cast<int>(k + 1)] = c;
    system_ids[static_cast<int>(k + 1)] = s.track(l);
    ++routed;
  }
  // 2. Normalize the boundary word, routing every move inside the current disk.
  int next_letter = static_cast<int>(n) + 1;
  auto realize = [&](BoundaryWord bw, CutPasteMove mv) {
    Route route;
    bool found = false;
    for (int refine = 0; !found && refine < 3; ++refine) {
      if (refine > 0) {  // too coarse here: subdivide and read the corners again
        s.subdivide();
        BoundaryWord again = boundary_word(s.mesh(), rotation(s.mesh(), base, system()));
        // The same word, possibly read from another corner: shift the move's corners to match.
        const std::size_t len = bw.word.size();
        std::size_t shift = len;
        for (std::size_t r = 0; r < len && shift == len; ++r) {
          bool same = true;
          for (std::size_t i = 0; i < len && same; ++i) same = again.word[i] == bw.word[(i + r) % len];
          if (same) shift = r;
        }
        if (shift == len) throw std::logic_error("canonical_basis: subdivision changed the boundary word");
        mv.from = (mv.from + len - shift) % len;
        mv.to = (mv.to + len - shift) % len;
        bw = again;
      }
      const auto sys = system();
      const Rotation rot = rotation(s.mesh(), base, sys);
      found = find_route(s.mesh(), base, bw.corner_slots[mv.from], bw.corner_slots[mv.to], blocked_edges(sys), {},
                         Accept(), rot, route);
    }
    if (!found) throw std::runtime_error("canonical_basis: no route for a normalization move");
    std::vector<long> c(n, 0);
    for (std::size_t k = mv.from; k != mv.to; k = (k + 1) % bw.word.size()) {
      const auto& cl = cls.at(std::abs(bw.word[k]));
      for (std::size_t t = 0; t < n; ++t) c[t] += bw.word[k] > 0 ? cl[t] : -cl[t];
    }
    const Loop l = materialize(s, base, route);
    system_ids.erase(std::abs(mv.paste));
    system_ids[mv.created] = s.track(l);
    cls[mv.created] = c;
    ++routed;
    const BoundaryWord after = boundary_word(s.mesh(), rotation(s.mesh(), base, system()));
    if (!same_cyclic_word(after.word, cut_paste(bw.word, mv)))
      throw std::logic_error("canonical_basis: the routed move gave " + to_string(after.word) + ", expected " +
                             to_string(cut_paste(bw.word, mv)));
    return after;
  };
  BoundaryWord bw = boundary_word(s.mesh(), rotation(s.mesh(), base, system()));
  std::vector<std::size_t> initial_ids;
  for (const auto& [letter, id] : system_ids) initial_ids.push_back(id);
  const Word initial_word = bw.word;
  for (std::size_t guard = 0; guard <= 2 * n; ++guard) {
    CutPasteMove m1;
    int x = 0;
    if (!first_handle_move(bw.word, next_letter, m1, x)) break;
    const int d = next_letter++;
    bw = realize(bw, m1);
    bw = realize(bw, second_handle_move(bw.word, x, d, next_letter++));
  }
  if (!is_canonical(bw.word)) throw std::logic_error("canonical_basis: the word is not canonical: " + to_string(bw.word));

  // 3. Read off the handles. The counter-clockwise word has blocks x y x^-1 y^-1; read clockwise
  //    they are y x y^-1 x^-1. Take the reading in which iota(a, b) = +1 (the same for every
  //    handle: it only depends on the orientation).
  const std::size_t len = bw.word.size();
  std::size_t start = 0;
  auto blocks_from = [&](std::size_t r0) {
    for (std::size_t i = r0; i < r0 + len; i += 4) {
      const int p = bw.word[i % len], qq = bw.word[(i + 1) % len];
      if (std::abs(p) == std::abs(qq) || bw.word[(i + 2) % len] != -p || bw.word[(i + 3) % len] != -qq) return false;
    }
    return true;
  };
  while (!blocks_from(start)) ++start;
  auto oriented = [&](int letter) {
    Loop l = s.loop(system_ids.at(std::abs(letter)));
    std::vector<long> c = cls.at(std::abs(letter));
    if (letter < 0) {
      std::reverse(l.begin(), l.end());
      for (Halfedge& e : l) e = s.mesh().opposite(e);
      for (long& t : c) t = -t;
    }
    return std::pair{l, c};
  };
  auto iota = [&](const std::vector<long>& a, const std::vector<long>& b) {
    long v = 0;
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j) v += a[i] * q[i][j] * b[j];
    return v;
  };
  HomologyBasis out;
  out.routed_loops = routed;
  int reading = 0;  // +1: counter-clockwise (a, b) = (x, y); -1: clockwise (a, b) = (y, x)
  for (std::size_t i = start; i < start + len; i += 4) {
    const int x = bw.word[i % len], y = bw.word[(i + 1) % len];
    const auto [lx, cx] = oriented(x);
    const auto [ly, cy] = oriented(y);
    const long sxy = iota(cx, cy);
    const int here = sxy == 1 ? 1 : sxy == -1 ? -1 : 0;
    if (here == 0 || (reading != 0 && here != reading))
      throw std::logic_error("canonical_basis: handle with intersection " + std::to_string(sxy));
    reading = here;
    out.loops.push_back(reading == 1 ? lx : ly);
    out.loops.push_back(reading == 1 ? ly : lx);
    out.classes.push_back(reading == 1 ? cx : cy);
    out.classes.push_back(reading == 1 ? cy : cx);
  }
  out.counter_clockwise = reading == 1;
  out.initial_word = initial_word;
  kept.clear();
  for (const Loop& l : out.loops) {
    out.lengths.push_back(length(s.mesh(), l));
    kept.push_back(s.track(l));
  }
  for (const std::size_t id : initial_ids) {  // kept after the basis' own loops
    out.initial.push_back(s.loop(id));
    kept.push_back(id);
  }
  return out;
}

// Rank over Q of the chosen rows (exact: the entries are small integers, eliminated in doubles
// only as a filter would be wrong, so fractions are kept as exact long ratios via Bareiss).
std::size_t rank_of(const std::vector<std::vector<long>>& pool, const std::vector<std::size_t>& rows) {
  std::vector<std::vector<long>> a;
  for (std::size_t i : rows) a.push_back(pool[i]);
  const std::size_t cols = a.empty() ? 0 : a[0].size();
  std::size_t rank = 0;
  long prev = 1;
  for (std::size_t c = 0; c < cols && rank < a.size(); ++c) {
    std::size_t p = rank;
    while (p < a.size() && a[p][c] == 0) ++p;
    if (p == a.size()) continue;
    std::swap(a[p], a[rank]);
    for (std::size_t i = rank + 1; i < a.size(); ++i) {
      for (std::size_t j = c + 1; j < cols; ++j) a[i][j] = (a[i][j] * a[rank][c] - a[i][c] * a[rank][j]) / prev;
      a[i][c] = 0;
    }
    prev = a[rank][c];
    ++rank;
  }
  return rank;
}

long determinant(std::vector<std::vector<long>> a) {
  // Fraction-free elimination on small integer matrices (entries stay small here).
  const std::size_t n = a.size();
  if (n == 0) return 1;
  long sign = 1, prev = 1;
  for (std::size_t k = 0; k + 1 < n; ++k) {
    if (a[k][k] == 0) {
      std::size_t r = k + 1;
      while (r < n && a[r][k] == 0) ++r;
      if (r == n) return 0;
      std::swap(a[k], a[r]);
      sign = -sign;
    }
    for (std::size_t i = k + 1; i < n; ++i)
      for (std::size_t j = k + 1; j < n; ++j) a[i][j] = (a[i][j] * a[k][k] - a[i][k] * a[k][j]) / prev;
    prev = a[k][k];
  }
  return sign * a[n - 1][n - 1];
}

}  // namespace

Arrangement arrangement_at_base(const Mesh& mesh, Vertex base, const std::vector<Loop>& loops) {
  Arrangement out;
  std::map<int, Loop> system;
  for (std::size_t k = 0; k < loops.size(); ++k) {
    if (k >= 1) {
      const Rotation rot = rotation(mesh, base, system);
      auto before = [&](Halfedge h) {
        const auto j = sector_of(rot, h);
        if (!j) throw std::invalid_argument("arrangement_at_base: a loop does not start and end at the base");
        const auto [letter, is_out] = rot.at[rot.ends[*j]];
        return EndAtBase{letter, is_out};
      };
      out.push_back({before(loops[k].front()), before(mesh.opposite(loops[k].back()))});
    }
    system[static_cast<int>(k + 1)] = loops[k];
  }
  return out;
}

BasisSet canonical_bases(const Mesh& mesh, Vertex base, const BasisOptions& options) {
  if (options.count > kMaxBases)
    throw std::invalid_argument("canonical_bases: " + std::to_string(options.count) + " bases asked for, at most " + std::to_string(kMaxBases));
  const TreeCotree tc = tree_cotree(mesh, base);
  const std::size_t n = tc.generators.size();
  if (n == 0) throw std::invalid_argument("canonical_bases: genus-0 meshes have no homology basis");
  std::vector<Loop> generators;
  for (Edge e : tc.generators) generators.push_back(generator_loop(mesh, tc, e));
  const auto q = intersection_matrix(mesh, generators);
  const HomologyCoordinates h(mesh, tc);
  CoverOptions cover_options = options.cover;
  const bool with_cover = n <= 2 * static_cast<std::size_t>(kMaxCoverGenus);
  CoverSearch cover = with_cover ? shortest_loops_by_class(mesh, tc, h, cover_options) : CoverSearch{};
  // Initial classes: Z-bases among the candidates (2g of them with determinant +-1), in
  // lexicographic order of candidate ranks, so shorter loops come first.
  BasisSet result;
  result.base = base;
  result.ucs_layers = cover.layers_used;
  Surgery s(mesh);
  std::vector<std::size_t> ref_ids;
  for (const Loop& l : generators) ref_ids.push_back(s.track(l));
  std::vector<std::vector<std::size_t>> kept_ids;
  std::vector<HomologyBasis>& out = result.bases;
  std::set<std::set<std::vector<long>>> seen;
  std::vector<std::vector<long>> pool;
  for (const auto& c : cover.candidates) pool.push_back(c.homology);
  // The greedy generators' classes always form a Z-basis: the last resort when the shortest
  // candidates do not span H1 (e.g. all around the same few tubes).
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<long> e(n, 0);
    e[i] = 1;
    if (std::find(pool.begin(), pool.end(), e) == pool.end()) pool.push_back(e);
  }
  // Depth-first over sets of 2g independent pool classes in index order (shorter first); a set
  // with determinant +-1 starts a basis. Only sets using a class at index >= fresh are tried
  // (after widening, the older sets were tried already).
  // Each failed routing costs about as much as a basis: give up after a few, or after the
  // first if no basis was found before it (the surface then refuses every set alike).
  std::vector<std::size_t> pick;
  std::size_t nodes = 0, fresh = 0, failures = 0;
  std::string first_failure;
  auto gave_up = [&] { return failures >= (out.empty() ? 1u : 3u); };
  // The set of a basis' classes up to sign: bases are distinct when these are.
  auto key_of = [](const std::vector<std::vector<long>>& classes) {
    std::set<std::vector<long>> key;
    for (const auto& c : classes) {
      std::vector<long> neg = c;
      for (long& t : neg) t = -t;
      key.insert(std::min(c, neg));
    }
    return key;
  };
  auto try_pick = [&] {
    if (std::none_of(pick.begin(), pick.end(), [&](std::size_t i) { return i >= fresh; })) return;
    std::vector<std::vector<long>> sq;
    for (std::size_t i : pick) sq.push_back(pool[i]);
    if (std::abs(determinant(sq)) != 1) return;
    std::vector<std::size_t> kept;
    HomologyBasis b;
    try {
      b = build(s, base, sq, ref_ids, q, kept, options.keep_clear);
    } catch (const std::exception& e) {
      // A set of classes the routing cannot realize here (no route, or, rarely, loops whose cut
      // is not one disk): skipped, the search goes on with the next set.
      if (failures++ == 0) first_failure = e.what();
      return;
    }
    if (seen.insert(key_of(b.classes)).second) {
      out.push_back(std::move(b));
      kept_ids.push_back(kept);
    }
  };
  std::function<void(std::size_t)> search = [&](std::size_t from) {
    if (out.size() >= options.count || ++nodes > 200000 || gave_up()) return;
    if (pick.size() == n) return try_pick();
    for (std::size_t i = from; i < pool.size() && out.size() < options.count; ++i) {
      pick.push_back(i);
      if (rank_of(pool, pick) == pick.size()) search(i + 1);
      pick.pop_back();
    }
  };
  // The classes asked for first, in the arrangement asked for (a larger budget for exact routes:
  // these classes need not be among the shortest).
  if (options.preferred_classes.size() == n && std::abs(determinant(preferred_classes_of(options, h))) == 1) {
    std::vector<std::size_t> kept;
    try {
      // The walks guide the routes when they pass through the base (they were carried there).
      std::vector<std::size_t> guides;
      for (const Loop& w : options.preferred_classes)
        if (std::any_of(w.begin(), w.end(), [&](Halfedge e) { return mesh.source(e) == base; })) guides.push_back(s.track(w));
      if (guides.size() < n) guides.clear();
      HomologyBasis b = build(s, base, preferred_classes_of(options, h), ref_ids, q, kept, options.keep_clear, {.states = 4000000},
                              options.preferred_arrangement, guides);
      seen.insert(key_of(b.classes));
      out.push_back(std::move(b));
      kept_ids.push_back(kept);
    } catch (const std::exception&) {
      // not routable here: the search below still finds a basis
    }
  }
  search(0);
  // Not enough distinct bases among the shortest classes: widen the search (more sheet layers,
  // longer loops, more candidates), as the paper adds layers of the cover on demand.
  for (int widen = 0; with_cover && widen < 3 && out.size() < options.count && !gave_up(); ++widen) {
    cover_options.layers = std::min(cover_options.layers + 1, 15);
    cover_options.length_factor *= 1.5;
    cover_options.max_candidates *= 2;
    cover = shortest_loops_by_class(mesh, tc, h, cover_options);
    result.ucs_layers = cover.layers_used;
    fresh = pool.size();
    for (const auto& c : cover.candidates)
      if (std::find(pool.begin(), pool.end(), c.homology) == pool.end()) pool.push_back(c.homology);
    nodes = 0;
    search(0);
  }
  // Still short of `count`: Dehn twists of the bases found, breadth first (a_i -> a_i +- b_i and
  // b_i -> b_i +- a_i, one handle at a time, each a symplectic basis again): an endless supply of
  // further class sets, shortest first. Each is routed like the candidates' sets.
  std::size_t twisted_failures = 0;
  for (std::size_t from = 0; from < out.size() && out.size() < options.count && twisted_failures < 4 * options.count; ++from) {
    const std::vector<std::vector<long>> classes = out[from].classes;
    for (std::size_t handle = 0; 2 * handle + 1 < n && out.size() < options.count; ++handle)
      for (const auto& [which, sign] : {std::pair{0, 1}, {0, -1}, {1, 1}, {1, -1}}) {
        if (out.size() >= options.count) break;
        std::vector<std::vector<long>> twisted = classes;
        std::vector<long>& moved = twisted[2 * handle + static_cast<std::size_t>(which)];
        const std::vector<long>& along = classes[2 * handle + static_cast<std::size_t>(1 - which)];
        for (std::size_t t = 0; t < n; ++t) moved[t] += sign * along[t];
        if (seen.count(key_of(twisted))) continue;
        std::vector<std::size_t> kept;
        try {
          HomologyBasis b = build(s, base, twisted, ref_ids, q, kept, options.keep_clear, {.states = 4000000, .wide_counts = true});
          if (seen.insert(key_of(b.classes)).second) {
            out.push_back(std::move(b));
            kept_ids.push_back(kept);
          } else {
            ++twisted_failures;
          }
        } catch (const std::exception&) {
          ++twisted_failures;
        }
      }
  }
  if (out.empty() && failures > 0) throw std::runtime_error(first_failure);
  if (out.size() < options.count)
    throw std::runtime_error("canonical_bases: found " + std::to_string(out.size()) + " of " +
                             std::to_string(options.count) + " bases within the candidate search" +
                             (failures ? " (" + std::to_string(failures) + " candidate class sets could not be routed; first: " + first_failure + ")" : ""));
  // Later bases subdivided the mesh under earlier ones: take every basis's loops as they are now.
  for (std::size_t k = 0; k < out.size(); ++k) {
    const std::size_t m = out[k].loops.size();
    for (std::size_t i = 0; i < m; ++i) {
      out[k].loops[i] = s.loop(kept_ids[k][i]);
      out[k].lengths[i] = length(s.mesh(), out[k].loops[i]);
    }
    for (std::size_t i = 0; i < out[k].initial.size(); ++i) out[k].initial[i] = s.loop(kept_ids[k][m + i]);
  }
  result.mesh = s.mesh();
  result.input_location = s.locations();
  return result;
}

}  // namespace topomap::topology
