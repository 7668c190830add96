// reactdem DEM: YAML -> DemParams and SampleSpec. All validation of DEM settings is here.
#pragma once
#include "common/config.hpp"
#include "dem/engine.hpp"
#include "dem/sample_builder.hpp"

namespace rd::dem {

/// Reads the `dem:` section (contact law, damping, time step, bonds, servo, neighbour search).
DemParams parse_dem_params(ConfigNode dem);
/// Reads the `sample:` section; mineral names are those of the DEM's table (`dem.minerals`).
SampleSpec parse_sample_spec(ConfigNode sample, const std::vector<std::string>& minerals = default_mineral_names());
/// A mineral by name from `table` (DemParams::minerals); InputError naming the key otherwise.
MineralId parse_mineral(ConfigNode& node, const std::string& key, const std::string& def,
                        const std::vector<std::string>& table);

}  // namespace rd::dem
