#include "app/pore_bridge.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>

#include "app/sample_file.hpp"
#include "coupler/packing_sync.hpp"
#include "common/error.hpp"

namespace rd::app {

pore::Packing load_packing(const std::string& path) {
  if (path.size() > 3 && (path.ends_with(".h5") || path.ends_with(".hdf5"))) {
    dem::DemParams p;
    p.minerals = sample_mineral_names(path);  // the packing keeps the file's mineral names
    dem::DemEngine e{p};
    load_sample(e, path, true);
    return coupler::packing_from_engine(e);
  }
  return pore::read_text_packing(path);
}

nlohmann::json network_summary(const pore::PoreNetwork& net) {
  const auto& h = net.health;
  nlohmann::json j;
  j["pores"] = net.pores();
  j["throats"] = net.throats();
  j["pore_volume_m3"] = h.pore_volume;
  j["sample_volume_m3"] = h.sample_volume;
  j["porosity"] = net.porosity();
  j["conductance_model"] = net.conductance_model;
  j["health"] = {{"volume_closure", h.volume_closure},     {"solid_closure", h.solid_closure},
                 {"hidden_grains", h.hidden_grains},       {"bonds_not_edges", h.bonds_not_edges},
                 {"bonds_clamped", h.bonds_clamped},       {"wall_overlaps", h.wall_overlaps},
                 {"wall_overlaps_not_edges", h.wall_overlaps_not_edges}, {"nonpositive_pores", h.nonpositive_pores},
                 {"negative_wetted_areas", h.negative_wetted}, {"isolated_pores", h.isolated_pores},
                 {"merged_cells", h.merged_cells},         {"small_cells_merged", h.small_cells_merged},
                 {"sliver_cells", h.sliver_cells},         {"facets_closed", h.facets_closed},
                 {"problems", h.problems()}};
  return j;
}

nlohmann::json permeability_report(const PermeabilityCommand& cmd) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  const pore::Packing p = load_packing(cmd.packing);
  const auto t1 = clock::now();
  pore::BuildOptions bo;
  bo.conductance = cmd.conductance;
  const pore::PoreNetwork net = pore::build_network(p, bo);
  const auto t2 = clock::now();
  pore::FlowOptions fo;
  if (cmd.axis == "x") fo.axis = 0;
  else if (cmd.axis == "y") fo.axis = 1;
  else if (cmd.axis == "z") fo.axis = 2;
  else throw InputError(fmt::format("--axis '{}': expected x, y or z", cmd.axis));
  fo.pressure_drop = cmd.pressure_drop;
  const pore::FlowResult f = pore::solve_flow(net, fo);
  const auto t3 = clock::now();
  nlohmann::json j = network_summary(net);
  j["packing"] = cmd.packing;
  j["grains"] = p.grains();
  j["bonds"] = p.bonds();
  j["axis"] = cmd.axis;
  j["permeability_m2"] = f.permeability;
  j["permeability_layers_m2"] = f.permeability_layers;
  j["length_convention"] = "walls (distance between the inlet and outlet walls; pressures imposed in the pores that touch them)";
  j["flow_rate_m3_s"] = f.flow_rate;
  j["pressure_drop_Pa"] = cmd.pressure_drop;
  j["viscosity_Pa_s"] = net.viscosity;
  j["inlet_pores"] = f.inlet_pores;
  j["outlet_pores"] = f.outlet_pores;
  j["unconnected_pores"] = f.unconnected_pores;
  j["cg_iterations"] = f.iterations;
  auto s = [](clock::duration d) { return std::chrono::duration<double>(d).count(); };
  j["time_s"] = {{"read", s(t1 - t0)}, {"extraction", s(t2 - t1)}, {"flow", s(t3 - t2)}};
  return j;
}

}  // namespace rd::app
