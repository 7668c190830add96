#include "app/alteration_scenario.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <cctype>
#include <chrono>
#include <cmath>
#include <random>
#include <unordered_map>

#include "app/chem_scenario.hpp"
#include "app/ensemble.hpp"
#include "io/atomic_file.hpp"
#include "app/transport_scenario.hpp"
#include "chem/brine.hpp"
#include "coupler/computed.hpp"
#include "app/plotting.hpp"
#include "app/pore_bridge.hpp"
#include "app/progress.hpp"
#include "app/provenance.hpp"
#include "app/run_checkpoint.hpp"
#include "app/run_control.hpp"
#include "app/run_output.hpp"
#include "chem/thermo_db.hpp"
#include "common/error.hpp"
#include "common/text.hpp"
#include "coupler/alteration.hpp"
#include "coupler/packing_sync.hpp"
#include "coupler/prescribed.hpp"
#include "dem/dem_config.hpp"
#include "pore/builder.hpp"
#include "pore/conductance.hpp"
#include "pore/flow.hpp"

namespace rd::app {

namespace {


/// A mineral's id in the DEM's table (dem.minerals), or a located error naming the table.
int mineral_code(ConfigNode& node, const std::string& key, const std::string& name, const std::vector<std::string>& table) {
  for (std::size_t m = 0; m < table.size(); ++m)
    if (name == table[m]) return static_cast<int>(m);
  node.fail(key, fmt::format("unknown mineral '{}'{}; the mineral table (dem.minerals) has {}", name, did_you_mean(name, table),
                             join(table, ", ")));
}

/// The database phase of a DEM mineral: its name capitalised (calcite -> Calcite).
std::string phase_of(const std::string& mineral) {
  std::string s = mineral;
  s[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(s[0])));
  return s;
}

}  // namespace

AlterationScenario parse_alteration_scenario(ConfigDocument& doc) {
  AlterationScenario sc;
  ConfigNode root = doc.root();
  root.choice("scenario", kScenarioKinds, std::nullopt);
  sc.base.title = root.string("title", "");
  sc.base.seed = static_cast<unsigned long>(root.integer("seed", 1, 0));
  sc.base.dem = dem::parse_dem_params(root.section("dem"));
  parse_sample_section(doc, root.section("sample"), sc.base);
  sc.base.output = parse_output_section(root.section("output"));
  coupler::AlterationSpec& a = sc.spec;
  {
    ConfigNode b = root.section("boundary");
    const std::string path = b.choice("path", {"oedometric", "isotropic", "triaxial"}, "oedometric");
    a.path.kind = path == "oedometric" ? coupler::PathKind::oedometric
                  : path == "isotropic" ? coupler::PathKind::isotropic
                                        : coupler::PathKind::triaxial;
    a.path.sigma_v = b.quantity("axial_stress", Dim::pressure, coupler::BoundaryPath{}.sigma_v, Range::positive());
    if (a.path.kind == coupler::PathKind::triaxial) a.path.sigma_h = b.quantity("lateral_stress", Dim::pressure, std::nullopt, Range::positive());
    a.path.initial_k0 = b.number("initial_k0", 0.0, Range::between(0.0, 1.0));
    if (a.path.initial_k0 > 0.0 && a.path.kind != coupler::PathKind::oedometric)
      b.fail("initial_k0", "applies to the oedometric path only (the lateral walls are servoed to k0 sigma_v, then fixed)");
    b.finish();
  }
  {
    ConfigNode r = root.section("relax");
    const coupler::RelaxCriterion d;  // the defaults live in the struct (one source)
    a.relax.force_tolerance = r.number("force_tolerance", d.force_tolerance, Range::positive());
    a.relax.force_tolerance_segmented = r.number("force_tolerance_segmented", d.force_tolerance_segmented, Range::positive());
    a.relax.stress_tolerance = r.number("stress_tolerance", d.stress_tolerance, Range::positive());
    a.relax.boundary_motion_tolerance = r.number("boundary_motion_tolerance", d.boundary_motion_tolerance, Range::non_negative());
    a.relax.method = r.choice("method", {"damped", "fire"}, d.method == dem::RelaxMethod::fire ? "fire" : "damped") == "fire"
                         ? dem::RelaxMethod::fire
                         : dem::RelaxMethod::damped;
    a.relax.check_interval = r.integer("check_interval", d.check_interval, 1, 1'000'000);
    a.relax.max_steps = r.integer("max_steps", d.max_steps, 1);
    r.finish();
  }
  {
    ConfigNode c = root.section("chemistry");
    sc.computed = c.choice("mode", {"prescribed", "computed"}, "prescribed") == "computed";
    if (sc.computed) {
      read_kinetic_setup(root, doc.filename(), sc.kin, &c);
      refuse_area_models_on_networks(root, sc.kin.problem);
      sc.initial = read_brine(root.section("initial"));
      coupler::NetworkChemistrySpec& n = sc.network;
      {
        ConfigNode net = root.section("network");
        n.flow.axis = net.choice("axis", {"x", "y", "z"}, "z")[0] - 'x';
        n.build.conductance = net.choice("conductance", pore::conductance_models(), n.build.conductance);
        sc.surface_keys = read_surface_keys(net);
        if (net.has("rebuild")) {
          ConfigNode rb = net.section("rebuild");
          const coupler::NetworkRebuild d;  // the defaults live in the struct (one source)
          n.rebuild.enabled = rb.boolean("enabled", d.enabled);
          n.rebuild.displacement = rb.number("displacement", d.displacement, Range::positive());
          n.rebuild.radius_change = rb.number("radius_change", d.radius_change, Range::between(0.0, 1.0));
          rb.finish();
        }
        net.finish();
      }
      {
        ConfigNode t = root.section("transport");
        n.flow.pressure_drop = t.quantity("pressure_drop", Dim::pressure, n.flow.pressure_drop, Range::positive());
        n.dispersivity = t.quantity("dispersivity", Dim::length, 0.0, Range::non_negative());
        n.diffusion = t.number("diffusion_coefficient", 0.0, Range::between(0.0, 1e-6));  // m2/s
        n.max_step_pore_volumes = t.number("max_step_pore_volumes", coupler::NetworkChemistrySpec{}.max_step_pore_volumes,
                                           Range::positive());
        n.split = parse_split(t, "lie");
        if (t.has("quasi_steady")) {
          ConfigNode q = t.section("quasi_steady");
          const coupler::QuasiSteady d;  // the defaults live in the struct (one source)
          n.quasi_steady.acceleration = q.number("acceleration", d.acceleration, Range::between(1.0, 1e6));
          n.quasi_steady.spin_up_pore_volumes =
              q.number("spin_up_pore_volumes", d.spin_up_pore_volumes, Range::non_negative());
          q.finish();
        }
        t.finish();
      }
      n.surfaces = resolve_surfaces(sc.surface_keys, sc.base.dem.minerals, sc.kin);
      for (const auto& sp : n.surfaces) {
        const auto m = static_cast<std::size_t>(sp.code);
        sc.spec.molar_volume[m] = sp.molar_volume;
        sc.phase_names[m] = sc.kin.problem.minerals[sp.mineral].name;
      }
    } else {
      sc.database = resolve_database(c.string("database", "builtin"), doc.filename());
      c.finish();
      ConfigNode pr = root.section("prescribed");
      coupler::PrescribedSpec& p = sc.prescribed;
      p.bond_area_rate = pr.quantity("bond_area_rate", Dim::rate, 0.0, Range::non_negative());
      p.bond_radius_rate = pr.quantity("bond_radius_rate", Dim::rate, 0.0, Range::non_negative());
      if (p.bond_area_rate > 0.0 && p.bond_radius_rate > 0.0)
        pr.fail("bond_radius_rate", "give bond_area_rate or bond_radius_rate, not both");
      // Default: every cement of the table but quartz and inert (calcite, dolomite and hematite in
      // the default table).
      const std::vector<std::string>& table = sc.base.dem.minerals;
      std::vector<std::string> soluble;
      for (const auto& m : table)
        if (m != "quartz" && m != "inert") soluble.push_back(m);
      p.cement_dissolves.fill(false);
      for (const auto& name : pr.strings("cements", soluble))
        p.cement_dissolves[static_cast<std::size_t>(mineral_code(pr, "cements", name, table))] = true;
      if (pr.has("grain_mineral"))
        p.grain_mineral = mineral_code(pr, "grain_mineral", pr.string("grain_mineral", std::nullopt), table);
      p.grain_radius_rate = pr.quantity("grain_radius_rate", Dim::rate, 0.0, Range::non_negative());
      p.remove_grains = pr.boolean("remove_grains", false);
      if ((p.grain_radius_rate > 0.0 || p.remove_grains) && p.grain_mineral < 0)
        pr.fail(p.remove_grains ? "remove_grains" : "grain_radius_rate", "needs grain_mineral (the pore-filling grains' mineral)");
      p.grain_size_exponent = pr.number("grain_size_exponent", 0.0, Range::between(0.0, 4.0));
      if (p.grain_size_exponent > 0.0 && !(p.grain_radius_rate > 0.0))
        pr.fail("grain_size_exponent", "sets how the grain_radius_rate depends on a grain's size: give grain_radius_rate too");
      if (pr.has("stress_corrosion")) {
        ConfigNode sk = pr.section("stress_corrosion");
        const coupler::StressCorrosion d;  // the defaults live in the struct (one source)
        p.stress_corrosion.rate = sk.quantity("rate", Dim::rate, std::nullopt, Range::non_negative());
        p.stress_corrosion.sensitivity = sk.number("sensitivity", d.sensitivity, Range::between(0.0, 100.0));
        p.stress_corrosion.activation = sk.number("activation", d.activation, Range::unit_interval());
        sk.finish();
      }
      {
        ConfigNode z = pr.section("zone");
        const std::string axis = z.choice("axis", {"x", "y", "z"}, "z");
        p.zone.axis = axis[0] - 'x';
        p.zone.from = z.number("from", 0.0, Range::unit_interval());
        p.zone.to = z.number("to", 1.0, Range::unit_interval());
        if (p.zone.to <= p.zone.from) z.fail("to", "the zone must end above where it starts (from < to, fractions of the sample)");
        z.finish();
      }
      pr.finish();
    }
  }
  {
    ConfigNode t = root.section("alteration");
    a.duration = t.quantity("duration", Dim::time, std::nullopt, Range::positive());
    a.stop_when_cement_gone = t.choice("stop_when", {"duration", "cement_gone"}, "duration") == "cement_gone";
    if (t.has("stop_cements")) {
      if (!a.stop_when_cement_gone) t.fail("stop_cements", "names the cements that stop_when: cement_gone waits for: set stop_when: cement_gone");
      // The cements that dissolve here: the network's bond surfaces, or prescribed.cements.
      const std::vector<std::string>& table = sc.base.dem.minerals;
      std::array<bool, dem::kMaxMinerals> dissolves{};
      if (sc.computed) {
        for (const auto& s : sc.network.surfaces)
          if (s.on_bonds) dissolves[static_cast<std::size_t>(s.code)] = true;
      } else {
        dissolves = sc.prescribed.cement_dissolves;
      }
      std::vector<std::string> soluble;
      for (std::size_t m = 0; m < table.size(); ++m)
        if (dissolves[m]) soluble.push_back(table[m]);
      for (const auto& name : t.strings("stop_cements", std::nullopt)) {
        const int code = mineral_code(t, "stop_cements", name, table);
        if (!dissolves[static_cast<std::size_t>(code)])
          t.fail("stop_cements", fmt::format("cement '{}' does not dissolve in this scenario (the dissolving cements: {}); "
                                             "the run would stop at once",
                                             name, soluble.empty() ? std::string("none") : join(soluble, ", ")));
        a.stop_cements.push_back(static_cast<dem::MineralId>(code));
      }
    }
    a.dt_initial = t.quantity("dt", Dim::time, a.duration / 20.0, Range::positive());
    a.dt_max = t.quantity("dt_max", Dim::time, a.duration, Range::positive());
    const coupler::AlterationSpec d;
    a.max_radius_change = t.number("max_radius_change", d.max_radius_change, {0.0, 1.0, true});
    a.grain_min_radius_fraction = t.number("grain_min_radius_fraction", d.grain_min_radius_fraction, Range::between(0.0, 1.0));
    a.max_steps = t.integer("max_steps", d.max_steps, 1);
    a.permeability_every = t.integer("permeability_every", 0, 0);
    t.finish();
  }
  if (root.has("then")) {
    ConfigNode then = root.section("then");
    parse_test_section(then.section("triaxial"), sc.base);
    sc.then_triaxial = true;
    then.finish();
  }
  root.finish();
  if (!sc.computed) {
    // Molar volumes of the dissolving minerals: the database's -Vm (one source with the chemistry).
    const chem::ThermoDatabase db = chem::read_phreeqc_database(sc.database);
    const std::vector<std::string>& table = sc.base.dem.minerals;
    for (std::size_t m = 0; m < table.size(); ++m) {
      const bool used = sc.prescribed.cement_dissolves[m] || sc.prescribed.grain_mineral == static_cast<int>(m);
      if (!used) continue;
      const chem::Phase* ph = db.phase(phase_of(table[m]));
      if (!ph || !(ph->molar_volume > 0.0))
        throw InputError(fmt::format("{}: chemistry: the database {} has no phase '{}' with a molar volume (-Vm), which the {} "
                                     "dissolution needs", doc.filename(), sc.database, phase_of(table[m]), table[m]));
      sc.spec.molar_volume[m] = ph->molar_volume;
      sc.phase_names[m] = phase_of(table[m]);
    }
  }
  return sc;
}

namespace {

nlohmann::json row_json(const coupler::AlterationRow& r, const std::array<std::string, dem::kMaxMinerals>& minerals) {
  const auto cols = coupler::alteration_columns(minerals);
  const auto vals = coupler::to_vector(r, minerals);
  nlohmann::json j = nlohmann::json::object();
  for (std::size_t k = 0; k < cols.size(); ++k) j[cols[k]] = std::isfinite(vals[k]) ? nlohmann::json(vals[k]) : nlohmann::json();
  return j;
}

/// A reactive zone between inert layers: per layer (below, reactive, above along the zone's axis,
/// each bond in the layer of its centre at the start), the bonds it held and those that left, by
/// cause. Null when the zone is the whole sample.
/// Per layer (below, reactive, above along the zone's axis): the bonds at the start and those that
/// left by cause, and the Love-Weber stresses (dem::slab_stresses: axial, and lateral as the mean of
/// the two normal components across the axis; Pa, compression positive) at the alteration's start
/// and end, the layers' bounds the zone's fractions of each state's extent. `before`: the built
/// sample (bond layers), `start`: at the alteration's start (after the boundary path's
/// consolidation), `after`: at its end.
nlohmann::json layer_report(const dem::DemEngine& before, const dem::DemEngine& start, const dem::DemEngine& after,
                            const coupler::Zone& zone) {
  if (zone.from <= 0.0 && zone.to >= 1.0) return nullptr;
  const auto ext = before.extent(zone.axis);
  const double lo = ext.first + zone.from * (ext.second - ext.first), hi = ext.first + zone.to * (ext.second - ext.first);
  const std::array<std::pair<double, double>, 3> bounds{{{ext.first, lo}, {lo, hi}, {hi, ext.second}}};
  auto layer_of = [&](double c) { return c < lo ? 0 : (c <= hi ? 1 : 2); };
  std::array<long, 3> initial{};
  std::array<std::array<long, 4>, 3> left{};
  std::unordered_map<std::int64_t, std::size_t> layer;  // bond id -> its layer at the start
  const auto& P = before.particles();
  const auto& B = before.bonds();
  for (std::size_t b = 0; b < B.size(); ++b) {
    const auto l = static_cast<std::size_t>(layer_of(0.5 * (P.x(zone.axis, B.i[b]) + P.x(zone.axis, B.j[b]))));
    layer[B.id[b]] = l;
    ++initial[l];
  }
  for (const auto& ev : after.events())
    if (const auto f = layer.find(ev.bond_id); f != layer.end()) ++left[f->second][static_cast<std::size_t>(ev.cause)];
  const auto stresses = [&](const dem::DemEngine& e) {
    const auto x = e.extent(zone.axis);
    const double l = x.second - x.first;
    return e.slab_stresses(zone.axis, {x.first, x.first + zone.from * l, x.first + zone.to * l, x.second});
  };
  const std::vector<Eigen::Matrix3d> s0 = stresses(start), s1 = stresses(after);
  const int a = zone.axis, b = (zone.axis + 1) % 3, c = (zone.axis + 2) % 3;
  nlohmann::json out = nlohmann::json::array();
  const char* names[] = {"below", "reactive", "above"};
  for (std::size_t l = 0; l < 3; ++l) {
    nlohmann::json j = {{"layer", names[l]}, {"from_m", bounds[l].first}, {"to_m", bounds[l].second}, {"bonds_initial", initial[l]}};
    for (std::size_t k = 0; k < 4; ++k) j[fmt::format("bonds_{}", k < 2 ? std::string("broken_") + dem::kBreakCauseNames[k] : dem::kBreakCauseNames[k])] = left[l][k];
    j["sigma_axial_initial_Pa"] = s0[l](a, a);
    j["sigma_axial_final_Pa"] = s1[l](a, a);
    j["sigma_lateral_initial_Pa"] = 0.5 * (s0[l](b, b) + s0[l](c, c));
    j["sigma_lateral_final_Pa"] = 0.5 * (s1[l](b, b) + s1[l](c, c));
    out.push_back(j);
  }
  return out;
}

}  // namespace

std::unique_ptr<coupler::ChemistryModel> make_alteration_chemistry(const AlterationScenario& sc, const dem::DemEngine& e) {
  if (!sc.computed) return std::make_unique<coupler::PrescribedChemistry>(sc.prescribed, sc.spec.molar_volume, e);
  coupler::NetworkChemistrySpec ns = sc.network;
  const chem::ChemicalSystem& sys = sc.kin.chem->sys;
  ns.inlet = chem::make_brine(sys, sc.kin.brine);
  ns.initial = chem::make_brine(sys, sc.initial);
  ns.kinetics = sc.kin.problem;
  ns.kinetics.phi_co2 = ns.inlet.phi_co2;
  return std::make_unique<coupler::NetworkChemistry>(ns, e);
}

void check_alteration_scenario(ConfigDocument& doc) { parse_alteration_scenario(doc); }

nlohmann::json run_alteration_scenario(const RunOptions& opt) {
  // A resumed run reads the scenario (text and overrides) from its checkpoint.
  RunCheckpoint ckpt;
  auto doc = run_document(opt, ckpt, "alteration");
  const AlterationScenario sc = parse_alteration_scenario(*doc);
  if (opt.threads > 0) omp_set_num_threads(opt.threads);
  const int threads = omp_get_max_threads();
  const auto wall0 = std::chrono::steady_clock::now();
  nlohmann::json prov = provenance(threads, opt.command_line, doc->text());
  if (opt.resume) prov["resumes"] = ckpt.resumes + 1;
  RunOutput out(opt.out, doc->effective(), prov);
  if (sc.computed) {  // the brines' own warnings (a model outside its range), as the run will make them
    const chem::ChemicalSystem& sys = sc.kin.chem->sys;
    out.set_input_warnings(with_brine_warnings(doc->warnings(), chem::make_brine(sys, sc.kin.brine),
                                               chem::make_brine(sys, sc.initial)),
                           opt.quiet);
  } else {
    out.set_input_warnings(doc->warnings(), opt.quiet);
  }
  out.set_vtp(sc.base.output.vtp);
  RunControl control(sc.base.output.checkpoint_interval, opt.time_limit);
  // Whether the run can resume is the chemistry's to say (ChemistryModel::checkpointable): set once
  // it is made.
  bool resumable = false;
  std::string resume_hint;
  Progress progress(opt.quiet, opt.out / "run.log");
  dem::DemEngine engine(sc.base.dem), unaltered(sc.base.dem);
  SampleResult smp;
  long build_steps = 0;
  // A run stopped during its sample build continues the build, then goes on as a new run.
  const bool sample_ready = opt.resume && holds_sample(ckpt);
  if (sample_ready) {
    smp = restore_sample(ckpt, opt.out, unaltered, build_steps);
    out.load(ckpt.output);  // before any reference into its tables is taken
  } else {
    // Both chemistry models checkpoint (ChemistryModel::checkpointable), so the build can resume.
    smp = build_run_sample(engine, sc.base, *doc, opt, "alteration", ckpt, control, progress,
                           fmt::format("continue with 'reactdem run --resume {}'", opt.out.string()), wall0, build_steps);
    unaltered = engine;
  }

  // The chemistry is made once the sample is on the path (the pore network of the consolidated sample).
  const coupler::ChemistryFactory make_chemistry = [&](const dem::DemEngine& e) {
    if (sc.computed) progress.update("pore network and chemistry", e.steps(), 0.0, 0.3);
    return make_alteration_chemistry(sc, e);
  };
  std::unique_ptr<coupler::ChemistryModel> model;
  io::Table& hist = out.history("alteration", coupler::alteration_columns(sc.phase_names));
  const double snap_every = sc.base.output.snapshot_time > 0.0
                                ? sc.base.output.snapshot_time
                                : sc.spec.duration / static_cast<double>(sc.base.output.snapshots - 1);
  double next_snap = 0.0, last_snap_t = -1.0;
  const double share = sc.then_triaxial ? 0.4 : 0.7;
  const coupler::PermeabilityProbe probe = [](const dem::DemEngine& e) {
    const pore::PoreNetwork net = pore::build_network(coupler::packing_from_engine(e));
    return pore::solve_flow(net).permeability;
  };
  const coupler::AlterationObserver observe = [&](const dem::DemEngine& e, const coupler::AlterationRow& r) {
    hist.append(coupler::to_vector(r, sc.phase_names));
    if (r.t >= next_snap * (1.0 - 1e-12)) {
      Snapshot snap = capture(e, "alteration", fmt::format("t={:.6g} s", r.t));
      snap.time = r.t;  // ParaView's time axis is the alteration's time, not the DEM's
      out.add_snapshot(std::move(snap));
      last_snap_t = r.t;
      while (next_snap <= r.t * (1.0 + 1e-12)) next_snap += snap_every;
    }
    progress.update("alteration", e.steps(), r.t, 0.3 + share * std::fmin(1.0, r.t / sc.spec.duration));
  };
  coupler::AlterationRun run(sc.spec);
  const double wall_before = ckpt.wall_before;
  // Between two coupled steps the state is whole: the engines, the run, the chemistry, the outputs.
  const auto save = [&]() {
    out.set_events(0, engine.events());
    if (resumable) {
      ckpt.stage = 0;
      ckpt.altered = engine.checkpoint();
      ckpt.alteration = run.save();
      ckpt.chemistry = model->save();
      ckpt.next_snap = next_snap;
      ckpt.last_snap = last_snap_t;
      ckpt.output = out.save();
      ckpt.wall_before = wall_before + std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
      write_run_checkpoint(opt.out, ckpt);
    }
    out.write(false);
  };
  const auto made = [&]() {
    resumable = model->checkpointable();
    resume_hint = resumable ? fmt::format("continue with 'reactdem run --resume {}'", opt.out.string())
                            : fmt::format("{}-chemistry alteration runs do not resume yet: run.h5 in {} (status "
                                          "partial) holds what was done; run the scenario again with --overwrite to "
                                          "start over",
                                          model->name(), opt.out.string());
  };
  if (sample_ready) {
    progress.note(fmt::format("resumed from {}/{} (resume {})", opt.out.string(), kCheckpointFile, ckpt.resumes + 1));
    engine.restore(ckpt.altered);
    {  // the model as it was made (from the sample at the alteration's start), then its state
      dem::DemEngine start(sc.base.dem);
      start.restore(ckpt.chemistry_engine);
      model = make_chemistry(start);
    }
    made();
    if (!resumable) throw InputError(resume_hint);
    model->load(ckpt.chemistry);
    run.load(ckpt.alteration);
    next_snap = ckpt.next_snap;
    last_snap_t = ckpt.last_snap;
    ckpt.resumes += 1;
  } else {
    const dem::RelaxStats consolidation = coupler::apply_path(engine, sc.spec.path, sc.spec.relax);
    model = make_chemistry(engine);
    ckpt.chemistry_engine = engine.checkpoint();
    made();
    run.begin(engine, *model, consolidation, observe, probe);
    save();  // the sample on its path: a run killed in its first steps keeps it
    control.checkpoint_written();
    control.stop_if_asked(resume_hint);
  }
  while (run.advance(engine, *model, observe, probe)) {
    if (!control.checkpoint_due()) continue;
    save();
    control.checkpoint_written();
    control.stop_if_asked(resume_hint);
  }
  const std::int64_t resumed_stage = sample_ready ? ckpt.stage : 0;
  if (resumed_stage == 0) save();  // the alteration's end (stage 0 with the run done)
  const coupler::AlterationResult& res = run.result();
  // A run resumed in its triaxials has the final snapshot in its restored outputs already.
  if (resumed_stage == 0 && last_snap_t < res.rows.back().t) {
    Snapshot snap = capture(engine, "alteration", "final");
    snap.time = res.rows.back().t;
    out.add_snapshot(std::move(snap));
  }
  out.set_events(0, engine.events());

  nlohmann::json summary = {{"scenario", "alteration"}, {"title", sc.base.title}};
  summary["sample"] = {{"particles", unaltered.particles().size()},
                       {"bonds", smp.bonds},
                       {"porosity", smp.build.porosity_consolidated},
                       {"diameter_m", smp.diameter},
                       {"height_m", smp.height},
                       {"file", sc.base.sample_file}};
  nlohmann::json vm = nlohmann::json::object(), detached = nlohmann::json::object();
  for (std::size_t m = 0; m < 5; ++m)
    if (!sc.phase_names[m].empty()) {
      vm[sc.phase_names[m]] = sc.spec.molar_volume[m];
      detached[sc.phase_names[m]] = res.detached_m3[m];
    }
  dem::DemEngine start(sc.base.dem);  // the sample at the alteration's start, as the model was made from it
  start.restore(ckpt.chemistry_engine);
  nlohmann::json layers = layer_report(unaltered, start, engine, sc.prescribed.zone);
  summary["alteration"] = {
      {"chemistry", model->name()},
      {"path", coupler::kPathNames[static_cast<std::size_t>(sc.spec.path.kind)]},
      {"initial", row_json(res.rows.front(), sc.phase_names)},
      {"final", row_json(res.rows.back(), sc.phase_names)},
      {"stop_reason", res.stop_reason},
      {"coupled_steps", res.coupled_steps},
      {"rejected_steps", res.rejected_steps},
      {"max_conservation_error", res.max_conservation_error},
      {"detached_volume_m3", detached},
      {"molar_volume_m3_mol", vm},
      {"max_stress_error", res.max_stress_error},
      {"relax",
       {{"consolidation_steps", res.consolidation.steps},
        {"steps_total", res.relax_steps_total},
        {"steps_max", res.relax_steps_max},
        {"steps_mean", res.coupled_steps ? static_cast<double>(res.relax_steps_total) / static_cast<double>(res.coupled_steps) : 0.0},
        {"unconverged", res.relax_unconverged},
        {"force_tolerance", sc.spec.relax.force_tolerance},
        {"force_tolerance_segmented", sc.spec.relax.force_tolerance_segmented},
        {"stress_tolerance", sc.spec.relax.stress_tolerance}}}};
  if (!layers.is_null()) summary["alteration"]["layers"] = layers;
  summary["alteration"]["time_s"] = {{"chemistry", res.chemistry_s}, {"relax", res.relax_s}, {"network_update", res.sync_s}};
  if (const auto* net = dynamic_cast<const coupler::NetworkChemistry*>(model.get())) {
    nlohmann::json unbooked = nlohmann::json::object();
    for (std::size_t m = 0; m < 5; ++m)
      if (!sc.phase_names[m].empty()) unbooked[sc.phase_names[m]] = net->unbooked_mol()[m];
    summary["alteration"]["network"] = network_summary(net->network().net);
    summary["alteration"]["network"]["permeability_m2"] = net->permeability();
    summary["alteration"]["network"]["pore_volume_time_s"] = net->pore_volume_time();
    summary["alteration"]["network"]["pore_volumes"] = res.rows.back().t / net->pore_volume_time();
    summary["alteration"]["network"]["quasi_steady"] = {
        {"acceleration", sc.network.quasi_steady.acceleration},
        {"spin_up_pore_volumes", sc.network.quasi_steady.spin_up_pore_volumes},
        {"aqueous_time_s", net->aqueous_time()},
        {"aqueous_pore_volumes", net->aqueous_time() / net->pore_volume_time()}};
    summary["alteration"]["network"]["mass_balance_relative_error"] = net->balance_error();
    summary["alteration"]["network"]["rebuilds"] = net->rebuilds();
    summary["alteration"]["network"]["last_rebuild_reason"] = net->last_rebuild_reason();
    summary["alteration"]["network"]["rebuild_water_change_kg"] = net->rebuild_water_change_kg();
    summary["alteration"]["network"]["rebuild_gross_exchange_kg"] = net->rebuild_gross_exchange_kg();
    {
      nlohmann::json sc_mol = nlohmann::json::object();
      const chem::ChemicalSystem& sys = *net->network().problem.sys;
      for (int k = 1; k < sys.n_basis(); ++k)
        sc_mol[chem::valence_label(sys.basis_element[static_cast<std::size_t>(k)])] = net->rebuild_solute_change_mol()[k];
      summary["alteration"]["network"]["rebuild_solute_change_mol"] = sc_mol;
    }
    summary["alteration"]["network"]["pores_without_reactions"] = net->network().tiny_pores;
    const chem::BatchStats st = net->integration();
    summary["alteration"]["network"]["cvode_continuations"] = st.continuations;
    summary["alteration"]["network"]["integration"] = integration_json(st, false);
    summary["alteration"]["unbooked_mol"] = unbooked;
  }
  if (sc.then_triaxial) {
    // Stage 1 (the unaltered sample) and 2 (the altered one) checkpoint their test in progress.
    SeriesResult before;
    auto series_save = [&](std::int64_t stage) {
      return [&, stage](const SeriesState& st) {
        if (resumable) {
          fill_series(ckpt, st, out);
          ckpt.stage = stage;
          ckpt.before_json = stage == 2 ? series_json(before) : std::string();
          ckpt.wall_before = wall_before + std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
          write_run_checkpoint(opt.out, ckpt);
        }
        out.write(false);
      };
    };
    const int offset_after = 1 + static_cast<int>(sc.base.confining.size());
    if (resumed_stage == 2) {
      before = series_result(ckpt.before_json);
    } else {
      before = run_triaxial_series(unaltered, sc.base, out, progress, "unaltered_", 0.7, 0.15, 1, control,
                                   series_save(1), resume_hint,
                                   resumed_stage == 1 ? series_from(ckpt, sc.base) : SeriesState{});
    }
    const SeriesResult after =
        run_triaxial_series(engine, sc.base, out, progress, "altered_", 0.85, 0.15, offset_after, control, series_save(2),
                            resume_hint, resumed_stage == 2 ? series_from(ckpt, sc.base) : SeriesState{});
    nlohmann::json cmp = nlohmann::json::array();
    for (std::size_t k = 0; k < sc.base.confining.size(); ++k) {
      const auto& u = before.tests[k];
      const auto& v = after.tests[k];
      cmp.push_back({{"confining_stress_Pa", sc.base.confining[k]},
                     {"peak_deviatoric_stress_Pa", {{"unaltered", u["peak_deviatoric_stress_Pa"]}, {"altered", v["peak_deviatoric_stress_Pa"]}}},
                     {"young_modulus_Pa", {{"unaltered", u["young_modulus_Pa"]}, {"altered", v["young_modulus_Pa"]}}},
                     {"brittleness_index", {{"unaltered", u["brittleness_index"]}, {"altered", v["brittleness_index"]}}}});
    }
    summary["triaxial"] = {{"unaltered", before.tests}, {"altered", after.tests}, {"comparison", cmp}};
    if (!before.mohr_coulomb.is_null())
      summary["mohr_coulomb"] = {{"unaltered", before.mohr_coulomb}, {"altered", after.mohr_coulomb}};
  }
  progress.done();
  out.write(true);
  summary["run"] = {{"time_step_s", engine.time_step()},
                    {"density_scaling", sc.base.dem.density_scaling},
                    {"dem_steps", engine.steps()},
                    {"threads", threads},
                    {"resumes", ckpt.resumes},
                    {"wall_time_s",
                     wall_before + std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count()}};
  out.write_summary(summary);
  remove_run_checkpoint(opt.out);
  if (sc.base.output.plot) run_plot_script("plot_alteration.py", opt.out, opt.quiet);
  return summary;
}

}  // namespace rd::app

namespace rd::app {

nlohmann::json run_compare(const CompareOptions& opt) {
  if (opt.scenarios.size() < 2) throw InputError("reactdem compare: give two or more alteration scenario files");
  std::vector<EnsemblePoint> pts;
  for (std::size_t k = 0; k < opt.scenarios.size(); ++k) {
    // Every file is validated first (and must be an alteration), so a bad one fails in milliseconds.
    RunOptions ro;
    ro.scenario_file = opt.scenarios[k];
    ro.overrides = opt.overrides;
    auto doc = load_scenario(ro);
    if (scenario_kind(*doc) != "alteration")
      throw InputError(fmt::format("{}: reactdem compare runs alteration scenarios, this is scenario: {}", opt.scenarios[k],
                                   scenario_kind(*doc)));
    check_alteration_scenario(*doc);
    EnsemblePoint p;
    p.scenario = opt.scenarios[k];
    p.out = opt.out / fmt::format("{}_{}", k + 1, std::filesystem::path(opt.scenarios[k]).stem().string());
    pts.push_back(p);
  }
  io::ensure_dir(opt.out);
  const auto res = run_ensemble("", opt.overrides, pts, opt.jobs);
  // Columns in the order of histories/alteration (the union over the runs: minerals may differ).
  std::vector<std::string> keys;
  nlohmann::json list = nlohmann::json::array();
  for (std::size_t k = 0; k < res.size(); ++k) {
    if (!res[k].ok) throw ModelError(fmt::format("{} failed: {}", opt.scenarios[k], res[k].error));
    const nlohmann::json& fin = res[k].summary["alteration"]["final"];
    for (const auto& key : read_history((pts[k].out / "run.h5").string(), "alteration").columns)
      if (fin.contains(key) && std::find(keys.begin(), keys.end(), key) == keys.end()) keys.push_back(key);
    list.push_back({{"scenario", opt.scenarios[k]}, {"out", pts[k].out.string()}, {"title", res[k].summary["title"]},
                    {"final", fin}, {"max_conservation_error", res[k].summary["alteration"]["max_conservation_error"]}});
  }
  // One table: scenario, title, then the union of the final rows' keys (empty where a run has none).
  std::string csv = "scenario,title";
  for (const auto& key : keys) csv += "," + key;
  csv += "\n";
  for (const auto& e : list) {
    std::string title = e["title"].get<std::string>();
    std::replace(title.begin(), title.end(), ',', ';');
    csv += e["scenario"].get<std::string>() + "," + title;
    for (const auto& key : keys) {
      csv += ",";
      if (e["final"].contains(key) && e["final"][key].is_number()) csv += fmt::format("{:.10g}", e["final"][key].get<double>());
    }
    csv += "\n";
  }
  io::write_text_atomic(opt.out / "compare.csv", csv);
  const nlohmann::json j = {{"scenarios", list}};
  io::write_text_atomic(opt.out / "compare.json", j.dump(2) + "\n");
  run_plot_script("plot_compare.py", opt.out, true);
  return j;
}

}  // namespace rd::app
