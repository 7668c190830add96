// reactdem: `reactdem diagnose STUDY.yaml --out DIR` and `reactdem synthesize`.
//
//   study: diagnose
//   baseline: batch_calcite.yaml          # a scenario file, relative to the study file
//   measured:
//     - {file: measured.csv, kind: batch, observables: [Ca_molal, pH]}   # kind optional (# kind: line)
//   mechanisms: [affinity_order, ...]      # default: every registered one (inapplicable ones skipped)
//   split: {method: auto | leave_one_condition_out | alternate | none, by: [nacl_molal]}
//   fit: {starts: 3, max_evaluations: 60, seed: 1}            # per start and parameter
//   significance: {delta_bic: -10, confounded_delta_bic: 2, trend_p_value: 0.01}
//   inhibitor: Ca+2                        # species of the inhibition mechanism
//   plot: true
// Split `auto`: leave one data set out when there are several; else leave one value out of the
// varying condition with the fewest distinct values; else `alternate` (every second row held out).
// Outputs in DIR: diagnosis.json, report.md, residuals.csv, extended_scenario.yaml (when a cause is
// named; it validates and runs), diagnosis.png (before/after).
//
// `reactdem synthesize STUDY.yaml --mechanism ID|none --seed N --noise S --out DIR` writes "measured"
// data made by reactdem itself: the study's baseline with the mechanism switched on at parameters
// drawn uniformly in its bounds by the seed (redrawn until the effect reaches `min_effect` sigma RMS,
// so that a hidden effect is detectable by construction), at the study's measured conditions and
// times, plus Gaussian noise of standard deviation S (relative for relative observables such as
// molalities, S pH units for pH). DIR gets measured_<i>.csv (with sigma columns), study.yaml
// (the same study on the new files) and truth.json (mechanism, parameters, effect size).
#pragma once
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace rd::app {

struct DiagnoseOptions {
  std::string study_file;
  std::filesystem::path out = "diagnosis";
  bool quiet = false;
  bool plot = true;  ///< also the study's `plot:`
};
/// Runs the diagnosis; writes the outputs; returns diagnosis.json.
nlohmann::json run_diagnosis(const DiagnoseOptions& opt);

struct SynthesizeOptions {
  std::string study_file;
  std::string mechanism = "none";
  unsigned long seed = 1;
  double noise = 0.01;
  double min_effect = 3.0;  ///< sigma RMS of the hidden effect (redraw below it)
  std::filesystem::path out = "synthetic";
};
/// Writes synthetic measured data; returns truth.json.
nlohmann::json synthesize(const SynthesizeOptions& opt);

}  // namespace rd::app
