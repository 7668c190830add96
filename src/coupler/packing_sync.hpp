// reactdem coupler: the DEM packing handed to the pore network as plain geometry (the coupler sits
// above both, so dem and pore never see each other).
#pragma once
#include "dem/engine.hpp"
#include "pore/packing.hpp"

namespace rd::coupler {

/// Grains, bonds and walls of an engine. A cylinder becomes a prism of max(48, 4 n_theta) sides
/// circumscribing its mean segment radius between the platens; six planar walls become a box.
/// Mineral codes are dem::MineralId values with the engine's mineral table (DemParams::minerals) as names.
pore::Packing packing_from_engine(const dem::DemEngine& engine);

/// The engine's walls alone, as packing_from_engine gives them (its `box` and `region`).
struct SampleWalls {
  pore::Box box;
  pore::Region region;
};
SampleWalls walls_from_engine(const dem::DemEngine& engine);

}  // namespace rd::coupler
