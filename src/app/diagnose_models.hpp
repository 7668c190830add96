// reactdem: the forward models of the diagnosis (analysis::ForwardModel) for the chemistry data
// kinds. Each evaluation re-reads the baseline scenario text with the run's conditions and the
// mechanism's keys as overrides, so a mechanism acts exactly as its extended scenario will.
//   batch:       one batch run (app/chem_scenario) per data set and condition tuple; the values
//                are the `kinetics` history columns at the measured times t_s.
//   solubility:  one CO2-saturated brine (chem/brine) per row; co2_molality is the total C(4) per
//                kg water, pH the brine's pH.
//   column:      one chain transport run per data set; the effluent at the measured times.
// Conditions become scenario keys: temperature_K -> brine.temperature, pressure_Pa ->
// brine.pressure, nacl_molal / kcl_molal / na2so4_molal -> brine.molalities {Na, Cl, K, S} summed
// per ion (Na = NaCl + 2 Na2SO4, Cl = NaCl + KCl; the baseline's components must hold them), axial_stress_Pa ->
// boundary.axial_stress (alteration data). The DEM kinds have their own files: triaxial
// (app/diagnose_triaxial.hpp), alteration (app/diagnose_alteration.hpp).
#pragma once
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "analysis/diagnosis.hpp"
#include "app/chem_scenario.hpp"

namespace rd::app {

/// One run of a forward model: its conditions and, for a time series, the times of its points.
struct DiagnosisRun {
  std::map<std::string, double> conditions;  ///< temperature_K, pressure_Pa, nacl_molal (those given)
  std::vector<double> times;                 ///< s, per point (batch); empty for a brine state
  std::vector<std::string> observables;      ///< per point
};

/// The text of a baseline scenario file (InputError naming it when it cannot be read).
std::string baseline_text(const std::string& file);

/// The baseline's text read as a scenario with `overrides` applied; InputError naming the file
/// when its `scenario:` is none of `kinds` ("<data> data need <need> baseline scenario, not 'x'").
std::unique_ptr<ConfigDocument> baseline_document(const std::string& text, const std::string& file,
                                                  const std::vector<std::string>& overrides,
                                                  const std::vector<std::string>& kinds, const std::string& data,
                                                  const std::string& need);

/// The scenario overrides that set a run's conditions.
std::vector<std::string> condition_overrides(const std::map<std::string, double>& conditions);
/// The measured-data salt columns and the salts (chem::salt_names) they are, from
/// analysis::measured_columns() (ColumnSpec::salt).
const std::vector<std::pair<std::string, std::string>>& salt_columns();

/// What every forward model of a baseline scenario holds: the file, its text (re-read with
/// overrides at every evaluation) and the runs.
class BaselineForwardModel : public analysis::ForwardModel {
 public:
  BaselineForwardModel(std::string baseline_file, std::vector<DiagnosisRun> runs)
      : file_(std::move(baseline_file)), text_(baseline_text(file_)), runs_(std::move(runs)) {}
  int runs() const override { return static_cast<int>(runs_.size()); }

 protected:
  std::string file_, text_;
  std::vector<DiagnosisRun> runs_;
};

/// Batch runs. Thread-safe across runs (each run has its own cache slot): the brine of a run is
/// made once per distinct chemistry/brine keys and reused while a mechanism changes only rates.
/// Every evaluation caps CVODE at kDiagnosisMaxSteps steps (10 times what the test baselines take,
/// 250-350 steps): a parameter set that needs more is a
/// pathological corner of a mechanism's bounds (a rate with q < 1 chattering at equilibrium) and
/// counts as a failed evaluation instead of costing minutes.
class BatchForwardModel final : public BaselineForwardModel {
 public:
  static constexpr long kDiagnosisMaxSteps = 3000;
  BatchForwardModel(std::string baseline_file, std::vector<DiagnosisRun> runs);
  bool thread_safe() const override { return true; }
  std::vector<double> predict(int run, const std::vector<std::string>& overrides) override;

 private:
  struct BrineCache {
    bool valid = false;
    std::string key;
    chem::Brine brine;
  };
  std::vector<BrineCache> brines_;
};

class SolubilityForwardModel final : public BaselineForwardModel {
 public:
  using BaselineForwardModel::BaselineForwardModel;
  std::vector<double> predict(int run, const std::vector<std::string>& overrides) override;

 private:
  // The chemical system of the last mechanism overrides (the same for every row of one evaluation).
  std::vector<std::string> cached_overrides_;
  std::unique_ptr<ChemistrySetup> cached_;
};

/// Column runs: one chain transport scenario (app/transport_scenario, chain_effluent) per data set
/// and condition tuple, in memory; the values are the effluent columns (histories/effluent.csv:
/// pH, Ca_molal, ...) at the measured times t_s, linear between the effluent's rows (one per
/// shift). Conditions set both brines: temperature_K and pressure_Pa -> brine.* and initial.*,
/// nacl_molal -> the Na and Cl molalities of both. Reentrant (nothing is shared between calls). CVODE is capped as in
/// the batch model.
class ColumnForwardModel final : public BaselineForwardModel {
 public:
  using BaselineForwardModel::BaselineForwardModel;
  bool thread_safe() const override { return true; }
  bool reentrant() const override { return true; }  ///< each run reads its scenario from the text anew
  std::vector<double> predict(int run, const std::vector<std::string>& overrides) override;
};

/// What the mechanisms need to know of a batch or transport (column) baseline (rates, areas,
/// system, gas).
analysis::ScenarioShape batch_shape(const std::string& baseline_file);

/// The baseline text with overrides applied (for the extended scenario): relative database paths
/// made absolute so the file runs from any folder.
std::string extended_scenario_text(const std::string& baseline_file, const std::vector<std::string>& overrides);

}  // namespace rd::app
