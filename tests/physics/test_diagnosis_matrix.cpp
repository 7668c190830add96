// The confusion matrix of the diagnosis (slow): every chemistry mechanism that acts on the batch
// test study hidden at 5 seeds each (parameters drawn in the mechanism's bounds, noise 1 %; 0.5 %
// for co2_supply, whose effect is small, see test_diagnosis.cpp), and 20 null data sets. The
// matrix must be diagonal and the false-positive rate on null data at most 5 % (1 in 20). The same
// for the mechanics mechanisms on the triaxial test study (tests/data/diagnosis/triaxial: peaks of a
// 170-grain bonded cylinder at four confining stresses, noise 5 %, test_diagnosis_triaxial.cpp), 3
// seeds each and 20 null data sets (about 10 min on 2 cores on the response surface, 40 before);
// and the alteration mechanisms on the alteration test studies, and the column mechanisms on the
// column test study (last tests below).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "../diagnosis_test_util.hpp"
#include "app/diagnose_study.hpp"

namespace fs = std::filesystem;

namespace {
const std::string kBatchStudy = std::string(REACTDEM_TEST_DIR) + "/data/diagnosis/batch_study.yaml";
const std::string kTriaxialStudy = std::string(REACTDEM_TEST_DIR) + "/data/diagnosis/triaxial/study.yaml";

std::string diagnose_hidden(const std::string& mechanism, unsigned long seed, double noise,
                            const std::string& study = kBatchStudy) {
  const fs::path dir = rd::test::diagnosis_scratch("reactdem_matrix", mechanism + "_" + std::to_string(seed));
  const std::string got = rd::test::named(rd::test::hide_and_diagnose(study, mechanism, seed, noise, dir).diagnosis);
  fs::remove_all(dir);
  return got;
}

void print_matrix(const std::map<std::string, std::map<std::string, int>>& matrix) {
  std::cout << "confusion matrix (hidden -> named: count)\n";
  for (const auto& [hidden, row] : matrix) {
    std::cout << "  " << hidden << ":";
    for (const auto& [named, n] : row) std::cout << " " << named << "=" << n;
    std::cout << "\n";
  }
}

/// One hidden case: a mechanism, its study, its noise and its row label in the matrix.
struct HiddenCase {
  std::string mechanism, study;
  double noise;
  std::string label;
};

/// Diagnoses every case at seeds 1..`seeds` and `nulls` null data sets per (study, noise) of
/// `null_sets`; expects the diagonal and at most 1 false positive in all the null sets (5 % of 20).
void expect_diagonal(const std::vector<HiddenCase>& cases, int seeds, const std::vector<HiddenCase>& null_sets, int nulls) {
  std::map<std::string, std::map<std::string, int>> matrix;
  for (const auto& c : cases)
    for (unsigned long seed = 1; seed <= static_cast<unsigned long>(seeds); ++seed) {
      const std::string got = diagnose_hidden(c.mechanism, seed, c.noise, c.study);
      ++matrix[c.label][got];
      EXPECT_EQ(got, c.mechanism) << "hidden " << c.label << ", seed " << seed;
    }
  int false_positives = 0;
  for (const auto& c : null_sets)
    for (unsigned long seed = 1; seed <= static_cast<unsigned long>(nulls); ++seed) {
      const std::string got = diagnose_hidden("none", seed, c.noise, c.study);
      ++matrix[c.label][got];
      if (got != "none") ++false_positives;
    }
  EXPECT_LE(false_positives, 1) << "false-positive rate above 5 % on 20 null data sets";
  print_matrix(matrix);
}
}  // namespace

TEST(DiagnosisMatrix, DiagonalAndFewFalsePositives) {
  std::vector<HiddenCase> cases;
  for (const std::string m : {"surface_area_evolution", "affinity_order", "carbonate_mechanism", "co2_supply", "inhibition",
                              "transport_limitation", "activity_model", "temperature_dependence"})
    cases.push_back({m, kBatchStudy, m == "co2_supply" ? 0.005 : 0.01, m});
  expect_diagonal(cases, 5, {{"none", kBatchStudy, 0.01, "none"}}, 20);
}

TEST(DiagnosisMatrix, TriaxialMechanicsDiagonalAndFewFalsePositives) {
  std::vector<HiddenCase> cases;
  for (const std::string m : {"friction", "rolling_resistance", "cement_weakening"}) cases.push_back({m, kTriaxialStudy, 0.05, m});
  expect_diagonal(cases, 3, {{"none", kTriaxialStudy, 0.05, "none"}}, 20);
}

// Alteration data (tests/data/diagnosis/alteration, test_diagnosis_alteration.cpp: compaction
// histories of 190- and 240-grain bonded boxes, noise 1e-4 in axial strain): grain_dissolution and
// subcritical_bond_failure hidden on study.yaml, size_selective_dissolution and
// subcritical_bond_failure on study_grains.yaml, 3 seeds each; 10 null data sets on each study.
TEST(DiagnosisMatrix, AlterationMechanismsDiagonalAndFewFalsePositives) {
  const std::string dir = std::string(REACTDEM_TEST_DIR) + "/data/diagnosis/alteration/";
  std::vector<HiddenCase> cases;
  for (const auto& [m, study] : std::vector<std::pair<std::string, std::string>>{{"grain_dissolution", "study.yaml"},
                                                                                 {"subcritical_bond_failure", "study.yaml"},
                                                                                 {"size_selective_dissolution", "study_grains.yaml"},
                                                                                 {"subcritical_bond_failure", "study_grains.yaml"}})
    cases.push_back({m, dir + study, 1e-4, m + " (" + study + ")"});
  expect_diagonal(cases, 3,
                  {{"none", dir + "study.yaml", 1e-4, "none (study.yaml)"},
                   {"none", dir + "study_grains.yaml", 1e-4, "none (study_grains.yaml)"}},
                  10);
}

// Column data (tests/data/diagnosis/column: effluent pH and Ca of an 8-cell kinetic calcite column at two flow rates,
// noise 1 % / 0.01 pH, test_diagnosis.cpp): inhibition and carbonate_mechanism hidden at 3 seeds
// each, transport_limitation a candidate only (its draws can stop the dissolution and leave the
// effluent at the trace floor, where a relative noise means nothing: test_diagnosis.cpp), and 20
// null data sets.
TEST(DiagnosisMatrix, ColumnMechanismsDiagonalAndFewFalsePositives) {
  const std::string study = std::string(REACTDEM_TEST_DIR) + "/data/diagnosis/column/study.yaml";
  std::vector<HiddenCase> cases;
  for (const std::string m : {"inhibition", "carbonate_mechanism"}) cases.push_back({m, study, 0.01, m});
  expect_diagonal(cases, 3, {{"none", study, 0.01, "none"}}, 20);
}
