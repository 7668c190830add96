// reactdem: parameter studies over a scenario. `sweep` maps macro-properties against
// micro-parameters (one at a time around the scenario, or a full grid); `calibrate` fits chosen
// micro-parameters to target macro-properties with NLopt. Both run their points as independent
// processes (app/ensemble.hpp) on one sample built once and re-bonded per point (unless a swept
// key changes the sample itself).
#pragma once
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace rd::app {

struct SweepOptions {
  std::string scenario_file;
  std::vector<std::string> params;     ///< KEY=LO:HI:N
  std::vector<std::string> overrides;  ///< --set, applied to every point
  bool grid = false;                   ///< false: one at a time around the scenario
  std::filesystem::path out = "sweep";
  int jobs = 2;
  bool quiet = false;
};

/// Runs the sweep; writes OUT/sweep.csv, OUT/sweep.json and OUT/sweep_<param>.png; returns the table.
nlohmann::json run_sweep(const SweepOptions& opt);

struct CalibrateOptions {
  std::string calibration_file;
  std::filesystem::path out = "calibration";
  int jobs = 1;
  bool quiet = false;
};

/// Runs the calibration; writes OUT/calibrated.yaml and OUT/fit_report.json; returns the report.
nlohmann::json run_calibration(const CalibrateOptions& opt);

}  // namespace rd::app
