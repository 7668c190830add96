#include "app/scenario.hpp"
#include "app/plotting.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <chrono>
#include <cstdlib>
#include <random>
#include <sstream>

#include "app/default_scenario.hpp"
#include "common/constants.hpp"
#include "app/progress.hpp"
#include "app/provenance.hpp"
#include "app/run_checkpoint.hpp"
#include "app/run_control.hpp"
#include "app/run_output.hpp"
#include "app/sample_file.hpp"
#include "io/atomic_file.hpp"
#include "common/error.hpp"
#include "common/text.hpp"
#include "dem/curve_metrics.hpp"
#include "dem/dem_config.hpp"


namespace rd::app {

namespace fs = std::filesystem;

std::unique_ptr<ConfigDocument> load_scenario(const RunOptions& opt) {
  auto doc = opt.scenario_file.empty() ? ConfigDocument::from_string(kDefaultScenario, "<embedded default scenario>")
                                       : ConfigDocument::from_file(opt.scenario_file);
  for (const auto& s : opt.overrides) doc->apply_override(s);
  return doc;
}

void parse_sample_section(ConfigDocument& doc, ConfigNode smp, CompressionScenario& sc) {
  if (smp.has("file")) {
    sc.sample_file = smp.string("file", std::nullopt);
    // Relative to the scenario file's folder.
    const fs::path f(sc.sample_file);
    if (f.is_relative() && fs::path(doc.filename()).has_parent_path() && fs::exists(doc.filename()))
      sc.sample_file = (fs::path(doc.filename()).parent_path() / f).string();
    if (!fs::exists(sc.sample_file))
      smp.fail("file", fmt::format("sample file '{}' not found; build one with 'reactdem sample SCENARIO.yaml --out DIR'",
                                   sc.sample_file));
    sc.sample_file_bonds = smp.choice("bonds", {"file", "install"}, "file") == "file";
    smp.finish();
  } else {
    sc.sample = dem::parse_sample_spec(smp, sc.dem.minerals);
  }
}

void parse_test_section(ConfigNode t, CompressionScenario& sc) {
  dem::CompressionSpec& c = sc.test;
  const std::string lat = t.choice("lateral", {"servo", "rigid", "free"}, "servo");
  c.lateral = lat == "servo" ? dem::LateralBoundary::servo
              : lat == "rigid" ? dem::LateralBoundary::rigid
                               : dem::LateralBoundary::free;
  if (t.has("confining_stresses")) {
    if (t.has("confining_stress"))
      t.fail("confining_stress", "give either confining_stress (one test) or confining_stresses (a list), not both");
    sc.confining = t.quantities("confining_stresses", Dim::pressure, std::nullopt, Range::non_negative());
    if (sc.confining.empty()) t.fail("confining_stresses", "the list is empty; give one or more stresses");
  } else {
    sc.confining = {t.quantity("confining_stress", Dim::pressure, 1e6, Range::non_negative())};
  }
  for (double s3 : sc.confining)
    if (c.lateral == dem::LateralBoundary::free && s3 > 0.0)
      t.fail(t.has("confining_stress") ? "confining_stress" : "confining_stresses",
             "must be 0 with lateral: free (uniaxial test); use lateral: servo for a triaxial test");
  c.confining_stress = sc.confining.front();
  sc.stop_after_peak = t.number("stop_after_peak", 0.0, Range::non_negative());
  c.strain_rate = t.quantity("strain_rate", Dim::rate, 1.0, Range::positive());
  c.strain_limit = t.number("strain_limit", 0.02, {0.0, 0.5, true});
  c.post_peak_drop = t.number("post_peak_drop", 0.0, Range::between(0.0, 1.0));
  c.history_interval = t.integer("history_interval", 200, 1, 100'000'000);
  c.min_strain = t.number("min_strain", 0.005, Range::between(0.0, 0.5));
  c.consolidation_tolerance = t.number("consolidation_tolerance", 0.01, Range::positive());
  c.max_consolidation_steps = t.integer("max_consolidation_steps", 200000, 0);
  t.finish();
}

OutputSpec parse_output_section(ConfigNode o) {
  OutputSpec out;
  out.snapshots = o.integer("snapshots", 4, 2, 100000);
  // The interval itself, if the user would rather give that than a count (0: use the count).
  out.snapshot_strain = o.number("snapshot_strain", 0.0, Range::between(0.0, 1.0));
  out.snapshot_time = o.quantity("snapshot_time", Dim::time, 0.0, Range::between(0.0, 1e15));
  out.checkpoint_interval = o.quantity("checkpoint_interval", Dim::time, 60.0, Range::positive());
  out.plot = o.boolean("plot", true);
  out.vtp = o.boolean("vtp", false);
  o.finish();
  return out;
}

CompressionScenario parse_compression_scenario(ConfigDocument& doc) {
  CompressionScenario sc;
  ConfigNode root = doc.root();
  root.choice("scenario", kScenarioKinds, "compression");
  if (const std::string k = root.string("scenario", "compression"); k == "batch" || k == "transport" || k == "alteration")
    root.fail("scenario", fmt::format("{} is run by reactdem run, not by the DEM commands (sample, sweep, calibrate)", k));
  sc.title = root.string("title", "");
  sc.seed = static_cast<unsigned long>(root.integer("seed", 1, 0));
  sc.dem = dem::parse_dem_params(root.section("dem"));
  parse_sample_section(doc, root.section("sample"), sc);
  parse_test_section(root.section("test"), sc);
  sc.output = parse_output_section(root.section("output"));
  root.finish();
  return sc;
}

std::unique_ptr<ConfigDocument> validated_scenario(const std::string& file, const std::vector<std::string>& overrides,
                                                   CompressionScenario* out) {
  RunOptions o;
  o.scenario_file = file;
  o.overrides = overrides;
  auto doc = load_scenario(o);
  const CompressionScenario sc = parse_compression_scenario(*doc);
  if (out) *out = sc;
  return doc;
}

void set_run_time_step(dem::DemEngine& engine, const CompressionScenario& sc) {
  if (sc.dem.time_step > 0.0) {
    // A given time step above the stability estimate sqrt(m/k) (critical_time_step() without its
    // safety factor) blows the sample apart: every bond breaks, or the neighbour search fails.
    const double limit = engine.critical_time_step() / sc.dem.time_step_safety;
    if (sc.dem.time_step > limit)
      throw InputError(fmt::format("dem.time_step: {:.3g} s is {:.3g} times the critical time step of this sample "
                                   "({:.3g} s, sqrt(m/k) over its particles and bonds); give at most {:.3g} s, or remove "
                                   "the key for the automatic {:.3g} x critical",
                                   sc.dem.time_step, sc.dem.time_step / limit, limit, limit, sc.dem.time_step_safety));
    engine.set_time_step(sc.dem.time_step);
  } else {
    engine.set_time_step(engine.critical_time_step());
  }
}

SampleResult prepare_sample(dem::DemEngine& engine, const CompressionScenario& sc, std::mt19937_64& rng,
                            Progress& progress, const BuildCheckpoints* ck) {
  SampleResult r;
  if (sc.sample_file.empty()) {
    const dem::BuildProgress report = [&](const std::string& stage, double f) {
      progress.update(stage, engine.steps(), engine.time(), 0.3 * f);
    };
    dem::SampleBuilder builder(sc.sample, engine.params().contact);  // the law before the build changes it
    if (ck && ck->resume_build) {
      engine.restore(*ck->resume_engine);
      builder.load(*ck->resume_build);
    } else {
      builder.start(engine, rng);
    }
    // Chunks of about 1000 steps: a checkpoint or a stop waits at most that long (the chunking
    // leaves the build's bits unchanged, dem::SampleBuilder).
    constexpr long kBuildChunk = 1000;
    while (!builder.advance(engine, kBuildChunk, report)) {
      if (!ck || !ck->control.checkpoint_due()) continue;
      ck->save(engine.checkpoint(), builder.save(), rng);
      ck->control.checkpoint_written();
      ck->control.stop_if_asked(ck->resume_hint);
    }
    r.build = builder.report();
    if (!r.build.consolidated || r.build.unconverged_relaxes > 0)
      progress.note(fmt::format("warning: the sample build {}{}{} (raise sample.max_steps_per_stage or "
                                "sample.relax_tolerance)",
                                r.build.consolidated ? "" : "stopped its consolidation at the step cap before the seating stress",
                                !r.build.consolidated && r.build.unconverged_relaxes > 0 ? " and " : "",
                                r.build.unconverged_relaxes > 0
                                    ? fmt::format("ended {} relaxation(s) at their step cap", r.build.unconverged_relaxes)
                                    : std::string()));
    const auto text = [](const std::mt19937_64& g) {
      std::ostringstream o;
      o << g;
      return o.str();
    };
    r.state.rng_unbonded = text(rng);
    if (sc.dem.bond.lambda > 0.0) {
      r.state.unbonded = engine.checkpoint();
      r.bonds = engine.install_bonds(rng);
    }
    r.state.rng_bonded = text(rng);
  } else {
    r.bonds = load_sample(engine, sc.sample_file, sc.sample_file_bonds, &rng);
    if (!sc.sample_file_bonds && sc.dem.bond.lambda > 0.0) r.bonds = engine.install_bonds(rng);
    r.build.particles = engine.particles().size();
    r.build.porosity_packed = r.build.porosity_consolidated = engine.measure().porosity;
  }
  r.build.bonds = r.bonds;
  const auto z = engine.extent(2), x = engine.extent(0);
  r.height = z.second - z.first;
  r.diameter = engine.cylinder() ? 2.0 * engine.cylinder()->mean_radius() : x.second - x.first;
  set_run_time_step(engine, sc);
  return r;
}


SeriesResult run_triaxial_series(const dem::DemEngine& base, const CompressionScenario& sc, RunOutput& out,
                                 Progress& progress, const std::string& prefix, double progress_from, double progress_span,
                                 int event_offset, RunControl& control, const SeriesCheckpoint& checkpoint,
                                 const std::string& resume_hint, SeriesState state) {
  // One test per confining stress, each on a copy of the same built sample.
  const bool single = sc.confining.size() == 1 && prefix.empty();
  const std::size_t ntests = sc.confining.size();
  SeriesResult& series = state.result;
  if (series.tests.is_null()) series.tests = nlohmann::json::array();
  // A loading that cannot end in any sensible time (strain_rate: 1e-300 /s ran forever) is refused.
  constexpr double kMaxLoadingSteps = 1e9;
  const double loading_steps = sc.test.strain_limit / (sc.test.strain_rate * base.time_step());
  if (!(loading_steps <= kMaxLoadingSteps))
    throw InputError(fmt::format("test.strain_rate: {:g} /s needs about {:.3g} steps of {:.3g} s to reach "
                                 "test.strain_limit {:g} (at most {:g}); raise the strain rate or dem.density_scaling",
                                 sc.test.strain_rate, loading_steps, base.time_step(), sc.test.strain_limit,
                                 kMaxLoadingSteps));
  for (; state.test < ntests; ++state.test) {
    const std::size_t k = state.test;
    dem::CompressionSpec spec = sc.test;
    spec.confining_stress = sc.confining[k];
    if (!state.engine) {
      state.engine.emplace(base);
      state.run.emplace(spec, sc.stop_after_peak);
      state.next_snap = 0.0;
      state.test_wall = 0.0;
    }
    dem::DemEngine& run = *state.engine;
    auto seg_wall0 = std::chrono::steady_clock::now();
    const std::string name = single ? "compression" : fmt::format("{}triaxial_{:.2f}MPa", prefix, spec.confining_stress / 1e6);
    io::Table& hist = out.history(name, dem::compression_columns());
    const double strain_step = sc.output.snapshot_strain > 0.0
                                   ? sc.output.snapshot_strain
                                   : spec.strain_limit / static_cast<double>(sc.output.snapshots - 1);
    const double share = progress_span / static_cast<double>(ntests);
    const auto observe = [&](const dem::DemEngine& e, const dem::CompressionRow& r) {
      hist.append(dem::to_vector(r));
      if (r.axial_strain >= state.next_snap - 1e-12) {
        out.add_snapshot(capture(e, name, fmt::format("axial_strain={:.4f}", r.axial_strain)));
        state.next_snap += strain_step;
      }
      progress.update(name, e.steps(), e.time(),
                      progress_from + share * (static_cast<double>(k) + std::fmin(1.0, r.axial_strain / spec.strain_limit)));
    };
    // Between two chunks the state is whole: checkpoint there, and stop there when asked.
    while (state.run->advance(run, observe)) {
      if (!control.checkpoint_due()) continue;
      const auto now = std::chrono::steady_clock::now();
      state.test_wall += std::chrono::duration<double>(now - seg_wall0).count();
      seg_wall0 = now;
      out.set_events(event_offset + static_cast<int>(k), run.events());
      checkpoint(state);
      control.checkpoint_written();
      control.stop_if_asked(resume_hint);
    }
    state.test_wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - seg_wall0).count();
    const dem::CompressionResult& res = state.run->result();
    out.add_snapshot(capture(run, name, "final"));
    out.set_events(event_offset + static_cast<int>(k), run.events());
    series.consolidation_steps += res.consolidation_steps;
    series.loading_steps += res.loading_steps;
    std::vector<double> ea, q, el;
    for (const auto& r : res.rows) {
      ea.push_back(r.axial_strain);
      q.push_back(r.deviatoric_stress);
      el.push_back(r.lateral_strain);
    }
    const dem::CurveMetrics m = dem::curve_metrics(ea, q, el);
    series.peaks.push_back(m.peak_q);
    const dem::CompressionRow& last = res.rows.back();
    if (!res.consolidated)
      series.failures.push_back(fmt::format("{}: consolidation did not reach test.consolidation_tolerance ({:g}) within "
                                            "test.max_consolidation_steps ({}); raise the cap or the tolerance",
                                            name, spec.consolidation_tolerance, spec.max_consolidation_steps));
    if (res.max_confining_error >= 1.0)
      series.failures.push_back(fmt::format("{}: the confining servo error reached {:.0f} % (the lateral stress was not "
                                            "held); lower test.strain_rate or raise dem.servo settings",
                                            name, 100.0 * res.max_confining_error));
    series.tests.push_back({{"history", name},
                            {"confining_stress_Pa", spec.confining_stress},
                            {"peak_deviatoric_stress_Pa", m.peak_q},
                            {"axial_strain_at_peak", m.strain_at_peak},
                            {"young_modulus_Pa", m.young_modulus},
                            {"poisson_ratio", m.poisson_ratio},
                            {"residual_deviatoric_stress_Pa", m.has_residual ? m.residual_q : last.deviatoric_stress},
                            {"has_residual_stage", m.has_residual},
                            {"k_ac_Pa", m.k_ac},
                            {"brittleness_index", m.bi_p},
                            {"brittleness_bip1", m.bi_p1},
                            {"brittleness_bip2", m.bi_p2},
                            {"bonds_broken_tension", last.broken_tension},
                            {"bonds_broken_shear", last.broken_shear},
                            {"final_axial_strain", last.axial_strain},
                            {"final_volumetric_strain", last.volumetric_strain},
                            {"consolidated", res.consolidated},
                            {"max_confining_stress_error", res.max_confining_error},
                            {"max_confining_stress_error_to_peak", res.max_confining_error_to_peak},
                            {"max_inertia_number", res.max_inertia_number},
                            {"final_unbalanced_ratio", last.unbalanced_ratio},
                            {"steps", res.consolidation_steps + res.loading_steps},
                            {"wall_time_s", state.test_wall}});
    state.engine.reset();
    state.run.reset();
  }
  const std::vector<double>& peaks = series.peaks;
  for (const auto& t : series.tests)
    if (t["max_inertia_number"].get<double>() > dem::kQuasiStaticInertiaNumber)
      series.warnings.push_back(fmt::format(
          "{}: the inertia number reached {:.3g}, above the quasi-static limit {:g} (GDR MiDi 2004): inertia is in the "
          "result; lower test.strain_rate or dem.density_scaling",
          t["history"].get<std::string>(), t["max_inertia_number"].get<double>(), dem::kQuasiStaticInertiaNumber));
  if (ntests >= 2) {
    const dem::MohrCoulomb mc = dem::mohr_coulomb_fit(sc.confining, peaks);
    series.mohr_coulomb = {{"cohesion_Pa", mc.cohesion},
                           {"friction_angle_deg", mc.friction_angle * 180.0 / kPi},
                           {"ucs_intercept_Pa", mc.ucs},
                           {"slope", mc.slope}};
  }
  return series;
}

nlohmann::json make_sample(const RunOptions& opt) {
  // A resumed build reads the scenario (text and overrides) from its checkpoint.
  RunCheckpoint ckpt;
  auto doc = run_document(opt, ckpt, "sample");
  const CompressionScenario sc = parse_compression_scenario(*doc);
  if (opt.threads > 0) omp_set_num_threads(opt.threads);
  const auto wall0 = std::chrono::steady_clock::now();
  io::ensure_dir(opt.out);
  Progress progress(opt.quiet, opt.out / "run.log");
  RunControl control(sc.output.checkpoint_interval, opt.time_limit);
  dem::DemEngine engine(sc.dem);
  long build_steps = 0;
  const SampleResult smp = build_run_sample(engine, sc, *doc, opt, "sample", ckpt, control, progress,
                                            fmt::format("continue with 'reactdem sample --resume {}'", opt.out.string()),
                                            wall0, build_steps);
  progress.done();
  nlohmann::json prov = provenance(omp_get_max_threads(), opt.command_line, doc->text());
  if (ckpt.resumes > 0) prov["resumes"] = ckpt.resumes;
  const std::string file = (opt.out / "sample.h5").string();
  save_sample(engine, file, doc->effective(), prov, &smp.state);
  const std::vector<std::string>& table = engine.params().minerals;
  std::vector<long> grains(table.size(), 0), cements(table.size(), 0);
  for (auto m : engine.particles().mineral) ++grains[static_cast<std::size_t>(m)];
  for (auto m : engine.bonds().cement) ++cements[static_cast<std::size_t>(m)];
  nlohmann::json by_grain, by_cement;
  for (std::size_t m = 0; m < table.size(); ++m) {
    by_grain[table[m]] = grains[m];
    by_cement[table[m]] = cements[m];
  }
  nlohmann::json summary = {{"sample",
                             {{"file", file},
                              {"particles", engine.particles().size()},
                              {"bonds", smp.bonds},
                              {"porosity", smp.build.porosity_consolidated},
                              {"porosity_after_expansion", smp.build.porosity_packed},
                              {"diameter_m", smp.diameter},
                              {"height_m", smp.height},
                              {"grains_by_mineral", by_grain},
                              {"bonds_by_cement", by_cement},
                              {"build_steps", smp.build.steps},
                              {"build_neighbor_rebuilds", smp.build.neighbor_rebuilds},
                              {"build_consolidated", smp.build.consolidated},
                              {"build_unconverged_relaxes", smp.build.unconverged_relaxes}}},
                            {"provenance", prov},
                            {"effective_config", doc->effective()}};
  io::write_text_atomic(opt.out / "sample.json", summary.dump(2) + "\n");
  remove_run_checkpoint(opt.out);
  return summary;
}

std::string series_json(const SeriesResult& r) {
  return nlohmann::json{{"tests", r.tests.is_null() ? nlohmann::json::array() : r.tests},
                        {"peaks", r.peaks},
                        {"consolidation_steps", r.consolidation_steps},
                        {"loading_steps", r.loading_steps},
                        {"mohr_coulomb", r.mohr_coulomb},
                        {"failures", r.failures},
                        {"warnings", r.warnings}}
      .dump();
}

SeriesResult series_result(const std::string& text) {
  SeriesResult r;
  try {
    const nlohmann::json j = nlohmann::json::parse(text);
    r.tests = j.at("tests");
    r.peaks = j.at("peaks").get<std::vector<double>>();
    r.consolidation_steps = j.at("consolidation_steps").get<long>();
    r.loading_steps = j.at("loading_steps").get<long>();
    r.mohr_coulomb = j.at("mohr_coulomb");
    r.failures = j.at("failures").get<std::vector<std::string>>();
    r.warnings = j.at("warnings").get<std::vector<std::string>>();
  } catch (const nlohmann::json::exception& e) {
    throw InputError(fmt::format("checkpoint: the record of a finished series is damaged ({}); start the run again with "
                                 "--overwrite",
                                 e.what()));
  }
  return r;
}

/// The checkpoint of a compression run at `state` (the sample part is filled once by the caller).
void fill_series(RunCheckpoint& c, const SeriesState& state, const RunOutput& out) {
  c.test = state.test;
  c.in_test = state.engine.has_value();
  c.engine = c.in_test ? state.engine->checkpoint() : std::vector<char>{};
  c.run = c.in_test ? state.run->save() : std::vector<char>{};
  c.next_snap = state.next_snap;
  c.test_wall = state.test_wall;
  c.tests_json = state.result.tests.is_null() ? "[]" : state.result.tests.dump();
  c.peaks = state.result.peaks;
  c.consolidation_steps = state.result.consolidation_steps;
  c.loading_steps = state.result.loading_steps;
  c.failures = state.result.failures;
  c.output = out.save();
}

SeriesState series_from(const RunCheckpoint& c, const CompressionScenario& sc) {
  SeriesState state;
  if (c.test > sc.confining.size())
    throw InputError(fmt::format("checkpoint: test {} of a scenario with {}; start the run again with --overwrite", c.test,
                                 sc.confining.size()));
  state.test = c.test;
  state.result.tests = nlohmann::json::parse(c.tests_json);
  state.result.peaks = c.peaks;
  state.result.consolidation_steps = c.consolidation_steps;
  state.result.loading_steps = c.loading_steps;
  state.result.failures = c.failures;
  state.next_snap = c.next_snap;
  state.test_wall = c.test_wall;
  if (c.in_test) {
    if (c.test >= sc.confining.size()) throw InputError("checkpoint: a test in progress past the last; start again with --overwrite");
    state.engine.emplace(sc.dem);
    state.engine->restore(c.engine);
    dem::CompressionSpec spec = sc.test;
    spec.confining_stress = sc.confining[c.test];
    state.run.emplace(spec, sc.stop_after_peak);
    state.run->load(c.run);
  }
  return state;
}

std::unique_ptr<ConfigDocument> run_document(const RunOptions& opt, RunCheckpoint& ckpt, const std::string& kind) {
  if (!opt.resume) return load_scenario(opt);
  ckpt = read_run_checkpoint(opt.out);
  if (ckpt.kind != kind)
    throw InputError(fmt::format("{}/{}: a checkpoint of a {} run, not of a {} run", opt.out.string(), kCheckpointFile,
                                 ckpt.kind, kind));
  auto doc = ConfigDocument::from_string(ckpt.scenario_text, ckpt.scenario_name);
  for (const auto& o : ckpt.overrides) doc->apply_override(o);
  return doc;
}

void store_sample(RunCheckpoint& c, const std::string& kind, const ConfigDocument& doc, const RunOptions& opt,
                  const dem::DemEngine& sample, const SampleResult& s, long build_steps, const std::mt19937_64& rng) {
  c.kind = kind;
  c.scenario_name = doc.filename();
  c.scenario_text = doc.text();
  c.overrides = opt.overrides;
  std::ostringstream rs;
  rs << rng;
  c.rng = rs.str();
  c.sample = sample.checkpoint();
  c.sample_numbers = {s.build.porosity_packed, s.build.porosity_consolidated, s.diameter, s.height};
  c.sample_counts = {static_cast<std::int64_t>(s.build.particles), static_cast<std::int64_t>(s.bonds),
                     static_cast<std::int64_t>(build_steps)};
}

bool holds_sample(const RunCheckpoint& c) { return c.build.empty(); }

SampleResult build_run_sample(dem::DemEngine& engine, const CompressionScenario& sc, const ConfigDocument& doc,
                              const RunOptions& opt, const std::string& kind, RunCheckpoint& ckpt, RunControl& control,
                              Progress& progress, const std::string& resume_hint,
                              std::chrono::steady_clock::time_point wall0, long& build_steps) {
  std::mt19937_64 rng(sc.seed);
  const double wall_before = ckpt.wall_before;
  const std::vector<std::string> overrides = opt.resume ? ckpt.overrides : opt.overrides;  // --resume takes no --set
  BuildCheckpoints ck{control, resume_hint, {}};
  const std::vector<char> resume_engine = opt.resume ? ckpt.engine : std::vector<char>{};
  const std::vector<char> resume_build = opt.resume ? ckpt.build : std::vector<char>{};
  if (opt.resume) {
    std::istringstream rs(ckpt.rng);
    rs >> rng;
    if (rs.fail() || resume_build.empty() || resume_engine.empty())
      throw InputError(fmt::format("{}/{}: the sample build in progress is damaged; start the run again with --overwrite",
                                   opt.out.string(), kCheckpointFile));
    ck.resume_engine = &resume_engine;
    ck.resume_build = &resume_build;
    ckpt.resumes += 1;
    progress.note(fmt::format("resumed from {}/{} (resume {}): the sample build", opt.out.string(), kCheckpointFile,
                              ckpt.resumes));
  }
  ck.save = [&](const std::vector<char>& e, const std::vector<char>& b, const std::mt19937_64& g) {
    RunCheckpoint c;  // only the scenario and the build: nothing else has begun
    c.kind = kind;
    c.scenario_name = doc.filename();
    c.scenario_text = doc.text();
    c.overrides = overrides;
    std::ostringstream gs;
    gs << g;
    c.rng = gs.str();
    c.engine = e;
    c.build = b;
    c.resumes = ckpt.resumes;
    c.wall_before = wall_before + std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    write_run_checkpoint(opt.out, c);
    progress.note(fmt::format("checkpoint: sample build, step {}", engine.steps()));
  };
  const SampleResult smp = prepare_sample(engine, sc, rng, progress, &ck);
  build_steps = engine.steps();
  store_sample(ckpt, kind, doc, opt, engine, smp, build_steps, rng);
  ckpt.overrides = overrides;
  ckpt.engine.clear();
  ckpt.build.clear();
  return smp;
}

SampleResult restore_sample(const RunCheckpoint& c, const std::filesystem::path& dir, dem::DemEngine& sample,
                            long& build_steps) {
  if (c.sample_numbers.size() != 4 || c.sample_counts.size() != 3)
    throw InputError(fmt::format("{}/{}: the sample record is damaged; start the run again with --overwrite",
                                 dir.string(), kCheckpointFile));
  sample.restore(c.sample);
  SampleResult smp;
  smp.build.porosity_packed = c.sample_numbers[0];
  smp.build.porosity_consolidated = c.sample_numbers[1];
  smp.diameter = c.sample_numbers[2];
  smp.height = c.sample_numbers[3];
  smp.build.particles = static_cast<std::size_t>(c.sample_counts[0]);
  smp.bonds = smp.build.bonds = static_cast<std::size_t>(c.sample_counts[1]);
  build_steps = static_cast<long>(c.sample_counts[2]);
  return smp;
}

nlohmann::json run_scenario(const RunOptions& opt) {
  // A resumed run reads the scenario (text and overrides) from its checkpoint.
  RunCheckpoint ckpt;
  auto doc = run_document(opt, ckpt, "compression");
  const CompressionScenario sc = parse_compression_scenario(*doc);
  if (opt.threads > 0) omp_set_num_threads(opt.threads);
  const int threads = omp_get_max_threads();
  const auto wall0 = std::chrono::steady_clock::now();

  io::ensure_dir(opt.out);  // cleared and locked by the caller (main.cpp, run_checkpoint.hpp)
  nlohmann::json prov = provenance(threads, opt.command_line, doc->text());
  if (opt.resume) prov["resumes"] = ckpt.resumes + 1;
  RunOutput out(opt.out, doc->effective(), prov);
  out.set_input_warnings(doc->warnings(), opt.quiet);
  out.set_vtp(sc.output.vtp);
  Progress progress(opt.quiet, opt.out / "run.log");
  RunControl control(sc.output.checkpoint_interval, opt.time_limit);
  const std::string resume_hint = fmt::format("continue with 'reactdem run --resume {}'", opt.out.string());

  dem::DemEngine engine(sc.dem);
  SeriesState state;
  SampleResult smp;
  long build_steps = 0;
  const bool sample_ready = opt.resume && holds_sample(ckpt);
  if (sample_ready) {
    progress.note(fmt::format("resumed from {}/{} (resume {}): test {} of {}", opt.out.string(), kCheckpointFile,
                              ckpt.resumes + 1, ckpt.test + 1, sc.confining.size()));
    smp = restore_sample(ckpt, opt.out, engine, build_steps);
    out.load(ckpt.output);
    state = series_from(ckpt, sc);
    ckpt.resumes += 1;
  } else {
    smp = build_run_sample(engine, sc, *doc, opt, "compression", ckpt, control, progress, resume_hint, wall0, build_steps);
  }
  const double wall_before = ckpt.wall_before;
  const auto save = [&](const SeriesState& st) {
    fill_series(ckpt, st, out);
    ckpt.wall_before = wall_before + std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    write_run_checkpoint(opt.out, ckpt);
    out.write(false);
    progress.note(fmt::format("checkpoint: test {} of {}, step {}", st.test + 1, sc.confining.size(),
                              st.engine ? st.engine->steps() : engine.steps()));
  };
  // The built sample is the first checkpoint: a run killed during its first test keeps it.
  if (!sample_ready) {
    save(state);
    control.checkpoint_written();
    control.stop_if_asked(resume_hint);
  }
  const SeriesResult series =
      run_triaxial_series(engine, sc, out, progress, "", 0.3, 0.7, 0, control, save, resume_hint, std::move(state));
  const nlohmann::json& tests = series.tests;
  const bool single = sc.confining.size() == 1;
  progress.done();
  out.write(true);

  const double wall = wall_before + std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  nlohmann::json summary = {
      {"scenario", single ? "compression" : "triaxial"},
      {"title", sc.title},
      {"sample",
       {{"particles", engine.particles().size()},
        {"bonds", smp.bonds},
        {"porosity", smp.build.porosity_consolidated},
        {"porosity_after_expansion", smp.build.porosity_packed},
        {"diameter_m", smp.diameter},
        {"height_m", smp.height},
        {"file", sc.sample_file}}},
      {"triaxial", tests},
      {"compression", tests.front()},
      {"run",
       {{"time_step_s", engine.time_step()},
        {"density_scaling", sc.dem.density_scaling},
        {"build_steps", build_steps},
        {"consolidation_steps", series.consolidation_steps},
        {"loading_steps", series.loading_steps},
        {"neighbor_rebuilds", engine.neighbor_rebuilds()},
        {"threads", threads},
        {"resumes", ckpt.resumes},
        {"wall_time_s", wall}}},
  };
  if (!series.mohr_coulomb.is_null()) summary["mohr_coulomb"] = series.mohr_coulomb;
  if (!series.failures.empty()) summary["failures"] = series.failures;
  if (!series.warnings.empty()) summary["warnings"] = series.warnings;
  if (!opt.quiet)
    for (const auto& w : series.warnings) fmt::print(stderr, "reactdem: warning: {}\n", w);
  out.write_summary(summary);
  remove_run_checkpoint(opt.out);
  if (sc.output.plot) run_plot_script("plot_history.py", opt.out, opt.quiet);
  if (!series.failures.empty())
    throw ModelError(fmt::format("the run did not go as asked (outputs written to {}): {}", opt.out.string(),
                                 join(series.failures, "; ")));
  return summary;
}

}  // namespace rd::app
