#include "topology/homology_cover.h"

#include "topology/flat_map.h"

#include <algorithm>
#include <cmath>
#include <numeric>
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

long gcd_of(const std::vector<long>& c) {
  long g = 0;
  for (long x : c) g = std::gcd(g, std::abs(x));
  return g;
}

// One of c and -c: the one whose first nonzero coordinate is positive.
bool canonical_sign(const std::vector<long>& c) {
  for (long x : c)
    if (x != 0) return x > 0;
  return false;
}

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
  std::vector<State> states;
  StateTable index;
  using Item = std::pair<double, std::uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  const std::vector<long> zero(r, 0);
  states.push_back({0, kNoState, Halfedge(), pack(zero)});
  index.emplace({static_cast<std::uint32_t>(tc.base.idx()), pack(zero)}, 0);
  queue.push({0, 0});
  CoverSearch out;
  while (!queue.empty() && out.candidates.size() < options.max_candidates) {
    const auto [d, si] = queue.top();
    queue.pop();
    if (states[si].done || d > states[si].distance) continue;
    if (d > cutoff) break;
    states[si].done = true;
    ++out.states_explored;
    const Vertex v = si == 0 ? tc.base : mesh.target(states[si].via);
    if (si != 0 && v == tc.base) {  // a preimage of the base: a loop, and the end of this branch
      const std::vector<long> c = unpack(states[si].cls, r);
      if (gcd_of(c) == 1 && canonical_sign(c)) {
        CandidateLoop cand;
        for (std::uint32_t s = si; states[s].previous != kNoState; s = states[s].previous) cand.loop.push_back(states[s].via);
        std::reverse(cand.loop.begin(), cand.loop.end());
        cand.homology = c;
        cand.length = d;
        for (long x : c) cand.layer = std::max<int>(cand.layer, static_cast<int>(std::abs(x)));
        out.layers_used = std::max(out.layers_used, cand.layer);
        out.candidates.push_back(std::move(cand));
      }
      continue;
    }
    for (Halfedge in : mesh.halfedges_around_target(mesh.halfedge(v))) {
      const Halfedge step = mesh.opposite(in);  // v -> w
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
        std::vector<long> c = unpack(here, r);
        const int* w = h.weight(step);
        bool inside = true;
        for (std::size_t i = 0; i < r; ++i) {
          c[i] += w[i];
          inside = inside && std::abs(c[i]) <= options.layers;
        }
        if (!inside) continue;
        next_cls = pack(c);
      }
      const double nd = d + step_length[step.idx()];
      if (nd > cutoff) continue;
      const StateKey key{static_cast<std::uint32_t>(mesh.target(step).idx()), next_cls};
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
  return out;
}

}  // namespace topomap::topology
