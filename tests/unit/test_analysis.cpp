// The analysis module's statistics against closed forms, and the located errors of measured data
// files and diagnosis studies.
#include <Eigen/Dense>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <omp.h>

#include "analysis/diagnosis.hpp"
#include "analysis/mechanisms.hpp"
#include "analysis/measured.hpp"
#include "analysis/statistics.hpp"
#include "app/diagnose_models.hpp"
#include "app/diagnose_study.hpp"
#include "chem/brine.hpp"
#include "common/error.hpp"

namespace fs = std::filesystem;
using namespace rd::analysis;

namespace {
fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("reactdem_analysis_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d / name;
}
fs::path write(const std::string& name, const std::string& text) {
  const fs::path p = scratch(name);
  std::ofstream(p) << text;
  return p;
}
/// The message of the InputError that `f` throws (fails the test if none).
template <class F>
std::string input_error(F f) {
  try {
    f();
  } catch (const rd::InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an InputError";
  return "";
}
}  // namespace

// y = 2 + 3x exactly: slope 3, intercept 2, no scatter; a noisy flat line has a large p-value.
TEST(Statistics, LineFitSlopeAndSignificance) {
  const std::vector<double> x{0, 1, 2, 3, 4, 5};
  std::vector<double> y;
  for (double v : x) y.push_back(2.0 + 3.0 * v);
  const LineFit f = fit_line(x, y);
  EXPECT_NEAR(f.slope, 3.0, 1e-12);
  EXPECT_NEAR(f.intercept, 2.0, 1e-12);
  EXPECT_LT(f.p_value, 1e-10);
  // Residuals +-1 alternating about a flat line: slope (-1+1-1+1-1+1 weighted) small, not significant.
  const LineFit g = fit_line(x, {1, -1, 1, -1, 1, -1});
  EXPECT_GT(g.p_value, 0.3);
  // Hand value: x = 0..5, y alternating: slope = sum (x - 2.5) y / sum (x - 2.5)^2 = -3/17.5.
  EXPECT_NEAR(g.slope, -3.0 / 17.5, 1e-12);
}

// Runs test against the formula by hand: 10 positives then 10 negatives = 2 runs, E[R] = 11,
// Var = 2*10*10*(200-20)/(400*19) = 4.7368, z = -4.135.
TEST(Statistics, RunsTestByHand) {
  std::vector<double> r(20, 1.0);
  for (int i = 10; i < 20; ++i) r[static_cast<std::size_t>(i)] = -1.0;
  const RunsTest t = runs_test(r);
  EXPECT_EQ(t.runs, 2);
  EXPECT_NEAR(t.expected, 11.0, 1e-12);
  EXPECT_NEAR(t.z, (2.0 - 11.0) / std::sqrt(36000.0 / 7600.0), 1e-12);
  EXPECT_LT(t.p_value, 1e-4);
  // Alternating signs: 20 runs, far above E[R]: also non-random, z > 0.
  std::vector<double> alt;
  for (int i = 0; i < 20; ++i) alt.push_back(i % 2 ? 1.0 : -1.0);
  EXPECT_GT(runs_test(alt).z, 3.0);
  EXPECT_DOUBLE_EQ(bic(10.0, 2, 100), 10.0 + 2.0 * std::log(100.0));
}

TEST(MeasuredData, ReadsMetadataColumnsAndSigma) {
  const auto f = write("ok.csv", "# kind: batch\n# source: a test\n# temperature_K: 323.15\nt_s,Ca_molal,sigma_Ca_molal\n"
                                 "1,0.001,1e-5\n10,0.002,2e-5\n");
  const MeasuredData d = read_measured(f.string());
  EXPECT_EQ(d.kind, "batch");
  EXPECT_EQ(d.rows(), 2u);
  EXPECT_DOUBLE_EQ(*d.condition("temperature_K", 1), 323.15);
  EXPECT_EQ(d.source(), "a test");
  EXPECT_EQ(d.lines[1], 6);
}

// Every bad file gets an error with the file, the line and the column.
TEST(MeasuredData, LocatedErrors) {
  auto msg = [](const std::string& name, const std::string& text) {
    const auto f = write(name, text);
    return input_error([&] { read_measured(f.string()); });
  };
  std::string m = msg("unknown.csv", "# kind: batch\nt_s,Ca_mola\n1,0.1\n");
  EXPECT_NE(m.find("unknown.csv:2: column 'Ca_mola'"), std::string::npos) << m;
  EXPECT_NE(m.find("did you mean 'Ca_molal'"), std::string::npos) << m;
  m = msg("valence.csv", "# kind: batch\nt_s,Fe3_molal\n1,0.1\n");  // the former spelling (issue 12)
  EXPECT_NE(m.find("column 'Fe3_molal'"), std::string::npos) << m;
  EXPECT_NE(m.find("'Fe(3)_molal'"), std::string::npos) << m;
  m = msg("nounit.csv", "# kind: solubility\ntemperature,co2_molality\n300,0.1\n");
  EXPECT_NE(m.find("nounit.csv:2: column 'temperature'"), std::string::npos) << m;
  EXPECT_NE(m.find("temperature_K"), std::string::npos) << m;
  m = msg("nan.csv", "# kind: batch\nt_s,Ca_molal\n1,0.1\n2,nan\n");
  EXPECT_NE(m.find("nan.csv:4: column 'Ca_molal': 'nan' is not a finite number"), std::string::npos) << m;
  m = msg("range.csv", "# kind: solubility\ntemperature_K,pressure_Pa,co2_molality\n900,1e6,0.1\n");
  EXPECT_NE(m.find("range.csv:3: column 'temperature_K': 900 K is outside"), std::string::npos) << m;
  m = msg("sigma.csv", "# kind: batch\nt_s,Ca_molal,sigma_pH\n1,0.1,0.01\n");
  EXPECT_NE(m.find("column 'sigma_pH': its observable 'pH' is not in the file"), std::string::npos) << m;
  m = msg("short.csv", "# kind: batch\nt_s,Ca_molal\n1\n");
  EXPECT_NE(m.find("short.csv:3: 1 values for 2 columns"), std::string::npos) << m;
  m = msg("empty.csv", "# kind: batch\nt_s,Ca_molal\n1,\n");
  EXPECT_NE(m.find("empty.csv:3: column 'Ca_molal': empty value"), std::string::npos) << m;
  m = msg("kind.csv", "# kind: batchh\nt_s,Ca_molal\n1,0.1\n");
  EXPECT_NE(m.find("did you mean 'batch'"), std::string::npos) << m;
  m = msg("neg_sigma.csv", "# kind: batch\nt_s,Ca_molal,sigma_Ca_molal\n1,0.1,0\n");
  EXPECT_NE(m.find("neg_sigma.csv:3: column 'sigma_Ca_molal': 0 is not a positive uncertainty"), std::string::npos) << m;
}

// The salt columns of measured data become element molalities, summed per element: 1 m NaCl +
// 0.5 m KCl + 0.25 m Na2SO4 is Na 1.5, Cl 1.5, K 0.5, S 0.25 mol/kg (by stoichiometry).
TEST(MeasuredData, SaltColumnsBecomeElementMolalities) {
  const auto o = rd::app::condition_overrides(
      {{"nacl_molal", 1.0}, {"kcl_molal", 0.5}, {"na2so4_molal", 0.25}, {"temperature_K", 323.15}});
  for (const char* want : {"brine.molalities.Na=1.5", "brine.molalities.Cl=1.5", "brine.molalities.K=0.5",
                           "brine.molalities.S=0.25", "brine.temperature=323.14999999999998 K"})
    EXPECT_NE(std::find(o.begin(), o.end(), want), o.end()) << want;
  EXPECT_EQ(o.size(), 5u);
  // The salts replace the baseline's: every salt element is set, a missing column counting as 0
  // (a KCl point: Na 0, Cl = K, S 0); without salt columns the baseline's brine stays.
  const auto k = rd::app::condition_overrides({{"kcl_molal", 2.0}});
  EXPECT_EQ(k, (std::vector<std::string>{"brine.molalities.Na=0", "brine.molalities.Cl=2", "brine.molalities.K=2",
                                         "brine.molalities.S=0"}));
  EXPECT_EQ(rd::app::condition_overrides({{"temperature_K", 300.0}}).size(), 1u);
  const std::string m = input_error([] { rd::chem::salt_ions({{"NaCI", 1.0}}); });
  EXPECT_NE(m.find("salt 'NaCI' is not known (known: NaCl, KCl, CaCl2, MgCl2, Na2SO4)"), std::string::npos) << m;
  const auto f = write("na2so4.csv", "# kind: solubility\ntemperature_K,pressure_Pa,na2so4_molal,co2_molality\n"
                                     "323,1e6,5,0.1\n");
  const std::string r = input_error([&] { read_measured(f.string()); });
  EXPECT_NE(r.find("na2so4.csv:3: column 'na2so4_molal': 5 mol/kg is outside"), std::string::npos) << r;
}

// Study errors name the study file's key and say what to do.
TEST(DiagnosisStudy, LocatedErrors) {
  const std::string base = std::string(REACTDEM_TEST_DIR) + "/data/diagnosis/batch_base.yaml";
  const auto data = write("d.csv", "# kind: batch\n# temperature_K: 323.15\nt_s,Ca_molal\n1,0.001\n10,0.002\n");
  auto msg = [&](const std::string& name, const std::string& extra, const std::string& measured) {
    const auto f = write(name, "study: diagnose\nbaseline: " + base + "\nmeasured:\n  - " + measured + "\n" + extra);
    rd::app::DiagnoseOptions o;
    o.study_file = f.string();
    o.out = scratch(name + ".out");
    o.quiet = true;
    o.plot = false;
    return input_error([&] { rd::app::run_diagnosis(o); });
  };
  const std::string ok = "{file: " + data.string() + ", observables: [Ca_molal]}";
  std::string m = msg("s1.yaml", "mechanisms: [afinity_order]\n", ok);
  EXPECT_NE(m.find("mechanisms"), std::string::npos) << m;
  EXPECT_NE(m.find("did you mean 'affinity_order'"), std::string::npos) << m;
  m = msg("s2.yaml", "mechanisms: [grain_disolution]\n", ok);
  EXPECT_NE(m.find("did you mean 'grain_dissolution'"), std::string::npos) << m;
  m = msg("s3.yaml", "", "{file: " + data.string() + ", observables: [pH]}");
  EXPECT_NE(m.find("'pH' is not a column of"), std::string::npos) << m;
  m = msg("s4.yaml", "", "{file: " + data.string() + ", kind: triaxial, observables: [Ca_molal]}");
  EXPECT_NE(m.find("the study says kind 'triaxial' but the file says '# kind: batch'"), std::string::npos) << m;
  m = msg("s5.yaml", "split: {method: leave_one_condition_out, by: [temperature_K]}\n", ok);
  EXPECT_NE(m.find("takes one value in the data"), std::string::npos) << m;
  m = msg("s6.yaml", "", "{file: " + data.string() + ", observables: [Ca_molal], colour: red}");
  EXPECT_NE(m.find("colour"), std::string::npos) << m;
  m = msg("s7.yaml", "fit: {scan: 3, response_surface: 2}\n", ok);
  EXPECT_NE(m.find("s7.yaml:"), std::string::npos) << m;
  EXPECT_NE(m.find("fit.response_surface"), std::string::npos) << m;
  EXPECT_NE(m.find("needs at least 4 points per parameter (scan is 3)"), std::string::npos) << m;
}

// Every registered mechanism has parameters inside sane bounds with the start within them, a doc
// line and a source; its scenario keys are produced for every parameter vector.
TEST(Mechanisms, RegistryIsComplete) {
  ScenarioShape s;
  s.rate_paths = {"kinetics.minerals[0].rate"};
  s.rate_has_pco2 = {true};
  s.area_paths = {"kinetics.minerals[0]"};
  s.co2_saturated = true;
  s.temperatures = 3;
  s.bonds_installed = true;  // the mechanics shape: a bonded baseline with its strengths
  s.tensile_strength = s.shear_strength = 10e6;
  s.prescribed = true;  // the alteration shape: prescribed dissolution over 30 s, pore-filling calcite
  s.duration = 30.0;
  s.pore_filling_mineral = "calcite";
  s.pitzer = true;  // the solubility shape: a Pitzer baseline, data in KCl and Na2SO4 brines
  s.salts = {"kcl_molal", "na2so4_molal"};
  for (const auto& m : mechanism_library()) {
    ScenarioShape sh = s;
    if (m.id == "size_selective_dissolution") sh.grains_dissolve = sh.grains_shrink = true;  // it changes how they shrink
    EXPECT_FALSE(m.doc.empty()) << m.id;
    EXPECT_FALSE(m.source.empty()) << m.id;
    std::vector<double> x;
    for (const auto& p : m.parameters) {
      EXPECT_LT(p.lo, p.hi) << m.id << "." << p.name;
      EXPECT_GE(p.start, p.lo) << m.id << "." << p.name;
      EXPECT_LE(p.start, p.hi) << m.id << "." << p.name;
      x.push_back(p.start);
    }
    EXPECT_EQ(not_applicable(m, sh, m.kinds[0]), "") << m.id;
    EXPECT_FALSE(mechanism_overrides(m, sh, x).empty()) << m.id;
  }
  // The Pitzer lambda mechanisms need a Pitzer baseline and data in a brine of their salt.
  const MechanismInfo* so4 = find_mechanism("co2_sulfate_interaction");
  ASSERT_NE(so4, nullptr);
  ScenarioShape n = s;
  n.pitzer = false;
  EXPECT_NE(not_applicable(*so4, n, "solubility").find("not Pitzer"), std::string::npos);
  n.pitzer = true;
  n.salts = {"nacl_molal"};
  EXPECT_EQ(not_applicable(*so4, n, "solubility"), "the data hold no Na2SO4 brine (column na2so4_molal)");
  EXPECT_EQ(mechanism_overrides(*so4, s, {0.1, -1e-3}),
            std::vector<std::string>{"chemistry.pitzer_lambda={CO2: {SO4-2: {a0: 0.10000000000000001, a_T: -0.001}}}"});
  // The curved term adds PHREEQC's a1 (1/T - 1/Tr) as its third parameter.
  const MechanismInfo* curved = find_mechanism("co2_sulfate_interaction_curved");
  ASSERT_NE(curved, nullptr);
  ASSERT_EQ(curved->parameters.size(), 3u);
  EXPECT_EQ(curved->parameters[2].name, "a1");
  EXPECT_EQ(mechanism_extends("co2_sulfate_interaction_curved"), "co2_sulfate_interaction");
  EXPECT_EQ(mechanism_extends("co2_sulfate_interaction"), "");
  // The ternary term refits zeta(CO2, Na+, SO4-2) beside the linear lambda: two keys.
  const MechanismInfo* ternary = find_mechanism("co2_sulfate_interaction_ternary");
  ASSERT_NE(ternary, nullptr);
  ASSERT_EQ(ternary->parameters.size(), 4u);
  EXPECT_EQ(ternary->parameters[2].start, -0.015);  // pitzer.dat's zeta
  EXPECT_EQ(mechanism_extends("co2_sulfate_interaction_ternary"), "co2_sulfate_interaction");
  EXPECT_EQ(mechanism_overrides(*ternary, s, {0.1, -1e-3, -0.02, 2e-4}),
            (std::vector<std::string>{"chemistry.pitzer_lambda={CO2: {SO4-2: {a0: 0.10000000000000001, a_T: -0.001}}}",
                                      "chemistry.pitzer_zeta={CO2: {Na+: {SO4-2: {a0: -0.02, a_T: 0.00020000000000000001}}}}"}));
  EXPECT_EQ(mechanism_overrides(*curved, s, {0.1, -1e-3, 250}),
            std::vector<std::string>{"chemistry.pitzer_lambda={CO2: {SO4-2: {a0: 0.10000000000000001, a_T: -0.001, a1: 250}}}"});
}

namespace {
/// A closed-form triaxial model for the diagnosis' own machinery: q_peak = c + mu sigma_3 tan-like
/// slope 4 mu (a Mohr-Coulomb line in q, c = 2 MPa), mu from the friction mechanism's key
/// (dem.contact.friction, baseline 0.5). It counts every (overrides, run) it is asked for and how
/// many calls overlap, and may claim to be reentrant or not.
class CountingModel final : public ForwardModel {
 public:
  CountingModel(std::vector<double> sigma3, bool reentrant) : sigma3_(std::move(sigma3)), reentrant_(reentrant) {}
  int runs() const override { return static_cast<int>(sigma3_.size()); }
  bool thread_safe() const override { return true; }
  bool reentrant() const override { return reentrant_; }
  std::vector<double> predict(int run, const std::vector<std::string>& overrides) override {
    double mu = 0.5;
    std::string key;
    for (const auto& o : overrides) {
      key += o + ";";
      if (o.rfind("dem.contact.friction=", 0) == 0) mu = std::stod(o.substr(o.find('=') + 1));
    }
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      ++asked_[{key, run}];
      max_overlap_ = std::max(max_overlap_, ++inside_);
    }
    // Some work, so that concurrent calls overlap.
    volatile double w = 0.0;
    for (int i = 0; i < 200000; ++i) w = w + 1e-9 * i;
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      --inside_;
    }
    return {2e6 + 4.0 * mu * sigma3_[static_cast<std::size_t>(run)]};
  }
  std::map<std::pair<std::string, int>, int> asked_;
  int max_overlap_ = 0;

 private:
  std::vector<double> sigma3_;
  bool reentrant_;
  std::mutex mutex_;
  int inside_ = 0;
};

/// The measured point of run r (its own row; alternate folds), a relative observable with a given
/// sigma of `rel` times the value.
DataPoint point_of_run(int r, const std::string& observable, std::map<std::string, double> conditions, double measured,
                       double rel) {
  DataPoint p;
  p.observable = observable;
  p.row = r;
  p.run = r;
  p.fold = r % 2;
  p.conditions = std::move(conditions);
  p.measured = measured;
  p.sigma = rel * measured;
  p.sigma_given = true;
  p.relative = true;
  return p;
}

/// Six peaks at mu = 0.3 with a fixed +-2 % pattern, alternate folds; diagnosed for friction and
/// rolling resistance (which the model ignores) on `threads` threads.
DiagnosisResult diagnose_counting(CountingModel& model, int threads, int response_surface = 0, bool exact = false) {
  std::vector<DataPoint> pts;
  const double pattern[] = {0.02, -0.015, 0.01, -0.02, 0.015, -0.01};
  const double scale = exact ? 0.0 : 1.0;
  for (int r = 0; r < model.runs(); ++r) {
    const double s3 = 1e6 * (1 + r);
    pts.push_back(point_of_run(r, "peak_deviatoric_stress_Pa", {{"confining_stress_Pa", s3}},
                               (2e6 + 4.0 * 0.3 * s3) * (1.0 + scale * pattern[r]), 0.02));
  }
  DiagnosisOptions opt;
  opt.kind = "triaxial";
  opt.mechanisms = {"friction", "rolling_resistance"};
  opt.starts = 1;
  opt.max_evaluations = 6;
  opt.scan = 7;
  opt.jacobian_step = 0.05;
  opt.response_surface = response_surface;
  if (response_surface > 0) opt.scan = 5;
  omp_set_num_threads(threads);
  DiagnosisResult r = diagnose(pts, model, opt);
  omp_set_num_threads(omp_get_num_procs());
  return r;
}
}  // namespace

// The diagnosis never asks the model for the same run twice (the folds' scans, the held-out
// predictions and the extended values are read back), counts what it asked for, and a reentrant
// model's scans, Jacobians and folds run concurrently without changing a bit of the result; on
// the model itself (response_surface 0) and on a response surface through the scan.
void each_run_once_and_concurrency_changes_no_bit(int response_surface) {
  const std::vector<double> s3{1e6, 2e6, 3e6, 4e6, 5e6, 6e6};
  CountingModel serial(s3, false), together(s3, true);
  const DiagnosisResult a = diagnose_counting(serial, 1, response_surface);
  const DiagnosisResult b = diagnose_counting(together, 2, response_surface);
  EXPECT_EQ(a.named_cause, "friction") << a.verdict;
  for (const auto* m : {&serial, &together}) {
    long made = 0;
    for (const auto& [key, n] : m->asked_) {
      EXPECT_EQ(n, 1) << key.first << " run " << key.second;
      made += n;
    }
    long counted = 0;
    for (const auto& c : (m == &serial ? a : b).candidates) counted += c.model_runs;
    // The baseline's runs are made before the first candidate.
    EXPECT_EQ(counted + static_cast<long>(s3.size()), made);
  }
  // Concurrent calls happened with the reentrant model (2 threads), never with the serial one.
  EXPECT_EQ(serial.max_overlap_, 1);
  if (omp_get_num_procs() > 1) {
    EXPECT_GT(together.max_overlap_, 1);
  }
  ASSERT_EQ(a.candidates.size(), b.candidates.size());
  for (std::size_t i = 0; i < a.candidates.size(); ++i) {
    const Candidate &x = a.candidates[i], &y = b.candidates[i];
    EXPECT_EQ(x.parameters, y.parameters);
    // A parameter the model ignores has no finite sigma (NaN): compared bit for bit.
    ASSERT_EQ(x.parameter_sigma.size(), y.parameter_sigma.size());
    for (std::size_t k = 0; k < x.parameter_sigma.size(); ++k) {
      EXPECT_EQ(std::memcmp(&x.parameter_sigma[k], &y.parameter_sigma[k], sizeof(double)), 0) << x.mechanism;
    }
    EXPECT_EQ(x.delta_bic, y.delta_bic);
    EXPECT_EQ(x.rmse_test, y.rmse_test);
    EXPECT_EQ(x.rmse_test_by_fold, y.rmse_test_by_fold);
    EXPECT_EQ(x.evaluations, y.evaluations);
    EXPECT_EQ(x.model_runs, y.model_runs);
  }
  // friction is recovered near the 0.3 the peaks were made at (their +-2 % pattern moves it by
  // about 0.01 at sigma_3 ~ 3 MPa: 2 % of 5.6 MPa over 4 x 3 MPa).
  EXPECT_NEAR(a.candidates[0].parameters[0], 0.3, 0.02);
  EXPECT_TRUE(std::isfinite(a.candidates[0].parameter_sigma[0]));
}

TEST(Diagnosis, EachRunIsMadeOnceAndConcurrencyChangesNoBit) { each_run_once_and_concurrency_changes_no_bit(0); }

TEST(Diagnosis, OnAResponseSurfaceEachRunIsMadeOnceAndConcurrencyChangesNoBit) {
  each_run_once_and_concurrency_changes_no_bit(2);
}

namespace {
/// A closed-form two-parameter model for the response surface in k = 2: the value of run r is
/// 1 + a0 g_r + a_T h_r + a0 a_T c_r (bilinear, so a quadratic surface with its cross term is exact),
/// a0 and a_T read from co2_sulfate_interaction's key (chemistry.pitzer_lambda={CO2: {SO4-2: {a0:
/// .., a_T: ..}}}).
class BilinearModel final : public ForwardModel {
 public:
  int runs() const override { return 6; }
  bool thread_safe() const override { return true; }
  bool reentrant() const override { return true; }
  std::vector<double> predict(int run, const std::vector<std::string>& overrides) override {
    double a0 = 0.075, aT = 0.0;
    for (const auto& o : overrides) {
      const auto i = o.find("a0: "), j = o.find("a_T: ");
      if (i != std::string::npos) a0 = std::stod(o.substr(i + 4));
      if (j != std::string::npos) aT = std::stod(o.substr(j + 5));
    }
    return {value(run, a0, aT)};
  }
  static double g(int r) { return 1.0 + 0.5 * r; }
  static double h(int r) { return 100.0 * (r % 3) - 80.0; }
  static double c(int r) { return 40.0 * (r % 2) + 10.0 * r; }
  static double value(int r, double a0, double aT) { return 1.0 + a0 * g(r) + aT * h(r) + a0 * aT * c(r); }
};
}  // namespace

// The surface in two parameters: a 5 x 5 design through a bilinear model is exact, so the fit on
// exact data lands on the hidden (a0, a_T) (to 1e-6 of each range: BOBYQA's xtol 1e-7 of the unit
// cube times the conditioning of six points), the sigmas are the analytic Gauss-Newton ones
// (J = dv/d(a0, a_T) = (g + a_T c, h + a0 c) / sigma), and the model runs 25 x 6 design runs, 6 at
// the optimum and at most 3 + 3 at the folds' optima.
TEST(Diagnosis, AResponseSurfaceInTwoParametersIsExactForABilinearModel) {
  BilinearModel model;
  const double a0 = 0.1, aT = 1e-3;
  std::vector<DataPoint> pts;
  for (int r = 0; r < model.runs(); ++r) {
    pts.push_back(point_of_run(r, "co2_molality", {{"temperature_K", 300.0 + 20.0 * r}}, BilinearModel::value(r, a0, aT), 0.01));
  }
  DiagnosisOptions opt;
  opt.kind = "solubility";
  opt.mechanisms = {"co2_sulfate_interaction"};
  opt.shape.pitzer = true;
  opt.shape.salts = {"na2so4_molal"};
  opt.scan = 5;
  opt.response_surface = 2;
  const DiagnosisResult res = diagnose(pts, model, opt);
  ASSERT_EQ(res.candidates.size(), 1u);
  const Candidate& f = res.candidates[0];
  ASSERT_TRUE(f.skipped.empty()) << f.skipped;
  EXPECT_EQ(f.surface_design_points, 25);
  EXPECT_LT(f.surface_misfit_rms, 1e-6);
  ASSERT_EQ(f.parameters.size(), 2u);
  EXPECT_NEAR(f.parameters[0], a0, 1e-6 * 0.6);   // a0 in -0.2-0.4
  EXPECT_NEAR(f.parameters[1], aT, 1e-6 * 6e-3);  // a_T in -3e-3-3e-3
  Eigen::MatrixXd J(6, 2);
  for (int r = 0; r < 6; ++r) {
    const double s = pts[static_cast<std::size_t>(r)].sigma;
    J(r, 0) = (BilinearModel::g(r) + aT * BilinearModel::c(r)) / s;
    J(r, 1) = (BilinearModel::h(r) + a0 * BilinearModel::c(r)) / s;
  }
  const Eigen::Matrix2d C = (J.transpose() * J).inverse();
  EXPECT_NEAR(f.parameter_sigma[0], std::sqrt(C(0, 0)), 1e-5 * std::sqrt(C(0, 0)));
  EXPECT_NEAR(f.parameter_sigma[1], std::sqrt(C(1, 1)), 1e-5 * std::sqrt(C(1, 1)));
  EXPECT_GE(f.model_runs, 25 * 6 + 6);
  EXPECT_LE(f.model_runs, 25 * 6 + 6 + 3 + 3);
  EXPECT_EQ(res.named_cause, "co2_sulfate_interaction") << res.verdict;
}

// A response surface reproduces a model that is a polynomial of its degree or less: the counting
// model's peaks are linear in mu, so a quadratic through the 5-point scan is exact (misfit at
// rounding), the fit on exact data at mu = 0.3 lands on 0.3 (to BOBYQA's xtol of 1e-7 of the
// range, times the conditioning of a 6-point chi2: 1e-6), its sigma is the analytic Gauss-Newton
// one, and the model runs only at the design points and the optima: 5 x 6 runs of the design, 6
// at the full fit's optimum, 3 + 3 at the folds' (each fold's optimum on its held-out runs; none
// where a fold's optimum equals the full fit's to the bit: read back).
TEST(Diagnosis, AResponseSurfaceIsExactForAPolynomialModelAndRunsOnlyTheDesignAndTheOptima) {
  const std::vector<double> s3{1e6, 2e6, 3e6, 4e6, 5e6, 6e6};
  CountingModel model(s3, true);
  const DiagnosisResult r = diagnose_counting(model, 2, 2, true);
  ASSERT_EQ(r.candidates.size(), 2u);
  const Candidate& f = r.candidates[0];
  ASSERT_EQ(f.mechanism, "friction");
  EXPECT_EQ(r.named_cause, "friction") << r.verdict;
  EXPECT_EQ(f.surface_degree, 2);
  EXPECT_EQ(f.surface_design_points, 5);
  EXPECT_TRUE(f.surface_note.empty()) << f.surface_note;
  EXPECT_LT(f.surface_misfit_rms, 1e-6);
  EXPECT_NEAR(f.parameters[0], 0.3, 1e-6);
  // sigma_mu = 1 / sqrt(sum_i (dq_i/dmu / sigma_i)^2), dq/dmu = 4 sigma_3, sigma_i = 2 % of q_i.
  double h = 0.0;
  for (double s : s3) h += std::pow(4.0 * s / (0.02 * (2e6 + 1.2 * s)), 2);
  EXPECT_NEAR(f.parameter_sigma[0], 1.0 / std::sqrt(h), 1e-6 / std::sqrt(h));
  EXPECT_GE(f.model_runs, 5 * 6 + 6);
  EXPECT_LE(f.model_runs, 5 * 6 + 6 + 3 + 3);
  EXPECT_EQ(f.evaluations, 5 + 1);
  EXPECT_LT(f.rmse_train, 1e-3);
  // rolling resistance changes nothing in this model: a flat surface, no finite sigma, and no run
  // beyond the design (its optimum stays on the first design point, read back).
  const Candidate& q = r.candidates[1];
  EXPECT_EQ(q.model_runs, 5 * 6);
  EXPECT_FALSE(std::isfinite(q.parameter_sigma[0]));
  EXPECT_FALSE(q.significant);
}
