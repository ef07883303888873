#include "topology/homology_cover.h"

#include "topology/flat_map.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <array>
#include <limits>
#include <queue>
#include <stdexcept>
#include <unordered_map>

namespace topomap::topology {
namespace {

// A class with every coordinate in [-15, 15], packed 5 bits per coordinate (2g <= 12).
using Packed = std::uint64_t;
constexpr int kBits = 5;
constexpr long kOffset = 15;

Packed pack(const std::vector<long>& c) {
  Packed p = 0;
  for (std::size_t i = 0; i < c.size(); ++i) p |= static_cast<Packed>(c[i] + kOffset) << (kBits * i);
  return p;
}

struct StateKey {
  std::uint32_t vertex;
  Packed cls;
  friend bool operator==(const StateKey&, const StateKey&) = default;
};
struct StateHash {
  std::size_t operator()(const StateKey& k) const noexcept {
    return internal::Mix64()(k.cls ^ (static_cast<std::uint64_t>(k.vertex) * 0xC2B2AE3D27D4EB4Full));
  }
};
using StateTable = internal::FlatMap<StateKey, StateHash>;

struct State {
  double distance;
  std::uint32_t previous;  // index of the previous state, or kNoState
  Halfedge via;            // the halfedge walked to get here
  Packed cls;
  bool done = false;
};

std::vector<long> unpack(Packed p, std::size_t r) {
  std::vector<long> c(r);
  for (std::size_t i = 0; i < r; ++i) c[i] = static_cast<long>((p >> (kBits * i)) & ((1u << kBits) - 1)) - kOffset;
  return c;
}
constexpr std::uint32_t kNoState = 0xffffffffu;

double edge_length(const Mesh& m, Halfedge h) {
  return std::sqrt(CGAL::squared_distance(m.point(m.source(h)), m.point(m.target(h))));
}

}  // namespace

CoverSearch shortest_loops_by_class(const Mesh& mesh, const TreeCotree& tc, const HomologyCoordinates& h,
                                    const CoverOptions& options) {
  const std::size_t r = h.rank();
  if (r == 0) throw std::invalid_argument("shortest_loops_by_class: genus 0 has no essential loops");
  if (r > 12 || options.layers < 1 || options.layers > 15)
    throw std::invalid_argument("shortest_loops_by_class: supports genus up to 6 and 1 to 15 layers");
  double longest = 0;
  for (Edge e : tc.generators) longest = std::max(longest, length(mesh, generator_loop(mesh, tc, e)));
  const double cutoff = options.length_factor * longest;

  // Per halfedge: its length, and its cocycle weights packed as one addition on packed classes
  // (safe when every |weight| keeps fields within range: |w| <= kOffset - layers).
  std::vector<double> step_length(mesh.number_of_halfedges());
  std::vector<Packed> delta(mesh.number_of_halfedges(), 0);
  std::vector<char> safe(mesh.number_of_halfedges(), 1);
  for (Halfedge x : mesh.halfedges()) {
    step_length[x.idx()] = edge_length(mesh, x);
    const int* w = h.weight(x);
    std::int64_t d = 0;
    for (std::size_t i = 0; i < r; ++i) {
      if (std::abs(w[i]) > kOffset - options.layers) safe[x.idx()] = 0;
      d += static_cast<std::int64_t>(w[i]) * (std::int64_t{1} << (kBits * i));
    }
    delta[x.idx()] = static_cast<Packed>(d);
  }
  // Meet in the middle: Dijkstra from (base, 0) only to half the cutoff. A loop of length L in
  // class c has an edge v -> w around its midpoint; its first part reaches (v, c1) and its last
  // part, reversed, reaches (w, c2) from (base, 0), both within L / 2, with
  // c = c1 + delta(v -> w) - c2. So when a state settles, pairing it with the states already
  // settled at the other end of each of its edges gives every class's shortest loop, exactly,
  // once the search radius reaches half its length. Paths through a preimage (base, c != 0)
  // are not continued, as the loops should only meet the base at their ends.
  std::vector<State> states;
  StateTable index;
  std::vector<std::vector<std::uint32_t>> settled_at(mesh.number_of_vertices());
  using Item = std::pair<double, std::uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  const std::vector<long> zero(r, 0);
  states.push_back({0, kNoState, Halfedge(), pack(zero)});
  index.emplace({static_cast<std::uint32_t>(tc.base.idx()), pack(zero)}, 0);
  queue.push({0, 0});
  struct Best {
    double length;
    std::uint32_t first, second;  // the states (v, c1) and (w, c2)
    Halfedge middle;              // v -> w
    bool reversed;                // stored as -c: the loop is walked backwards
  };
  std::unordered_map<Packed, Best> best;  // canonical-sign primitive classes
  auto vertex_of = [&](std::uint32_t si) { return si == 0 ? tc.base : mesh.target(states[si].via); };
  // Every state nearer than `frontier` is settled, so every best loop shorter than twice it is
  // final.
  auto final_count = [&](double frontier) {
    std::size_t n = 0;
    for (const auto& [c, b] : best) n += b.length < 2 * frontier;
    return n;
  };
  CoverSearch out;
  double frontier = std::numeric_limits<double>::infinity();  // stays so if the queue runs out
  for (std::size_t pops = 0; !queue.empty(); ++pops) {
    const auto [d, si] = queue.top();
    if (d > cutoff / 2 || (pops % 512 == 0 && final_count(d) >= options.max_candidates)) {
      frontier = d;
      break;
    }
    queue.pop();
    if (states[si].done || d > states[si].distance) continue;
    states[si].done = true;
    ++out.states_explored;
    const Vertex v = vertex_of(si);
    const bool stop_here = si != 0 && v == tc.base;
    if (!stop_here) settled_at[v.idx()].push_back(si);
    const std::vector<long> c1 = unpack(states[si].cls, r);
    for (Halfedge in : mesh.halfedges_around_target(mesh.halfedge(v))) {
      const Halfedge step = mesh.opposite(in);  // v -> w
      const Vertex w = mesh.target(step);
      const double l = step_length[step.idx()];
      // Pair with the states settled at w.
      if (!stop_here)
        for (std::uint32_t sj : settled_at[w.idx()]) {
          const double total = d + l + states[sj].distance;
          if (total > cutoff) continue;
          const int* wt = h.weight(step);
          const Packed p2 = states[sj].cls;
          std::array<long, 12> c{};
          bool ok = true;
          long g = 0;
          for (std::size_t i = 0; i < r && ok; ++i) {
            c[i] = c1[i] + wt[i] - (static_cast<long>((p2 >> (kBits * i)) & 31u) - kOffset);
            ok = std::abs(c[i]) <= options.layers;
            g = std::gcd(g, std::abs(c[i]));
          }
          if (!ok || g != 1) continue;
          std::size_t first = 0;
          while (c[first] == 0) ++first;
          const bool reversed = c[first] < 0;
          Packed key = 0;
          for (std::size_t i = 0; i < r; ++i) key |= static_cast<Packed>((reversed ? -c[i] : c[i]) + kOffset) << (kBits * i);
          const auto [it, inserted] = best.try_emplace(key, Best{total, si, sj, step, reversed});
          if (!inserted && total < it->second.length) it->second = Best{total, si, sj, step, reversed};
        }
      if (stop_here) continue;
      // Advance the packed class by the step's precomputed packed weights; fields stay in
      // [0, 30], so no field borrows from or carries into its neighbour.
      const Packed here = states[si].cls;
      Packed next_cls;
      if (safe[step.idx()]) {
        next_cls = here + delta[step.idx()];
        bool inside = true;
        for (std::size_t i = 0; i < r && inside; ++i) {
          const long field = static_cast<long>((next_cls >> (kBits * i)) & 31u) - kOffset;
          inside = field >= -options.layers && field <= options.layers;
        }
        if (!inside) continue;
      } else {
        std::vector<long> c = c1;
        const int* wt = h.weight(step);
        bool inside = true;
        for (std::size_t i = 0; i < r; ++i) {
          c[i] += wt[i];
          inside = inside && std::abs(c[i]) <= options.layers;
        }
        if (!inside) continue;
        next_cls = pack(c);
      }
      const double nd = d + l;
      if (nd > cutoff / 2) continue;
      const StateKey key{static_cast<std::uint32_t>(w.idx()), next_cls};
      const auto [id, inserted] = index.emplace(key, static_cast<std::uint32_t>(states.size()));
      if (inserted) {
        states.push_back({nd, si, step, key.cls});
        queue.push({nd, id});
      } else if (!states[id].done && nd < states[id].distance) {
        states[id].distance = nd;
        states[id].previous = si;
        states[id].via = step;
        queue.push({nd, id});
      }
    }
  }
  auto path_to = [&](std::uint32_t s) {
    Loop p;
    for (; states[s].previous != kNoState; s = states[s].previous) p.push_back(states[s].via);
    std::reverse(p.begin(), p.end());
    return p;
  };
  for (const auto& [key, b] : best) {
    if (!(b.length < 2 * frontier)) continue;
    const std::vector<long> c = unpack(key, r);
    CandidateLoop cand;
    cand.loop = path_to(b.first);
    cand.loop.push_back(b.middle);
    const Loop back = path_to(b.second);
    for (auto it = back.rbegin(); it != back.rend(); ++it) cand.loop.push_back(mesh.opposite(*it));
    if (b.reversed) {
      std::reverse(cand.loop.begin(), cand.loop.end());
      for (Halfedge& x : cand.loop) x = mesh.opposite(x);
    }
    cand.homology = c;
    cand.length = b.length;
    for (long x : c) cand.layer = std::max<int>(cand.layer, static_cast<int>(std::abs(x)));
    out.candidates.push_back(std::move(cand));
  }
  std::sort(out.candidates.begin(), out.candidates.end(), [](const CandidateLoop& a, const CandidateLoop& b) {
    return a.length != b.length ? a.length < b.length : a.homology < b.homology;  // deterministic
  });
  if (out.candidates.size() > options.max_candidates) out.candidates.resize(options.max_candidates);
  for (const auto& c : out.candidates) out.layers_used = std::max(out.layers_used, c.layer);
  return out;
}

}  // namespace topomap::topology
