// reactdem DEM: the loops over particles, bonds and wall candidates on the OpenMP team.
//
// A time step opens one parallel region (forces.cpp, advance_motion); the rooms' loops inside it
// are orphaned worksharing loops that bind to that region, or run every iteration on the calling
// thread when no region is open (a sample below DemParams::parallel_min_items grains, or one
// thread). One region per step instead of one per loop: each region costs ~15 us to wake the team
// on the 2-vCPU VM, barriers inside one cost a few.
//
// schedule(static): the same thread handles the same slots in every loop over the particles of a
// step (pair loop, gather, integration) and in every step, so a particle's data stay in that
// core's cache. (With dynamic chunks the data of a chunk moved between the cores at each loop:
// 2 threads spent 1.8x the CPU time of one on the 8000-grain benchmark, 1.24x with static
// chunks: perf samples, 2026-12-18, docs/dem.md.) Every iteration writes its own slots only, so the
// result does not depend on the thread count or the schedule.
#pragma once
#include <omp.h>

#include <algorithm>
#include <cstdint>
#include <utility>
#include <vector>

namespace rd::dem {

/// Runs f(i) for i in [0, n) shared over the enclosing team, with the barrier at the end.
template <class F>
inline void team_for(std::int64_t n, F&& f) {
#pragma omp for schedule(static)
  for (std::int64_t i = 0; i < n; ++i) f(i);
}

/// As team_for, without the closing barrier: for loops whose results the next loop does not read.
template <class F>
inline void team_for_nowait(std::int64_t n, F&& f) {
#pragma omp for schedule(static) nowait
  for (std::int64_t i = 0; i < n; ++i) f(i);
}

/// The calling thread's share [lo, hi) of the slots [0, n): contiguous ranges, split so that
/// every thread gets the same count of slots plus CSR entries (`offset`, size n + 1: the neighbour
/// list's entries per owner, which set the cost of the pair loop). The same
/// offsets give the same split in every loop, so the pair loop and the integration of a slot run
/// on the same thread. A static split by slots alone left one thread 5 % more pair work
/// (8000-grain benchmark, per-thread timers): the other waited at the barrier. `block_shift` >= 0:
/// every range starts on a multiple of 2^block_shift (the pair blocks, neighbor.hpp), so a block
/// is one thread's; < 0: no blocks.
inline std::pair<std::int64_t, std::int64_t> team_share(std::int64_t n, const std::vector<std::int32_t>& offset,
                                                        int block_shift = -1) {
  const auto nt = static_cast<std::int64_t>(omp_get_num_threads()), me = static_cast<std::int64_t>(omp_get_thread_num());
  const bool csr = static_cast<std::int64_t>(offset.size()) == n + 1;
  // First slot whose cumulative weight (slots + entries before it) reaches share t / nt.
  auto start = [&](std::int64_t t) -> std::int64_t {
    if (t == 0) return 0;
    if (t == nt) return n;
    if (!csr) return n * t / nt;
    const double total = static_cast<double>(n + offset[static_cast<std::size_t>(n)]);
    const double goal = total * static_cast<double>(t) / static_cast<double>(nt);
    std::int64_t lo = 0, hi = n;  // smallest i with i + offset[i] >= goal
    while (lo < hi) {
      const std::int64_t mid = (lo + hi) / 2;
      if (static_cast<double>(mid + offset[static_cast<std::size_t>(mid)]) < goal) lo = mid + 1;
      else hi = mid;
    }
    if (block_shift <= 0) return lo;
    const std::int64_t half = std::int64_t{1} << (block_shift - 1);  // to the nearest block start
    return std::min(n, ((lo + half) >> block_shift) << block_shift);
  };
  return {start(me), start(me + 1)};
}

/// Runs f(i) for the calling thread's slots of team_share, no barrier at the end.
template <class F>
inline void team_share_nowait(std::int64_t n, const std::vector<std::int32_t>& offset, int block_shift, F&& f) {
  const auto [lo, hi] = team_share(n, offset, block_shift);
  for (std::int64_t i = lo; i < hi; ++i) f(i);
}

/// Waits for the whole team (a no-op outside a parallel region).
inline void team_barrier() {
#pragma omp barrier
}

}  // namespace rd::dem
