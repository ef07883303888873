#pragma once
// Timing and memory helpers shared by the benchmarks.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <optional>
#include <type_traits>
#include <utility>

namespace topomap::bench {

using Clock = std::chrono::steady_clock;

inline double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// Peak resident memory of this process so far, in MB.
inline double peak_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0;
}

// Runs f in a forked child and returns what it returned (a trivially copyable value, sent back
// through a pipe) with the child's peak resident memory in MB, or nothing if the child failed.
// Each measurement then has its own peak; a child starts from the parent's resident set.
template <class F>
auto in_child(F f) -> std::optional<std::pair<decltype(f()), double>> {
  using R = decltype(f());
  static_assert(std::is_trivially_copyable_v<R>);
  int fd[2];
  if (pipe(fd) != 0) return std::nullopt;
  const pid_t pid = fork();
  if (pid == 0) {
    close(fd[0]);
    const R r = f();
    const bool sent = write(fd[1], &r, sizeof r) == static_cast<ssize_t>(sizeof r);
    _exit(sent ? 0 : 1);
  }
  close(fd[1]);
  R r{};
  const bool got = read(fd[0], &r, sizeof r) == static_cast<ssize_t>(sizeof r);
  close(fd[0]);
  int status = 0;
  rusage u{};
  wait4(pid, &status, 0, &u);
  if (!got || !WIFEXITED(status) || WEXITSTATUS(status) != 0) return std::nullopt;
  return std::pair{r, u.ru_maxrss / 1024.0};
}

}  // namespace topomap::bench
