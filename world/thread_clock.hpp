// The calling thread's own CPU time: what a loop costs, apart from what other threads and
// processes take from it on a shared machine.
#pragma once

#include <ctime>

namespace drm1 {

inline double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

}  // namespace drm1
