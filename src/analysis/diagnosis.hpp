// reactdem analysis: the diagnosis of a model against measured data. The residuals of the baseline
// are characterised per observable (bias, RMSE, chi2 per degree of freedom, trends with every
// condition and in time, a runs test, statistics.hpp); every applicable mechanism of the library is
// fitted on training data (NLopt BOBYQA, bounded, multi-start) and scored on held-out data; a cause
// is named only when it is significant by the criterion of DiagnosisOptions.
//
// Points and sigmas: every measured value is a DataPoint with its standard uncertainty. Where the
// file has no sigma column the uncertainty is estimated from the baseline's residuals by the
// successive-difference estimator of von Neumann et al. (1941, Ann. Math. Stat. 12:367),
// s^2 = sum (r_i+1 - r_i)^2 / (2 (n - 1)) over the points of a data set in file order: it measures the
// point-to-point scatter and is blind to a smooth systematic deviation (which is what the diagnosis
// looks for); relative for relative observables. The estimate is reported as such.
#pragma once
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "analysis/mechanisms.hpp"

namespace rd::analysis {

/// One measured value the model is compared with.
struct DataPoint {
  int dataset = 0;         ///< index of its measured file in the study
  int row = 0;             ///< row in the file
  int line = 0;            ///< line in the file
  std::string observable;  ///< column name ("Ca_molal")
  double measured = 0;     ///< SI
  double sigma = 0;        ///< standard uncertainty (SI), given or estimated
  bool sigma_given = false;
  /// A file-wide systematic uncertainty (a laboratory's calibration), added in quadrature to sigma
  /// after any estimate: a fraction of the value for relative observables, SI otherwise; 0: none.
  double systematic = 0;
  bool relative = false;   ///< residuals read as relative deviations
  int run = 0;             ///< forward-model run it belongs to (a batch run, a brine state)
  int fold = 0;            ///< held-out group of the split
  std::map<std::string, double> conditions;  ///< conditions of the point (t_s included where it is a time series)
};

/// The model's value at the points of one run with a set of scenario overrides on (the mechanism's
/// keys; empty: the baseline). Throws ModelError when the model cannot be evaluated there.
class ForwardModel {
 public:
  virtual ~ForwardModel() = default;
  virtual int runs() const = 0;
  /// True when predict() may run for different runs at once (OpenMP threads, one run each).
  virtual bool thread_safe() const { return false; }
  /// True when predict() may run for any runs and any overrides at once (no state shared between
  /// calls): the points of a fit's scan and of its Jacobian are then made on OpenMP threads together.
  virtual bool reentrant() const { return false; }
  /// Values at the points of run `run`, in the order of `points_of_run(run)`. A pure function of
  /// `run` and `overrides`, the same bits whatever was asked before: the diagnosis remembers each
  /// run it made and never asks for it twice.
  virtual std::vector<double> predict(int run, const std::vector<std::string>& overrides) = 0;
};

/// ModelError unless run `run` gave one value per point of the run (`got` against `points`).
void check_run_values(std::size_t run, std::size_t got, std::size_t points);

struct DiagnosisOptions {
  std::vector<std::string> mechanisms;  ///< ids to try (empty: every applicable one)
  int starts = 3;                       ///< multi-start count (the first from the parameters' start values)
  int max_evaluations = 60;             ///< per start and parameter
  unsigned long seed = 1;               ///< of the multi-start points
  /// Grid points per parameter evaluated before the local fits (0: none); the first start begins
  /// at the best of them. For rough models (a DEM's peak strength jumps where the failure mode
  /// changes), where BOBYQA from one point stops in a local minimum.
  int scan = 0;
  /// Step h of the Gauss-Newton Jacobian (the least-squares slope through the optimum and -+ h,
  /// -+ 2h), as a fraction of each parameter's range: small for smooth (chemistry) models; for
  /// rough ones a secant across the roughness, so that the sigma measures the trend the data
  /// constrain, not a local wiggle.
  double jacobian_step = 1e-3;
  /// Degree d of a response surface through the scan (0: none, the fits run the model). With
  /// d >= 1 and a scan, the scan is the design: every fit minimises the chi2 of the per-point
  /// least-squares polynomial of total degree d through it, the model runs only at the fits'
  /// optima, and the parameters' sigmas come from the surface's slopes (diagnosis.cpp).
  int response_surface = 0;
  double significance_delta_bic = -10;  ///< Kass & Raftery (1995): <= -10 is very strong evidence
  double confounded_delta_bic = 2;      ///< within this BIC of the best: not worth more than a bare mention
  double trend_p_value = 0.01;          ///< a trend or a runs test is reported as significant below this
  ScenarioShape shape;
  std::string kind;                     ///< data kind (for applicability)
  std::function<void(const std::string&)> progress;  ///< a line per step, or null
};

struct Candidate {
  std::string mechanism;
  std::string skipped;                  ///< why it was not tried ("" when it was)
  std::vector<double> parameters;       ///< fitted on all points
  std::vector<double> parameter_sigma;  ///< 1-sigma from the Gauss-Newton covariance at the optimum
  double chi2_train = 0, rmse_train = 0, rmse_test = 0, delta_bic = 0;
  bool significant = false;
  int evaluations = 0, failed_evaluations = 0;
  long model_runs = 0;  ///< runs the model made for this candidate (those read back from earlier evaluations not counted)
  double wall_time_s = 0;
  std::vector<double> rmse_test_by_fold;  ///< normalised RMS on each held-out fold
  std::vector<double> held_out_values;    ///< per point: the prediction of the fit that did not see it (NaN: none)
  std::vector<std::string> overrides;   ///< the scenario keys of the fitted mechanism
  int surface_degree = 0;               ///< of the response surface the fits used (0: none)
  int surface_design_points = 0;        ///< design points it was fitted through
  double surface_misfit_rms = 0;        ///< RMS of (model - surface)/sigma over them and the points
  std::string surface_note;             ///< why a surface asked for was not used, or its optimum not taken
};

struct DiagnosisResult {
  nlohmann::json baseline;                ///< residual characterisation
  std::vector<Candidate> candidates;
  std::string named_cause;                ///< "" = none
  std::vector<std::string> confounded;    ///< significant candidates within confounded_delta_bic of the best
  std::string verdict;                    ///< one sentence
  std::vector<double> baseline_values;    ///< per point
  std::vector<double> extended_values;    ///< per point, with the named cause (or the best candidate)
  int shown = -1;                         ///< index of that candidate in `candidates` (-1: none)
  double rmse_test_baseline = 0;          ///< normalised RMS (r/sigma) of the baseline on the held-out points
  int folds = 1;
};

/// Runs the diagnosis. Sigmas of points without a given one are filled in (see the header).
DiagnosisResult diagnose(std::vector<DataPoint>& points, ForwardModel& model, const DiagnosisOptions& opt);

/// The residual characterisation of `values` against the points (normalised and per observable),
/// with the finding in words (units from the measured-column table, measured.hpp).
nlohmann::json characterise(const std::vector<DataPoint>& points, const std::vector<double>& values,
                            double trend_p_value);

}  // namespace rd::analysis
