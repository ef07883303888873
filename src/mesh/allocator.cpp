#include "mesh/allocator.h"

#include <malloc.h>

namespace topomap::mesh {

bool keep_freed_memory() {
  constexpr int kOneGiB = 1 << 30;
  const bool mmap_ok = mallopt(M_MMAP_THRESHOLD, kOneGiB) == 1;
  const bool trim_ok = mallopt(M_TRIM_THRESHOLD, kOneGiB) == 1;
  return mmap_ok && trim_ok;
}

}  // namespace topomap::mesh
