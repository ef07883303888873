#pragma once
// Shared pieces of the randomized test suites: the run's seed (random, printed, and taken from
// TOPOMAP_SEED to repeat a run) and a named pair of planar triangulations for data-driven cases.
#include "exact/planar_triangulation.h"

#include <cstdint>
#include <cstdlib>
#include <functional>
#include <iostream>
#include <random>
#include <string>
#include <utility>

namespace topomap::fixtures {

inline std::uint32_t run_seed() {
  static const std::uint32_t seed = [] {
    const char* env = std::getenv("TOPOMAP_SEED");
    const std::uint32_t s = env ? static_cast<std::uint32_t>(std::stoul(env)) : std::random_device{}();
    std::cout << "seed " << s << " (set TOPOMAP_SEED=" << s << " to repeat)\n";
    return s;
  }();
  return seed;
}

struct PairCase {
  const char* name;
  std::function<std::pair<exact::PlanarTriangulation, exact::PlanarTriangulation>()> make;
  int exponent = 0;  // optional: scale both by 2^exponent where a test supports it
};
inline std::ostream& operator<<(std::ostream& o, const PairCase& c) { return o << c.name; }

}  // namespace topomap::fixtures
