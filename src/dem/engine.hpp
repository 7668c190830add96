// reactdem DEM engine facade: bonded-particle DEM (Potyondy & Cundall 2004) with linear or
// Hertz-Mindlin contacts, parallel bonds, planar and segmented cylindrical walls with stress
// servos, local (Cundall) and viscous damping, density scaling, and the narrow mutation API the
// coupler needs (bond radius, particle radius, particle removal, relax to equilibrium).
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

#include "dem/bonds.hpp"
#include "dem/contact_laws.hpp"
#include "dem/neighbor.hpp"
#include "dem/particles.hpp"
#include "dem/walls.hpp"

namespace rd::dem {

/// How the bond radius follows from the particle radii.
enum class BondRadiusRule : std::uint8_t {
  mean,  ///< Rb = lambda (Ri + Rj)/2, the seed paper's eq. (1) (default)
  min,   ///< Rb = lambda min(Ri, Rj), Potyondy & Cundall (2004)
};

struct BondParams {
  double lambda = 0.5;                        ///< radius multiplier (-)
  BondRadiusRule rule = BondRadiusRule::mean;
  double E = 1e9;                             ///< bond modulus Eb (Pa); kn_bar = Eb / (Ri + Rj) (Pa/m)
  double kn_kt = 2.5;                         ///< bond stiffness ratio kN/kT (-)
  double sigma_c = 20e6;                      ///< mean tensile strength (Pa)
  double tau_c = 20e6;                        ///< mean shear strength (Pa)
  double strength_cv = 0.0;                   ///< coefficient of variation of both strengths (-), normal
  double gap_tolerance = 0.05;                ///< bond pairs with gap < tol * min(Ri, Rj) (-)
  double removal_fraction = 0.01;             ///< a bond thinner than this * radius0 is removed ("dissolved")
  /// Fraction of the candidate contacts that are bonded (-), drawn per pair; 1 = all (the seed's).
  double bonded_fraction = 1.0;
  /// Coefficient of variation of a lognormal bond section area about the rule's pi Rb^2 (-), mean
  /// kept (Sac-Morane et al. 2024 draw lognormal areas); Rb capped at min(Ri, Rj). 0 = constant.
  double area_cv = 0.0;
  Mineral cement = Mineral::calcite;          ///< default cement mineral
  /// Fractions of bonds by cement mineral (index = Mineral), drawn per bond at installation;
  /// all zero = every bond gets `cement`.
  std::array<double, 5> cement_fraction{};
};

struct DemParams {
  ContactLaw contact = LinearLaw{};
  bool limit_damping = false;     ///< true: clamp the damped normal force at >= 0 (no attraction)
  double density = 2650.0;        ///< grain density (kg/m^3)
  double wall_friction = 0.0;     ///< Coulomb friction of walls (-); 0 = frictionless platens (PFC practice)
  double local_damping = 0.7;     ///< Cundall local damping alpha (-), PFC's default 0.7
  double density_scaling = 1.0;   ///< mass multiplier for quasi-static runs (-)
  double time_step = 0.0;         ///< fixed dt (s); 0 = automatic (safety * critical)
  double time_step_safety = 0.5;  ///< fraction of the critical time step (-)
  double skin = 0.0;              ///< Verlet skin (m); 0 = 0.1 * mean radius
  double max_cells_per_particle = 8.0;
  bool sort_particles = true;     ///< reorder slots by cell at each neighbour rebuild (cache locality)
  Eigen::Vector3d gravity = Eigen::Vector3d::Zero();  ///< (m/s^2)
  ServoSettings servo;
  BondParams bond;
};

/// Whole-sample measurements (compression positive for stresses).
struct Measurements {
  double time = 0.0;                 ///< (s)
  long step = 0;
  Eigen::Matrix3d stress_contacts = Eigen::Matrix3d::Zero();  ///< Love-Weber over particles: contacts, bonds, wall contacts (Pa)
  double volume = 0.0;               ///< sample volume from the walls (m^3)
  double porosity = 0.0;             ///< 1 - solid volume / volume (-)
  double coordination = 0.0;         ///< mechanical coordination 2 (contacts + bonds, pairs) / N (-)
  long contacts = 0;                 ///< touching pairs
  double kinetic_energy = 0.0;       ///< with the dynamic (scaled) masses (J)
  double unbalanced_ratio = 0.0;     ///< mean |F_net| / mean |F_contact| (-)
  long bonds_intact = 0;
  std::array<long, 4> bonds_broken{}; ///< by BreakCause
};

struct RelaxResult {
  long steps = 0;
  double unbalanced_ratio = 0.0;
  bool converged = false;
};

class DemEngine {
 public:
  explicit DemEngine(DemParams params);

  // ----- set-up
  /// Adds a sphere; returns its stable id. Mass and inertia follow from radius and density.
  std::int64_t add_particle(const Eigen::Vector3d& x, double radius, Mineral mineral = Mineral::quartz);
  std::size_t add_wall(const PlanarWall& wall);
  void set_cylinder(const CylinderWall& cyl);
  void clear_cylinder() { cylinder_.reset(); }
  /// Bonds every pair closer than gap_tolerance * min(Ri, Rj) (gap may be negative: overlap).
  /// Strengths are drawn from the seeded generator; cement minerals from `cement_of(rng)` or the
  /// default cement. Returns the number of bonds installed.
  std::size_t install_bonds(std::mt19937_64& rng);
  /// Adds one bond between slots a and b with the radius from the bond rule, or with the given
  /// current and initial radii (m) when they are > 0 (a bond read back from a sample file).
  std::size_t add_bond(std::size_t a, std::size_t b, Mineral cement, double sigma_c, double tau_c,
                       double radius = 0.0, double radius0 = 0.0);

  // ----- running
  double time_step() const { return dt_; }
  void set_time_step(double dt);
  /// safety * min_i min(sqrt(m_i / k_t,i), sqrt(I_i / k_r,i)) with the current contacts and bonds
  /// (each particle counted with at least 6 contacts at 1 % overlap) (s).
  double critical_time_step() const;
  void step();
  void run(long steps);
  /// Steps under the current boundary conditions until the unbalanced-force ratio falls below
  /// `tolerance` (checked every 10 steps) or `max_steps` is reached.
  RelaxResult relax(double tolerance, long max_steps);

  // ----- coupler API
  /// New cement radius (m); stored force scales with the area ratio, moments with the inertia
  /// ratio (the cement that carried load is gone). Below removal_fraction * radius0 the bond is
  /// removed with cause "dissolved". Returns false if removed.
  bool set_bond_radius(std::size_t bond, double radius);
  /// New grain radius (m); mass and inertia follow. Throws ModelError for radius <= 0.
  void set_particle_radius(std::size_t slot, double radius);
  /// Removes a particle (its bonds leave with cause "removed"); the last slot moves into `slot`.
  void remove_particle(std::size_t slot);
  /// Slot of a stable id, or -1. Slots change when particles are removed and at neighbour rebuilds
  /// (particles are kept in spatial order): hold ids, not slots, across steps.
  std::int64_t slot_of(std::int64_t id) const;

  // ----- read-only views
  const ParticleStore& particles() const { return p_; }
  const BondStore& bonds() const { return b_; }
  const std::vector<PlanarWall>& walls() const { return walls_; }
  std::vector<PlanarWall>& walls_mut() { return walls_; }
  const CylinderWall* cylinder() const { return cylinder_ ? &*cylinder_ : nullptr; }
  CylinderWall* cylinder_mut() { return cylinder_ ? &*cylinder_ : nullptr; }
  const std::vector<BondEvent>& events() const { return events_; }
  const DemParams& params() const { return params_; }
  /// Replaces the contact law (e.g. frictionless during sample genesis); history is kept.
  void set_contact_law(const ContactLaw& law) { params_.contact = law; }
  /// Changes the mass multiplier of density scaling (-); the time step is not changed.
  void set_density_scaling(double s) { params_.density_scaling = s; }
  double time() const { return t_; }
  long steps() const { return step_; }
  long neighbor_rebuilds() const { return rebuilds_; }
  /// Force on the partner of each neighbour entry and on particle j of each bond (N), for output.
  const Eigen::Matrix3Xd& bond_forces() const { return bf_; }

  Measurements measure() const;
  double sample_volume() const;
  /// Axis extents [lo, hi] of the sample along axis a (m): walls where present, else particles.
  std::pair<double, double> extent(int axis) const;
  double kinetic_energy() const;
  /// Elastic energy stored in contacts (normal and tangential springs) and bonds (J).
  double elastic_energy() const;
  Eigen::Vector3d linear_momentum() const;
  /// Angular momentum about the origin, sum of m x cross v + I omega (kg m^2/s).
  Eigen::Vector3d angular_momentum() const;
  double unbalanced_ratio() const;
  /// Number of touching contacts and intact bonds of each particle slot (mechanical coordination).
  std::vector<int> coordination_per_particle() const;

  /// Forces a neighbour-list rebuild before the next step (after external edits of positions).
  void invalidate_neighbors() { need_rebuild_ = true; }
  /// Writable access for set-up code (sample builders, tests); call invalidate_neighbors() after.
  ParticleStore& particles_mut() { return p_; }

 private:
  struct HistoryKeyed {
    std::vector<std::uint64_t> pair_key;          // (id_lo << 32) | id_hi, sorted
    std::vector<Eigen::Vector3d> pair_us, pair_ur;
    std::vector<std::vector<std::pair<std::int64_t, Eigen::Vector3d>>> wall_us;  // per wall, by id
    std::vector<std::pair<std::int64_t, Eigen::Vector3d>> cyl_us;
  };
  HistoryKeyed collect_history() const;
  void rebuild(const HistoryKeyed& h);
  void sort_particles();
  void rebuild_bond_index();
  void compute_forces();
  template <class Law> void pair_forces(const Law& law);
  template <bool Rolling, class Law> void pair_forces_impl(const Law& law);
  template <class Law> void wall_forces(const Law& law);
  void bond_forces_and_breaks();
  void kick_and_drift();
  void update_walls();
  void remove_bond(std::size_t b, BreakCause cause);
  double dyn_mass(std::size_t i) const { return p_.mass[static_cast<Eigen::Index>(i)] * params_.density_scaling; }
  double bond_radius_for(double ri, double rj) const;
  double skin() const;

  DemParams params_;
  ParticleStore p_;
  BondStore b_;
  std::vector<PlanarWall> walls_;
  std::optional<CylinderWall> cylinder_;
  std::vector<BondEvent> events_;
  std::array<long, 4> broken_{};
  std::vector<std::int64_t> slot_of_id_;
  std::int64_t next_pid_ = 0, next_bid_ = 0;
  double t_ = 0.0, dt_ = 0.0;
  long step_ = 0, rebuilds_ = 0;

  // neighbour list and contact state, aligned with its entries
  NeighborList nl_;
  Eigen::Matrix3Xd us_, ur_;        // tangential / rolling history per entry (m), (rad)
  Eigen::Matrix3Xd pf_, ptj_;       // force on partner, torque on partner per entry (valid where touch_)
  std::vector<std::uint8_t> touch_; // 1 while the pair of an entry is in contact
  Eigen::Matrix3Xd x_ref_;          // positions at the last rebuild
  std::vector<double> wall_ref_;    // wall offsets at the last rebuild
  std::vector<double> cyl_ref_;
  bool need_rebuild_ = true;
  // wall candidates and their history
  std::vector<std::vector<std::int32_t>> wall_cand_;
  std::vector<Eigen::Matrix3Xd> wall_us_, wall_f_;
  std::vector<std::vector<double>> wall_kn_;
  std::vector<std::int32_t> cyl_cand_;
  Eigen::Matrix3Xd cyl_us_, cyl_f_;
  std::vector<double> cyl_kn_;
  std::vector<std::int32_t> cyl_seg_;
  // bonds: per-bond results and per-particle bond index
  Eigen::Matrix3Xd bf_, bti_, btj_;
  std::vector<std::uint8_t> bbreak_;
  std::vector<std::int32_t> pb_offset_, pb_list_;  // particle -> bonds (signed: ~b when particle is i)
  bool bonds_dirty_ = true;
};

}  // namespace rd::dem
