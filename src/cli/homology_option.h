#pragma once
// The text of `topomap map --homology`: a JSON list of 2g integer rows, e.g. [[0,1],[-1,0]].
#include "map/surface_map.h"

#include <optional>
#include <string>

namespace topomap::cli {

// The matrix `text` names for a genus-g pair, or nullopt with `problem` set to one line: not a
// JSON list of integer rows, not 2g x 2g, or not symplectic (no map of the surfaces induces it).
std::optional<map::Matrix> parse_homology(const std::string& text, int genus, std::string& problem);

}  // namespace topomap::cli
