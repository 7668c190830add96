// reactdem DEM: run parameters, plain data. These struct defaults are the only defaults: the YAML
// reader (dem_config.cpp) passes them on, so parameters built in code and scenarios agree.
#pragma once
#include <Eigen/Core>
#include <array>
#include <cstdint>

#include "dem/contact_laws.hpp"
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
  MineralId cement = kDefaultCementMineral;   ///< default cement mineral (id in DemParams::minerals)
  /// Fractions of bonds by cement mineral (index = mineral id), drawn per bond at installation;
  /// all zero = every bond gets `cement`.
  std::array<double, kMaxMinerals> cement_fraction{};
};

struct DemParams {
  /// The mineral table: grain and cement minerals are ids into it (at most kMaxMinerals names).
  std::vector<std::string> minerals = default_mineral_names();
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
  /// Integrate the orientation quaternions (-). Spheres need no orientation for their forces and
  /// nothing in reactdem reads it, so it is off: about 80 instructions per particle-step saved.
  bool track_orientation = false;
  /// A sample of this many grains or fewer runs the whole step on one thread (-): docs/dem.md
  /// has the measurement behind the default. Results are bit-identical whatever it is (tests set
  /// 0 to run every loop on the team).
  std::int64_t parallel_min_items = 2500;
  Eigen::Vector3d gravity = Eigen::Vector3d::Zero();  ///< (m/s^2)
  ServoSettings servo;
  BondParams bond;
};

}  // namespace rd::dem
