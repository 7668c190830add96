// reactdem: the transport scenario (the YAML boundary of chem/transport).
//
//   scenario: transport
//   chemistry, brine (the inflowing solution), kinetics (per cell), solver: as a batch scenario
//   initial: a brine recipe: the solution in every cell at t = 0
//   network: {kind: chain, cells: 20, length: 1 cm (per cell), water_per_cell: 1 kg}
//   transport: {time_per_shift: 60 s, shifts: 100, dispersivity: 2 mm,
//               diffusion_coefficient: 1e-9 (m2/s), correct_dispersion: true,
//               inlet_dispersion: true, split: strang | lie | source}
//   output: {plot: true}
// Outputs: summary.json (effluent plateau, breakthrough, dissolved moles per mineral, the
// mass-balance error, cost per cell-step), run.h5 (config, provenance, histories), histories/
// effluent.csv (t_s, pore_volumes, pH, <element>_molal, Ca_molal, Fe_molal, SI_<Mineral>),
// histories/profiles.csv (the cells at the end: t_s, cell, x_m, pH, <element>_molal, SI_<Mineral>,
// dissolved_<Mineral>_mol), effluent.png.
#pragma once
#include <nlohmann/json.hpp>

#include "app/chem_scenario.hpp"
#include "app/scenario.hpp"
#include "coupler/network_transport.hpp"

namespace rd::app {

/// One entry of `network.surfaces`: a kinetic phase on the bonds or grains of a DEM mineral.
struct SurfaceKey {
  std::string phase, on, dem_mineral;
  double molar_volume = 0;  ///< m^3/mol; 0 = the database's -Vm
};
/// Reads `surfaces` of a network section (at least one).
std::vector<SurfaceKey> read_surface_keys(ConfigNode& network);
/// The surfaces against a sample's mineral names and the kinetic minerals (molar volumes from the
/// database where not given); InputError naming network.surfaces otherwise.
std::vector<coupler::SurfaceSpec> resolve_surfaces(const std::vector<SurfaceKey>& keys,
                                                   const std::vector<std::string>& mineral_names, const BatchScenario& kin);

/// Validates a transport scenario without running it (reactdem run --check).
void check_transport_scenario(ConfigDocument& doc);
/// Runs a chain (column) transport scenario in memory, nothing written: its effluent table, the
/// columns of histories/effluent.csv (the diagnosis' column forward model). InputError for a
/// sample network.
io::Table chain_effluent(ConfigDocument& doc);
/// The same at another flow rate: the mean pore-water velocity `pore_velocity` (m/s) sets the time
/// per shift to network.length / pore_velocity (s), and the run takes the fewest shifts that reach
/// `t_end` (s) (at least one). The column diagnosis' condition pore_velocity_m_s.
io::Table chain_effluent(ConfigDocument& doc, double pore_velocity, double t_end);
/// Runs a transport scenario; returns the summary (also in OUT/summary.json).
nlohmann::json run_transport_scenario(const RunOptions& opt);

}  // namespace rd::app
