// Shared by the diagnosis tests (test_diagnosis, test_diagnosis_triaxial, test_diagnosis_alteration,
// test_diagnosis_matrix):
// hide a mechanism in synthetic data (reactdem synthesize), diagnose it (reactdem diagnose), and
// check that it was found.
#pragma once
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "app/diagnose_study.hpp"
#include "common/error.hpp"

namespace rd::test {

/// An empty scratch folder <tmp>/<prefix>_<pid>/<name>.
inline std::filesystem::path diagnosis_scratch(const std::string& prefix, const std::string& name) {
  const std::filesystem::path d =
      std::filesystem::temp_directory_path() / (prefix + "_" + std::to_string(::getpid())) / name;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

struct DiagnosisOutcome {
  nlohmann::json truth, diagnosis;
};

/// Synthetic data of `study` with `mechanism` hidden ("none": nothing) at `seed` and `noise`, in
/// `dir`/synthetic, and their diagnosis in `dir`/diagnosis (no plot).
inline DiagnosisOutcome hide_and_diagnose(const std::string& study, const std::string& mechanism, unsigned long seed,
                                          double noise, const std::filesystem::path& dir) {
  rd::app::SynthesizeOptions s;
  s.study_file = study;
  s.mechanism = mechanism;
  s.seed = seed;
  s.noise = noise;
  s.out = dir / "synthetic";
  DiagnosisOutcome o;
  o.truth = rd::app::synthesize(s);
  rd::app::DiagnoseOptions d;
  d.study_file = (dir / "synthetic" / "study.yaml").string();
  d.out = dir / "diagnosis";
  d.quiet = true;
  d.plot = false;
  o.diagnosis = rd::app::run_diagnosis(d);
  return o;
}

/// A mechanism hidden by hand (nothing drawn): `dir`/hidden.yaml is `baseline` with `added` inserted
/// after its line `after`; the data are synthesized at the conditions of `measured` (a study's
/// `measured:` entry, flow style) with noise seed `seed`, into `dir`/synthetic (measured_0.csv).
/// Returns false when `baseline` has no line `after`.
inline bool synthesize_hidden_by_hand(const std::filesystem::path& dir, const std::string& baseline, const std::string& after,
                                      const std::string& added, const std::string& measured, unsigned long seed) {
  std::ifstream in(baseline);
  std::string text;
  bool found = false;
  for (std::string line; std::getline(in, line);) {
    text += line + "\n";
    if (line == after) {
      text += added + "\n";
      found = true;
    }
  }
  if (!found) return false;
  std::ofstream(dir / "hidden.yaml") << text;
  std::ofstream(dir / "study.yaml") << "study: diagnose\nbaseline: hidden.yaml\nmeasured:\n  - " << measured << "\n";
  rd::app::SynthesizeOptions s;
  s.study_file = (dir / "study.yaml").string();
  s.seed = seed;
  s.min_effect = 0;
  s.out = dir / "synthetic";
  rd::app::synthesize(s);
  return true;
}

/// run_diagnosis of `study` into `out`, quiet and without plots.
inline nlohmann::json diagnose_quietly(const std::filesystem::path& study, const std::filesystem::path& out) {
  rd::app::DiagnoseOptions d;
  d.study_file = study.string();
  d.out = out;
  d.quiet = true;
  d.plot = false;
  return rd::app::run_diagnosis(d);
}

/// The named cause is `mechanism` and every hidden parameter is recovered within 4 of the fit's
/// own sigmas (Gauss-Newton covariance from the noise): a Gaussian deviation beyond 4 sigma has
/// probability 6e-5. Each test file states why the linearised sigma holds for its models.
inline void expect_found(const DiagnosisOutcome& o, const std::string& mechanism) {
  const auto& d = o.diagnosis;
  ASSERT_FALSE(d["named_cause"].is_null()) << d["verdict"];
  EXPECT_EQ(d["named_cause"].get<std::string>(), mechanism) << d["verdict"];
  for (const auto& [name, truth] : o.truth["parameters"].items()) {
    const double x = d["recovered"][name].get<double>(), s = d["recovered_sigma"][name].get<double>();
    EXPECT_LE(std::abs(x - truth.get<double>()), 4.0 * s)
        << mechanism << "." << name << ": recovered " << x << " +- " << s << ", hidden " << truth;
  }
  EXPECT_EQ(d["extended_scenario"], "extended_scenario.yaml");
}

/// Writes `text` to dir/name and returns the path.
inline std::string write_study_file(const std::filesystem::path& dir, const std::string& name, const std::string& text) {
  std::ofstream(dir / name) << text;
  return (dir / name).string();
}

/// The diagnosis of `study` fails with an InputError whose message holds `needle`.
inline void expect_study_error(const std::string& study, const std::string& needle, const std::filesystem::path& out) {
  rd::app::DiagnoseOptions d;
  d.study_file = study;
  d.out = out;
  d.quiet = true;
  d.plot = false;
  try {
    rd::app::run_diagnosis(d);
    ADD_FAILURE() << study << ": no error";
  } catch (const rd::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

/// What a diagnosis named: the cause, "confounded", or "none".
inline std::string named(const nlohmann::json& d) {
  return d["named_cause"].is_null() ? (d["confounded"].empty() ? "none" : "confounded") : d["named_cause"].get<std::string>();
}

}  // namespace rd::test
