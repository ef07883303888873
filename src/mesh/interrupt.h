#pragma once
// Cooperative interruption of long computations. Code that runs for long (the stages of a map,
// every relaxation step) calls check_interrupt(); it throws Interrupted when the thread it runs
// on watches a flag that has been raised. A host that wants to stop a computation midway (the
// Python module on Ctrl-C) runs it on a thread that watches its flag (InterruptWatch) and raises
// the flag from elsewhere. Threads that watch nothing (the command line) never throw.
#include <atomic>
#include <exception>

namespace topomap::mesh {

// Thrown by check_interrupt(); not a std::runtime_error, so no "invalid input" handler takes it
// for a refusal of the input.
struct Interrupted : std::exception {
  const char* what() const noexcept override { return "interrupted"; }
};

// While alive, check_interrupt() on this thread throws once *flag is true.
class InterruptWatch {
 public:
  explicit InterruptWatch(const std::atomic<bool>* flag);
  ~InterruptWatch();
  InterruptWatch(const InterruptWatch&) = delete;
  InterruptWatch& operator=(const InterruptWatch&) = delete;

 private:
  const std::atomic<bool>* previous_;
};

// Throws Interrupted if this thread watches a raised flag.
void check_interrupt();

}  // namespace topomap::mesh
