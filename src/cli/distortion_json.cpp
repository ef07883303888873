#include "cli/distortion_json.h"

#include <cmath>

namespace topomap::cli {
namespace {

const char* const kMeasures[] = {"symmetric_dirichlet", "conformal", "area"};
const char* const kStatistics[] = {"mean", "p95", "max"};

const mesh::DistortionSummary& summary(const mesh::Distortion& d, int i) {
  return i == 0 ? d.symmetric_dirichlet : i == 1 ? d.conformal : d.area;
}
double statistic(const mesh::DistortionSummary& s, int i) { return i == 0 ? s.mean : i == 1 ? s.p95 : s.max; }

nlohmann::json finite_or_null(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }

}  // namespace

nlohmann::json distortion_json(const mesh::Distortion& d) {
  nlohmann::json j;
  for (int m = 0; m < 3; ++m)
    for (int s = 0; s < 3; ++s) j[kMeasures[m]][kStatistics[s]] = finite_or_null(statistic(summary(d, m), s));
  j["triangles"] = d.triangles;
  j["collapsed_triangles"] = d.collapsed;
  j["weights"] = "source area; both surfaces scaled to unit area";
  return j;
}

bool distortion_agrees(const nlohmann::json& reported, const mesh::Distortion& recomputed, std::string& what) {
  const nlohmann::json fresh = distortion_json(recomputed);
  for (int m = 0; m < 3; ++m)
    for (int s = 0; s < 3; ++s) {
      const nlohmann::json &a = reported.at(kMeasures[m]).at(kStatistics[s]), &b = fresh[kMeasures[m]][kStatistics[s]];
      const bool same = a.is_null() || b.is_null() ? a.is_null() && b.is_null()
                                                   : std::abs(a.get<double>() - b.get<double>()) <= 1e-6 * std::max(1.0, std::abs(b.get<double>()));
      if (!same) {
        what = std::string(kMeasures[m]) + " " + kStatistics[s] + ": reported " + a.dump() + ", recomputed " + b.dump();
        return false;
      }
    }
  if (reported.at("collapsed_triangles") != fresh["collapsed_triangles"]) {
    what = "collapsed triangles: reported " + reported.at("collapsed_triangles").dump() + ", recomputed " + fresh["collapsed_triangles"].dump();
    return false;
  }
  return true;
}

}  // namespace topomap::cli
