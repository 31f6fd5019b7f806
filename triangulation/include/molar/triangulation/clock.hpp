#pragma once
/// \file clock.hpp
/// The one clock of molar's records: wall time (steady) and the process's CPU time, which is the
/// robust figure on a shared, noisy machine.
#include <time.h>

#include <chrono>

namespace molar::triangulation {

/// CPU seconds used by this process so far (CLOCK_PROCESS_CPUTIME_ID).
inline double cpu_seconds_now() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

/// Wall-clock stopwatch that also reads CPU time.
class Stopwatch {
 public:
  Stopwatch() noexcept : wall0_(std::chrono::steady_clock::now()), cpu0_(cpu_seconds_now()) {}
  double seconds() const noexcept {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0_).count();
  }
  double cpu_seconds() const noexcept { return cpu_seconds_now() - cpu0_; }

 private:
  std::chrono::steady_clock::time_point wall0_;
  double cpu0_;
};

}  // namespace molar::triangulation
