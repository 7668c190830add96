#include "app/transport_scenario.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <functional>
#include <map>

#include "app/chem_scenario.hpp"
#include "coupler/network_transport.hpp"
#include "app/plotting.hpp"
#include "app/progress.hpp"
#include "app/pore_bridge.hpp"
#include "app/provenance.hpp"
#include "app/run_output.hpp"
#include "chem/transport.hpp"
#include "common/error.hpp"
#include "common/text.hpp"
#include "common/units.hpp"
#include "pore/conductance.hpp"

namespace rd::app {

using namespace rd::chem;
using namespace rd::coupler;
namespace fs = std::filesystem;

std::vector<SurfaceKey> read_surface_keys(ConfigNode& n) {
  std::vector<SurfaceKey> out;
  for (auto& s : n.list("surfaces")) {
    SurfaceKey k;
    k.phase = s.string("phase", std::nullopt);
    k.on = s.choice("on", {"bonds", "grains"}, "bonds");
    k.dem_mineral = s.string("mineral", std::nullopt);
    if (s.has("molar_volume")) k.molar_volume = s.number("molar_volume", std::nullopt, Range::positive());  // m3/mol
    s.finish();
    out.push_back(k);
  }
  if (out.empty()) n.fail("surfaces", "a sample network needs at least one surface: {phase, on: bonds | grains, mineral}");
  return out;
}

std::vector<SurfaceSpec> resolve_surfaces(const std::vector<SurfaceKey>& keys, const std::vector<std::string>& mineral_names,
                                          const BatchScenario& kin) {
  std::vector<SurfaceSpec> specs;
  const auto& minerals = kin.problem.minerals;
  for (const auto& k : keys) {
    SurfaceSpec s;
    std::size_t m = 0;
    while (m < minerals.size() && minerals[m].name != k.phase) ++m;
    if (m == minerals.size())
      throw InputError(fmt::format("network.surfaces: phase '{}' is not one of kinetics.minerals", k.phase));
    s.mineral = m;
    s.on_bonds = k.on == "bonds";
    const auto code = std::find(mineral_names.begin(), mineral_names.end(), k.dem_mineral);
    if (mineral_names.empty() ? k.dem_mineral != "quartz" && k.dem_mineral != "any" : code == mineral_names.end())
      throw InputError(fmt::format("network.surfaces: mineral '{}' is not a mineral of the sample ({})", k.dem_mineral,
                                   mineral_names.empty() ? "a text packing: any" : join(mineral_names)));
    s.code = mineral_names.empty() ? 0 : static_cast<int>(code - mineral_names.begin());
    s.molar_volume = k.molar_volume;
    if (s.molar_volume <= 0) {
      const auto* ph = kin.chem->db.phase(k.phase);
      s.molar_volume = ph ? ph->molar_volume : 0.0;
    }
    if (s.molar_volume <= 0)
      throw InputError(fmt::format("network.surfaces: the database gives phase '{}' no -Vm: set molar_volume (m3/mol)", k.phase));
    specs.push_back(s);
  }
  return specs;
}

namespace {
struct TransportScenario {
  BatchScenario kin;
  BrineRecipe initial;
  std::string kind = "chain";
  // chain
  int cells = 20;
  double dx = 0.01, water = 1.0, time_per_shift = 60;
  int shifts = 100;
  bool correct_dispersion = true, inlet_dispersion = true;
  // sample
  std::string sample_file, build_scenario;
  pore::BuildOptions build;
  pore::FlowOptions flow;
  double pore_volumes = 5;
  int steps = 50;
  std::vector<SurfaceKey> surfaces;
  // both
  double dispersivity = 0, diffusion = 0;
  chem::Split split = chem::Split::strang;
  bool plot = true;
  std::vector<double> profiles_at;  ///< s: profiles are also written at the end
  int profile_slabs = 20;           ///< sample: slabs along the flow axis
};

TransportScenario parse(ConfigDocument& doc) {
  TransportScenario sc;
  ConfigNode root = doc.root();
  root.choice("scenario", kScenarioKinds, "compression");
  root.string("title", "");
  read_kinetic_setup(root, doc.filename(), sc.kin);
  sc.initial = read_brine(root.section("initial"));
  const fs::path here = fs::path(doc.filename()).parent_path();
  {
    ConfigNode n = root.section("network");
    sc.kind = n.choice("kind", {"chain", "sample"}, "chain");
    if (sc.kind == "chain") {
      sc.cells = static_cast<int>(n.integer("cells", 20, 1));
      sc.dx = n.quantity("length", Dim::length, 0.01, Range::positive());
      sc.water = n.quantity("water_per_cell", Dim::mass, 1.0, Range::positive());
    } else {
      if (n.has("file") == n.has("build"))
        n.fail("kind", "a sample network needs either file: (a sample.h5 or a text packing) or build: (a DEM scenario whose sample is built)");
      if (n.has("file")) sc.sample_file = (here / n.string("file", std::nullopt)).string();
      else sc.build_scenario = (here / n.string("build", std::nullopt)).string();
      if (!sc.sample_file.empty() && !fs::exists(sc.sample_file)) n.fail("file", fmt::format("no such file: {}", sc.sample_file));
      if (!sc.build_scenario.empty() && !fs::exists(sc.build_scenario))
        n.fail("build", fmt::format("no such file: {}", sc.build_scenario));
      const std::string axis = n.choice("axis", {"x", "y", "z"}, "z");
      sc.flow.axis = axis[0] - 'x';
      sc.build.conductance = n.choice("conductance", pore::conductance_models(), sc.build.conductance);
      sc.surfaces = read_surface_keys(n);
      refuse_area_models_on_networks(root, sc.kin.problem);
    }
    n.finish();
  }
  {
    ConfigNode t = root.section("transport");
    if (sc.kind == "chain") {
      sc.time_per_shift = t.quantity("time_per_shift", Dim::time, std::nullopt, Range::positive());
      sc.shifts = static_cast<int>(t.integer("shifts", 100, 1));
      sc.correct_dispersion = t.boolean("correct_dispersion", true);
      sc.inlet_dispersion = t.boolean("inlet_dispersion", true);
    } else {
      sc.flow.pressure_drop = t.quantity("pressure_drop", Dim::pressure, sc.flow.pressure_drop, Range::positive());
      sc.pore_volumes = t.number("pore_volumes", 5.0, Range::positive());
      sc.steps = static_cast<int>(t.integer("steps", 50, 1));
    }
    sc.dispersivity = t.quantity("dispersivity", Dim::length, 0.0, Range::non_negative());
    sc.diffusion = t.number("diffusion_coefficient", 0.0, Range::between(0.0, 1e-6));  // m2/s
    sc.split = parse_split(t, "strang");
    t.finish();
  }
  {
    ConfigNode o = root.section("output");
    sc.profiles_at = o.quantities("profiles_at", Dim::time, std::vector<double>{}, Range::positive());
    if (sc.kind == "sample") sc.profile_slabs = static_cast<int>(o.integer("profile_slabs", 20, 1, 10000));
    sc.plot = o.boolean("plot", true);
    o.finish();
  }
  root.finish();
  return sc;
}

// The effluent table: columns and rows from a speciated solution.
struct EffluentTable {
  const ChemicalSystem& sys;
  const std::vector<KineticMineral>& minerals;
  std::vector<std::string> cols{"t_s", "pore_volumes", "pH"};
  SolutionColumns solution;
  EffluentTable(const ChemicalSystem& s, const std::vector<KineticMineral>& m) : sys(s), minerals(m), solution(s) {
    cols.insert(cols.end(), solution.names.begin(), solution.names.end());
    for (const auto& mn : minerals) cols.push_back("SI_" + mn.name);
  }
  std::vector<double> row(double t, double pv, const AqueousState& st) const {
    std::vector<double> r{t, pv, st.ph()};
    solution.append(st, r);
    const Eigen::VectorXd si = saturation_indices(sys, st);
    for (const auto& mn : minerals) r.push_back(si[mn.phase]);
    return r;
  }
};

nlohmann::json final_row(const io::Table& t) {
  nlohmann::json j = nlohmann::json::object();
  for (std::size_t k = 0; k < t.columns.size(); ++k) j[t.columns[k]] = t.data[k].back();
  return j;
}

void progress_line(bool quiet, int s, int n, double t, double pv) {
  if (!quiet && (s % std::max(1, n / 10) == 0 || s == n))
    fmt::print(stderr, "  transport: step {}/{} (t = {:g} s, {:.2f} pore volumes)\n", s, n, t, pv);
}

/// Where a run puts its history tables: RunOutput::history, or a map in memory (the diagnosis).
using HistorySink = std::function<io::Table&(const std::string&, const std::vector<std::string>&)>;

nlohmann::json run_chain(const TransportScenario& sc, const Brine& inlet, const Brine& init, const HistorySink& history,
                         bool quiet) {
  const ChemicalSystem& sys = sc.kin.chem->sys;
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
    b.warm_start_scale = scale;
    b.atol = sc.kin.problem.atol * scale;  // solver.atol is stated for the 1 kg brine
    tp.cells.push_back(b);
  }
  ReactiveTransport rt(tp);
  const EffluentTable et(sys, sc.kin.problem.minerals);
  io::Table& eff = history("effluent", et.cols);
  const double total_water = sc.water * sc.cells;
  KineticCell& outlet = rt.cell(static_cast<std::size_t>(sc.cells - 1));
  eff.append(et.row(0.0, 0.0, outlet.state()));
  // Profiles along the column: every cell at the first step reaching each output.profiles_at time,
  // and at the end.
  const auto& minerals = sc.kin.problem.minerals;
  std::vector<std::string> pcols{"t_s", "cell", "x_m"};
  for (std::size_t k = 2; k < et.cols.size(); ++k) pcols.push_back(et.cols[k]);
  for (const auto& m : minerals) pcols.push_back("dissolved_" + m.name + "_mol");
  io::Table& prof = history("profiles", pcols);
  std::vector<double> dissolved(minerals.size(), 0.0);
  const auto& rx = sc.kin.problem.reactions;
  double last_profile = -1;
  auto add_profiles = [&]() {
    last_profile = rt.time();
    std::fill(dissolved.begin(), dissolved.end(), 0.0);
    for (int i = 0; i < sc.cells; ++i) {
      const auto r = et.row(rt.time(), 0.0, rt.cell(static_cast<std::size_t>(i)).state());
      std::vector<double> row{rt.time(), static_cast<double>(i), (i + 0.5) * sc.dx};
      row.insert(row.end(), r.begin() + 2, r.end());
      std::vector<double> d(minerals.size(), 0.0);
      for (std::size_t k = 0; k < rx.size(); ++k)
        d[static_cast<std::size_t>(rx[k].mineral)] += rt.reacted()[static_cast<std::size_t>(i)][static_cast<Eigen::Index>(k)];
      for (std::size_t m = 0; m < d.size(); ++m) {
        row.push_back(d[m]);
        dissolved[m] += d[m];
      }
      prof.append(row);
    }
  };
  std::vector<double> pending = sc.profiles_at;
  std::sort(pending.begin(), pending.end());
  const auto cpu0 = std::clock();
  for (int s = 1; s <= sc.shifts; ++s) {
    rt.step(sc.time_per_shift, sc.split);
    if (!pending.empty() && rt.time() >= pending.front() * (1 - 1e-12)) {
      add_profiles();
      while (!pending.empty() && rt.time() >= pending.front() * (1 - 1e-12)) pending.erase(pending.begin());
    }
    // The effluent: the outlet cell after the step (PHREEQC punches its last cell likewise).
    eff.append(et.row(rt.time(), rt.water_in_kg() / total_water, outlet.state()));
    progress_line(quiet, s, sc.shifts, rt.time(), rt.water_in_kg() / total_water);
  }
  const double cpu = static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;
  if (last_profile != rt.time()) add_profiles();
  nlohmann::json mj = nlohmann::json::object();
  for (std::size_t m = 0; m < minerals.size(); ++m) mj["dissolved_" + minerals[m].name + "_mol"] = dissolved[m];
  return {{"network", {{"kind", "chain"}, {"cells", sc.cells}, {"cell_length_m", sc.dx}, {"water_per_cell_kg", sc.water}}},
          {"pores", sc.cells},
          {"throats", sc.cells - 1},
          {"t_s", rt.time()},
          {"pore_volumes", rt.water_in_kg() / total_water},
          {"effluent_final", final_row(eff)},
          {"dissolved", mj},
          {"mass_balance_relative_error", rt.balance().relative_error()},
          {"advection_substeps", rt.last_advection_substeps()},
          {"dispersion_substeps", rt.last_dispersion_substeps()},
          {"integration", integration_json(rt.stats(), true)},
          {"cost", {{"cpu_s", cpu}, {"cpu_per_cell_step_ms", 1e3 * cpu / (static_cast<double>(sc.shifts) * sc.cells)}}}};
}

nlohmann::json run_sample(const TransportScenario& sc, const Brine& inlet, const Brine& init, RunOutput& out, const RunOptions& opt) {
  using clock = std::chrono::steady_clock;
  const ChemicalSystem& sys = sc.kin.chem->sys;
  std::string file = sc.sample_file;
  const auto t0 = clock::now();
  if (file.empty()) {
    RunOptions so;
    so.scenario_file = sc.build_scenario;
    so.out = opt.out / "sample";
    so.quiet = opt.quiet;
    so.threads = opt.threads;
    make_sample(so);
    file = (so.out / "sample.h5").string();
  }
  const pore::Packing packing = load_packing(file);
  const auto t1 = clock::now();
  const auto& minerals = sc.kin.problem.minerals;
  const std::vector<SurfaceSpec> specs = resolve_surfaces(sc.surfaces, packing.mineral_names, sc.kin);
  BatchProblem kin = sc.kin.problem;
  kin.phi_co2 = inlet.phi_co2;
  NetworkTransport nt = assemble_network_transport(packing, sc.build, sc.flow, kin, specs, init, inlet, sc.dispersivity, sc.diffusion);
  const auto t2 = clock::now();
  ReactiveTransport rt(nt.problem);
  const auto t3 = clock::now();
  const double duration = sc.pore_volumes * nt.water_kg / nt.water_rate;
  const double dt = duration / sc.steps;
  const EffluentTable et(sys, minerals);
  io::Table& eff = out.history("effluent", et.cols);
  AqueousState eff_state = init.state;  // warm start for the effluent's speciation
  eff.append(et.row(0.0, 0.0, eff_state));
  std::size_t reacting = 0;
  for (const auto& c : nt.problem.cells) reacting += c.reactions.empty() ? 0 : 1;
  // Profiles along the flow axis: slabs between the inlet and outlet walls; per slab the water-
  // weighted pH, the molalities (moles over water) and the moles dissolved so far.
  const int axis = sc.flow.axis;
  const double x0 = -nt.net.region.planes[static_cast<std::size_t>(nt.net.region.axis_plane[static_cast<std::size_t>(axis)][0])].offset;
  const double len = nt.flow.length_walls;
  const int nslab = sc.profile_slabs, nb0 = sys.n_basis();
  std::vector<std::string> pcols{"t_s", "slab", "x_m", "pH"};
  for (int b = 1; b < nb0; ++b)
    if (b != sys.electron) pcols.push_back(molality_column(sys.basis_element[b]));
  for (const auto& m : minerals) pcols.push_back("dissolved_" + m.name + "_mol");
  io::Table& prof = out.history("profiles", pcols);
  double last_profile = -1;
  auto add_profiles = [&]() {
    last_profile = rt.time();
    const auto ns = static_cast<std::size_t>(nslab);
    std::vector<double> w(ns, 0.0), ph(ns, 0.0);
    std::vector<std::vector<double>> mol(ns, std::vector<double>(static_cast<std::size_t>(nb0), 0.0)),
        dis(ns, std::vector<double>(minerals.size(), 0.0));
    for (std::size_t q = 0; q < rt.cells(); ++q) {
      const double xq = (nt.net.centroid(axis, static_cast<Eigen::Index>(q)) - x0) / len;
      const auto k = static_cast<std::size_t>(std::clamp(static_cast<int>(xq * nslab), 0, nslab - 1));
      KineticCell& c = rt.cell(q);
      const AqueousState& st = c.state();
      w[k] += st.water_kg;
      ph[k] += st.water_kg * st.ph();
      // A pore's total at the trace floor is absent (chem::at_trace_floor): 0, as in every table.
      for (int b = 1; b < nb0; ++b)
        if (!at_trace_floor(c.solution().totals[b])) mol[k][static_cast<std::size_t>(b)] += c.solution().totals[b];
      const auto& rx = nt.problem.cells[q].reactions;
      for (std::size_t r = 0; r < rx.size(); ++r) dis[k][static_cast<std::size_t>(rx[r].mineral)] += rt.reacted()[q][static_cast<Eigen::Index>(r)];
    }
    for (std::size_t k = 0; k < ns; ++k) {
      if (w[k] <= 0) continue;
      std::vector<double> row{rt.time(), static_cast<double>(k), x0 + (static_cast<double>(k) + 0.5) * len / nslab, ph[k] / w[k]};
      for (int b = 1; b < nb0; ++b)
        if (b != sys.electron) row.push_back(mol[k][static_cast<std::size_t>(b)] / w[k]);
      for (double d : dis[k]) row.push_back(d);
      prof.append(row);
    }
  };
  std::vector<double> pending = sc.profiles_at;
  std::sort(pending.begin(), pending.end());
  const auto cpu0 = std::clock();
  for (int s = 1; s <= sc.steps; ++s) {
    rt.step(dt, sc.split);
    if (!pending.empty() && rt.time() >= pending.front() * (1 - 1e-12)) {
      add_profiles();
      while (!pending.empty() && rt.time() >= pending.front() * (1 - 1e-12)) pending.erase(pending.begin());
    }
    const Eigen::VectorXd& e = rt.effluent_per_kg();
    const int nb = sys.n_basis();
    SpeciationInput in = inlet.input;
    in.totals = e.head(nb);
    floor_totals(sys, in.totals);
    in.water_moles = e[nb];
    in.charge = e[nb + 1];
    scale_state(eff_state, 1.0 / eff_state.water_kg);
    try {
      speciate(sys, in, eff_state);
    } catch (const ModelError& err) {
      throw ModelError(fmt::format("the effluent at t = {:g} s: {}", rt.time(), err.what()));
    }
    eff.append(et.row(rt.time(), rt.water_in_kg() / nt.water_kg, eff_state));
    progress_line(opt.quiet, s, sc.steps, rt.time(), rt.water_in_kg() / nt.water_kg);
  }
  const double cpu = static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;
  const auto t4 = clock::now();
  if (last_profile != rt.time()) add_profiles();

  // Per bond and grain, and per pore.
  const SurfaceBooking book = book_dissolution(nt, rt, packing.bonds(), packing.grains());
  nlohmann::json mj = nlohmann::json::object(), initial_mol = nlohmann::json::object();
  for (std::size_t m = 0; m < minerals.size(); ++m) {
    double total = 0;
    for (double v : book.bonds[m]) total += v;
    for (double v : book.grains[m]) total += v;
    mj["dissolved_" + minerals[m].name + "_mol"] = total;
    initial_mol[minerals[m].name + "_mol"] = nt.mineral_moles0[m];
    out.set_dataset("/bonds/dissolved_" + minerals[m].name + "_mol", book.bonds[m], "mol");
    out.set_dataset("/grains/dissolved_" + minerals[m].name + "_mol", book.grains[m], "mol");
  }
  std::vector<double> bond_ids(packing.bond_id.begin(), packing.bond_id.end()), grain_ids(packing.id.begin(), packing.id.end());
  out.set_dataset("/bonds/id", bond_ids, "1");
  out.set_dataset("/grains/id", grain_ids, "1");
  PointFields pf;
  pf.name = "pores";
  pf.time = rt.time();
  const std::size_t np = nt.net.pores();
  pf.position.resize(3 * np);
  std::vector<double> vol(np), pres(np), ph(np);
  std::vector<std::vector<double>> molal(static_cast<std::size_t>(sys.n_basis()), std::vector<double>(np));
  std::vector<std::vector<double>> diss(minerals.size(), std::vector<double>(np, 0.0));
  for (std::size_t q = 0; q < np; ++q) {
    for (int a = 0; a < 3; ++a) pf.position[3 * q + static_cast<std::size_t>(a)] = nt.net.centroid(a, static_cast<Eigen::Index>(q));
    vol[q] = nt.net.volume[static_cast<Eigen::Index>(q)];
    pres[q] = nt.flow.pressure[static_cast<Eigen::Index>(q)];
    KineticCell& c = rt.cell(q);
    const SpeciationInput& s = c.solution();
    const AqueousState* st = nullptr;
    try {
      st = &c.state();
    } catch (const ModelError& e) {
      throw ModelError(fmt::format("pore {} at the end: {}", q, e.what()));
    }
    const double wkg = st->water_kg;
    ph[q] = st->ph();
    for (int b = 1; b < sys.n_basis(); ++b) molal[static_cast<std::size_t>(b)][q] = at_trace_floor(s.totals[b]) ? 0.0 : s.totals[b] / wkg;
    const auto& rx = nt.problem.cells[q].reactions;
    for (std::size_t k = 0; k < rx.size(); ++k) diss[static_cast<std::size_t>(rx[k].mineral)][q] += rt.reacted()[q][static_cast<Eigen::Index>(k)];
  }
  pf.fields.push_back({"fluid_volume", "m3", vol});
  pf.fields.push_back({"pressure", "Pa", pres});
  pf.fields.push_back({"pH", "1", ph});
  for (int b = 1; b < sys.n_basis(); ++b)
    if (b != sys.electron) pf.fields.push_back({molality_column(sys.basis_element[b]), "mol/kg", molal[static_cast<std::size_t>(b)]});
  for (std::size_t m = 0; m < minerals.size(); ++m) pf.fields.push_back({"dissolved_" + minerals[m].name + "_mol", "mol", diss[m]});
  out.set_points(std::move(pf));

  auto secs = [](clock::duration d) { return std::chrono::duration<double>(d).count(); };
  const auto& h = nt.net.health;
  return {{"network", {{"kind", "sample"}, {"file", file}, {"grains", packing.grains()}, {"bonds", packing.bonds()},
                       {"conductance_model", nt.net.conductance_model}, {"health_problems", h.problems()},
                       {"reacting_pores", reacting}}},
          {"permeability_m2", nt.flow.permeability},
          {"pores", np},
          {"throats", nt.net.throats()},
          {"porosity", nt.net.porosity()},
          {"pore_volume_m3", h.pore_volume},
          {"pressure_drop_Pa", sc.flow.pressure_drop},
          {"flow_rate_m3_s", nt.flow.flow_rate},
          {"t_s", rt.time()},
          {"time_step_s", dt},
          {"pore_volumes", rt.water_in_kg() / nt.water_kg},
          {"effluent_final", final_row(eff)},
          {"minerals_initial", initial_mol},
          {"dissolved", mj},
          {"mass_balance_relative_error", rt.balance().relative_error()},
          {"integration", integration_json(rt.stats(), true)},
          {"cost",
           {{"cpu_s", cpu},
            {"cpu_per_cell_step_ms", reacting ? 1e3 * cpu / (static_cast<double>(sc.steps) * reacting) : 0.0},
            {"wall_sample_s", secs(t1 - t0)},
            {"wall_network_and_flow_s", secs(t2 - t1)},
            {"wall_cells_s", secs(t3 - t2)},
            {"wall_transport_s", secs(t4 - t3)}}}};
}
}  // namespace

void check_transport_scenario(ConfigDocument& doc) { parse(doc); }

namespace {
io::Table chain_effluent(ConfigDocument& doc, const TransportScenario& sc) {
  if (sc.kind != "chain")
    throw InputError(fmt::format("{}: network.kind: a column is run in memory on a chain network (kind: chain); a "
                                 "sample's network is not diagnosed yet",
                                 doc.filename()));
  const ChemicalSystem& sys = sc.kin.chem->sys;
  const Brine inlet = make_brine(sys, sc.kin.brine);
  const Brine init = make_brine(sys, sc.initial);
  std::map<std::string, io::Table> tables;
  const HistorySink sink = [&tables](const std::string& name, const std::vector<std::string>& cols) -> io::Table& {
    return tables.try_emplace(name, cols).first->second;
  };
  run_chain(sc, inlet, init, sink, true);
  return tables.at("effluent");
}
}  // namespace

io::Table chain_effluent(ConfigDocument& doc) { return chain_effluent(doc, parse(doc)); }

io::Table chain_effluent(ConfigDocument& doc, double pore_velocity, double t_end) {
  TransportScenario sc = parse(doc);
  if (!(pore_velocity > 0) || !std::isfinite(pore_velocity))
    throw InputError(fmt::format("{}: a pore velocity of {:g} m/s: it must be positive", doc.filename(), pore_velocity));
  sc.time_per_shift = sc.dx / pore_velocity;
  // The fewest shifts that reach t_end; a relative slack of 1e-12 keeps a t_end that is a whole
  // number of shifts from taking one more.
  sc.shifts = std::max(1, static_cast<int>(std::ceil(t_end / sc.time_per_shift * (1 - 1e-12))));
  return chain_effluent(doc, sc);
}

nlohmann::json run_transport_scenario(const RunOptions& opt) {
  auto doc = load_scenario(opt);
  const TransportScenario sc = parse(*doc);
  Progress progress(true, opt.out / "run.log");  // a log line at the start and the end; too short for more
  const ChemicalSystem& sys = sc.kin.chem->sys;
  const auto wall0 = std::chrono::steady_clock::now();
  const Brine inlet = make_brine(sys, sc.kin.brine);
  const Brine init = make_brine(sys, sc.initial);
  RunOutput out(opt.out, doc->effective(), provenance(1, opt.command_line, doc->text()));
  out.set_input_warnings(with_brine_warnings(doc->warnings(), inlet, init), opt.quiet);
  const HistorySink sink = [&out](const std::string& name, const std::vector<std::string>& cols) -> io::Table& {
    return out.history(name, cols);
  };
  nlohmann::json summary = sc.kind == "chain" ? run_chain(sc, inlet, init, sink, opt.quiet) : run_sample(sc, inlet, init, out, opt);
  summary["scenario"] = "transport";
  summary["split"] = chem::split_names()[static_cast<std::size_t>(sc.split)];
  summary["run"] = {{"wall_time_s", std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count()}};
  out.write(true);
  out.write_summary(summary);
  progress.done();
  if (sc.plot) run_plot_script("plot_effluent.py", opt.out, opt.quiet);
  return summary;
}

}  // namespace rd::app
