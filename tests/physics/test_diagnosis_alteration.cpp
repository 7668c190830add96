// The diagnosis of alteration data finds what was hidden: compaction histories (axial strain at 15
// times, 12 for the grains study) made by reactdem itself (reactdem synthesize) on a small bonded box under oedometric load
// whose calcite bonds dissolve (tests/data/diagnosis/alteration, about 240 grains, 30 s of
// prescribed dissolution), with one alteration mechanism switched on at a parameter drawn by the
// seed, plus noise, must be diagnosed as that mechanism and its parameter recovered; a null data
// set names nothing. Two baselines: baseline.yaml (the pore-filling grains do not dissolve:
// grain_dissolution and subcritical_bond_failure can act) and baseline_grains.yaml (190 grains of
// 40-120 um that shrink by a uniform fraction: size_selective_dissolution and
// subcritical_bond_failure can act).
//
// Noise 1e-4 in axial strain (absolute): the model's own resolution on boxes this small. One burst
// of bond breaks moves a history point by 2e-4 (a size-exponent sweep on a 50-100 um version of
// baseline_grains.yaml stepped by that much between s = 2.75 and 2.80 at t = 26 s), so a noise below it asks
// the fit to place such bursts and it stops in a local minimum (at 3e-5 a stress-corrosion fit
// ended 5 of its sigmas off and a hidden stress corrosion was named grain_dissolution). A
// compaction cell's LVDT resolves about 1 um over a 25-50 mm specimen (2-4e-5): real data are
// finer than this model is smooth, which a larger sample would cure.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <omp.h>

#include "../diagnosis_test_util.hpp"
#include "app/alteration_scenario.hpp"
#include "app/diagnose_alteration.hpp"
#include "app/diagnose_study.hpp"
#include "app/scenario.hpp"
#include "common/error.hpp"
#include "common/text.hpp"

namespace fs = std::filesystem;

namespace {
const std::string kDir = std::string(REACTDEM_TEST_DIR) + "/data/diagnosis/alteration";
constexpr double kNoise = 1e-4;

fs::path scratch(const std::string& name) { return rd::test::diagnosis_scratch("reactdem_diagnosis_alteration", name); }

rd::test::DiagnosisOutcome hide_and_diagnose(const std::string& study, const std::string& mechanism, unsigned long seed) {
  return rd::test::hide_and_diagnose(kDir + "/" + study, mechanism, seed, kNoise,
                                     scratch(study.substr(0, study.find('.')) + "_" + mechanism + "_" + std::to_string(seed)));
}
}  // namespace

// rd::test::expect_found: recovered within 4 of the fit's sigmas (Gauss-Newton, from the slope of
// the cubic response surface through the 11-point scan, the alteration default).
TEST(AlterationDiagnosis, GrainDissolutionIsNamedAndItsParameterRecovered) {
  rd::test::expect_found(hide_and_diagnose("study.yaml", "grain_dissolution", 1), "grain_dissolution");
}

TEST(AlterationDiagnosis, SubcriticalBondFailureIsNamedAndItsParameterRecovered) {
  rd::test::expect_found(hide_and_diagnose("study.yaml", "subcritical_bond_failure", 1), "subcritical_bond_failure");
}

TEST(AlterationDiagnosis, SizeSelectiveDissolutionIsNamedAndItsParameterRecovered) {
  rd::test::expect_found(hide_and_diagnose("study_grains.yaml", "size_selective_dissolution", 1),
                         "size_selective_dissolution");
}

TEST(AlterationDiagnosis, NullDataNameNothing) {
  for (const std::string study : {"study.yaml", "study_grains.yaml"}) {
    const auto o = hide_and_diagnose(study, "none", 1);
    EXPECT_TRUE(o.diagnosis["named_cause"].is_null()) << study << ": " << o.diagnosis["verdict"];
    EXPECT_TRUE(o.diagnosis["confounded"].empty()) << study << ": " << o.diagnosis["verdict"];
  }
}

// The forward model runs the alteration `reactdem run` runs: the same history bit for bit at the
// coupled steps' times, and the same on 1 and 2 threads.
TEST(AlterationDiagnosis, ForwardModelEqualsTheRunOfTheBaseline) {
  const fs::path dir = scratch("equal");
  rd::app::RunOptions o;
  o.scenario_file = kDir + "/baseline.yaml";
  o.out = dir / "run";
  o.quiet = true;
  rd::app::run_alteration_scenario(o);
  // The CSV holds 17 significant digits: the doubles read back exactly.
  std::ifstream in(dir / "run" / "histories" / "alteration.csv");
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> names = rd::split(line, ',');
  const auto col = [&](const std::string& n) { return std::find(names.begin(), names.end(), n) - names.begin(); };
  std::vector<double> t, strain, k0;
  while (std::getline(in, line)) {
    const std::vector<std::string> cells = rd::split(line, ',');
    t.push_back(std::stod(cells[static_cast<std::size_t>(col("t_s"))]));
    strain.push_back(std::stod(cells[static_cast<std::size_t>(col("axial_strain"))]));
    k0.push_back(std::stod(cells[static_cast<std::size_t>(col("k0"))]));
  }
  ASSERT_GT(t.size(), 5u);
  rd::app::DiagnosisRun r;
  for (std::size_t i = 1; i < t.size(); ++i) {
    r.times.insert(r.times.end(), {t[i], t[i]});
    r.observables.insert(r.observables.end(), {"axial_strain", "k0"});
  }
  rd::app::AlterationForwardModel model(kDir + "/baseline.yaml", {r});
  std::vector<std::vector<double>> v;
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    v.push_back(model.predict(0, {}));
  }
  ASSERT_EQ(v[0].size(), 2 * (t.size() - 1));
  for (std::size_t i = 1; i < t.size(); ++i) {
    EXPECT_EQ(v[0][2 * (i - 1)], strain[i]) << "t = " << t[i];
    EXPECT_EQ(v[0][2 * (i - 1) + 1], k0[i]) << "t = " << t[i];
  }
  EXPECT_EQ(v[0], v[1]);
  // The mechanisms' keys act: dissolving grains compact the box further by the end.
  const auto more = model.predict(0, {"prescribed.grain_mineral=calcite", "prescribed.grain_radius_rate=0.01 /s"});
  EXPECT_GT(more[more.size() - 2], strain.back());
  // A condition acts: a higher axial stress compacts more.
  rd::app::DiagnosisRun hi = r;
  hi.conditions["axial_stress_Pa"] = 2.5e6;  // at 4 MPa every bond breaks on the way to the path
  rd::app::AlterationForwardModel loaded(kDir + "/baseline.yaml", {hi});
  const auto h = loaded.predict(0, {});
  EXPECT_GT(h[h.size() - 2], strain.back());
}

// Located errors: an alteration study needs an alteration baseline, observables of the history,
// t_s, and times within the baseline's duration; a mechanism that cannot act says why.
TEST(AlterationDiagnosis, BadStudiesAreRefusedWithTheirCause) {
  const fs::path dir = scratch("errors");
  auto write = [&](const std::string& name, const std::string& text) { return rd::test::write_study_file(dir, name, text); };
  const std::string history = kDir + "/history.csv";
  auto expect_error = [&](const std::string& study, const std::string& needle) {
    rd::test::expect_study_error(study, needle, dir / "out");
  };
  const std::string triaxial = std::string(REACTDEM_TEST_DIR) + "/data/diagnosis/triaxial/baseline.yaml";
  expect_error(write("triaxial_baseline.yaml", "study: diagnose\nbaseline: " + triaxial + "\nmeasured:\n  - {file: " + history +
                                                   ", observables: [axial_strain]}\n"),
               "alteration data need an alteration baseline scenario");
  write("peaks.csv", "# kind: alteration\nt_s,peak_deviatoric_stress_Pa\n1,5e6\n");
  expect_error(write("peaks.yaml", "study: diagnose\nbaseline: " + kDir + "/baseline.yaml\nmeasured:\n  - {file: peaks.csv, "
                                   "observables: [peak_deviatoric_stress_Pa]}\n"),
               "'peak_deviatoric_stress_Pa' is not an observable of alteration data");
  write("no_t.csv", "# kind: alteration\naxial_strain\n0.001\n");
  expect_error(write("no_t.yaml", "study: diagnose\nbaseline: " + kDir + "/baseline.yaml\nmeasured:\n  - {file: no_t.csv, "
                                  "observables: [axial_strain]}\n"),
               "needs a t_s column");
  write("late.csv", "# kind: alteration\nt_s,axial_strain\n10,0.001\n60,0.002\n");
  expect_error(write("late.yaml", "study: diagnose\nbaseline: " + kDir + "/baseline.yaml\nmeasured:\n  - {file: late.csv, "
                                  "observables: [axial_strain]}\n"),
               "t_s = 60 s lies beyond the baseline's alteration.duration (30 s)");
  // A study naming a mechanism that cannot act on its baseline: the synthesizer refuses it with
  // the reason (size_selective_dissolution on a baseline whose grains do not dissolve).
  rd::app::SynthesizeOptions s;
  s.study_file = kDir + "/study.yaml";
  s.mechanism = "size_selective_dissolution";
  s.out = dir / "syn";
  try {
    rd::app::synthesize(s);
    ADD_FAILURE() << "no error";
  } catch (const rd::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("the baseline shrinks no grains"), std::string::npos) << e.what();
  }
}

// The new prescribed keys are validated with their key named.
TEST(AlterationDiagnosis, PrescribedKeysAreChecked) {
  auto check = [](const std::vector<std::string>& overrides, const std::string& needle) {
    auto doc = rd::ConfigDocument::from_file(kDir + "/baseline.yaml");
    for (const auto& o : overrides) doc->apply_override(o);
    try {
      rd::app::check_alteration_scenario(*doc);
      ADD_FAILURE() << "no error for " << needle;
    } catch (const rd::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  check({"prescribed.grain_size_exponent=1"}, "grain_size_exponent");
  check({"prescribed.stress_corrosion={sensitivity: 3}"}, "rate");
  check({"prescribed.stress_corrosion={rate: 0.01 /s, activation: 1.5}"}, "activation");
}
