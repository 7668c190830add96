#include "app/transport_scenario.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>

#include "app/chem_scenario.hpp"
#include "app/plotting.hpp"
#include "app/provenance.hpp"
#include "app/run_output.hpp"
#include "chem/transport.hpp"
#include "common/error.hpp"
#include "common/units.hpp"

namespace rd::app {

using namespace rd::chem;

namespace {
struct TransportScenario {
  BatchScenario kin;
  BrineRecipe initial;
  int cells = 20;
  double dx = 0.01, water = 1.0;
  double time_per_shift = 60, dispersivity = 0, diffusion = 0;
  int shifts = 100;
  bool correct_dispersion = true, inlet_dispersion = true, strang = true;
  bool plot = true;
};

TransportScenario parse(ConfigDocument& doc) {
  TransportScenario sc;
  ConfigNode root = doc.root();
  root.choice("scenario", kScenarioKinds, "compression");
  root.string("title", "");
  read_kinetic_setup(root, doc.filename(), sc.kin);
  sc.initial = read_brine(root.section("initial"));
  {
    ConfigNode n = root.section("network");
    const std::string kind = n.choice("kind", {"chain", "sample"}, "chain");
    if (kind == "sample")
      n.fail("kind", "reactive transport on a sample's pore network is not available in this release; "
                     "'reactdem permeability SAMPLE' computes its network and flow. Use kind: chain");
    sc.cells = static_cast<int>(n.integer("cells", 20, 1));
    sc.dx = n.quantity("length", Dim::length, 0.01, Range::positive());
    sc.water = n.quantity("water_per_cell", Dim::mass, 1.0, Range::positive());
    n.finish();
  }
  {
    ConfigNode t = root.section("transport");
    sc.time_per_shift = t.quantity("time_per_shift", Dim::time, std::nullopt, Range::positive());
    sc.shifts = static_cast<int>(t.integer("shifts", 100, 1));
    sc.dispersivity = t.quantity("dispersivity", Dim::length, 0.0, Range::non_negative());
    sc.diffusion = t.number("diffusion_coefficient", 0.0, Range::between(0.0, 1e-6));  // m2/s
    sc.correct_dispersion = t.boolean("correct_dispersion", true);
    sc.inlet_dispersion = t.boolean("inlet_dispersion", true);
    sc.strang = t.choice("split", {"strang", "lie"}, "strang") == "strang";
    t.finish();
  }
  {
    ConfigNode o = root.section("output");
    sc.plot = o.boolean("plot", true);
    o.finish();
  }
  root.finish();
  return sc;
}

}  // namespace

void check_transport_scenario(ConfigDocument& doc) { parse(doc); }

nlohmann::json run_transport_scenario(const RunOptions& opt) {
  auto doc = load_scenario(opt);
  TransportScenario sc = parse(*doc);
  const ChemicalSystem& sys = sc.kin.chem->sys;
  const auto wall0 = std::chrono::steady_clock::now();
  const Brine inlet = make_brine(sys, sc.kin.brine);
  const Brine init = make_brine(sys, sc.initial);

  TransportProblem tp;
  tp.sys = &sys;
  tp.graph = chain_graph(sc.cells, sc.dx, sc.water, sc.time_per_shift, sc.dispersivity, sc.diffusion, sc.correct_dispersion);
  if (!sc.inlet_dispersion) tp.graph.inlet_exchange.clear();
  tp.boundary = inlet.input;
  tp.boundary_water_kg = inlet.state.water_kg;
  // Every cell holds `water_per_cell` of the initial solution and the kinetic minerals as the
  // kinetics section states them per cell.
  const double scale = sc.water / init.state.water_kg;
  for (int i = 0; i < sc.cells; ++i) {
    BatchProblem b = sc.kin.problem;
    b.initial = init.input;
    b.initial.totals *= scale;
    b.initial.water_moles *= scale;
    b.initial.charge *= scale;
    b.phi_co2 = inlet.phi_co2;
    b.warm_start = &init.state;
    tp.cells.push_back(b);
  }
  ReactiveTransport rt(tp);

  const int nb = sys.n_basis();
  std::vector<std::string> cols{"t_s", "pore_volumes", "pH"};
  for (int b = 1; b < nb; ++b) cols.push_back(molality_column(sys.basis_element[b]));
  const bool has_ca = sys.basis_index("Ca") > 0;
  if (!has_ca) cols.push_back("Ca_molal");
  cols.push_back("Fe_molal");
  const auto& minerals = sc.kin.problem.minerals;
  for (const auto& m : minerals) cols.push_back("SI_" + m.name);
  std::vector<int> fe_basis;
  for (int b = 1; b < nb; ++b)
    if (sys.basis_element[b].rfind("Fe", 0) == 0) fe_basis.push_back(b);
  RunOutput out(opt.out, doc->effective(), provenance(1));
  io::Table& eff = out.history("effluent", cols);
  const double total_water = sc.water * sc.cells;
  auto row_of = [&](double t, double pv, KineticCell& c) {
    const AqueousState& st = c.state();
    const Eigen::VectorXd T = component_totals(sys, st);
    std::vector<double> row{t, pv, st.ph()};
    for (int b = 1; b < nb; ++b) row.push_back(T[b] / st.water_kg);
    if (!has_ca) row.push_back(0.0);
    double fe = 0;
    for (int b : fe_basis) fe += T[b] / st.water_kg;
    row.push_back(fe);
    const Eigen::VectorXd si = saturation_indices(sys, st);
    for (const auto& m : minerals) row.push_back(si[m.phase]);
    return row;
  };
  KineticCell& outlet = rt.cell(static_cast<std::size_t>(sc.cells - 1));
  eff.append(row_of(0.0, 0.0, outlet));
  const auto cpu0 = std::clock();
  for (int s = 1; s <= sc.shifts; ++s) {
    rt.step(sc.time_per_shift, sc.strang);
    // The effluent: the outlet cell after the step (PHREEQC punches its last cell likewise).
    eff.append(row_of(rt.time(), rt.water_in_kg() / total_water, outlet));
    if (!opt.quiet && (s % std::max(1, sc.shifts / 10) == 0 || s == sc.shifts))
      fmt::print(stderr, "  transport: shift {}/{} (t = {:g} s, {:.2f} pore volumes)\n", s, sc.shifts, rt.time(),
                 rt.water_in_kg() / total_water);
  }
  const double cpu = static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;
  // Profiles at the end.
  std::vector<std::string> pcols{"t_s", "cell", "x_m"};
  for (std::size_t k = 1; k < cols.size(); ++k)
    if (cols[k] != "pore_volumes") pcols.push_back(cols[k]);
  for (const auto& m : minerals) pcols.push_back("dissolved_" + m.name + "_mol");
  io::Table& prof = out.history("profiles", pcols);
  std::vector<double> dissolved(minerals.size(), 0.0);
  for (int i = 0; i < sc.cells; ++i) {
    auto r = row_of(rt.time(), 0.0, rt.cell(static_cast<std::size_t>(i)));
    std::vector<double> row{rt.time(), static_cast<double>(i), (i + 0.5) * sc.dx};
    row.insert(row.end(), r.begin() + 2, r.end());
    std::vector<double> d(minerals.size(), 0.0);
    const auto& rx = sc.kin.problem.reactions;
    for (std::size_t k = 0; k < rx.size(); ++k) d[static_cast<std::size_t>(rx[k].mineral)] += rt.reacted()[static_cast<std::size_t>(i)][static_cast<Eigen::Index>(k)];
    for (std::size_t m = 0; m < d.size(); ++m) {
      row.push_back(d[m]);
      dissolved[m] += d[m];
    }
    prof.append(row);
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  nlohmann::json mj = nlohmann::json::object();
  for (std::size_t m = 0; m < minerals.size(); ++m) mj["dissolved_" + minerals[m].name + "_mol"] = dissolved[m];
  nlohmann::json final_eff = nlohmann::json::object();
  for (std::size_t k = 0; k < cols.size(); ++k) final_eff[cols[k]] = eff.data[k].back();
  nlohmann::json summary{
      {"scenario", "transport"},
      {"network", {{"kind", "chain"}, {"cells", sc.cells}, {"cell_length_m", sc.dx}, {"water_per_cell_kg", sc.water}}},
      {"pores", sc.cells},
      {"throats", sc.cells - 1},
      {"split", sc.strang ? "strang" : "lie"},
      {"time_s", rt.time()},
      {"pore_volumes", rt.water_in_kg() / total_water},
      {"effluent_final", final_eff},
      {"dissolved", mj},
      {"mass_balance_relative_error", rt.balance().relative_error()},
      {"advection_substeps", rt.last_advection_substeps()},
      {"dispersion_substeps", rt.last_dispersion_substeps()},
      {"cost", {{"cpu_s", cpu}, {"cpu_per_cell_step_ms", 1e3 * cpu / (static_cast<double>(sc.shifts) * sc.cells)}}},
      {"run", {{"wall_time_s", wall}}}};
  out.write(true);
  out.write_summary(summary);
  if (sc.plot) run_plot_script("plot_effluent.py", opt.out, opt.quiet);
  return summary;
}

}  // namespace rd::app
