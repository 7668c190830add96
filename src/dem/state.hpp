// reactdem DEM: the whole state of a DEM run as plain data, one struct per room. The engine
// (engine.hpp) is a facade over it; the rooms (pair_forces, parallel_bond, boundary_forces, servo,
// contact_history, spatial_sort, time_step, measure, checkpoint) are free functions over it. A
// checkpoint (checkpoint.hpp) writes every field listed here, so a resumed run equals the
// uninterrupted one bit for bit: a field added here and left out of the checkpoint fails the
// resume test (tests/physics/test_checkpoint.cpp). The exceptions are derived, and read_checkpoint
// derives them again: the skin of the last rebuild, the particle -> wall candidates index, the
// per-step wall torques and normal forces, and the pair entries' owners and the pair loop's hit
// buffer (index_pair_entries).
#pragma once
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "dem/bonds.hpp"
#include "dem/neighbor.hpp"
#include "dem/params.hpp"
#include "dem/particles.hpp"
#include "dem/walls.hpp"

namespace rd::dem {

/// Particle-particle contacts: the neighbour list and the state aligned with its entries.
struct PairState {
  NeighborList nl;
  Eigen::Matrix3Xd us, ur;         ///< tangential (m) and rolling (rad) spring history per entry
  Eigen::Matrix3Xd pf;             ///< force on the partner per entry (N; zero where not touching), for the measurements
  Eigen::Matrix3Xd xf, xtj;        ///< force (N) and torque (N m) on the partner of each cross-block entry, by its reverse slot nl.rev_pos[e] (zero where not touching)
  std::vector<std::uint8_t> touch; ///< 1 while the pair of an entry is in contact
  // Derived from the list (index_pair_entries), not stored in checkpoints:
  std::vector<std::int32_t> owner; ///< owner slot per entry
  std::vector<std::int32_t> hit;   ///< the pair loop's touching entries (within a block, with pair blocks), per thread from its first entry
  std::vector<std::int32_t> hit_cross;  ///< ... those across blocks (with pair blocks only; else empty)
  Eigen::Matrix3Xd x_ref;          ///< positions at the last rebuild (m)
  double skin = 0.0;               ///< Verlet skin of the last rebuild (m): DemState::skin() then
};

/// Contacts of the particles with one boundary: candidates (slots within the skin, slot order)
/// and the state aligned with them.
struct WallContacts {
  std::vector<std::int32_t> cand;  ///< particle slots
  Eigen::Matrix3Xd us;             ///< tangential spring history (m)
  Eigen::Matrix3Xd f;              ///< force of the particle on the wall (N); the particle feels -f
  Eigen::Matrix3Xd torque;         ///< torque of the contact on the particle (N m), this step
  std::vector<double> kn;          ///< normal stiffness, 0 where not touching (N/m)
  std::vector<double> fn;          ///< normal force on the wall, f . n (N), this step
  std::vector<std::int32_t> seg;   ///< cylinder segment of each candidate (-1 for planes)
};

/// Walls, the segmented cylinder, their contacts and the wall positions at the last rebuild.
struct BoundaryState {
  std::vector<PlanarWall> walls;
  std::optional<CylinderWall> cylinder;
  std::vector<WallContacts> wall_contacts;  ///< one per planar wall
  WallContacts cyl_contacts;
  std::vector<double> wall_ref;             ///< wall offsets n.x at the last rebuild (m)
  std::vector<double> cyl_ref;              ///< segment radii at the last rebuild (m)
  /// Particle -> wall candidates (CSR over slots, walls ascending, the cylinder last as wall
  /// index walls.size()), for the gather; derived from the candidates (index_wall_contacts).
  std::vector<std::int32_t> pw_offset, pw_wall, pw_cand;
};

/// Per-bond results of the current step, the bonds grouped by pair block and the particle -> bonds
/// index of the gather (bond_forces.cpp). With pair blocks (NeighborList::block_shift >= 0) a bond
/// whose two ends lie in one block adds its loads to both particles in the bond loop, on the
/// block's thread; the others (every bond, without blocks) are gathered per particle.
struct BondResults {
  Eigen::Matrix3Xd f, ti, tj;              ///< force on j (N), torques on i and j (N m)
  std::vector<std::uint8_t> brk;           ///< 0 intact, 1 tension, 2 shear (this step)
  std::vector<std::int32_t> pb_offset, pb_list;  ///< particle -> crossing bonds (~b when the particle is i)
  /// The store's groups: the bonds of pair block q at slots group_start[q] .. group_start[q + 1],
  /// those across blocks (every bond, without blocks) last, to group_start.back() = the bond
  /// count; empty where the store is not so grouped. rebuild_bond_index groups the store and sets
  /// it; remove_bond keeps the groups. Known when groups_current (cleared by whatever moves bonds
  /// or their particles' slots, and by every neighbour-list build, which sets the blocks);
  /// otherwise remove_bond reads it off the store, so it is a function of the state alone.
  std::vector<std::int32_t> group_start;
  bool groups_current = false;
  bool dirty = true;                       ///< bond set changed: index and result arrays rebuilt
};

/// Stable ids: slots of particle and bond ids, the next ids to hand out.
struct Identity {
  std::vector<std::int64_t> slot_of_pid;   ///< particle id -> slot, -1 once removed
  std::vector<std::int64_t> slot_of_bid;   ///< bond id -> slot, -1 once broken or removed
  std::int64_t next_pid = 0, next_bid = 0;
};

/// Clock and counters.
struct Clock {
  double t = 0.0;     ///< simulated time (s)
  double dt = 0.0;    ///< time step (s); 0 until the first step
  long step = 0;
  long rebuilds = 0;
  bool need_rebuild = true;
};

struct DemState {
  DemParams params;
  ParticleStore p;
  BondStore b;
  PairState pairs;
  BoundaryState bnd;
  BondResults bres;
  Identity ids;
  Clock clock;
  std::vector<BondEvent> events;
  std::array<long, 4> broken{};  ///< bonds gone by BreakCause
  /// Per slot, the motion rows of simd.hpp (kMotionRow doubles: x, R, v, m, omega), copied from
  /// the particle arrays at the start of every force phase (fill_motion_rows) for the pair and bond
  /// loops' gathers; derived, never stored, never read outside that phase.
  std::vector<double> motion_rows;

  double dyn_mass(Eigen::Index i) const { return p.mass[i] * params.density_scaling; }
  /// Verlet skin (m): the configured one or 0.1 x the mean radius.
  double skin() const { return params.skin > 0.0 ? params.skin : (p.size() ? 0.1 * p.radius.mean() : 0.0); }
};

}  // namespace rd::dem
