// reactdem DEM: the deterministic gather of one particle's force and torque. To the particle's
// sums from the pair and bond loops (pair_forces.cpp, bond_forces.cpp: its reactions as owner and,
// with pair blocks, the pair and bond loads within its block) it adds, in a fixed order: the parked
// loads of the crossing entries where it is the partner (entry order), its bonds across blocks
// (ascending bond slot; every bond without blocks), then its wall contacts
// (walls ascending, the cylinder last). No force is summed in thread order, so results are
// bit-identical for any number of threads. Called per particle by the integration
// (integrate.cpp), inside the same loop.
#pragma once
#include <Eigen/Core>

#include "dem/state.hpp"

namespace rd::dem {

/// Adds every contribution to particle i's force f (N) and torque t (N m) after its own pair sums.
[[gnu::always_inline]] inline void gather_particle(const DemState& s, std::size_t i, Eigen::Vector3d& f, Eigen::Vector3d& t) {
  const NeighborList& nl = s.pairs.nl;
  const PairState& ps = s.pairs;
  // The cross-block entries' loads, parked by reverse slot (neighbor.hpp) in entry order: one
  // forward sweep, no index. Branch-free: an entry not touching holds zero force and torque
  // (pair_forces.cpp), so every slot is added. (A touch test was a data-dependent branch per
  // entry, mispredicted about 0.4 times per particle-step each: callgrind --branch-sim.)
  for (std::int32_t r = nl.rev_offset[i]; r < nl.rev_offset[i + 1]; ++r) {
    f += ps.xf.col(r);
    t += ps.xtj.col(r);
  }
  const BondResults& br = s.bres;
  for (std::int32_t r = br.pb_offset[i]; r < br.pb_offset[i + 1]; ++r) {
    const std::int32_t code = br.pb_list[static_cast<std::size_t>(r)];
    if (code < 0) {
      f -= br.f.col(~code);
      t += br.ti.col(~code);
    } else {
      f += br.f.col(code);
      t += br.tj.col(code);
    }
  }
  const BoundaryState& bd = s.bnd;
  for (std::int32_t r = bd.pw_offset[i]; r < bd.pw_offset[i + 1]; ++r) {
    const auto w = static_cast<std::size_t>(bd.pw_wall[static_cast<std::size_t>(r)]);
    const WallContacts& wc = w < bd.wall_contacts.size() ? bd.wall_contacts[w] : bd.cyl_contacts;
    const std::int32_t c = bd.pw_cand[static_cast<std::size_t>(r)];
    if (wc.kn[static_cast<std::size_t>(c)] == 0.0) continue;
    f -= wc.f.col(c);
    t += wc.torque.col(c);
  }
}

}  // namespace rd::dem
