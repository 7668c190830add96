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
  double calcite_grain_fraction = 0.0;  ///< fraction of grains made pore-filling grains (-), calcite by default
  /// Mineral of those pore-filling grains (id in DemParams::minerals; YAML sample.pore_filling_mineral).
  MineralId pore_filling_mineral = kDefaultCementMineral;
  /// Where the calcite grains go: at random, or the grains with the fewest contacts after
  /// consolidation (those sitting loose in the largest pores; ties by id).
  bool calcite_in_largest_pores = false;
};

struct BuildReport {
  std::size_t particles = 0, bonds = 0;
  double porosity_packed = 0.0;       ///< after radius expansion (-)
  double porosity_consolidated = 0.0; ///< after seating (-)
  long steps = 0;
  long neighbor_rebuilds = 0;  ///< neighbour-list rebuilds over the whole build (the engine's count)
  /// Relaxations (the four expansion stages and the seating's last) that ended at their step cap
  /// above the tolerance (the seating's bracketing probes are capped by design), and
  /// whether the servo consolidation reached the seating stress before its cap (10 x
  /// max_steps_per_stage).
  long unconverged_relaxes = 0;
  bool consolidated = true;
};

using BuildProgress = std::function<void(const std::string&, double)>;

/// The build as a resumable sequence (a mid-build checkpoint, issue 12): start() draws and places
/// the grains, advance() runs the stages in chunks of whole relax checks, save()/load() keep where
/// it stands. A build stopped after any advance(), saved with the engine's checkpoint, restored
/// (engine.restore, then load) and advanced to the end equals the uninterrupted build bit for bit
/// (tests/physics/test_checkpoint.cpp): relaxations run in multiples of their 10-step check and
/// consolidation in its 500-step chunks, however the steps are split between calls.
class SampleBuilder {
 public:
  /// `law`: the contact law of the finished sample (the expansion runs frictionless, then puts it
  /// back), that of the engine before start().
  SampleBuilder(const SampleSpec& spec, const ContactLaw& law);
  /// Places the grains and the container into `engine` (which must be empty), drawing from `rng`.
  void start(DemEngine& engine, std::mt19937_64& rng);
  /// Runs the build on for about `steps` DEM steps (at least one relax check or consolidation
  /// chunk); true when it is complete. `progress(stage, fraction)` is called between stages.
  bool advance(DemEngine& engine, long steps, const BuildProgress& progress = {});
  const BuildReport& report() const { return rep_; }
  /// Where the build stands (not the engine: save its checkpoint beside it).
  std::vector<char> save() const;
  /// InputError naming the field when `bytes` are not a build state of this spec's kind.
  void load(const std::vector<char>& bytes);

  /// The stages, in order (the state's phase; see sample_builder.cpp).
  enum class Phase : std::uint8_t {
    expand, expand_done, seat_init, seat_init_done, seat_down, seat_down_done, seat_up, seat_up_done,
    seat_bisect, seat_bisect_done, seat_final, seat_final_done, consolidate_init, consolidate, finish, done
  };

  template <class A, class B> friend void io_build(A& a, B& b);

 private:
  struct Relax {  ///< the relaxation in progress
    bool active = false;
    double tolerance = 0.0;
    long max_steps = 0, steps = 0;
  };
  void begin_relax(long max_steps);
  void set_radii(DemEngine& engine, double factor) const;
  void step_phase(DemEngine& engine, const BuildProgress& progress);

  SampleSpec spec_;
  ContactLaw law_;
  std::vector<double> radii_;  ///< final radii (m)
  Phase phase_ = Phase::expand;
  bool started_ = false;
  int stage_ = 0, k_ = 0;      ///< expansion stage; iteration of the seating loops
  double lo_ = 1.0, hi_ = 1.0, s_lo_ = 0.0, s_hi_ = 0.0, m_ = 1.0;  ///< seating bracket (-, Pa)
  long used_ = 0;              ///< consolidation steps so far
  Relax relax_;
  BuildReport rep_;
};

/// Builds the sample into `engine` (which must be empty): particles, container walls
/// (platens "bottom"/"top" for a cylinder with a segmented lateral wall; six walls for a box),
/// consolidation, bonds. `progress(stage, fraction)` is called between stages if given.
/// (SampleBuilder, start and advance to the end.)
BuildReport build_sample(DemEngine& engine, const SampleSpec& spec, std::mt19937_64& rng,
                         const BuildProgress& progress = {});

}  // namespace rd::dem
