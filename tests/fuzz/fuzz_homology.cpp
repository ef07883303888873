// libFuzzer target: the text of `topomap map --homology` for genus 1 to 4 (the first byte).
// Any input must give a symplectic matrix of the right size or a one-line problem.
#include "cli/homology_option.h"

#include <cstddef>
#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const int genus = 1 + data[0] % 4;
  std::string problem;
  const auto f = topomap::cli::parse_homology(std::string(reinterpret_cast<const char*>(data) + 1, size - 1), genus, problem);
  if (f ? f->size() != static_cast<std::size_t>(2 * genus) || !topomap::map::is_symplectic(*f) : problem.empty()) __builtin_trap();
  return 0;
}
