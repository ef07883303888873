#include "mesh/interrupt.h"

namespace topomap::mesh {

namespace {
thread_local const std::atomic<bool>* watched = nullptr;
}

InterruptWatch::InterruptWatch(const std::atomic<bool>* flag) : previous_(watched) { watched = flag; }
InterruptWatch::~InterruptWatch() { watched = previous_; }

void check_interrupt() {
  if (watched && watched->load(std::memory_order_relaxed)) throw Interrupted();
}

}  // namespace topomap::mesh
