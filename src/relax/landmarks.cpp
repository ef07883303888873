#include "relax/landmarks.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace topomap::relax {

std::size_t choose_candidate(const std::vector<std::pair<double, double>>& error_energy) {
  double least_error = std::numeric_limits<double>::infinity();
  for (const auto& [error, energy] : error_energy)
    if (std::isfinite(energy) && std::isfinite(error)) least_error = std::min(least_error, error);
  std::size_t best = 0;
  double best_energy = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < error_energy.size(); ++i) {
    const auto& [error, energy] = error_energy[i];
    if (std::isfinite(least_error) && !(error <= least_error + kLandmarkTolerance)) continue;
    if (energy < best_energy) {
      best_energy = energy;
      best = i;
    }
  }
  return best;
}

}  // namespace topomap::relax
