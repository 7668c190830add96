#include "app/studies.hpp"
#include "app/plotting.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <nlopt.hpp>

#include "app/chem_scenario.hpp"
#include "app/ensemble.hpp"
#include "app/scenario.hpp"
#include "common/config.hpp"
#include "common/error.hpp"
#include "common/text.hpp"
#include "io/atomic_file.hpp"
#include "io/table.hpp"


namespace rd::app {

namespace fs = std::filesystem;

namespace {

/// The macro-properties recorded for every point: per test, named by its confining stress
/// ("peak_q_Pa_sigma3_0.5MPa": the unit of the value, then the test it belongs to), and the
/// Mohr-Coulomb fit.
std::vector<std::pair<std::string, std::string>> macro_columns(const std::vector<double>& confining) {
  std::vector<std::pair<std::string, std::string>> c;
  const std::size_t ntests = confining.size();
  for (std::size_t k = 0; k < ntests; ++k) {
    const std::string test = fmt::format("sigma3_{:g}MPa", confining[k] / 1e6);
    c.emplace_back("peak_q_Pa_" + test, fmt::format("triaxial.{}.peak_deviatoric_stress_Pa", k));
    c.emplace_back("E50_Pa_" + test, fmt::format("triaxial.{}.young_modulus_Pa", k));
    c.emplace_back("BIp_" + test, fmt::format("triaxial.{}.brittleness_index", k));
    c.emplace_back("poisson_" + test, fmt::format("triaxial.{}.poisson_ratio", k));
  }
  if (ntests >= 2) {
    c.emplace_back("cohesion_Pa", "mohr_coulomb.cohesion_Pa");
    c.emplace_back("friction_angle_deg", "mohr_coulomb.friction_angle_deg");
  }
  return c;
}

/// Builds the scenario's sample once into OUT/sample and returns the overrides that make every
/// point read it and install its own bonds.
std::vector<std::string> shared_sample(const std::string& scenario, const std::vector<std::string>& overrides,
                                       const fs::path& out, bool quiet) {
  RunOptions o;
  o.scenario_file = scenario;
  o.overrides = overrides;
  o.out = out / "sample";
  o.quiet = true;
  const nlohmann::json s = make_sample(o);
  if (!quiet)
    fmt::print("reactdem: shared sample {} ({} particles)\n", s["sample"]["file"].get<std::string>(),
               s["sample"]["particles"].get<long>());
  return {"sample={file: \"" + fs::absolute(s["sample"]["file"].get<std::string>()).string() + "\", bonds: install}"};
}

/// For batch (chemistry) scenarios: per kinetic mineral t50, t99 and the amount dissolved, and the
/// final pH. Empty for DEM scenarios.
std::vector<std::pair<std::string, std::string>> batch_columns(const std::string& scenario,
                                                               const std::vector<std::string>& overrides) {
  RunOptions o;
  o.scenario_file = scenario;
  o.overrides = overrides;
  auto doc = load_scenario(o);
  if (scenario_kind(*doc) != "batch") return {};
  const BatchScenario sc = parse_batch_scenario(*doc);
  std::vector<std::pair<std::string, std::string>> c;
  for (std::size_t k = 0; k < sc.problem.minerals.size(); ++k) {
    const std::string& m = sc.problem.minerals[k].name;
    c.emplace_back("t50_" + m + "_s", fmt::format("minerals.{}.t50_s", k));
    c.emplace_back("t99_" + m + "_s", fmt::format("minerals.{}.t99_s", k));
    c.emplace_back("dissolved_" + m + "_mol", fmt::format("minerals.{}.dissolved_final_mol", k));
  }
  c.emplace_back("final_pH", "final_solution.pH");
  return c;
}

/// Validates one point's configuration, whatever the scenario kind.
void validate_point(const std::string& scenario, const std::vector<std::string>& overrides) {
  RunOptions o;
  o.scenario_file = scenario;
  o.overrides = overrides;
  auto doc = load_scenario(o);
  if (scenario_kind(*doc) == "batch") parse_batch_scenario(*doc);
  else parse_compression_scenario(*doc);
}

std::vector<double> confining_stresses(const std::string& scenario, const std::vector<std::string>& overrides) {
  CompressionScenario sc;
  validated_scenario(scenario, overrides, &sc);
  return sc.confining;
}

}  // namespace

nlohmann::json run_sweep(const SweepOptions& opt) {
  if (opt.params.empty()) throw InputError("sweep: give at least one --param KEY=LO:HI:N");
  struct Param {
    std::string key;
    std::vector<std::string> values;
  };
  std::vector<Param> params;
  bool touches_sample = false;
  for (const auto& p : opt.params) {
    const auto eq = p.find('=');
    if (eq == std::string::npos || eq == 0) throw InputError(fmt::format("--param {}: expected KEY=LO:HI:N", p));
    params.push_back({p.substr(0, eq), parse_range(p.substr(eq + 1), "--param " + p)});
    touches_sample = touches_sample || params.back().key.rfind("sample.", 0) == 0;
  }
  // Validate every point's configuration before any run starts.
  std::vector<std::vector<std::string>> sets;
  if (opt.grid) {
    sets.emplace_back();
    for (const auto& p : params) {
      std::vector<std::vector<std::string>> next;
      for (const auto& s : sets)
        for (const auto& v : p.values) {
          auto t = s;
          t.push_back(p.key + "=" + v);
          next.push_back(t);
        }
      sets = next;
    }
  } else {
    sets.emplace_back();  // the scenario itself
    for (const auto& p : params)
      for (const auto& v : p.values) sets.push_back({p.key + "=" + v});
  }
  for (const auto& s : sets) {
    std::vector<std::string> o = opt.overrides;
    o.insert(o.end(), s.begin(), s.end());
    validate_point(opt.scenario_file, o);
  }
  io::ensure_dir(opt.out);
  std::vector<std::string> base = opt.overrides;
  const auto chem_cols = batch_columns(opt.scenario_file, opt.overrides);
  const bool batch = !chem_cols.empty();
  if (!touches_sample && !batch) {
    const auto s = shared_sample(opt.scenario_file, opt.overrides, opt.out, opt.quiet);
    base.insert(base.end(), s.begin(), s.end());
  }
  std::vector<EnsemblePoint> pts;
  for (std::size_t k = 0; k < sets.size(); ++k) pts.push_back({sets[k], opt.out / fmt::format("run_{:03d}", k), {}});
  if (!opt.quiet) fmt::print("reactdem: sweep of {} runs, {} at a time\n", pts.size(), opt.jobs);
  const auto res = run_ensemble(opt.scenario_file, base, pts, opt.jobs);

  const auto macro = batch ? chem_cols : macro_columns(confining_stresses(opt.scenario_file, opt.overrides));
  std::vector<std::string> cols{"run"};
  for (const auto& p : params) cols.push_back(p.key);
  for (const auto& m : macro) cols.push_back(m.first);
  io::Table table(cols);
  nlohmann::json rows = nlohmann::json::array();
  for (std::size_t k = 0; k < pts.size(); ++k) {
    std::vector<double> row{static_cast<double>(k)};
    // One-at-a-time sweeps run the scenario itself first (run 0, the baseline every point is read against).
    nlohmann::json jr = {{"run", k}, {"ok", res[k].ok}, {"overrides", sets[k]}, {"baseline", !opt.grid && k == 0}};
    for (const auto& p : params) {
      // The value this point used (the scenario's own value for the baseline / other params).
      const double v = res[k].ok ? summary_value(res[k].summary["effective_config"], p.key) : std::nan("");
      row.push_back(v);
      jr[p.key] = v;
    }
    for (const auto& m : macro) {
      const double v = res[k].ok ? summary_value(res[k].summary, m.second) : std::nan("");
      row.push_back(v);
      jr[m.first] = v;
    }
    if (!res[k].ok) {
      jr["error"] = res[k].error;
      if (!opt.quiet) fmt::print(stderr, "warning: sweep run {} failed: {}\n", k, res[k].error);
    }
    table.append(row);
    rows.push_back(jr);
  }
  io::write_text_atomic(opt.out / "sweep.csv", io::to_csv(table));
  nlohmann::json report = {{"scenario", opt.scenario_file}, {"mode", opt.grid ? "grid" : "one_at_a_time"},
                           {"baseline_run", opt.grid ? nlohmann::json(nullptr) : nlohmann::json(0)},
                           {"params", nlohmann::json::array()}, {"rows", rows}};
  for (const auto& p : params) report["params"].push_back({{"key", p.key}, {"values", p.values}});
  // Sensitivity: the range of each macro-property over each parameter's values (one at a time).
  if (!opt.grid) {
    nlohmann::json sens;
    std::size_t first = 1;
    for (const auto& p : params) {
      nlohmann::json ps;
      for (std::size_t c = 0; c < macro.size(); ++c) {
        double lo = std::numeric_limits<double>::infinity(), hi = -lo;
        for (std::size_t k = first; k < first + p.values.size(); ++k) {
          const double v = table.data[1 + params.size() + c][k];
          if (std::isfinite(v)) {
            lo = std::fmin(lo, v);
            hi = std::fmax(hi, v);
          }
        }
        ps[macro[c].first] = std::isfinite(lo) ? hi - lo : std::nan("");
      }
      sens[p.key] = ps;
      first += p.values.size();
    }
    report["range_of_each_property_over_each_parameter"] = sens;
  }
  io::write_text_atomic(opt.out / "sweep.json", report.dump(2) + "\n");
  run_plot_script("plot_sweep.py", opt.out, false);
  return report;
}

// ---------------------------------------------------------------------------- calibration

nlohmann::json run_calibration(const CalibrateOptions& opt) {
  auto doc = ConfigDocument::from_file(opt.calibration_file);
  ConfigNode root = doc->root();
  std::string scenario = root.string("scenario", std::nullopt);
  if (fs::path(scenario).is_relative()) scenario = (fs::path(opt.calibration_file).parent_path() / scenario).string();
  if (!fs::exists(scenario)) root.fail("scenario", fmt::format("scenario file '{}' not found", scenario));
  std::vector<std::string> base;  // overrides of the base scenario, validated with it below
  for (const auto& [k, v] : root.raw_entries("set")) base.push_back(k + "=" + v);
  struct Param {
    std::string key, unit;
    double lo, hi, start, scale;
  };
  std::vector<Param> params;
  for (ConfigNode p : root.list("parameters")) {
    Param q;
    q.key = p.string("key", std::nullopt);
    q.unit = p.string("unit", "");
    // Bounds are plain numbers in `unit` (what the override will carry).
    q.lo = p.number("min", std::nullopt);
    q.hi = p.number("max", std::nullopt);
    if (!(q.hi > q.lo)) p.fail("max", "must be greater than min");
    q.start = p.number("start", 0.5 * (q.lo + q.hi), Range::between(q.lo, q.hi));
    p.finish();
    params.push_back(q);
  }
  if (params.empty()) root.fail("parameters", "give at least one parameter: - {key: dem.bond.tensile_strength, unit: MPa, min: 5, max: 30}");
  const std::size_t ntests = confining_stresses(scenario, base).size();
  std::vector<double> target_peaks;
  double target_E = 0.0;
  {
    ConfigNode t = root.section("targets");
    if (t.has("peak_deviatoric_stress")) {
      target_peaks = t.quantities("peak_deviatoric_stress", Dim::pressure, std::nullopt, Range::positive());
      if (target_peaks.size() != ntests)
        t.fail("peak_deviatoric_stress", fmt::format("give one target per confining stress of the scenario ({}), found {}",
                                                     ntests, target_peaks.size()));
    }
    target_E = t.quantity("young_modulus", Dim::pressure, 0.0, Range::non_negative());
    t.finish();
    if (target_peaks.empty() && target_E == 0.0) root.fail("targets", "give peak_deviatoric_stress and/or young_modulus");
  }
  std::string algorithm;
  long max_eval = 30;
  double xtol = 1e-3;
  {
    ConfigNode o = root.section("optimizer");
    algorithm = o.choice("algorithm", {"bobyqa", "neldermead", "cobyla"}, "bobyqa");
    max_eval = o.integer("max_evaluations", 30, 1, 10000);
    xtol = o.number("relative_tolerance", 1e-3, Range::positive());
    o.finish();
  }
  root.finish();
  // Validate the base scenario with the start values before running anything.
  auto overrides_for = [&](const std::vector<double>& x) {
    std::vector<std::string> o;
    for (std::size_t i = 0; i < params.size(); ++i) {
      const double v = params[i].lo + x[i] * (params[i].hi - params[i].lo);
      o.push_back(params[i].key + "=" + (params[i].unit.empty() ? fmt::format("{:.10g}", v) : fmt::format("\"{:.10g} {}\"", v, params[i].unit)));
    }
    return o;
  };
  std::vector<double> x0;
  for (const auto& p : params) x0.push_back((p.start - p.lo) / (p.hi - p.lo));
  {
    std::vector<std::string> o = base;
    const auto extra = overrides_for(x0);
    o.insert(o.end(), extra.begin(), extra.end());
    validated_scenario(scenario, o);
  }
  io::ensure_dir(opt.out);
  std::vector<std::string> shared = base;
  bool touches_sample = false;
  for (const auto& p : params) touches_sample = touches_sample || p.key.rfind("sample.", 0) == 0;
  if (!touches_sample) {
    const auto s = shared_sample(scenario, base, opt.out, opt.quiet);
    shared.insert(shared.end(), s.begin(), s.end());
  }

  // Objective: sum of squared relative misfits (each target counts once).
  nlohmann::json history = nlohmann::json::array();
  long evals = 0;
  auto objective = [&](const std::vector<double>& x) {
    const std::vector<EnsemblePoint> pts{{overrides_for(x), opt.out / fmt::format("eval_{:03d}", evals), {}}};
    const auto r = run_ensemble(scenario, shared, pts, 1, opt.jobs > 1 ? opt.jobs : 0);
    double f = 0.0;
    nlohmann::json h = {{"evaluation", evals}, {"overrides", pts[0].overrides}};
    if (!r[0].ok) {
      f = 1e6;  // a failed run is a very bad point, not the end of the calibration
      h["error"] = r[0].error;
    } else {
      for (std::size_t k = 0; k < target_peaks.size(); ++k) {
        const double sim = summary_value(r[0].summary, fmt::format("triaxial.{}.peak_deviatoric_stress_Pa", k));
        f += std::pow(sim / target_peaks[k] - 1.0, 2);
        h["peak_q_Pa"].push_back(sim);
      }
      if (target_E > 0.0) {
        double e = 0.0;
        for (std::size_t k = 0; k < ntests; ++k) e += summary_value(r[0].summary, fmt::format("triaxial.{}.young_modulus_Pa", k));
        e /= static_cast<double>(ntests);
        f += std::pow(e / target_E - 1.0, 2);
        h["young_modulus_Pa"] = e;
      }
    }
    h["objective"] = f;
    history.push_back(h);
    if (!opt.quiet) fmt::print("  evaluation {:3d}: {}  objective {:.4g}\n", evals, join(pts[0].overrides, " "), f);
    ++evals;
    return f;
  };
  const nlopt::algorithm alg = algorithm == "bobyqa" ? nlopt::LN_BOBYQA : algorithm == "cobyla" ? nlopt::LN_COBYLA : nlopt::LN_NELDERMEAD;
  nlopt::opt solver(alg, static_cast<unsigned>(params.size()));
  solver.set_lower_bounds(std::vector<double>(params.size(), 0.0));
  solver.set_upper_bounds(std::vector<double>(params.size(), 1.0));
  solver.set_xtol_rel(xtol);
  solver.set_maxeval(static_cast<int>(max_eval));
  solver.set_initial_step(std::vector<double>(params.size(), 0.1));
  struct Ctx {
    decltype(objective)* f;
  } ctx{&objective};
  solver.set_min_objective(
      [](const std::vector<double>& x, std::vector<double>&, void* data) { return (*static_cast<Ctx*>(data)->f)(x); }, &ctx);
  std::vector<double> x = x0;
  double best = 0.0;
  std::string status;
  try {
    const nlopt::result rc = solver.optimize(x, best);
    status = fmt::format("nlopt result {}", static_cast<int>(rc));
  } catch (const nlopt::roundoff_limited&) {
    status = "stopped: round-off limited";
    best = solver.last_optimum_value();
  } catch (const std::runtime_error& e) {
    // Evaluation budget exhausted or NLopt failure: keep the best point seen.
    status = std::string("stopped: ") + e.what();
    best = solver.last_optimum_value();
  }
  // The best evaluation recorded (NLopt returns its best x as well).
  std::size_t ib = 0;
  for (std::size_t k = 0; k < history.size(); ++k)
    if (history[k]["objective"].get<double>() < history[ib]["objective"].get<double>()) ib = k;
  nlohmann::json calibrated;
  const auto best_over = history[ib]["overrides"].get<std::vector<std::string>>();
  for (std::size_t i = 0; i < params.size(); ++i) {
    std::string v = best_over[i].substr(best_over[i].find('=') + 1);
    if (v.size() >= 2 && v.front() == '"' && v.back() == '"') v = v.substr(1, v.size() - 2);
    calibrated[params[i].key] = v;
  }
  nlohmann::json report = {{"scenario", scenario},
                           {"algorithm", algorithm},
                           {"status", status},
                           {"evaluations", evals},
                           {"best_objective", history[ib]["objective"]},
                           {"calibrated", calibrated},
                           {"targets", {{"peak_deviatoric_stress_Pa", target_peaks}, {"young_modulus_Pa", target_E}}},
                           {"best", history[ib]},
                           {"history", history}};
  io::write_text_atomic(opt.out / "fit_report.json", report.dump(2) + "\n");
  // The calibrated scenario: the base scenario's effective configuration with the best values
  // (JSON is valid YAML: `reactdem run OUT/calibrated.yaml` runs it).
  {
    std::vector<std::string> o = base;
    o.insert(o.end(), best_over.begin(), best_over.end());
    const auto d = validated_scenario(scenario, o);
    io::write_text_atomic(opt.out / "calibrated.yaml",
                          "# calibrated by reactdem calibrate " + opt.calibration_file + "\n" + d->effective().dump(2) + "\n");
  }
  return report;
}

}  // namespace rd::app
