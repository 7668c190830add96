// reactdem coupler: reactive transport on a sample's pore network. The coupler sits above both the
// pore network (src/pore) and the chemistry (src/chem), so it turns one into the other's plain graph:
//   pores -> kinetic cells with their water (fluid volume x 1000 kg/m3) and the inflowing
//   solution's neighbours; throats -> water fluxes (Stokes flow at the imposed pressure drop) and
//   dispersive exchange e = rho (De + alpha |v|) A / L (v = Q / A of the throat); inlet pores
//   receive the boundary brine at their net outflow, outlet pores discharge theirs.
// The flow follows the cement: when update_bond_radii has changed the throats, update_flow solves
// the flow again and hands the new rates to the transport (the cells keep their water).
// Surfaces: each kinetic mineral can sit on the cement of bonds of one DEM cement mineral or on
// grains of one DEM grain mineral; a pore's area of it is the sum of its exposure-map entries, its
// amount the same share of each bond's ring volume (V(Rb)) or grain's volume, divided by the
// molar volume. Moles dissolved in a pore are booked to its surfaces in proportion to their areas
// (the rate is linear in the area and the pore's solution is one), so they add up per bond and
// per grain exactly.
#pragma once
#include <functional>
#include <vector>

#include "chem/batch.hpp"
#include "chem/brine.hpp"
#include "chem/transport.hpp"
#include "pore/builder.hpp"
#include "pore/flow.hpp"

namespace rd::coupler {

struct SurfaceSpec {
  std::size_t mineral = 0;   ///< index into the kinetic minerals
  bool on_bonds = true;      ///< bond cement (true) or grains (false)
  int code = 0;              ///< the packing's mineral code of that cement or grain
  double molar_volume = 0;   ///< m^3/mol
};

struct PoreSurface {
  std::size_t mineral;
  bool on_bonds;
  std::int32_t index;  ///< bond or grain index of the packing
  double area;         ///< m^2 exposed in this pore
};

struct NetworkTransport {
  pore::PoreNetwork net;
  pore::FlowResult flow;
  chem::TransportProblem problem;
  std::vector<std::vector<PoreSurface>> surfaces;  ///< per pore
  double water_kg = 0;        ///< in all pores
  double water_rate = 0;      ///< kg/s through the sample
  std::vector<double> mineral_moles0;  ///< per kinetic mineral, in the whole sample
  std::vector<SurfaceSpec> specs;      ///< the surfaces it was built with
  long tiny_pores = 0;                 ///< pores without reactions (PoreMinerals::tiny_pores)
  pore::FlowOptions flow_options;      ///< as built (its warm start is not kept)
  double dispersivity = 0, diffusion = 0;  ///< m, m^2/s
};

/// The transport graph's water fluxes (kg/s, throat flux x 1000 kg/m3), dispersive exchanges
/// e = rho (De + alpha |v|) A / L, and the boundary rates (inlet pores receive the boundary brine at
/// their net outflow, outlet pores discharge theirs) from `nt.flow` and the throats of `nt.net`;
/// sets nt.water_rate.
void transport_rates(NetworkTransport& nt);

/// After the throats changed (pore::update_bond_radii: the cement follows dissolution): the flow
/// again (warm-started from the last pressure field), the transport graph's rates, and the
/// transport's (chem::ReactiveTransport::set_rates). Returns the new permeability (m^2).
double update_flow(NetworkTransport& nt, chem::ReactiveTransport& rt);

/// Per pore: its surfaces, and per kinetic mineral the area (m^2) and the amount (mol) behind them
/// (each bond's ring volume V(Rb) or grain's volume shared by area among its pores, over Vm).
struct PoreMinerals {
  std::vector<std::vector<PoreSurface>> surfaces;
  std::vector<std::vector<double>> area, moles;
  long tiny_pores = 0;  ///< pores below kTinyPoreFraction of the mean fluid volume: no reactions
};
/// Fluid volume, as a fraction of the mean pore's, below which a pore carries no reactions (-).
inline constexpr double kTinyPoreFraction = 1e-9;
PoreMinerals pore_minerals(const pore::PoreNetwork& net, const pore::Packing& packing, const std::vector<SurfaceSpec>& specs,
                           std::size_t n_minerals);

/// After the network followed new cement radii (pore::update_bond_radii): every kinetic cell's
/// mineral amounts and areas, and the surfaces used for booking, follow it.
void refresh_minerals(NetworkTransport& nt, const pore::Packing& packing, chem::ReactiveTransport& rt);

/// Builds the network and its flow, and the transport problem: every pore a cell with the
/// `initial` solution, the kinetic minerals of `kinetics` on their surfaces (pores with none of
/// them carry no reactions), the `inlet` brine flowing in. Backward-Euler transport.
NetworkTransport assemble_network_transport(const pore::Packing& packing, const pore::BuildOptions& build,
                                            const pore::FlowOptions& flow, const chem::BatchProblem& kinetics,
                                            const std::vector<SurfaceSpec>& surfaces, const chem::Brine& initial,
                                            const chem::Brine& inlet, double dispersivity, double diffusion);

/// A pore's own initial solution, for a network rebuilt from a previous one (coupler/computed.cpp):
/// called for every pore q with its free water (kg) and its cell, whose `initial` (the `initial`
/// brine scaled to that water) and warm start it may replace. The extents' tolerance is set after
/// it, from the solution it leaves.
using PoreInitial = std::function<void(std::size_t pore, double water_kg, chem::BatchProblem& cell)>;

/// The same on a network already built (`net`, of `packing`), each pore's solution from
/// `pore_initial` when given; the tolerances are stated per kg of the `initial` brine's water.
NetworkTransport assemble_network_transport(pore::PoreNetwork net, const pore::Packing& packing,
                                            const pore::FlowOptions& flow, const chem::BatchProblem& kinetics,
                                            const std::vector<SurfaceSpec>& surfaces, const chem::Brine& initial,
                                            const chem::Brine& inlet, double dispersivity, double diffusion,
                                            const PoreInitial& pore_initial);

/// Moles dissolved per bond and per grain (mol), by kinetic mineral: [mineral][bond or grain].
struct SurfaceBooking {
  std::vector<std::vector<double>> bonds, grains;
};
/// Since the start, or since the reacted amounts `since` (per cell and reaction, as rt.reacted()).
SurfaceBooking book_dissolution(const NetworkTransport& nt, const chem::ReactiveTransport& rt, std::size_t n_bonds,
                                std::size_t n_grains, const std::vector<Eigen::VectorXd>* since = nullptr);

}  // namespace rd::coupler
