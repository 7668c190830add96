// reactdem DEM: sample builder. Radius expansion (Potyondy & Cundall 2004, section 3.1, the
// "material-genesis" procedure): particles drawn from the grain-size distribution are placed at
// random inside the container at a fraction of their size, grown in stages to the size that gives
// the target porosity (frictionless, with the container fixed, cycling to equilibrium between
// stages so that no overlap artefacts remain), then brought to the seating stress (by a common
// radius multiplier in the fixed container, or with every wall a stress servo), and bonded on
// every contact within the gap tolerance.
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <random>
#include <string>

#include "dem/engine.hpp"

namespace rd::dem {

enum class SampleShape : std::uint8_t { box, cylinder };
enum class SizeDistribution : std::uint8_t { uniform_diameter, lognormal };

struct SampleSpec {
  SampleShape shape = SampleShape::cylinder;  ///< the seed paper's specimen
  Eigen::Vector3d box = Eigen::Vector3d(0.6e-3, 0.6e-3, 1.2e-3);  ///< box edges (m)
  double diameter = 1.27e-3;          ///< cylinder diameter (m)
  double height = 2.54e-3;            ///< cylinder height (m)
  SizeDistribution distribution = SizeDistribution::uniform_diameter;
  double d_min = 50e-6, d_max = 100e-6;  ///< grain diameters (m), uniform in diameter
  double d_median = 75e-6, sigma_ln = 0.2;  ///< lognormal: median diameter (m), sigma of ln d (-)
  double porosity = 0.39;             ///< target porosity of the packing before consolidation (-)
  double seating_stress = 0.5e6;      ///< consolidation stress (Pa)
  /// true: reach the seating stress by a common radius multiplier in the fixed container (the
  /// sample keeps its dimensions and porosity); false: every wall a stress servo (it moves).
  bool seat_by_radius = false;
  double relax_tolerance = 1e-3;      ///< unbalanced-force ratio accepted at each stage (-)
  long max_steps_per_stage = 20000;
  int n_z = 10, n_theta = 12;         ///< lateral servo segments (cylinder)
  double calcite_grain_fraction = 0.0;  ///< fraction of grains made pore-filling calcite (-)
  /// Where the calcite grains go: at random, or the grains with the fewest contacts after
  /// consolidation (those sitting loose in the largest pores; ties by id).
  bool calcite_in_largest_pores = false;
};

struct BuildReport {
  std::size_t particles = 0, bonds = 0;
  double porosity_packed = 0.0;       ///< after radius expansion (-)
  double porosity_consolidated = 0.0; ///< after seating (-)
  long steps = 0;
};

/// Builds the sample into `engine` (which must be empty): particles, container walls
/// (platens "bottom"/"top" for a cylinder with a segmented lateral wall; six walls for a box),
/// consolidation, bonds. `progress(stage, fraction)` is called between stages if given.
BuildReport build_sample(DemEngine& engine, const SampleSpec& spec, std::mt19937_64& rng,
                         const std::function<void(const std::string&, double)>& progress = {});

}  // namespace rd::dem
