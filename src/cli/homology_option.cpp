#include "cli/homology_option.h"

#include <nlohmann/json.hpp>

#include <cstdint>

namespace topomap::cli {

std::optional<map::Matrix> parse_homology(const std::string& text, int genus, std::string& problem) {
  // Read entry by entry: a JSON float converted to an integer could be out of range.
  map::Matrix f;
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  bool rows = j.is_array();
  for (const auto& row : j) {
    rows = rows && row.is_array();
    if (!rows) break;
    f.emplace_back();
    for (const auto& e : row) {
      rows = rows && e.is_number_integer() && (!e.is_number_unsigned() || e.get<std::uint64_t>() <= static_cast<std::uint64_t>(map::kMaxSymplecticEntry));
      if (!rows) break;
      f.back().push_back(e.get<long>());
    }
  }
  if (!rows) {
    problem = "--homology expects a JSON list of integer rows, e.g. [[1,0],[0,1]], got '" + text + "'";
    return std::nullopt;
  }
  const std::size_t n = 2 * static_cast<std::size_t>(genus);
  bool square = f.size() == n;
  for (const auto& row : f) square = square && row.size() == n;
  if (!square) {
    problem = "--homology must be " + std::to_string(n) + " x " + std::to_string(n) + " for genus " + std::to_string(genus);
    return std::nullopt;
  }
  if (!map::is_symplectic(f)) {
    problem = "--homology is not symplectic (F J F^T != J): no map of the surfaces induces it";
    return std::nullopt;
  }
  return f;
}

}  // namespace topomap::cli
