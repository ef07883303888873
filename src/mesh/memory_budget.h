#pragma once
// How much memory a run may take, so that an input too large for the machine is refused up
// front with the estimate instead of being killed by the kernel halfway through.
#include <cstdint>
#include <optional>
#include <string>

namespace topomap::mesh {

// Bytes a run may use: the environment variable TOPOMAP_MEMORY_BUDGET if set (bytes, or with a
// K, M or G suffix, powers of 1024), else the memory available now (/proc/meminfo's
// MemAvailable, capped by the cgroup's memory.max less its memory.current). nullopt if neither
// can be read (nothing is refused then).
std::optional<std::uint64_t> memory_budget();

// Peak bytes to read, validate and build a mesh of `faces` triangles (measured: 57 MB for the
// 89k faces of refined_elephant.off, about 640 bytes a face with the program's own).
inline constexpr std::uint64_t kLoadBytesPerFace = 700;

// "33.5 GiB", "120 MiB".
std::string human_bytes(std::uint64_t bytes);

}  // namespace topomap::mesh
