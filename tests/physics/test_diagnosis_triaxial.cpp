// The diagnosis of triaxial data finds what was hidden: peak strengths made by reactdem itself
// (reactdem synthesize) on a small bonded cylinder (tests/data/diagnosis/triaxial, about 170
// grains, four confining stresses) with one mechanics mechanism switched on at a parameter drawn
// by the seed, plus noise, must be diagnosed as that mechanism and its parameter recovered; a null
// data set names nothing. The forward model equals `reactdem run` of the baseline bit for bit.
//
// Noise 5 % (relative): the scatter of rock-strength replicates. Zigong sandstone's five UCS
// specimens (inputs/data/measured/triaxial_peaks_zigong_sandstone.csv, Zhang et al. 2020) give
// 100.1-114.9 MPa, a coefficient of variation of 5.2 %.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <omp.h>

#include "../diagnosis_test_util.hpp"
#include "analysis/mechanisms.hpp"
#include "app/diagnose_study.hpp"
#include "app/diagnose_triaxial.hpp"
#include "app/scenario.hpp"
#include "common/error.hpp"

namespace fs = std::filesystem;

namespace {
const std::string kDir = std::string(REACTDEM_TEST_DIR) + "/data/diagnosis/triaxial";
const std::string kStudy = kDir + "/study.yaml";
constexpr double kNoise = 0.05;

fs::path scratch(const std::string& name) { return rd::test::diagnosis_scratch("reactdem_diagnosis_triaxial", name); }

using Outcome = rd::test::DiagnosisOutcome;

Outcome hide_and_diagnose(const std::string& mechanism, unsigned long seed) {
  return rd::test::hide_and_diagnose(kStudy, mechanism, seed, kNoise, scratch(mechanism + "_" + std::to_string(seed)));
}

// rd::test::expect_found: recovered within 4 of the fit's sigmas. The sigma is the Gauss-Newton
// one from the slope of the quadratic response surface through the 5-point scan (the triaxial
// default, docs/diagnosis.md "Response surface"): the peaks of a 170-grain sample are rough in the
// micro-parameters (a sweep of mu over 0.30-0.40 moved the 2 MPa peak by -3.7 % between 0.33 and
// 0.34, a change of failure mode, while the trend is +1 % per 0.01), so a local derivative would
// measure the roughness, not what the data constrain; the surface's slope is the trend's.
using rd::test::expect_found;
}  // namespace

class HiddenMechanicsMechanism : public ::testing::TestWithParam<std::string> {};

TEST_P(HiddenMechanicsMechanism, IsNamedAndItsParameterRecovered) {
  expect_found(hide_and_diagnose(GetParam(), 1), GetParam());
}

INSTANTIATE_TEST_SUITE_P(Triaxial, HiddenMechanicsMechanism,
                         ::testing::Values("friction", "rolling_resistance", "cement_weakening"));

TEST(TriaxialDiagnosis, NullDataNamesNothing) {
  const Outcome o = hide_and_diagnose("none", 1);
  EXPECT_TRUE(o.diagnosis["named_cause"].is_null()) << o.diagnosis["verdict"];
  EXPECT_TRUE(o.diagnosis["confounded"].empty()) << o.diagnosis["verdict"];
}

// The forward model runs the test `reactdem run` runs: the same sample, bonds and bits; and the
// same on 1 and 2 threads (the engine's loops are bit-identical on any thread count).
TEST(TriaxialDiagnosis, ForwardModelEqualsTheRunOfTheBaseline) {
  const fs::path dir = scratch("equal");
  rd::app::RunOptions o;
  o.scenario_file = kDir + "/baseline.yaml";
  o.overrides = {"test.confining_stresses=[2 MPa]"};
  o.out = dir / "run";
  o.quiet = true;
  const nlohmann::json s = rd::app::run_scenario(o);
  const double run_peak = s["triaxial"][0]["peak_deviatoric_stress_Pa"].get<double>();
  rd::app::DiagnosisRun r;
  r.conditions = {{"confining_stress_Pa", 2e6}};
  r.observables = {"peak_deviatoric_stress_Pa", "peak_axial_stress_Pa"};
  rd::app::TriaxialForwardModel model(kDir + "/baseline.yaml", {r});
  std::vector<std::vector<double>> v;
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    v.push_back(model.predict(0, {}));
  }
  ASSERT_EQ(v[0].size(), 2u);
  EXPECT_EQ(v[0][0], run_peak);
  EXPECT_EQ(v[0][1], run_peak + 2e6);
  EXPECT_EQ(v[0], v[1]);
  // A mechanism's key acts: a lower friction lowers the peak at 2 MPa.
  EXPECT_LT(model.predict(0, {"dem.contact.friction=0.1"})[0], run_peak);
}

// Located errors: a triaxial study needs a triaxial baseline, peak observables, and its points a
// confining stress; the mechanisms of alteration data say that they do not act on triaxial data.
TEST(TriaxialDiagnosis, BadStudiesAreRefusedWithTheirCause) {
  const fs::path dir = scratch("errors");
  auto write = [&](const std::string& name, const std::string& text) { return rd::test::write_study_file(dir, name, text); };
  const std::string peaks = kDir + "/peaks.csv";
  auto expect_error = [&](const std::string& study, const std::string& needle) {
    rd::test::expect_study_error(study, needle, dir / "out");
  };
  const std::string batch = std::string(REACTDEM_TEST_DIR) + "/data/diagnosis/batch_base.yaml";
  expect_error(write("batch_baseline.yaml", "study: diagnose\nbaseline: " + batch + "\nmeasured:\n  - {file: " + peaks +
                                                ", observables: [peak_deviatoric_stress_Pa]}\n"),
               "triaxial data need a triaxial (or compression) baseline scenario");
  write("curve.csv", "# kind: triaxial\n# confining_stress_Pa: 1e6\naxial_strain,deviatoric_stress_Pa\n0.01,1e6\n");
  expect_error(write("curve.yaml", "study: diagnose\nbaseline: " + kDir + "/baseline.yaml\nmeasured:\n  - {file: curve.csv, "
                                   "observables: [deviatoric_stress_Pa]}\n"),
               "triaxial data are diagnosed by their peaks");
  write("no_sigma3.csv", "# kind: triaxial\npeak_deviatoric_stress_Pa\n5e6\n");
  expect_error(write("no_sigma3.yaml", "study: diagnose\nbaseline: " + kDir + "/baseline.yaml\nmeasured:\n  - {file: "
                                       "no_sigma3.csv, observables: [peak_deviatoric_stress_Pa]}\n"),
               "no_sigma3.csv:3: a triaxial point needs confining_stress_Pa");
  // The alteration mechanisms do not act on triaxial data: a study naming one skips it, saying so.
  EXPECT_EQ(rd::analysis::not_applicable(*rd::analysis::find_mechanism("grain_dissolution"),
                                         rd::app::triaxial_shape(kDir + "/baseline.yaml"), "triaxial"),
            "acts on alteration data, not triaxial");
}
