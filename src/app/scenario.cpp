#include "app/scenario.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <chrono>
#include <cstdlib>
#include <random>

#include "app/default_scenario.hpp"
#include "app/progress.hpp"
#include "app/provenance.hpp"
#include "app/run_output.hpp"
#include "common/error.hpp"
#include "dem/dem_config.hpp"

#ifndef REACTDEM_SOURCE_DIR
#define REACTDEM_SOURCE_DIR "."
#endif

namespace rd::app {

namespace fs = std::filesystem;

std::unique_ptr<ConfigDocument> load_scenario(const RunOptions& opt) {
  auto doc = opt.scenario_file.empty() ? ConfigDocument::from_string(kDefaultScenario, "<embedded default scenario>")
                                       : ConfigDocument::from_file(opt.scenario_file);
  for (const auto& s : opt.overrides) doc->apply_override(s);
  return doc;
}

CompressionScenario parse_compression_scenario(ConfigDocument& doc) {
  CompressionScenario sc;
  ConfigNode root = doc.root();
  root.choice("scenario", {"compression"}, "compression");
  sc.title = root.string("title", "");
  sc.seed = static_cast<unsigned long>(root.integer("seed", 1, 0));
  sc.dem = dem::parse_dem_params(root.section("dem"));
  sc.sample = dem::parse_sample_spec(root.section("sample"));
  {
    ConfigNode t = root.section("test");
    dem::CompressionSpec& c = sc.test;
    const std::string lat = t.choice("lateral", {"servo", "rigid", "free"}, "servo");
    c.lateral = lat == "servo" ? dem::LateralBoundary::servo
                : lat == "rigid" ? dem::LateralBoundary::rigid
                                 : dem::LateralBoundary::free;
    c.confining_stress = t.quantity("confining_stress", Dim::pressure, 1e6, Range::non_negative());
    if (c.lateral == dem::LateralBoundary::free && c.confining_stress > 0.0)
      t.fail("confining_stress", "must be 0 with lateral: free (uniaxial test); use lateral: servo for a triaxial test");
    c.strain_rate = t.quantity("strain_rate", Dim::rate, 1.0, Range::positive());
    c.strain_limit = t.number("strain_limit", 0.02, {0.0, 0.5, true});
    c.post_peak_drop = t.number("post_peak_drop", 0.0, Range::between(0.0, 1.0));
    c.history_interval = t.integer("history_interval", 200, 1, 100'000'000);
    c.consolidation_tolerance = t.number("consolidation_tolerance", 0.01, Range::positive());
    c.max_consolidation_steps = t.integer("max_consolidation_steps", 200000, 0);
    t.finish();
  }
  {
    ConfigNode o = root.section("output");
    sc.output.snapshots = o.integer("snapshots", 4, 2, 100000);
    sc.output.checkpoint_interval = o.quantity("checkpoint_interval", Dim::time, 60.0, Range::positive());
    sc.output.plot = o.boolean("plot", true);
    o.finish();
  }
  root.finish();
  return sc;
}

namespace {

void plot(const fs::path& out, bool quiet) {
  const fs::path script = fs::path(REACTDEM_SOURCE_DIR) / "scripts" / "plot_history.py";
  if (!fs::exists(script)) return;
  // Debian's interpreter (python3-matplotlib is a Debian package), whatever python3 is first on PATH.
  const std::string py = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  const std::string cmd = fmt::format("{} '{}' '{}' > '{}' 2>&1", py, script.string(), out.string(),
                                      (out / "plot.log").string());
  if (std::system(cmd.c_str()) != 0 && !quiet)
    fmt::print(stderr, "warning: plotting failed (see {}); the data files are complete\n", (out / "plot.log").string());
}

}  // namespace

nlohmann::json run_scenario(const RunOptions& opt) {
  auto doc = load_scenario(opt);
  const CompressionScenario sc = parse_compression_scenario(*doc);
  if (opt.threads > 0) omp_set_num_threads(opt.threads);
  const int threads = omp_get_max_threads();
  const auto wall0 = std::chrono::steady_clock::now();

  RunOutput out(opt.out, doc->effective(), provenance(threads));
  Progress progress(opt.quiet);
  dem::DemEngine engine(sc.dem);
  std::mt19937_64 rng(sc.seed);
  const dem::BuildReport build = dem::build_sample(engine, sc.sample, rng, [&](const std::string& stage, double f) {
    progress.update(stage, engine.steps(), engine.time(), 0.3 * f);
  });
  const std::size_t nbonds = sc.dem.bond.lambda > 0.0 ? engine.install_bonds(rng) : 0;
  if (sc.dem.time_step > 0.0) engine.set_time_step(sc.dem.time_step);
  else engine.set_time_step(engine.critical_time_step());
  const long build_steps = engine.steps();

  io::Table& hist = out.history("compression", dem::compression_columns());
  const double strain_step = sc.test.strain_limit / static_cast<double>(sc.output.snapshots - 1);
  double next_snap = 0.0;
  auto last_ckpt = std::chrono::steady_clock::now();
  const dem::CompressionResult res =
      dem::run_compression(engine, sc.test, [&](const dem::DemEngine& e, const dem::CompressionRow& r) {
        hist.append(dem::to_vector(r));
        if (r.axial_strain >= next_snap - 1e-12) {
          out.add_snapshot(capture(e, fmt::format("axial_strain={:.4f}", r.axial_strain)));
          next_snap += strain_step;
        }
        progress.update("axial loading", e.steps(), e.time(), 0.3 + 0.7 * std::fmin(1.0, r.axial_strain / sc.test.strain_limit));
        const auto now = std::chrono::steady_clock::now();
        if (std::chrono::duration<double>(now - last_ckpt).count() > sc.output.checkpoint_interval) {
          out.set_events(e.events());
          out.write(false);
          last_ckpt = now;
        }
      });
  progress.done();
  if (res.rows.empty() || res.rows.back().axial_strain > next_snap - strain_step + 1e-12)
    out.add_snapshot(capture(engine, "final"));
  out.set_events(engine.events());
  out.write(true);

  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  const dem::CompressionRow& last = res.rows.back();
  nlohmann::json summary = {
      {"scenario", "compression"},
      {"title", sc.title},
      {"sample",
       {{"particles", engine.particles().size()},
        {"bonds", nbonds},
        {"porosity", build.porosity_consolidated},
        {"porosity_after_expansion", build.porosity_packed},
        {"diameter_m", sc.sample.shape == dem::SampleShape::cylinder ? sc.sample.diameter : 0.0},
        {"height_m", sc.sample.shape == dem::SampleShape::cylinder ? sc.sample.height : sc.sample.box.z()}}},
      {"compression",
       {{"confining_stress_Pa", sc.test.confining_stress},
        {"peak_deviatoric_stress_Pa", res.peak_deviatoric_stress},
        {"axial_strain_at_peak", res.axial_strain_at_peak},
        {"final_axial_strain", last.axial_strain},
        {"final_volumetric_strain", last.volumetric_strain},
        {"bonds_broken_tension", last.broken_tension},
        {"bonds_broken_shear", last.broken_shear},
        {"max_confining_stress_error", res.max_confining_error},
        {"max_inertia_number", res.max_inertia_number},
        {"final_unbalanced_ratio", last.unbalanced_ratio}}},
      {"run",
       {{"time_step_s", engine.time_step()},
        {"density_scaling", sc.dem.density_scaling},
        {"build_steps", build_steps},
        {"consolidation_steps", res.consolidation_steps},
        {"loading_steps", res.loading_steps},
        {"neighbor_rebuilds", engine.neighbor_rebuilds()},
        {"threads", threads},
        {"wall_time_s", wall}}},
  };
  out.write_summary(summary);
  if (sc.output.plot) plot(opt.out, opt.quiet);
  return summary;
}

}  // namespace rd::app
