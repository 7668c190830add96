// reactdem: the forward model of the diagnosis for alteration data (analysis::ForwardModel): a
// compaction history measured while the cement dissolves under constant boundary stress. A run is
// one data set at one axial stress (the measured `axial_stress_Pa`, else the baseline's
// boundary.axial_stress); its values are the alteration history's columns (coupler/alteration.hpp,
// histories/alteration.csv) at the measured times t_s, interpolated linearly in t between the
// coupled steps, exactly as `reactdem run` of the baseline writes them.
//
// The sample is built once, before its bonds (app/diagnose_sample.hpp); every evaluation takes the
// baseline with the conditions and the mechanism's keys (prescribed.grain_radius_rate,
// grain_size_exponent, stress_corrosion) as overrides, restores the sample, puts it on its path
// and runs the alteration in memory. Runs at different axial stresses go on OpenMP threads.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "analysis/diagnosis.hpp"
#include "app/diagnose_models.hpp"
#include "app/diagnose_sample.hpp"

namespace rd::app {

class AlterationForwardModel final : public BaselineForwardModel {
 public:
  /// Builds the baseline's sample. InputError: the baseline is not an alteration scenario, or a
  /// measured time lies outside [0, alteration.duration].
  AlterationForwardModel(std::string baseline_file, std::vector<DiagnosisRun> runs);
  bool thread_safe() const override { return true; }
  bool reentrant() const override { return true; }
  /// ModelError when the alteration does not run as asked (the relaxation lost its servo, a
  /// conservation failure, an observable the run does not record: permeability without
  /// alteration.permeability_every).
  std::vector<double> predict(int run, const std::vector<std::string>& overrides) override;

 private:
  std::unique_ptr<BaselineSample> sample_;
};

/// The observables the model predicts (names of histories/alteration.csv columns).
const std::vector<std::string>& alteration_observables();

/// What the alteration mechanisms need to know of an alteration baseline.
analysis::ScenarioShape alteration_shape(const std::string& baseline_file);

}  // namespace rd::app
