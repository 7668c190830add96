// reactdem: the forward model of the diagnosis for triaxial data (analysis::ForwardModel). A run is
// one confining stress sigma_3 (the measured `confining_stress_Pa`); its values are the peak
// deviatoric stress q_peak (`peak_deviatoric_stress_Pa`) or the peak axial stress sigma_3 + q_peak
// (`peak_axial_stress_Pa`) of one triaxial test on the baseline's sample, exactly as `reactdem run`
// of the baseline with `test.confining_stresses: [sigma_3]` gives them (the same sample, bonds and
// bits).
//
// The sample is built (or read) once, before its bonds (app/diagnose_sample.hpp): every evaluation
// takes the baseline scenario with the mechanism's keys (dem.contact.friction, rolling_friction,
// dem.bond strengths) as overrides, restores the sample with them and runs the test in memory (no
// process, no file). Evaluations at different sigma_3 run
// on OpenMP threads, one engine each (the engine's own loops then run on one thread: nested
// regions are inactive), so the values do not depend on the thread count.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "analysis/diagnosis.hpp"
#include "app/diagnose_models.hpp"
#include "app/diagnose_sample.hpp"

namespace rd::app {

class TriaxialForwardModel final : public BaselineForwardModel {
 public:
  /// Builds the baseline's sample (or reads sample.file). InputError: the baseline is not a
  /// triaxial (or compression) scenario, or a run has no confining_stress_Pa.
  TriaxialForwardModel(std::string baseline_file, std::vector<DiagnosisRun> runs);
  bool thread_safe() const override { return true; }
  bool reentrant() const override { return true; }
  /// ModelError when the test cannot be run as asked (consolidation cut by its step cap, the
  /// confining servo lost, an unstable time step): a failed evaluation, not the end of the study.
  std::vector<double> predict(int run, const std::vector<std::string>& overrides) override;

 private:
  std::unique_ptr<BaselineSample> sample_;
};

/// The observables the model predicts: peak_deviatoric_stress_Pa, peak_axial_stress_Pa.
const std::vector<std::string>& triaxial_observables();

/// What the mechanics mechanisms need to know of a triaxial baseline.
analysis::ScenarioShape triaxial_shape(const std::string& baseline_file);

}  // namespace rd::app
