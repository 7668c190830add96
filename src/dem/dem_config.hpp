// reactdem DEM: YAML -> DemParams and SampleSpec. All validation of DEM settings is here.
#pragma once
#include "common/config.hpp"
#include "dem/engine.hpp"
#include "dem/sample_builder.hpp"

namespace rd::dem {

/// Reads the `dem:` section (contact law, damping, time step, bonds, servo, neighbour search).
DemParams parse_dem_params(ConfigNode dem);
/// Reads the `sample:` section.
SampleSpec parse_sample_spec(ConfigNode sample);
/// Mineral by name ("quartz", "calcite", "dolomite", "hematite", "inert"); InputError otherwise.
Mineral parse_mineral(ConfigNode& node, const std::string& key, const std::string& def);

}  // namespace rd::dem
