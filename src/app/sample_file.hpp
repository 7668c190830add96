// reactdem: a built sample saved to HDF5 and read back, so later runs (triaxial series, sweeps,
// calibrations, alteration) reuse one sample. The file holds grains (id, position, radius,
// mineral), container walls, the segmented lateral wall, bonds (particle ids, radii, strengths,
// cement), the configuration that built it and provenance.
#pragma once
#include <nlohmann/json.hpp>
#include <string>

#include "dem/engine.hpp"

namespace rd::app {

/// Writes the sample held by `engine` (atomically).
void save_sample(const dem::DemEngine& engine, const std::string& filename, const nlohmann::json& config,
                 const nlohmann::json& provenance);

/// Reads a sample into an empty engine; with `with_bonds` false the saved bonds are skipped (the
/// caller installs new ones with its own bond parameters). Returns the number of bonds read.
std::size_t load_sample(dem::DemEngine& engine, const std::string& filename, bool with_bonds);

}  // namespace rd::app
