// reactdem command line. Every error ends here as one clear message and a non-zero status:
// 2 bad input, 3 model/solver failure, 4 file I/O failure, 5 stopped early with a checkpoint
// (SIGINT, SIGTERM, --time-limit; `reactdem run --resume OUT` continues), 1 anything else.
// Never a stack trace.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <iostream>

#include "common/process.hpp"
#include "app/default_scenario.hpp"
#include "app/run_output.hpp"
#include "app/scenario.hpp"
#include "app/chem_scenario.hpp"
#include "common/units.hpp"
#include <cmath>
#include "app/studies.hpp"
#include "app/pore_bridge.hpp"
#include "app/transport_scenario.hpp"
#include "app/alteration_scenario.hpp"
#include "app/diagnose_study.hpp"
#include "pore/conductance.hpp"
#include "common/error.hpp"
#include "io/atomic_file.hpp"
#include "app/run_checkpoint.hpp"
#include "common/text.hpp"

#include <optional>

namespace {
/// The headline numbers of a compression or triaxial run on stdout.
void print_compression(const nlohmann::json& s, const std::string& out_dir) {
  fmt::print("reactdem: {} particles, {} bonds, porosity {:.3f}\n", s["sample"]["particles"].get<long>(),
             s["sample"]["bonds"].get<long>(), s["sample"]["porosity"].get<double>());
  for (const auto& c : s["triaxial"]) {
    fmt::print("  sigma_3 {:.3g} MPa: peak q {:.3f} MPa at axial strain {:.4f}, E50 {:.3g} GPa, nu {:.3f}, BIp {:.3f}\n",
               c["confining_stress_Pa"].get<double>() / 1e6, c["peak_deviatoric_stress_Pa"].get<double>() / 1e6,
               c["axial_strain_at_peak"].get<double>(), c["young_modulus_Pa"].get<double>() / 1e9,
               c["poisson_ratio"].get<double>(), c["brittleness_index"].get<double>());
    fmt::print("    bonds broken: {} tension, {} shear; max inertia number {:.2e}\n",
               c["bonds_broken_tension"].get<long>(), c["bonds_broken_shear"].get<long>(),
               c["max_inertia_number"].get<double>());
  }
  if (s.contains("mohr_coulomb"))
    fmt::print("  Mohr-Coulomb: cohesion {:.3f} MPa, friction angle {:.1f} deg\n",
               s["mohr_coulomb"]["cohesion_Pa"].get<double>() / 1e6,
               s["mohr_coulomb"]["friction_angle_deg"].get<double>());
  fmt::print("  wall time {:.1f} s; results in {}/ (summary.json, run.h5, run.xdmf, histories/*.csv)\n",
             s["run"]["wall_time_s"].get<double>(), out_dir);
}

/// The headline numbers of an alteration run on stdout.
void print_alteration(const nlohmann::json& s, const std::string& out_dir) {
  const auto& a = s["alteration"];
  const auto& i = a["initial"];
  const auto& f = a["final"];
  fmt::print("reactdem: {} alteration ({} chemistry), {:g} s in {} coupled steps ({})\n", a["path"].get<std::string>(),
             a["chemistry"].get<std::string>(), f["t_s"].get<double>(), a["coupled_steps"].get<long>(),
             a["stop_reason"].get<std::string>());
  fmt::print("  axial strain {:.4e}, lateral strain {:.4e}, k0 {:.4f} -> {:.4f}\n", f["axial_strain"].get<double>(),
             f["lateral_strain"].get<double>(), i["k0"].get<double>(), f["k0"].get<double>());
  fmt::print("  bonds intact {} -> {} (dissolved {}, tension {}, shear {}), grains removed {}\n", i["bonds_intact"].get<double>(),
             f["bonds_intact"].get<double>(), f["bonds_dissolved"].get<double>(), f["bonds_broken_tension"].get<double>(),
             f["bonds_broken_shear"].get<double>(), f["grains_removed"].get<double>());
  fmt::print("  conservation error {:.2e} (max relative per step), {:.0f} DEM steps per relax on average; results in "
             "{}/ (summary.json, run.h5, histories/alteration.csv, alteration.png; docs/alteration.md lists them)\n",
             a["max_conservation_error"].get<double>(), a["relax"]["steps_mean"].get<double>(), out_dir);
}
}  // namespace

/// --time-limit DURATION ("2h", "30min") in s; InputError unless a positive time.
double parse_time_limit(const std::string& text) {
  std::string why;
  const auto t = rd::parse_quantity(text, rd::Dim::time, &why);
  if (!t || !(*t > 0.0)) throw rd::InputError(fmt::format("--time-limit '{}': {}", text, t ? "must be positive" : why));
  return *t;
}

int main(int argc, char** argv) {
  rd::default_process_environment(argv);
  CLI::App app{"reactdem: CO2-driven chemo-mechanical alteration of cemented sandstone (bonded-particle DEM)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("reactdem ") + REACTDEM_VERSION);

  // An output folder must be named: "" would write into the current directory.
  const CLI::Validator named_folder(
      [](std::string& dir) { return dir.empty() ? std::string("the output folder name is empty") : std::string(); },
      "DIR");
  rd::app::RunOptions run;
  std::string out_dir = "out";
  auto* cmd_run = app.add_subcommand("run", "run a scenario (the embedded default without a file)");
  cmd_run->add_option("scenario", run.scenario_file, "scenario YAML file")->check(CLI::ExistingFile);
  cmd_run->add_option("--out,-o", out_dir, "output folder (created)")->check(named_folder)->capture_default_str();
  cmd_run->add_option("--threads,-j", run.threads, "OpenMP threads (default: all cores)")->check(CLI::Range(0, 4096));
  cmd_run->add_flag("--quiet,-q", run.quiet, "no progress output");
  // --set takes one KEY=VALUE per occurrence (repeat it), so a scenario file after it is the scenario.
  cmd_run->add_option("--set", run.overrides, "override a scenario value: KEY.PATH=VALUE (repeatable)")->allow_extra_args(false);
  bool check_only = false;
  auto* opt_check = cmd_run->add_flag("--check", check_only, "validate the scenario and print the effective configuration; run nothing");
  std::string resume_dir, time_limit;
  auto* opt_resume = cmd_run->add_option("--resume", resume_dir,
                                         "continue the interrupted run in this folder from its checkpoint.bin (the "
                                         "scenario and overrides come from the checkpoint)")
                         ->check(named_folder);
  opt_resume->excludes("scenario")->excludes("--set")->excludes("--out")->excludes(opt_check);
  auto* opt_overwrite = cmd_run->add_flag("--overwrite", run.overwrite,
                                          "start again in a folder that holds an interrupted run's checkpoint (discards it)");
  opt_overwrite->excludes(opt_resume);
  cmd_run->add_option("--time-limit", time_limit,
                      "wall time after which the run writes its checkpoint and stops with status 5, e.g. 2h or 30min");

  rd::app::RunOptions smp;
  std::string smp_out = "sample";
  auto* cmd_sample = app.add_subcommand("sample", "build a scenario's sample, bond it and save it (OUT/sample.h5)");
  cmd_sample->add_option("scenario", smp.scenario_file, "scenario YAML file")->check(CLI::ExistingFile);
  cmd_sample->add_option("--out,-o", smp_out, "output folder (created)")->check(named_folder)->capture_default_str();
  cmd_sample->add_option("--threads,-j", smp.threads, "OpenMP threads")->check(CLI::Range(0, 4096));
  cmd_sample->add_flag("--quiet,-q", smp.quiet, "no progress output");
  cmd_sample->add_option("--set", smp.overrides, "override a scenario value: KEY.PATH=VALUE (repeatable)")->allow_extra_args(false);
  std::string smp_resume, smp_time_limit;
  auto* smp_opt_resume = cmd_sample->add_option("--resume", smp_resume,
                                                "continue the interrupted sample build in this folder from its "
                                                "checkpoint.bin (the scenario and overrides come from the checkpoint)")
                             ->check(named_folder);
  smp_opt_resume->excludes("scenario")->excludes("--set")->excludes("--out");
  cmd_sample->add_flag("--overwrite", smp.overwrite, "start again in a folder that holds an interrupted build's checkpoint")
      ->excludes(smp_opt_resume);
  cmd_sample->add_option("--time-limit", smp_time_limit,
                         "wall time after which the build writes its checkpoint and stops with status 5, e.g. 2h");

  rd::app::SweepOptions sw;
  std::string sw_out = "sweep";
  std::string sw_mode = "oat";
  auto* cmd_sweep = app.add_subcommand("sweep", "map macro-properties against micro-parameters (one at a time or a grid)");
  cmd_sweep->add_option("scenario", sw.scenario_file, "scenario YAML file")->required()->check(CLI::ExistingFile);
  cmd_sweep->add_option("--param,-p", sw.params, "KEY=LO:HI:N, e.g. dem.bond.lambda=0.3:1.0:5 (repeatable)")->required();
  cmd_sweep->add_option("--mode", sw_mode, "oat (one at a time around the scenario) or grid")
      ->check(CLI::IsMember({"oat", "grid"}))->capture_default_str();
  cmd_sweep->add_option("--out,-o", sw_out, "output folder")->check(named_folder)->capture_default_str();
  cmd_sweep->add_option("--jobs", sw.jobs, "runs at a time (one thread each; -j is --threads on every command)")->check(CLI::Range(1, 256))->capture_default_str();
  cmd_sweep->add_option("--set", sw.overrides, "override a scenario value for every run: KEY.PATH=VALUE")->allow_extra_args(false);
  cmd_sweep->add_flag("--quiet,-q", sw.quiet, "no progress output");

  rd::app::CalibrateOptions cal;
  std::string cal_out = "calibration";
  auto* cmd_cal = app.add_subcommand("calibrate", "fit micro-parameters to target macro-properties (NLopt)");
  cmd_cal->add_option("calibration", cal.calibration_file, "calibration YAML file")->required()->check(CLI::ExistingFile);
  cmd_cal->add_option("--out,-o", cal_out, "output folder")->check(named_folder)->capture_default_str();
  cmd_cal->add_option("--threads,-j", cal.jobs, "OpenMP threads per evaluation")->check(CLI::Range(1, 4096));
  cmd_cal->add_flag("--quiet,-q", cal.quiet, "no progress output");

  rd::app::DiagnoseOptions diag;
  std::string diag_out = "diagnosis";
  auto* cmd_diag = app.add_subcommand("diagnose", "confront a scenario with measured data: residuals, mechanisms, named cause");
  cmd_diag->add_option("study", diag.study_file, "study YAML file (study: diagnose)")->required()->check(CLI::ExistingFile);
  cmd_diag->add_option("--out,-o", diag_out, "output folder")->check(named_folder)->capture_default_str();
  cmd_diag->add_flag("--quiet,-q", diag.quiet, "no progress output");
  bool diag_no_plot = false;
  cmd_diag->add_flag("--no-plot", diag_no_plot, "write no PNG");

  rd::app::SynthesizeOptions syn;
  std::string syn_out = "synthetic";
  auto* cmd_syn = app.add_subcommand("synthesize", "make measured data from reactdem itself with one mechanism hidden in it");
  cmd_syn->add_option("study", syn.study_file, "study YAML file whose conditions and times are used")->required()->check(CLI::ExistingFile);
  cmd_syn->add_option("--mechanism,-m", syn.mechanism, "mechanism id to switch on, or none")->capture_default_str();
  cmd_syn->add_option("--seed", syn.seed, "seed of the parameter draw and the noise")->capture_default_str();
  cmd_syn->add_option("--noise", syn.noise, "noise standard deviation: relative (molalities) or pH units")->capture_default_str();
  cmd_syn->add_option("--min-effect", syn.min_effect, "redraw the parameters until the effect is this many sigma RMS")
      ->check(CLI::Range(0.0, 1e3))->capture_default_str();
  cmd_syn->add_option("--out,-o", syn_out, "output folder")->check(named_folder)->capture_default_str();

  auto* cmd_default = app.add_subcommand("default-scenario", "print the embedded default scenario YAML");

  rd::app::BrineCommand brine;
  std::string brine_t = "50 degC", brine_p = "10 MPa";
  bool brine_json = false;
  auto* cmd_brine = app.add_subcommand("brine", "equilibrium state of a (CO2-saturated) NaCl brine");
  cmd_brine->add_option("--temperature", brine_t, "temperature, e.g. 50degC or 323.15 K")->capture_default_str();
  cmd_brine->add_option("--pressure", brine_p, "pressure, e.g. 10MPa")->capture_default_str();
  cmd_brine->add_option("--nacl", brine.nacl, "NaCl molality (mol/kg water)")->capture_default_str();
  cmd_brine->add_option("--molality", brine.molalities,
                        "ELEMENT=MOLALITY of any brine, mol/kg water, repeatable (--molality K=2.5 --molality Cl=2.5); "
                        "added to --nacl");
  cmd_brine->add_option("--salt", brine.salts,
                        "SALT=MOLALITY, mol/kg water, repeatable, as its elements (" + rd::join(rd::chem::salt_names(), ", ") +
                            "): --salt KCl=2.5 --salt Na2SO4=0.5; added to --nacl and --molality");
  cmd_brine->add_option("--extra-definitions", brine.extra_definitions,
                        "PHREEQC data blocks merged into the database (repeatable)");
  cmd_brine->add_flag("--co2-saturated", brine.co2_saturated, "saturate with a CO2-H2O gas at the pressure (Peng-Robinson)");
  cmd_brine->add_option("--equilibrate-with", brine.equilibrate_with, "mineral brought to equilibrium (repeatable)");
  cmd_brine->add_option("--database", brine.database, "PHREEQC-format database (default: builtin)")->capture_default_str();
  auto* components_opt =
      cmd_brine->add_option("--components", brine.components, "element valences besides H and O")->capture_default_str();
  cmd_brine->add_option("--activity-model", brine.activity,
                        "database (the database's own model) or one of: " + rd::join(rd::chem::activity_model_names(), ", "))
      ->capture_default_str();
  cmd_brine->add_flag("--redox", brine.redox,
                      "redox equilibrium: pe a master variable, valences coupled (components name elements)");
  cmd_brine->add_option("--co2-model", brine.co2_model, "phreeqc (Peng-Robinson + log K) or duan_sun")
      ->check(CLI::IsMember({"phreeqc", "duan_sun"}))
      ->capture_default_str();
  double brine_ph = -100.0;
  cmd_brine->add_option("--ph", brine_ph, "fix the pH instead of balancing the charge on H+");
  cmd_brine->add_flag("--json", brine_json, "print the whole state as JSON");

  rd::app::PermeabilityCommand perm;
  bool perm_json = false;
  auto* cmd_perm = app.add_subcommand("permeability", "pore network of a packing and its permeability (Stokes flow)");
  cmd_perm->add_option("packing", perm.packing, "sample.h5, or a text packing (x y z r per line, m) with box.txt beside it")
      ->required()->check(CLI::ExistingFile);
  cmd_perm->add_option("--axis", perm.axis, "flow axis: x, y or z")->check(CLI::IsMember({"x", "y", "z"}))->capture_default_str();
  cmd_perm->add_option("--conductance", perm.conductance, "throat conductance model: chareyre2012 or series_conduit")
      ->check(CLI::IsMember(rd::pore::conductance_models()))->capture_default_str();
  cmd_perm->add_flag("--json", perm_json, "print one JSON object");

  std::string h5, hist, csv;
  rd::app::CompareOptions cmp;
  std::string cmp_out = "compare";
  auto* cmd_compare = app.add_subcommand("compare", "run alteration scenarios side by side: one table, overlaid plots");
  cmd_compare->add_option("scenarios", cmp.scenarios, "alteration scenario files (two or more)")->required()->check(CLI::ExistingFile);
  cmd_compare->add_option("--out,-o", cmp_out, "output folder (created)")->check(named_folder)->capture_default_str();
  cmd_compare->add_option("--jobs", cmp.jobs, "runs at a time (one thread each; -j is --threads on every command)")->check(CLI::Range(1, 256))->capture_default_str();
  cmd_compare->add_option("--set", cmp.overrides, "override a value in every scenario: KEY.PATH=VALUE (repeatable)")->allow_extra_args(false);
  auto* cmd_export = app.add_subcommand("export", "export a history table of a run file to CSV");
  cmd_export->add_option("run_file", h5, "run HDF5 file (out/run.h5)")->required();
  cmd_export->add_option("--history", hist, "history name (e.g. compression)")->required();
  cmd_export->add_option("--csv", csv, "CSV file to write (- for standard output)")->required();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version end here with status 0; every other command-line error is bad input:
    // 4 when a named file does not exist (README: file error), else 2 (CLI11's own codes, 100+,
    // are not the documented ones).
    const int rc = app.exit(e);
    if (rc == 0) return 0;
    return std::string(e.what()).find("does not exist") != std::string::npos ? 4 : 2;
  }

  try {
    if (cmd_run->parsed()) {
      run.out = out_dir;
      run.command_line.assign(argv, argv + argc);
      if (!time_limit.empty()) run.time_limit = parse_time_limit(time_limit);
      std::string resume_kind;
      if (!resume_dir.empty()) {
        run.out = resume_dir;
        run.resume = true;
        out_dir = resume_dir;
        resume_kind = rd::app::read_run_checkpoint(run.out).kind;
        if (resume_kind != "compression" && resume_kind != "alteration")
          throw rd::InputError(fmt::format("{}/{}: a checkpoint of a {} run; compression, triaxial and alteration runs "
                                           "resume", resume_dir, rd::app::kCheckpointFile, resume_kind));
        run.scenario_file.clear();
      }
      // The folder: cleared of a finished run, refused when it holds an interrupted one (unless
      // --resume or --overwrite), and locked against a second run (run_checkpoint.hpp).
      std::optional<rd::io::FolderLock> lock;
      if (!check_only) {
        rd::io::ensure_dir(run.out);
        lock.emplace(run.out);  // first: a folder in use is "in use", not "interrupted"
        const auto cleared = rd::app::prepare_run_folder(run.out, run.resume, run.overwrite);
        if (!run.quiet && !cleared.empty())
          fmt::print(stderr, "reactdem: cleared the previous run's outputs from {}: {}\n", out_dir, rd::join(cleared, ", "));
      }
      if (run.resume) {
        rd::install_stop_handlers();
        if (resume_kind == "alteration") {
          const nlohmann::json s = rd::app::run_alteration_scenario(run);
          if (!run.quiet) print_alteration(s, out_dir);
        } else {
          const nlohmann::json s = rd::app::run_scenario(run);
          if (!run.quiet) print_compression(s, out_dir);
        }
        return 0;
      }
      auto peek = rd::app::load_scenario(run);
      const bool batch = rd::app::scenario_kind(*peek) == "batch";
      const bool transport = rd::app::scenario_kind(*peek) == "transport";
      const bool alteration = rd::app::scenario_kind(*peek) == "alteration";
      if (check_only) {
        auto doc = rd::app::load_scenario(run);
        rd::app::check_scenario(*doc);
        for (const auto& w : doc->warnings()) fmt::print(stderr, "reactdem: warning: {}\n", w);
        std::cout << doc->effective().dump(2) << "\n";
        return 0;
      }
      // SIGINT/SIGTERM checkpoint and stop the runs that check for them between chunks
      // (run_control.hpp); batch and transport runs keep the default action.
      if (!batch && !transport) rd::install_stop_handlers();
      if ((batch || transport) && run.time_limit > 0.0)
        throw rd::InputError("--time-limit: batch and transport runs do not stop at checkpoints yet; remove the option");
      if (alteration) {
        const nlohmann::json s = rd::app::run_alteration_scenario(run);
        if (!run.quiet) print_alteration(s, out_dir);
        return 0;
      }
      if (transport) {
        const nlohmann::json s = rd::app::run_transport_scenario(run);
        if (!run.quiet) {
          const auto& f = s["effluent_final"];
          fmt::print("reactdem: reactive transport on a {} of {} pores, {:.2f} pore volumes, {:g} s ({} split)\n",
                     s["network"]["kind"].get<std::string>(), s["pores"].get<long>(), s["pore_volumes"].get<double>(),
                     s["time_s"].get<double>(), s["split"].get<std::string>());
          if (s.contains("permeability_m2"))
            fmt::print("  permeability {:.4g} m2, porosity {:.4f}\n", s["permeability_m2"].get<double>(), s["porosity"].get<double>());
          fmt::print("  effluent: pH {:.4f}, Ca {:.6g} mol/kgw\n", f["pH"].get<double>(), f["Ca_molal"].get<double>());
          for (const auto& [k, v] : s["dissolved"].items()) fmt::print("  {} {:.6g}\n", k, v.get<double>());
          fmt::print("  mass balance {:.2e} (relative); {:.3f} ms of CPU per cell-step; results in {}/ (summary.json, run.h5, "
                     "histories/effluent.csv, effluent.png; docs/pore_network.md lists them)\n",
                     s["mass_balance_relative_error"].get<double>(), s["cost"]["cpu_per_cell_step_ms"].get<double>(), out_dir);
        }
        return 0;
      }
      if (batch) {
        const nlohmann::json s = rd::app::run_batch_scenario(run);
        if (!run.quiet) {
          const auto& f = s["final_solution"];
          fmt::print("reactdem: batch kinetics, {:.3g} s of CPU in CVODE ({} right-hand sides, {:.2f} us each)\n",
                     s["integration"]["cpu_integration_s"].get<double>(), s["integration"]["rhs_evaluations"].get<long>(),
                     s["integration"]["cpu_per_rhs_us"].get<double>());
          fmt::print("  initial pH {:.4f}, final pH {:.4f}\n", s["initial_solution"]["pH"].get<double>(), f["pH"].get<double>());
          for (const auto& m : s["minerals"])
            fmt::print("  {}: dissolved {:.6g} mol, t50 {:.4g} s, t99 {:.4g} s, final SI {:.3g}\n", m["phase"].get<std::string>(),
                       m["dissolved_final_mol"].get<double>(), m["t50_s"].is_number() ? m["t50_s"].get<double>() : NAN,
                       m["t99_s"].is_number() ? m["t99_s"].get<double>() : NAN, m["saturation_index_final"].get<double>());
          fmt::print("  conservation: max relative element error {:.2e}; results in {}/ (summary.json, run.h5, "
                     "histories/kinetics.csv, kinetics.png)\n",
                     s["conservation"]["max_relative_element_error"].get<double>(), out_dir);
        }
        return 0;
      }
      const nlohmann::json s = rd::app::run_scenario(run);
      if (!run.quiet) print_compression(s, out_dir);
    } else if (cmd_sample->parsed()) {
      // As a run: the folder locked and readied, a checkpoint of the build in progress at every
      // checkpoint interval, on SIGINT/SIGTERM and at --time-limit, and --resume from it.
      smp.out = smp_out;
      smp.command_line.assign(argv, argv + argc);
      if (!smp_time_limit.empty()) smp.time_limit = parse_time_limit(smp_time_limit);
      if (!smp_resume.empty()) {
        smp.out = smp_out = smp_resume;
        smp.resume = true;
        const std::string kind = rd::app::read_run_checkpoint(smp.out).kind;
        if (kind != "sample")
          throw rd::InputError(fmt::format("{}/{}: a checkpoint of a {} run; continue it with 'reactdem run --resume {}'",
                                           smp_resume, rd::app::kCheckpointFile, kind, smp_resume));
      }
      rd::io::ensure_dir(smp.out);
      rd::io::FolderLock lock(smp.out);
      rd::app::prepare_run_folder(smp.out, smp.resume, smp.overwrite);
      rd::install_stop_handlers();
      const nlohmann::json s = rd::app::make_sample(smp);
      if (!smp.quiet)
        fmt::print("reactdem: sample {}: {} particles, {} bonds, porosity {:.3f}\n", s["sample"]["file"].get<std::string>(),
                   s["sample"]["particles"].get<long>(), s["sample"]["bonds"].get<long>(),
                   s["sample"]["porosity"].get<double>());
    } else if (cmd_sweep->parsed()) {
      sw.out = sw_out;
      sw.grid = sw_mode == "grid";
      const nlohmann::json r = rd::app::run_sweep(sw);
      if (!sw.quiet)
        fmt::print("reactdem: {} runs{}; table {}/sweep.csv, report {}/sweep.json\n", r["rows"].size(),
                   sw.grid ? "" : fmt::format(" (run 0 is the scenario itself, the baseline; then {} one-at-a-time points)",
                                              r["rows"].size() - 1),
                   sw_out, sw_out);
    } else if (cmd_cal->parsed()) {
      cal.out = cal_out;
      const nlohmann::json r = rd::app::run_calibration(cal);
      if (!cal.quiet)
        fmt::print("reactdem: calibrated {} after {} evaluations (objective {:.3g}); {}/calibrated.yaml, {}/fit_report.json\n",
                   r["calibrated"].dump(), r["evaluations"].get<long>(), r["best_objective"].get<double>(), cal_out, cal_out);
    } else if (cmd_brine->parsed()) {
      std::string why;
      const auto T = rd::parse_quantity(brine_t, rd::Dim::temperature, &why);
      if (!T) throw rd::InputError(fmt::format("--temperature '{}': {}", brine_t, why));
      const auto P = rd::parse_quantity(brine_p, rd::Dim::pressure, &why);
      if (!P) throw rd::InputError(fmt::format("--pressure '{}': {}", brine_p, why));
      brine.temperature = *T;
      brine.pressure = *P;
      if (std::isnan(brine_ph) || brine_ph > -99.0) brine.ph = brine_ph;
      brine.components_given = components_opt->count() > 0;
      const nlohmann::json j = rd::app::brine_report(brine);
      if (brine_json) {
        std::cout << j.dump(2) << "\n";
      } else {
        fmt::print("pH {:.4f}, ionic strength {:.4f} mol/kg, CO2 {:.5g} mol/kg, a(H2O) {:.5f}\n", j["pH"].get<double>(),
                   j["ionic_strength_molal"].get<double>(), j["CO2_molal"].get<double>(), j["water_activity"].get<double>());
        if (j.contains("gas"))
          fmt::print("  gas: f(CO2) {:.5g} atm, phi(CO2) {:.5f}, y(H2O) {:.5f} ({}, CO2 model {})\n",
                     j["gas"]["CO2_fugacity_atm"].get<double>(), j["gas"]["CO2_fugacity_coefficient"].get<double>(),
                     j["gas"]["y_H2O"].get<double>(), j["gas"]["equation_of_state"].get<std::string>(),
                     j["gas"]["co2_model"].get<std::string>());
        for (const auto& [el, m] : j["molalities"].items())
          if (m.get<double>() > 0.0) fmt::print("  {:8s} {:.6g} mol/kg\n", el, m.get<double>());
        if (j.contains("pe")) {
          fmt::print("  pe {:.4f} (redox equilibrium)\n", j["pe"].get<double>());
          for (const auto& [v, m] : j["valence_molalities"].items())
            if (m.get<double>() > 0.0) fmt::print("  {:8s} {:.6g} mol/kg\n", v, m.get<double>());
        }
        for (const auto& w : j["warnings"]) fmt::print(stderr, "warning: {}\n", w.get<std::string>());
        if (!j["dropped_components"].empty())
          fmt::print(stderr, "note: default components not in {}: {} (left out)\n", j["database"].get<std::string>(),
                     rd::join(j["dropped_components"].get<std::vector<std::string>>(), ", "));
        fmt::print("  {:<16s} {:>12s} {:>12s} {:>9s}\n", "species", "molality", "activity", "log_gamma");
        for (const auto& d : j["species_distribution"])
          fmt::print("  {:<16s} {:>12.4e} {:>12.4e} {:>9.4f}\n", d["species"].get<std::string>(), d["molality"].get<double>(),
                     d["activity"].get<double>(), d["log_gamma"].get<double>());
        for (const auto& [ph, si] : j["saturation_indices"].items()) fmt::print("  SI {:12s} {:8.4f}\n", ph, si.get<double>());
      }
    } else if (cmd_perm->parsed()) {
      const nlohmann::json j = rd::app::permeability_report(perm);
      if (perm_json) {
        std::cout << j.dump(2) << "\n";
      } else {
        fmt::print("permeability_m2 {:.6g}\npores {}\nthroats {}\npore_volume_m3 {:.6g}\nporosity {:.5f}\n",
                   j["permeability_m2"].get<double>(), j["pores"].get<long>(), j["throats"].get<long>(),
                   j["pore_volume_m3"].get<double>(), j["porosity"].get<double>());
        fmt::print("  ({} grains, {} bonds; flow along {}; {}; extraction {:.3f} s, flow {:.3f} s)\n", j["grains"].get<long>(),
                   j["bonds"].get<long>(), perm.axis, j["length_convention"].get<std::string>(),
                   j["time_s"]["extraction"].get<double>(), j["time_s"]["flow"].get<double>());
        for (const auto& pr : j["health"]["problems"]) fmt::print("  warning: {}\n", pr.get<std::string>());
      }
    } else if (cmd_compare->parsed()) {
      cmp.out = cmp_out;
      const nlohmann::json j = rd::app::run_compare(cmp);
      fmt::print("reactdem: {} alteration scenarios compared in {}/ (compare.csv, compare.json, compare.png)\n",
                 j["scenarios"].size(), cmp_out);
      for (const auto& e : j["scenarios"])
        fmt::print("  {}: axial strain {:.4e}, k0 {:.4f}, bonds intact {}\n", e["scenario"].get<std::string>(),
                   e["final"]["axial_strain"].get<double>(), e["final"]["k0"].get<double>(), e["final"]["bonds_intact"].get<double>());
    } else if (cmd_diag->parsed()) {
      diag.out = diag_out;
      diag.plot = !diag_no_plot;
      const nlohmann::json j = rd::app::run_diagnosis(diag);
      if (!diag.quiet) {
        for (const auto& f : j["baseline"]["findings"]) fmt::print("  {}\n", f.get<std::string>());
        fmt::print("reactdem: {}; {}/diagnosis.json, report.md\n", j["verdict"].get<std::string>(), diag_out);
      }
    } else if (cmd_syn->parsed()) {
      syn.out = syn_out;
      const nlohmann::json j = rd::app::synthesize(syn);
      fmt::print("reactdem: synthetic data in {}/ (study.yaml, measured_*.csv, truth.json); hidden {} {}\n", syn_out,
                 j["mechanism"].is_null() ? "nothing" : j["mechanism"].get<std::string>(), j["parameters"].dump());
    } else if (cmd_default->parsed()) {
      std::cout << rd::app::kDefaultScenario;
    } else if (cmd_export->parsed()) {
      const rd::io::Table t = rd::app::read_history(h5, hist);
      if (csv == "-") std::cout << rd::io::to_csv(t);
      else rd::io::write_text_atomic(csv, rd::io::to_csv(t));
    }
  } catch (const rd::InputError& e) {
    fmt::print(stderr, "reactdem: error: {}\n", e.what());
    return 2;
  } catch (const rd::ModelError& e) {
    fmt::print(stderr, "reactdem: model error: {}\n", e.what());
    return 3;
  } catch (const rd::IoError& e) {
    fmt::print(stderr, "reactdem: file error: {}\n", e.what());
    return 4;
  } catch (const rd::StopRequested& e) {
    fmt::print(stderr, "reactdem: {}\n", e.what());
    return 5;
  } catch (const std::exception& e) {
    fmt::print(stderr, "reactdem: unexpected error: {}\n", e.what());
    return 1;
  }
  return 0;
}
