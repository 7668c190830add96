// reactdem coupler: the boundary paths under which the sample alters, and the quasi-static
// relaxation that holds them.
//   oedometric: the top platen a stress servo at sigma_v, the bottom platen fixed, zero lateral
//     strain (a rigid cylinder, or the lateral walls of a box held fixed). In a box the lateral
//     walls may first be servoed to initial_k0 * sigma_v and then fixed (Sac-Morane et al. 2024,
//     ../shared/reference/published.md); k0 = sigma_h / sigma_v from the wall forces.
//   isotropic: every wall a servo at sigma_v.
//   triaxial: the platens servos at sigma_v, the lateral boundary a servo at sigma_h.
// Relaxed (quasi-static) means: the unbalanced-force ratio below its tolerance at two
// consecutive checks, every servo within `stress_tolerance` of its target, and the kinetic energy
// no longer falling by more than a tenth between the two checks - so a state just disturbed,
// whose ratio may dip while the servos still move, does not pass.
#pragma once
#include <cstdint>

#include "dem/engine.hpp"

namespace rd::coupler {

enum class PathKind : std::uint8_t { oedometric, isotropic, triaxial };
inline constexpr const char* kPathNames[] = {"oedometric", "isotropic", "triaxial"};

struct BoundaryPath {
  PathKind kind = PathKind::oedometric;
  double sigma_v = 10e6;      ///< axial stress (Pa), compression positive
  double sigma_h = 0.0;       ///< lateral stress of the triaxial path (Pa)
  double initial_k0 = 0.0;    ///< oedometric box: lateral servo to k0 sigma_v before fixing (-); 0 = off
};

struct RelaxCriterion {
  double force_tolerance = 1e-3;   ///< unbalanced-force ratio (-)
  /// The ratio while a segmented servo cylinder is active (-): its segments keep nudging the
  /// grains, a floor measured at 2.5e-3 - 1.2e-2 on 4 x 8 segments at 1 MPa (about 500 grains).
  double force_tolerance_segmented = 1e-2;
  double stress_tolerance = 5e-3;  ///< relative servo error (-)
  long check_interval = 50;        ///< steps between checks
  long max_steps = 50000;          ///< per relax; an unconverged relax is counted and reported
};

struct RelaxStats {
  long steps = 0;
  bool converged = false;
  double unbalanced_ratio = 0.0;
  double stress_error = 0.0;  ///< largest relative servo error at the end (-)
};

/// Largest relative error |sigma / target - 1| of the servo-controlled boundaries (-).
double servo_error(const dem::DemEngine& e);

/// Puts the engine on the path (wall modes and targets) and relaxes it there. Returns the relax
/// of the consolidation (and of the k0 stage).
RelaxStats apply_path(dem::DemEngine& e, const BoundaryPath& path, const RelaxCriterion& crit);

/// Steps until the criterion holds (or max_steps).
RelaxStats relax_quasi_static(dem::DemEngine& e, const RelaxCriterion& crit);

}  // namespace rd::coupler
