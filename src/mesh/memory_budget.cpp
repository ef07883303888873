#include "mesh/memory_budget.h"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace topomap::mesh {

namespace {

std::optional<std::uint64_t> parse_bytes(const std::string& s) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end == s.c_str() || !(v >= 0) || v > 1e18) return std::nullopt;
  const std::string unit(end);
  const double scale = unit.empty() ? 1 : unit == "K" || unit == "k" ? 1024.0 : unit == "M" ? 1024.0 * 1024 : unit == "G" ? 1024.0 * 1024 * 1024 : -1;
  if (scale < 0) return std::nullopt;
  return static_cast<std::uint64_t>(v * scale);
}

std::optional<std::uint64_t> read_number(const char* path) {
  std::ifstream in(path);
  std::string w;
  if (!(in >> w) || w == "max") return std::nullopt;
  return parse_bytes(w);
}

}  // namespace

std::optional<std::uint64_t> memory_budget() {
  if (const char* env = std::getenv("TOPOMAP_MEMORY_BUDGET"))
    if (auto b = parse_bytes(env)) return b;
  std::optional<std::uint64_t> available;
  std::ifstream meminfo("/proc/meminfo");
  for (std::string line; std::getline(meminfo, line);)
    if (line.rfind("MemAvailable:", 0) == 0) {
      std::istringstream s(line.substr(13));
      std::uint64_t kb = 0;
      if (s >> kb) available = kb * 1024;
    }
  const auto limit = read_number("/sys/fs/cgroup/memory.max"), used = read_number("/sys/fs/cgroup/memory.current");
  if (limit) {
    const std::uint64_t room = used && *used < *limit ? *limit - *used : 0;
    available = available ? std::min(*available, room) : room;
  }
  return available;
}

std::string human_bytes(std::uint64_t bytes) {
  char buf[32];
  if (bytes >= (1ull << 30))
    std::snprintf(buf, sizeof buf, "%.1f GiB", static_cast<double>(bytes) / (1ull << 30));
  else
    std::snprintf(buf, sizeof buf, "%.0f MiB", static_cast<double>(bytes) / (1ull << 20));
  return buf;
}

}  // namespace topomap::mesh
