#include "coupler/network_transport.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "common/error.hpp"

namespace rd::coupler {

namespace {
constexpr double kExtentResolution = 1e-14;  // finest absolute tolerance of a pore's extents, per mol of what they draw on
}

PoreMinerals pore_minerals(const pore::PoreNetwork& net, const pore::Packing& p, const std::vector<SurfaceSpec>& specs,
                           std::size_t n_minerals) {
  const std::size_t np = net.pores();
  PoreMinerals pm;
  pm.surfaces.assign(np, {});
  pm.area.assign(np, std::vector<double>(n_minerals, 0.0));
  pm.moles.assign(np, std::vector<double>(n_minerals, 0.0));
  Eigen::VectorXd grain_volume(static_cast<Eigen::Index>(p.grains()));
  for (Eigen::Index k = 0; k < grain_volume.size(); ++k) grain_volume[k] = 4.0 / 3.0 * std::numbers::pi * std::pow(p.radius[k], 3);
  auto code_of_bond = [&](std::int32_t b) { return p.bond_mineral.empty() ? 0 : p.bond_mineral[static_cast<std::size_t>(b)]; };
  auto code_of_grain = [&](std::int32_t i) { return p.grain_mineral.empty() ? 0 : p.grain_mineral[static_cast<std::size_t>(i)]; };
  std::vector<double> grain_area_total(p.grains(), 0.0);
  for (std::size_t q = 0; q < np; ++q)
    for (auto k = net.pore_grain.offset[q]; k < net.pore_grain.offset[q + 1]; ++k)
      grain_area_total[static_cast<std::size_t>(net.pore_grain.index[static_cast<std::size_t>(k)])] += net.pore_grain.value[static_cast<std::size_t>(k)];
  // Pores with (almost) no fluid - slivers the merging left, a 1e-30 m3 pore met on a cylinder's
  // prism - would make a kinetic cell of 1e-25 mol of water that CVODE cannot integrate; they carry
  // no reactions (their share of a surface, ~1e-12 of it, is not dissolved) and are counted.
  double mean_volume = 0.0;
  for (std::size_t q = 0; q < np; ++q) mean_volume += net.volume[static_cast<Eigen::Index>(q)];
  mean_volume /= static_cast<double>(std::max<std::size_t>(np, 1));
  for (std::size_t q = 0; q < np; ++q) {
    std::vector<double>& area = pm.area[q];
    std::vector<double>& moles = pm.moles[q];
    if (net.volume[static_cast<Eigen::Index>(q)] < kTinyPoreFraction * mean_volume) {
      ++pm.tiny_pores;
      continue;
    }
    for (const auto& s : specs) {
      const auto& csr = s.on_bonds ? net.pore_bond : net.pore_grain;
      for (auto k = csr.offset[q]; k < csr.offset[q + 1]; ++k) {
        const std::int32_t idx = csr.index[static_cast<std::size_t>(k)];
        const double a = csr.value[static_cast<std::size_t>(k)];
        if (a <= 0 || (s.on_bonds ? code_of_bond(idx) : code_of_grain(idx)) != s.code) continue;
        const double total = s.on_bonds ? net.bond_ring_area[idx] : grain_area_total[static_cast<std::size_t>(idx)];
        const double volume = s.on_bonds ? net.bond_ring_volume[idx] : grain_volume[idx];
        if (volume <= 0 || total <= 0) continue;  // a dissolved bond or a removed grain (radius 0)
        pm.surfaces[q].push_back({s.mineral, s.on_bonds, idx, a});
        area[s.mineral] += a;
        moles[s.mineral] += (a / total) * volume / s.molar_volume;
      }
    }
  }
  return pm;
}

void refresh_minerals(NetworkTransport& nt, const pore::Packing& p, chem::ReactiveTransport& rt) {
  const std::size_t nm = nt.mineral_moles0.size();
  const PoreMinerals pm = pore_minerals(nt.net, p, nt.specs, nm);
  nt.surfaces = pm.surfaces;
  for (std::size_t q = 0; q < nt.net.pores(); ++q)
    for (std::size_t m = 0; m < nm; ++m) rt.cell(q).set_mineral(m, pm.moles[q][m], pm.area[q][m]);
}

void transport_rates(NetworkTransport& nt) {
  const auto& net = nt.net;
  const std::size_t np = net.pores();
  chem::TransportGraph& g = nt.problem.graph;
  const auto n_throats = static_cast<Eigen::Index>(net.throats());
  g.flow = kWaterDensity * nt.flow.throat_flux;
  g.exchange.resize(n_throats);
  for (Eigen::Index t = 0; t < n_throats; ++t) {
    const double A = net.throat_area[t], L = net.throat_length[t];
    const double v = A > 0 ? std::abs(nt.flow.throat_flux[t]) / A : 0.0;
    g.exchange[t] = (A > 0 && L > 0) ? kWaterDensity * (nt.diffusion + nt.dispersivity * v) * A / L : 0.0;
  }
  std::vector<double> net_out(np, 0.0);
  for (std::size_t t = 0; t < net.throats(); ++t) {
    const double f = g.flow[static_cast<Eigen::Index>(t)];
    net_out[static_cast<std::size_t>(net.throat_a[t])] += f;
    net_out[static_cast<std::size_t>(net.throat_b[t])] -= f;
  }
  g.inflow.clear();
  g.outflow.clear();
  nt.water_rate = 0.0;
  for (std::size_t q = 0; q < np; ++q) {
    if (nt.flow.boundary[q] == 1 && net_out[q] > 0) {
      g.inflow.emplace_back(static_cast<int>(q), net_out[q]);
      nt.water_rate += net_out[q];
    }
    if (nt.flow.boundary[q] == 2 && net_out[q] < 0) g.outflow.emplace_back(static_cast<int>(q), -net_out[q]);
  }
}

double update_flow(NetworkTransport& nt, chem::ReactiveTransport& rt) {
  pore::FlowOptions fo = nt.flow_options;
  const Eigen::VectorXd previous = nt.flow.pressure;
  fo.initial = &previous;
  nt.flow = pore::solve_flow(nt.net, fo);
  transport_rates(nt);
  if (nt.water_rate <= 0) throw ModelError("the pore network carries no flow from the inlet to the outlet any more (cement closed it)");
  rt.set_rates(nt.problem.graph);
  return nt.flow.permeability;
}

NetworkTransport assemble_network_transport(const pore::Packing& p, const pore::BuildOptions& build,
                                            const pore::FlowOptions& fo, const chem::BatchProblem& kin,
                                            const std::vector<SurfaceSpec>& specs, const chem::Brine& initial,
                                            const chem::Brine& inlet, double alpha, double de) {
  return assemble_network_transport(pore::build_network(p, build), p, fo, kin, specs, initial, inlet, alpha, de, {});
}

NetworkTransport assemble_network_transport(pore::PoreNetwork built, const pore::Packing& p, const pore::FlowOptions& fo,
                                            const chem::BatchProblem& kin, const std::vector<SurfaceSpec>& specs,
                                            const chem::Brine& initial, const chem::Brine& inlet, double alpha, double de,
                                            const PoreInitial& pore_initial) {
  NetworkTransport nt;
  nt.net = std::move(built);
  nt.flow = pore::solve_flow(nt.net, fo);
  nt.flow_options = fo;
  nt.flow_options.initial = nullptr;
  nt.dispersivity = alpha;
  nt.diffusion = de;
  const auto& net = nt.net;
  const std::size_t np = net.pores();
  chem::TransportGraph& g = nt.problem.graph;
  g.implicit = true;
  g.a.assign(net.throat_a.begin(), net.throat_a.end());
  g.b.assign(net.throat_b.begin(), net.throat_b.end());
  transport_rates(nt);
  nt.problem.sys = kin.sys;
  nt.problem.boundary = inlet.input;
  nt.problem.boundary_water_kg = inlet.state.water_kg;

  // Surfaces per pore, and the amounts behind them.
  const std::size_t nm = kin.minerals.size();
  nt.specs = specs;
  const PoreMinerals pm = pore_minerals(net, p, specs, nm);
  nt.surfaces = pm.surfaces;
  nt.tiny_pores = pm.tiny_pores;
  nt.mineral_moles0.assign(nm, 0.0);
  const double scale_ref = initial.state.water_kg;
  for (std::size_t q = 0; q < np; ++q) {
    chem::BatchProblem b = kin;
    const double w = kWaterDensity * net.volume[static_cast<Eigen::Index>(q)];
    nt.water_kg += w;
    b.initial = initial.input;
    b.initial.totals *= w / scale_ref;
    b.initial.water_moles *= w / scale_ref;
    b.initial.charge *= w / scale_ref;
    b.warm_start = &initial.state;
    b.warm_start_scale = w / scale_ref;
    if (pore_initial) pore_initial(q, w, b);
    const std::vector<double>& area = pm.area[q];
    const std::vector<double>& moles = pm.moles[q];
    // solver.atol is stated for the 1 kg brine: the same relative accuracy per pore, but no finer
    // than kExtentResolution of what the extents draw on: the kinetic minerals the pore holds and
    // the totals of the components a dissolution consumes (a reductant at trace level keeps the
    // tolerance at the user's). Near equilibrium the rate carries the speciation's noise (~1e-13
    // in SI); over a step that noise exceeds a tighter tolerance and CVODE runs out of steps (a
    // Strang half-step on a calcite-equilibrated pore of 7e-12 kg water, atol 6.7e-32 mol, took
    // 200,000 steps to reach 0.7 s).
    std::vector<chem::KineticReaction> kept;
    for (const auto& r : b.reactions)
      if (area[static_cast<std::size_t>(r.mineral)] > 0) kept.push_back(r);
    b.reactions = kept;
    double drawn = 0.0;
    for (double n : moles) drawn += n;
    for (const auto& r : b.reactions)
      for (Eigen::Index j = 1; j < r.nu.size(); ++j)
        if (r.nu[j] < 0.0 && j != kin.sys->electron) drawn = std::min(drawn, std::max(b.initial.totals[j], 0.0));
    b.atol = std::max(kin.atol * w / scale_ref, kExtentResolution * drawn);
    for (std::size_t m = 0; m < nm; ++m) {
      b.minerals[m].area_model = chem::AreaModel::kConstant;
      b.minerals[m].area0 = area[m];
      b.minerals[m].moles0 = moles[m];
      nt.mineral_moles0[m] += moles[m];
    }
    nt.problem.cells.push_back(std::move(b));
  }
  if (nt.water_rate <= 0) throw ModelError("the pore network carries no flow from the inlet to the outlet");
  return nt;
}

SurfaceBooking book_dissolution(const NetworkTransport& nt, const chem::ReactiveTransport& rt, std::size_t n_bonds,
                                std::size_t n_grains, const std::vector<Eigen::VectorXd>* since) {
  const std::size_t nm = nt.mineral_moles0.size();
  SurfaceBooking out;
  out.bonds.assign(nm, std::vector<double>(n_bonds, 0.0));
  out.grains.assign(nm, std::vector<double>(n_grains, 0.0));
  for (std::size_t q = 0; q < nt.surfaces.size(); ++q) {
    const auto& cell = nt.problem.cells[q];
    std::vector<double> dissolved(nm, 0.0), area(nm, 0.0);
    for (std::size_t k = 0; k < cell.reactions.size(); ++k)
      dissolved[static_cast<std::size_t>(cell.reactions[k].mineral)] +=
          rt.reacted()[q][static_cast<Eigen::Index>(k)] - (since ? (*since)[q][static_cast<Eigen::Index>(k)] : 0.0);
    for (const auto& s : nt.surfaces[q]) area[s.mineral] += s.area;
    for (const auto& s : nt.surfaces[q]) {
      if (area[s.mineral] <= 0) continue;
      const double share = dissolved[s.mineral] * s.area / area[s.mineral];
      (s.on_bonds ? out.bonds : out.grains)[s.mineral][static_cast<std::size_t>(s.index)] += share;
    }
  }
  return out;
}

}  // namespace rd::coupler
