// reactdem DEM: the rooms of one time step, free functions over the DemState, called by the
// engine facade in this order: (rebuild_contacts when needed), follow_platens, advance_motion
// (one parallel region: pair_forces, bond_forces, boundary_forces, then per particle the gather
// and integrate; sum_boundary_forces after it), update_servos, then the broken bonds leave.
// Internal to src/dem: outside code uses DemEngine.
#pragma once
#include <cstdint>
#include <utility>
#include <vector>

#include "dem/state.hpp"

namespace rd::dem {

/// Contact history keyed by stable ids, carried across a neighbour rebuild (contact_history.cpp).
struct HistoryKeyed {
  std::vector<std::uint64_t> pair_key;          ///< pair_key(id_lo, id_hi), sorted
  std::vector<Eigen::Vector3d> pair_us, pair_ur;
  std::vector<std::vector<std::pair<std::int64_t, Eigen::Vector3d>>> wall_us;  ///< per wall, by id
  std::vector<std::pair<std::int64_t, Eigen::Vector3d>> cyl_us;
};
HistoryKeyed collect_history(const DemState& s);
/// Re-sorts the particles (spatial_sort), rebuilds the neighbour list and the wall candidates,
/// and puts the history back on the pairs and wall contacts that survive.
void rebuild_contacts(DemState& s, const HistoryKeyed& h);
/// After a checkpoint is read: zeroes the forces of entries not touching (the gather adds every
/// entry; checkpoints of format 2 written before 2026-12-18 kept a lost contact's last force there).
void clear_untouched_entries(DemState& s);
/// Sizes the pair entries' derived arrays from the neighbour list: the owner of every entry and
/// the pair loop's hit buffer; after every rebuild and checkpoint read.
void index_pair_entries(PairState& ps);
/// Reorders the particle slots by cell (z-major), ties by id; remaps the bonds (spatial_sort.cpp).
void sort_particles(DemState& s);

/// The particle -> bonds index of the gather and the per-bond result arrays (bond_forces.cpp).
void rebuild_bond_index(DemState& s);
/// Copies the calling thread's slots of team_share into s.motion_rows (sized before the parallel
/// region); the pair and bond loops read every slot's row after the barrier that follows.
void fill_motion_rows(DemState& s);
/// Particle-particle contact forces: the partner's force and torque into the per-entry slots,
/// each particle's own sums (from its weight) into its row.
void pair_forces(DemState& s);
/// Parallel-bond forces into the per-bond slots; marks the bonds that break this step.
void bond_forces(DemState& s);
/// Planar wall and cylinder contact forces per candidate (boundary_forces.cpp).
void boundary_forces(DemState& s);
/// The wall forces and stiffnesses (N, N/m) of the step, summed in candidate order.
void sum_boundary_forces(DemState& s);
/// The particle -> wall candidates index of the gather and the per-candidate result arrays;
/// called after every rebuild of the candidates and after a checkpoint is read.
void index_wall_contacts(DemState& s);
/// The force and motion phase of a step in one parallel region: pairs, bonds and walls, then each
/// particle's gather and leapfrog update; the wall totals after it (forces.cpp).
void advance_motion(DemState& s);
/// Per particle: the gather (gather.hpp), then the leapfrog kick and drift with local damping;
/// sets `moved` when a particle moved half a skin since the last rebuild (integrate.cpp). Inside
/// advance_motion's region; `moved` is shared by the team.
void integrate(DemState& s, int& moved);
/// The cylinder segments span the platens (servo.cpp).
void follow_platens(DemState& s);
/// Wall stresses, servo velocities and the wall motion of the step (servo.cpp).
void update_servos(DemState& s);
/// Removes bond `b` with `cause` (swap-and-pop), records the event (bond_forces.cpp).
void remove_bond(DemState& s, std::size_t b, BreakCause cause);

}  // namespace rd::dem
