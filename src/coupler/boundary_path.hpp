// reactdem coupler: the boundary paths under which the sample alters, and the quasi-static
// relaxation that holds them.
//   oedometric: the top platen a stress servo at sigma_v, the bottom platen fixed, zero lateral
//     strain (a rigid cylinder, or the lateral walls of a box held fixed). In a box the lateral
//     walls may first be servoed to initial_k0 * sigma_v and then fixed (Sac-Morane et al. 2024,
//     ../shared/reference/published.md); k0 = sigma_h / sigma_v from the wall forces.
//   isotropic: every wall a servo at sigma_v.
//   triaxial: the platens servos at sigma_v, the lateral boundary a servo at sigma_h.
// Relaxed (quasi-static) is DemEngine::relax's criterion (dem/relax.hpp): the force ratio and every
// servo error below their tolerances on two consecutive checks, the kinetic energy no longer falling.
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

using dem::RelaxCriterion;  // the relaxation is the DEM's (dem/relax.hpp)
using dem::RelaxStats;

/// Puts the engine on the path (wall modes and targets) and relaxes it there. Returns the relax
/// of the consolidation (and of the k0 stage).
RelaxStats apply_path(dem::DemEngine& e, const BoundaryPath& path, const RelaxCriterion& crit);

}  // namespace rd::coupler
