// reactdem DEM: the force and motion phase of a step in one parallel region: the pair, bond and
// wall loops (each writes its own slots, without barriers between them), one barrier, then per
// particle the deterministic gather (gather.hpp) with the leapfrog update (integrate.cpp). The
// wall totals for the servos are summed after the region in candidate order.
#include "dem/parallel.hpp"
#include "dem/rooms.hpp"

namespace rd::dem {

void advance_motion(DemState& s) {
  if (s.bres.dirty) rebuild_bond_index(s);
  const bool team = static_cast<std::int64_t>(s.p.size()) > s.params.parallel_min_items;
  int moved = 0;  // set by any particle that moved half a skin since the last rebuild
#pragma omp parallel if (team) shared(moved)
  {
    pair_forces(s);
    bond_forces(s);
    boundary_forces(s);
    team_barrier();
    integrate(s, moved);
  }
  sum_boundary_forces(s);
  if (moved) s.clock.need_rebuild = true;
}

}  // namespace rd::dem
