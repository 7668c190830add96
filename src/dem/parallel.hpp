// reactdem DEM: the loops over particles, bonds and entries, on the OpenMP team or serially.
#pragma once
#include <omp.h>

#include <algorithm>
#include <cstdint>

namespace rd::dem {

// Below `min_items` items (DemParams::parallel_min_items) a loop runs on one thread: a parallel
// region costs more than the work. (Results do not depend on it: every loop writes its own slots.)
// The default, 2,500, measured on the 2-vCPU EPYC VM
// with passive waiting (bench_dem hertz, 5000 steps): 988 grains take 0.79 s on 1 thread and
// 1.08 s on 2 (each of the ~5 regions per step costs ~15 us to wake the team); 8000 grains 7.5 s
// and 6.4 s. The break-even of a linear fit is about 2,500 items. Fusing the step into one region
// would lower it (issue 11, later work).

/// Runs f(i) for i in [0, n): on the OpenMP team (dynamic chunks of 64: the cores of a shared
/// machine do not run at the same speed, and grains near walls have fewer neighbours) when n is
/// large, serially otherwise. Every f(i) writes its own slots only, so the result does not depend
/// on the thread count or the schedule.
template <class F>
inline void parallel_for(std::int64_t n, std::int64_t min_items, F&& f) {
  if (n > min_items) {
#pragma omp parallel for schedule(dynamic, 64)
    for (std::int64_t i = 0; i < n; ++i) f(i);
  } else {
    for (std::int64_t i = 0; i < n; ++i) f(i);
  }
}

/// As parallel_for; returns true if any f(i) returned true.
template <class F>
inline bool parallel_any(std::int64_t n, std::int64_t min_items, F&& f) {
  int any = 0;
  if (n > min_items) {
#pragma omp parallel for schedule(dynamic, 64) reduction(max : any)
    for (std::int64_t i = 0; i < n; ++i) any = std::max(any, f(i) ? 1 : 0);
  } else {
    for (std::int64_t i = 0; i < n; ++i) any = std::max(any, f(i) ? 1 : 0);
  }
  return any != 0;
}

}  // namespace rd::dem
