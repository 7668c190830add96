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
// chunks; bench/results/dem_2026-12-18_*.md.) Every iteration writes its own slots only, so the
// result does not depend on the thread count or the schedule.
#pragma once
#include <omp.h>

#include <cstdint>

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

/// Waits for the whole team (a no-op outside a parallel region).
inline void team_barrier() {
#pragma omp barrier
}

}  // namespace rd::dem
