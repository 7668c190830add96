// reactdem: a built sample saved to HDF5 and read back, so later runs (triaxial series, sweeps,
// calibrations, alteration) reuse one sample. The file holds grains (id, position, radius,
// mineral), container walls, the segmented lateral wall, bonds (particle ids, radii, strengths,
// cement), the configuration that built it and provenance.
#pragma once
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "dem/engine.hpp"

namespace rd::app {

/// The state of a built sample that its arrays do not hold: the engine the moment before its bonds
/// were installed and the random-number generator then and after. With it (`/state` in the file) a
/// run that reads the sample continues exactly as the run that built it: velocities, spins,
/// contact history, bond forces and moments, servo state, clock, and the same random bond draw
/// for `bonds: install` (issue 12: a sweep's baseline on a shared sample differed from the same
/// scenario run alone, 5.14896 vs 5.15127 MPa peak q, from the velocities, contact history and
/// clock lost in the round trip and from bonds drawn with a fresh generator).
struct SampleState {
  std::vector<char> unbonded;  ///< engine checkpoint before install_bonds (empty: no bonds were installed)
  std::string rng_unbonded;    ///< std::mt19937_64 state then (text form)
  std::string rng_bonded;      ///< and after
};

/// Writes the sample held by `engine` (atomically); with `state`, also /state (the engine
/// checkpoints /state/bonded and /state/unbonded as bytes, the generator states as attributes).
void save_sample(const dem::DemEngine& engine, const std::string& filename, const nlohmann::json& config,
                 const nlohmann::json& provenance, const SampleState* state = nullptr);

/// The mineral table a sample file was written with (the default table for older files).
std::vector<std::string> sample_mineral_names(const std::string& filename);

/// Reads a sample into an empty engine; mineral codes are matched by name to the engine's table
/// (InputError naming a mineral it lacks); with `with_bonds` false the saved bonds are skipped (the
/// caller installs new ones with its own bond parameters). Returns the number of bonds read.
/// Where the file has /state and its image is the sample the arrays describe (arrays edited
/// after the save win), the engine is that image with the engine's own parameters, and `rng`
/// (if given) takes the generator state of the same moment.
std::size_t load_sample(dem::DemEngine& engine, const std::string& filename, bool with_bonds,
                        std::mt19937_64* rng = nullptr);

}  // namespace rd::app
