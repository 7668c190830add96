// reactdem: packings read from files for the pore network, and the `reactdem permeability`
// command (the engine -> packing conversion is the coupler's, coupler/packing_sync.hpp).
#pragma once
#include <nlohmann/json.hpp>
#include <string>

#include "dem/engine.hpp"
#include "pore/builder.hpp"
#include "pore/flow.hpp"

namespace rd::app {

/// A packing from a reactdem sample file (`*.h5`) or a text packing (`x y z r` lines + box.txt).
pore::Packing load_packing(const std::string& path);

struct PermeabilityCommand {
  std::string packing;
  std::string axis = "z";
  std::string conductance = pore::BuildOptions{}.conductance;
  double pressure_drop = pore::FlowOptions{}.pressure_drop;  ///< Pa
};

/// `reactdem permeability`: permeability_m2, pores, throats, pore_volume_m3, porosity and the
/// health of the network, timings.
nlohmann::json permeability_report(const PermeabilityCommand& cmd);

/// The network's numbers every report shares (pores, throats, volumes, health).
nlohmann::json network_summary(const pore::PoreNetwork& net);

}  // namespace rd::app
