// reactdem DEM engine facade: bonded-particle DEM (Potyondy & Cundall 2004) with linear or
// Hertz-Mindlin contacts, parallel bonds, planar and segmented cylindrical walls with stress
// servos, local (Cundall) and viscous damping, density scaling, and the narrow mutation API the
// coupler needs (bond radii, particle radii, particle removal by id, relax to equilibrium under
// the boundary stresses, snapshot, checkpoint).
//
// The facade holds one DemState (state.hpp) and calls the rooms, one job each: contact laws and
// their traits (contact_laws.hpp, contact_kernel.hpp), the pair loop (pair_forces.cpp), the
// parallel-bond law (parallel_bond.cpp) and its loop (bond_forces.cpp), walls (boundary_forces.cpp)
// and servos (servo.cpp), contact history and neighbour lists (contact_history.cpp, neighbor.cpp),
// spatial sort (spatial_sort.cpp), integration (integrate.cpp), time step (time_step.cpp),
// measurements (measure.cpp), relaxation (relax.cpp) and checkpoints (checkpoint.cpp).
//
// Time integration: leapfrog (velocities at half steps), Cundall & Strack (1979) explicit scheme
// as in PFC: F(t) from x(t) and v(t - dt/2); v(t + dt/2) = v(t - dt/2) + dt (F + F_damp)/m;
// x(t + dt) = x(t) + dt v(t + dt/2); orientation q(t + dt) = exp(dt omega/2) q(t).
// Local damping (Cundall 1987; P&C 2004 eq. 1): F_damp,k = -alpha |F_k| sign(v_k) per component.
//
// Determinism: every force is computed per pair, per bond and per wall contact into its own slot,
// then gathered per particle in a fixed (stable-id) order, so results are bit-identical for any
// number of OpenMP threads.
#pragma once
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <random>
#include <vector>

#include "dem/measure.hpp"
#include "dem/params.hpp"
#include "dem/relax.hpp"
#include "dem/state.hpp"

namespace rd::dem {

/// Control of one planar wall: its mode, the servo target (Pa, compression positive) and the
/// prescribed speed along its normal (m/s, velocity mode).
struct WallControl {
  WallMode mode = WallMode::fixed;
  double target_stress = 0.0;
  double velocity = 0.0;
  bool stop = false;  ///< true: the wall's current speed is zeroed now (else a servo starts from it)
};

/// Plain arrays of the current configuration by stable id (for output and the coupler).
struct Snapshot {
  double time = 0.0;                  ///< (s)
  std::vector<std::int64_t> id;       ///< particle ids, ascending
  Eigen::Matrix3Xd x;                 ///< positions (m), by id order
  Eigen::VectorXd radius;             ///< (m)
  std::vector<MineralId> mineral;
  std::vector<std::int64_t> bond_id;  ///< bond ids, ascending
  std::vector<std::int64_t> bond_i, bond_j;  ///< particle ids of each bond (id_i < id_j)
  Eigen::VectorXd bond_radius;        ///< cement radius (m)
  std::vector<PlanarWall> walls;
  std::optional<CylinderWall> cylinder;
};

class DemEngine {
 public:
  explicit DemEngine(DemParams params);

  // ----- set-up
  /// Adds a sphere; returns its stable id. Mass and inertia follow from radius and density.
  std::int64_t add_particle(const Eigen::Vector3d& x, double radius, MineralId mineral = kDefaultGrainMineral);
  /// Adds a planar wall with its role (walls.hpp); returns its index.
  std::size_t add_wall(const PlanarWall& wall);
  void set_cylinder(const CylinderWall& cyl);
  /// Bonds every pair closer than gap_tolerance * min(Ri, Rj) (gap may be negative: overlap).
  /// Strengths are drawn from the seeded generator; cement minerals from the cement fractions or
  /// the default cement. Returns the number of bonds installed.
  std::size_t install_bonds(std::mt19937_64& rng);
  /// Adds one bond between slots a and b with the radius from the bond rule, or with the given
  /// current and initial radii (m) when they are > 0 (a bond read back from a sample file).
  /// Returns the bond's stable id.
  std::int64_t add_bond(std::size_t a, std::size_t b, MineralId cement, double sigma_c, double tau_c,
                        double radius = 0.0, double radius0 = 0.0);
  /// Velocity (m/s) and spin (rad/s) of a particle (initial conditions, prescribed motion).
  void set_velocity(std::size_t slot, const Eigen::Vector3d& v);
  void set_spin(std::size_t slot, const Eigen::Vector3d& omega);
  /// Moves a particle (m); the neighbour lists are rebuilt before the next step.
  void set_position(std::size_t slot, const Eigen::Vector3d& x);
  /// A fixed particle moves with its prescribed velocity and spin; forces do not change them.
  void set_fixed(std::size_t slot, bool fixed);
  void set_mineral(std::size_t slot, MineralId m);

  // ----- boundaries
  void set_wall_control(std::size_t wall, const WallControl& c);
  /// Rigid (zero lateral strain) or a radial servo of every segment to `target_stress` (Pa);
  /// the segment speeds are zeroed when rigid or when `stop`.
  void set_cylinder_control(bool rigid, double target_stress, bool stop = false);
  /// The lateral boundary leaves (walls with x or y roles, and the cylinder): uniaxial tests.
  void remove_lateral_boundary();
  /// Index of the wall with `role`, or -1.
  std::int64_t wall_with_role(WallRole role) const;

  // ----- running
  double time_step() const { return s_.clock.dt; }
  void set_time_step(double dt);
  /// safety * min_i min(sqrt(m_i / k_n,i), sqrt(I_i / k_r,i)) with the current contacts and bonds
  /// (each particle counted with at least 6 contacts at 1 % overlap) (s).
  double critical_time_step() const;
  void step();
  void run(long steps);
  /// Steps under the current boundary conditions (servos active) until the criterion holds
  /// (relax.hpp), or its step budget is spent.
  RelaxStats relax(const RelaxCriterion& criterion);
  /// The force-ratio-only relax (checked every 10 steps) that the sample builder's genesis stages
  /// use, in fixed containers where nothing creeps. It can pass a sample still settling under
  /// servos (docs/dem.md); everything after genesis uses relax(RelaxCriterion). Moving the builder
  /// to the full criterion changes every sample and is left for later.
  RelaxStats relax(double tolerance, long max_steps);

  // ----- coupler API (hold ids, not slots: slots change at removals and neighbour rebuilds)
  /// New cement radii (m) of the bonds with these ids; stored forces scale with the area ratio,
  /// moments with the inertia ratio (the cement that carried load is gone). A bond below
  /// removal_fraction * radius0 leaves with cause "dissolved". Returns how many left.
  std::size_t set_bond_radii(const std::vector<std::int64_t>& bond_ids, const std::vector<double>& radii);
  /// New grain radii (m) of the particles with these ids; mass and inertia follow (one rebuild).
  void set_particle_radii(const std::vector<std::int64_t>& ids, const std::vector<double>& radii);
  /// Removes the particles with these ids (their bonds leave with cause "removed"), one rebuild.
  void remove_particles(const std::vector<std::int64_t>& ids);
  /// Single-item forms (slot arguments), kept for set-up code and tests.
  /// `load_radius` in (radius, current radius]: the stored loads scale to it (P&C's s^2, s^4) and
  /// the rest of the thinning keeps its load on the smaller section (Potyondy 2007's stress
  /// corrosion; the stress then rises); otherwise the loads scale to `radius`.
  bool set_bond_radius(std::size_t bond_slot, double radius, double load_radius = -1.0);
  void set_particle_radius(std::size_t slot, double radius);
  void remove_particle(std::size_t slot);
  /// Slot of a particle id, or -1.
  std::int64_t slot_of(std::int64_t id) const;
  /// Slot of a bond id, or -1 once it broke or dissolved. Bond slots change within a step (breaks
  /// swap-and-pop; with pair blocks the bonds are regrouped by block, bond_forces.cpp): hold ids.
  std::int64_t bond_slot_of(std::int64_t bond_id) const;
  /// Plain arrays by id: positions, radii, minerals, bonds with cement radius, walls.
  Snapshot snapshot() const;

  // ----- checkpoint (checkpoint.hpp): the whole state; a resumed run equals the uninterrupted one
  std::vector<char> checkpoint() const;
  /// Replaces the whole state by a checkpoint's; InputError on a damaged or foreign buffer.
  void restore(const std::vector<char>& bytes);

  // ----- read-only views
  const ParticleStore& particles() const { return s_.p; }
  const BondStore& bonds() const { return s_.b; }
  const std::vector<PlanarWall>& walls() const { return s_.bnd.walls; }
  const CylinderWall* cylinder() const { return s_.bnd.cylinder ? &*s_.bnd.cylinder : nullptr; }
  const std::vector<BondEvent>& events() const { return s_.events; }
  const DemParams& params() const { return s_.params; }
  const DemState& state() const { return s_; }
  /// Replaces every parameter (a restored sample run with a scenario's own); state and history
  /// are kept, the time step is not changed.
  /// A mineral table other than the state's is matched by name: every grain's mineral and bond's
  /// cement takes its name's id in the new table (ModelError naming a mineral the new table lacks).
  void set_params(const DemParams& p);
  /// Replaces the contact law (e.g. frictionless during sample genesis); history is kept.
  void set_contact_law(const ContactLaw& law) { s_.params.contact = law; }
  /// Changes the mass multiplier of density scaling (-); the time step is not changed.
  void set_density_scaling(double s) { s_.params.density_scaling = s; }
  double time() const { return s_.clock.t; }
  long steps() const { return s_.clock.step; }
  long neighbor_rebuilds() const { return s_.clock.rebuilds; }
  /// Force on particle j of each bond (N), for output.
  const Eigen::Matrix3Xd& bond_forces() const { return s_.bres.f; }

  Measurements measure() const { return dem::measure(s_); }
  /// Love-Weber stress per slab along `axis` (measure.hpp slab_stresses) (Pa).
  std::vector<Eigen::Matrix3d> slab_stresses(int axis, const std::vector<double>& bounds) const {
    return dem::slab_stresses(s_, axis, bounds);
  }
  double sample_volume() const { return dem::sample_volume(s_); }
  /// Axis extents [lo, hi] of the sample along axis a (m): walls where present, else particles.
  std::pair<double, double> extent(int axis) const { return dem::extent(s_, axis); }
  double kinetic_energy() const { return dem::kinetic_energy(s_); }
  /// Elastic energy stored in contacts (normal and tangential springs) and bonds (J).
  double elastic_energy() const { return dem::elastic_energy(s_); }
  Eigen::Vector3d linear_momentum() const { return dem::linear_momentum(s_); }
  /// Angular momentum about the origin, sum of m x cross v + I omega (kg m^2/s).
  Eigen::Vector3d angular_momentum() const { return dem::angular_momentum(s_); }
  double unbalanced_ratio() const { return dem::unbalanced_ratio(s_); }
  /// Number of touching contacts and intact bonds of each particle slot (mechanical coordination).
  std::vector<int> coordination_per_particle() const { return dem::coordination_per_particle(s_); }

  /// Forces a neighbour-list rebuild before the next step.
  void invalidate_neighbors() { s_.clock.need_rebuild = true; }

 private:
  void remove_bond(std::size_t b, BreakCause cause);
  void check_slot(std::size_t slot) const;

  DemState s_;
};

}  // namespace rd::dem
