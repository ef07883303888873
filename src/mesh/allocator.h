#pragma once
// Allocator tuning for the command and the benchmarks (not a library default: it changes the
// whole process). Stage after stage allocates and frees buffers of many megabytes; glibc hands
// those back to the kernel (mmap above its threshold, trimming the heap top) and the next stage
// page-faults them in again, which cost about a fifth of the 25k-vertex genus-2 map
// (map_bench: 5.5 s -> 4.5 s, most of it in the basis search). Keeping freed memory in the
// process trades that for a peak resident set about 5% higher.
namespace topomap::mesh {

// Sets glibc's mmap and trim thresholds to 1 GiB. Returns false if glibc refused.
bool keep_freed_memory();

}  // namespace topomap::mesh
