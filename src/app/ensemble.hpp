// reactdem: many independent runs of one scenario (sweeps, calibrations). Each run is its own
// `reactdem run` process (the HDF5 library of Debian is not thread-safe), `jobs` at a time, one
// OpenMP thread each when jobs > 1, so an ensemble uses every core and a failed point cannot take
// the others down.
#pragma once
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace rd::app {

struct EnsemblePoint {
  std::vector<std::string> overrides;  ///< KEY=VALUE, applied after the base overrides
  std::filesystem::path out;           ///< the run's output folder
  std::string scenario;                ///< this point's scenario file; empty = the ensemble's
};

struct EnsembleResult {
  bool ok = false;
  nlohmann::json summary;   ///< summary.json of the run when ok
  std::string error;        ///< last lines of the run's log otherwise
};

/// Runs every point; returns results in point order. `threads_per_run` 0 = 1 when jobs > 1.
std::vector<EnsembleResult> run_ensemble(const std::string& scenario_file, const std::vector<std::string>& base,
                                         const std::vector<EnsemblePoint>& points, int jobs, int threads_per_run = 0);

/// "lo:hi:n" with an optional unit on lo and hi ("5 MPa:20 MPa:4", "0.3:1.0:5") -> n values as
/// strings the configuration accepts ("5 MPa", "10 MPa", ...); or a list "A,B,C" (names or
/// quantities) taken as given. InputError names `what`.
std::vector<std::string> parse_range(const std::string& text, const std::string& what);

/// The value of a dotted path ("triaxial.0.peak_deviatoric_stress_Pa") in a summary, or NaN.
double summary_value(const nlohmann::json& s, const std::string& path);

}  // namespace rd::app
