// reactdem DEM: the force and motion phase of a step in one parallel region: the motion rows
// (simd.hpp) and a barrier, the pair, bond and wall loops (each writes its own slots, without
// barriers between them), one barrier, then per particle the deterministic gather (gather.hpp)
// with the leapfrog update (integrate.cpp). The wall totals for the servos are summed after the
// region in candidate order.
#include "dem/parallel.hpp"
#include "dem/rooms.hpp"
#include "dem/simd.hpp"

namespace rd::dem {

void fill_motion_rows(DemState& s) {
  const ParticleStore& p = s.p;
  team_share_nowait(static_cast<std::int64_t>(p.size()), s.pairs.nl.offset, s.pairs.nl.block_shift, [&](std::int64_t i) {
    double* r = s.motion_rows.data() + kMotionRow * i;
    r[0] = p.x(0, i), r[1] = p.x(1, i), r[2] = p.x(2, i), r[3] = p.radius[i];
    r[4] = p.v(0, i), r[5] = p.v(1, i), r[6] = p.v(2, i), r[7] = p.mass[i];
    r[8] = p.omega(0, i), r[9] = p.omega(1, i), r[10] = p.omega(2, i), r[11] = 0.0;
  });
}

void advance_motion(DemState& s) {
  // The bond index and groups (bond_forces.cpp), where bonds, slots or blocks changed (a restored
  // state has groups_current false: it is not stored).
  if (s.bres.dirty || !s.bres.groups_current) rebuild_bond_index(s);
  const bool team = static_cast<std::int64_t>(s.p.size()) > s.params.parallel_min_items;
  int moved = 0;  // set by any particle that moved half a skin since the last rebuild
  s.motion_rows.resize(kMotionRow * s.p.size());
#pragma omp parallel if (team) shared(moved)
  {
    fill_motion_rows(s);
    team_barrier();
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
