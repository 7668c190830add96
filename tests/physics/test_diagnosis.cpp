// The diagnosis finds what was hidden: "measured" data made by reactdem itself (reactdem
// synthesize) with one mechanism switched on at a parameter drawn by the seed, plus Gaussian noise,
// must be diagnosed as that mechanism, its parameters recovered within the uncertainty the fit
// derives from the noise; data with nothing hidden must name nothing. And the real data: the CO2
// solubilities of Hou, Maitland & Trusler (2013) point at the activity model.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <tuple>
#include <sstream>
#include <nlohmann/json.hpp>
#include <omp.h>

#include "../diagnosis_test_util.hpp"
#include "reference_csv.hpp"
#include "app/chem_scenario.hpp"
#include "app/diagnose_study.hpp"
#include "app/transport_scenario.hpp"
#include "common/config.hpp"
#include "common/error.hpp"

namespace fs = std::filesystem;

namespace {
const std::string kStudy = std::string(REACTDEM_TEST_DIR) + "/data/diagnosis/batch_study.yaml";
const std::string kColumnStudy = std::string(REACTDEM_TEST_DIR) + "/data/diagnosis/column/study.yaml";

fs::path scratch(const std::string& name) { return rd::test::diagnosis_scratch("reactdem_diagnosis", name); }

/// reactdem synthesize's options: `mechanism` hidden in `study` at `seed`, into `out`.
rd::app::SynthesizeOptions synthesize_options(const std::string& study, const std::string& mechanism, unsigned long seed,
                                              const fs::path& out) {
  rd::app::SynthesizeOptions s;
  s.study_file = study;
  s.mechanism = mechanism;
  s.seed = seed;
  s.out = out;
  return s;
}

using Outcome = rd::test::DiagnosisOutcome;
using rd::test::expect_found;  // 4 sigma: the chemistry mechanisms are mildly nonlinear in their
                               // parameters at the noise used, so the linearised sigma holds

// Noise 1 % (relative, molalities) / 0.01 pH units: a careful batch experiment.
Outcome hide_and_diagnose(const std::string& mechanism, unsigned long seed, double noise = 0.01,
                          const std::string& study = kStudy) {
  const fs::path dir = scratch(fs::path(study).parent_path().filename().string() + "_" + mechanism + "_" + std::to_string(seed));
  return rd::test::hide_and_diagnose(study, mechanism, seed, noise, dir);
}

class HiddenMechanism : public ::testing::TestWithParam<std::string> {};

TEST_P(HiddenMechanism, IsNamedAndItsParametersRecovered) {
  expect_found(hide_and_diagnose(GetParam(), 1), GetParam());
}

INSTANTIATE_TEST_SUITE_P(Batch, HiddenMechanism,
                         ::testing::Values("surface_area_evolution", "affinity_order", "carbonate_mechanism",
                                           "inhibition", "transport_limitation", "activity_model",
                                           "temperature_dependence"));

// Column data (tests/data/diagnosis/column: effluent pH and Ca of a short kinetic calcite column, 8
// cells, 3.75 pore volumes at two flow rates, 15 times each; noise 1 % / 0.01 pH). transport_limitation is not among the column
// study's mechanisms: at seed 1 its draw (log10 r_max = -10.3) stops the dissolution, the effluent
// Ca falls to the inlet's trace floor, and a noise relative to that value makes the points
// meaningless (measured: no recovery), a limit of the generator's relative noise, not of the fit.
class HiddenColumnMechanism : public ::testing::TestWithParam<std::string> {};

TEST_P(HiddenColumnMechanism, IsNamedAndItsParametersRecovered) {
  expect_found(hide_and_diagnose(GetParam(), 1, 0.01, kColumnStudy), GetParam());
}

INSTANTIATE_TEST_SUITE_P(Column, HiddenColumnMechanism, ::testing::Values("inhibition", "carbonate_mechanism"));
}  // namespace

// Opening the closed batch to the CO2 gas moves dissolved carbon by a few per cent only (2 MPa,
// 0.03 mol calcite): a 1 % noise hides it below the generator's 3-sigma effect; at 0.5 % it shows.
TEST(Diagnosis, HiddenCO2SupplyIsNamed) { expect_found(hide_and_diagnose("co2_supply", 1, 0.005), "co2_supply"); }

// The diagnosis is the same on 1 and 2 threads, bit for bit (the batch runs of an evaluation run on
// OpenMP threads, each writing its own points).
TEST(Diagnosis, BitIdenticalOnOneAndTwoThreads) {
  const fs::path dir = scratch("threads");
  rd::app::synthesize(synthesize_options(kStudy, "inhibition", 2, dir / "synthetic"));
  std::ofstream(dir / "synthetic" / "study.yaml", std::ios::app) << "mechanisms: [inhibition, affinity_order]\n";
  std::vector<nlohmann::json> runs;
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    rd::app::DiagnoseOptions d;
    d.study_file = (dir / "synthetic" / "study.yaml").string();
    d.out = dir / ("diagnosis_" + std::to_string(threads));
    d.quiet = true;
    d.plot = false;
    nlohmann::json j = rd::app::run_diagnosis(d);
    runs.push_back(j["candidates"]);
  }
  for (auto* r : {&runs[0], &runs[1]})
    for (auto& c : *r) c.erase("wall_time_s");
  EXPECT_EQ(runs[0].dump(), runs[1].dump());
}

// The generator draws in batches on threads when the model may run several parameter sets at
// once (the column model): the first draw in order that reaches the effect is taken and the
// generator left where drawing one by one leaves it, so the data are the same bits on 1, 2 and 3
// threads. Seed 2 at --min-effect 100 takes 5 draws (measured), so the taken draw sits at another
// place of its batch on each thread count.
TEST(Diagnosis, SynthesizedDataAreTheSameOnAnyThreadCount) {
  const fs::path dir = scratch("synthesize_threads");
  std::vector<std::string> csv, truth;
  for (int threads : {1, 2, 3}) {
    omp_set_num_threads(threads);
    rd::app::SynthesizeOptions s =
        synthesize_options(kColumnStudy, "inhibition", 2, dir / ("synthetic_" + std::to_string(threads)));
    s.min_effect = 100;
    nlohmann::json t = rd::app::synthesize(s);
    EXPECT_EQ(t["draws"], 5) << threads << " threads";
    t.erase("study");
    truth.push_back(t.dump());
    std::ifstream in(s.out / "measured_0.csv");
    std::stringstream b;
    b << in.rdbuf();
    csv.push_back(b.str());
  }
  omp_set_num_threads(omp_get_num_procs());
  EXPECT_FALSE(csv[0].empty());
  EXPECT_EQ(csv[0], csv[1]);
  EXPECT_EQ(csv[0], csv[2]);
  EXPECT_EQ(truth[0], truth[1]);
  EXPECT_EQ(truth[0], truth[2]);
}

// A mechanism no draw of which reaches the effect asked for is refused, and the message names the
// largest effect among the 200 draws (not the last draw's), so that a user knows how far
// --min-effect is off: asked for 1 % more than that, the draws fail again; for 1 % less, one of
// them is taken (the message prints 3 significant digits, within 0.5 %).
TEST(Diagnosis, AnUnreachableEffectIsRefusedWithTheLargestDrawn) {
  const fs::path dir = scratch("synthesize_unreachable");
  rd::app::SynthesizeOptions s = synthesize_options(kStudy, "temperature_dependence", 3, dir / "out");
  const auto refusal = [&](double min_effect) -> std::string {
    s.min_effect = min_effect;
    try {
      rd::app::synthesize(s);
    } catch (const rd::ModelError& e) {
      return e.what();
    }
    return "";
  };
  const std::string m = refusal(1e3);
  EXPECT_NE(m.find("no draw of temperature_dependence in 200 reached an effect of 1000 sigma RMS"), std::string::npos) << m;
  EXPECT_NE(m.find("lower --noise or --min-effect"), std::string::npos) << m;
  const auto at = m.find("(largest ");
  ASSERT_NE(at, std::string::npos) << m;
  const double largest = std::stod(m.substr(at + 9));
  EXPECT_NE(refusal(1.01 * largest), "") << "a draw reached 1 % above the largest reported, " << largest;
  EXPECT_EQ(refusal(0.99 * largest), "") << "no draw reached 1 % below the largest reported, " << largest;
}

// The case that one flow rate could not tell apart (2026-12-17, seed 2 of the column matrix): a weak
// product inhibition, log10 K_I = -1.30 (an effect of about 3 sigma RMS), which at one flow rate
// fitted as well as a transport cap (delta BIC -397.8 against -397.1). Hidden by hand (the baseline
// with the inhibition, synthesized with nothing drawn), diagnosed against the plain baseline: with
// the second flow rate the cap falls far behind (measured: -311 against -398) and the constant is
// recovered within 4 sigma.
TEST(Diagnosis, WeakInhibitionIsToldFromATransportCapByTwoFlowRates) {
  const fs::path dir = scratch("weak_inhibition");
  const std::string col = std::string(REACTDEM_TEST_DIR) + "/data/diagnosis/column";
  ASSERT_TRUE(rd::test::synthesize_hidden_by_hand(dir, col + "/baseline.yaml", "        pco2: fugacity_atm",
                                                  "        inhibition: {species: Ca+2, log10_k: -1.30}",
                                                  "{file: " + col + "/effluent.csv, kind: column, observables: [pH, Ca_molal]}", 2))
      << "the baseline's rate section moved";
  std::ofstream(dir / "synthetic" / "study.yaml")
      << "study: diagnose\nbaseline: " << col << "/baseline.yaml\nmeasured: [{file: measured_0.csv, kind: column, "
      << "observables: [pH, Ca_molal]}]\nmechanisms: [inhibition, transport_limitation, carbonate_mechanism]\n"
      << "fit: {starts: 2, max_evaluations: 30, seed: 1}\nplot: false\n";
  const nlohmann::json j = rd::test::diagnose_quietly(dir / "synthetic" / "study.yaml", dir / "diagnosis");
  ASSERT_FALSE(j["named_cause"].is_null()) << j["verdict"];
  EXPECT_EQ(j["named_cause"].get<std::string>(), "inhibition") << j["verdict"];
  double bic_inhibition = 0, bic_cap = 0;
  for (const auto& c : j["candidates"]) {
    if (c["mechanism"] == "inhibition") {
      bic_inhibition = c["delta_bic"].get<double>();
      const double x = c["parameters"]["log10_k"].get<double>(), sx = c["parameter_sigma"]["log10_k"].get<double>();
      EXPECT_LE(std::abs(x - -1.30), 4 * sx) << "recovered " << x << " +- " << sx;
    }
    if (c["mechanism"] == "transport_limitation") bic_cap = c["delta_bic"].get<double>();
  }
  // 10 BIC units is "very strong" evidence (Kass & Raftery 1995, JASA 90:773, sec. 3.2).
  EXPECT_LT(bic_inhibition, bic_cap - 10) << "inhibition " << bic_inhibition << ", transport cap " << bic_cap;
  std::printf("weak inhibition at two flow rates: delta BIC inhibition %.1f, transport_limitation %.1f\n", bic_inhibition,
              bic_cap);
}

TEST(Diagnosis, ColumnNullDataNamesNothing) {
  const Outcome o = hide_and_diagnose("none", 1, 0.01, kColumnStudy);
  EXPECT_TRUE(o.diagnosis["named_cause"].is_null()) << o.diagnosis["verdict"];
}

// A column study needs a transport baseline and measured times within its run; located errors.
TEST(Diagnosis, ColumnStudiesRefuseABatchBaselineAndTimesAfterTheRun) {
  const fs::path dir = scratch("column_errors");
  const std::string col = std::string(REACTDEM_TEST_DIR) + "/data/diagnosis/column";
  auto run = [&](const std::string& baseline, const std::string& csv) {
    std::ofstream(dir / "m.csv") << csv;
    std::ofstream(dir / "s.yaml") << "study: diagnose\nbaseline: " << baseline
                                  << "\nmeasured:\n  - {file: m.csv, observables: [Ca_molal]}\n";
    rd::app::DiagnoseOptions d;
    d.study_file = (dir / "s.yaml").string();
    d.out = dir / "out";
    d.quiet = true;
    d.plot = false;
    try {
      rd::app::run_diagnosis(d);
    } catch (const rd::InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string early = "# kind: column\nt_s,Ca_molal\n120,0.005\n240,0.006\n";
  EXPECT_NE(run(std::string(REACTDEM_TEST_DIR) + "/data/diagnosis/batch_base.yaml", early)
                .find("column data need a transport baseline scenario"),
            std::string::npos);
  const std::string late = "# kind: column\nt_s,Ca_molal\n120,0.005\n1e5,0.006\n";
  const std::string e = run(col + "/baseline.yaml", late);
  EXPECT_NE(e.find("t_s = 100000 s lies after the end of the column run (1800 s"), std::string::npos) << e;
  const std::string no_t = "# kind: column\nCa_molal\n0.005\n";
  EXPECT_NE(run(col + "/baseline.yaml", no_t).find("a column data set needs a t_s column"), std::string::npos);
  // A flow rate belongs to column data only.
  const std::string batch_v = "# kind: batch\nt_s,pore_velocity_m_s,Ca_molal\n120,1e-4,0.005\n";
  const std::string ev = run(std::string(REACTDEM_TEST_DIR) + "/data/diagnosis/batch_base.yaml", batch_v);
  EXPECT_NE(ev.find("m.csv:3: pore_velocity_m_s is the flow rate of a column experiment; a batch data set has none"),
            std::string::npos)
      << ev;
}

// The condition pore_velocity_m_s sets the time per shift to network.length / v and runs to the
// last measured time. At the baseline's own velocity (1 cm / 60 s) the effluent is the baseline's
// (to 1e-9: 0.01 / (0.01 / 60) is 60 to one rounding); three times faster, the same 30 shifts
// (3.75 pore volumes) take 600 s, and the steady effluent Ca is lower but above a third of the slow
// column's: a third of the residence time, at a rate that rises as Ca falls (the TST affinity term).
TEST(Diagnosis, ColumnPoreVelocitySetsTheTimePerShift) {
  const std::string base = std::string(REACTDEM_TEST_DIR) + "/data/diagnosis/column/baseline.yaml";
  auto doc = rd::ConfigDocument::from_file(base);
  const rd::io::Table ref = rd::app::chain_effluent(*doc);
  doc = rd::ConfigDocument::from_file(base);
  const rd::io::Table same = rd::app::chain_effluent(*doc, 0.01 / 60.0, 1800.0);
  ASSERT_EQ(same.column("t_s").size(), ref.column("t_s").size());
  for (const std::string col : {"t_s", "Ca_molal", "pH"})
    for (std::size_t r = 0; r < ref.column(col).size(); ++r)
      EXPECT_NEAR(same.column(col)[r], ref.column(col)[r], 1e-9 * std::abs(ref.column(col)[r]) + 1e-15) << col << " row " << r;
  doc = rd::ConfigDocument::from_file(base);
  const rd::io::Table fast = rd::app::chain_effluent(*doc, 3 * 0.01 / 60.0, 600.0);
  EXPECT_EQ(fast.column("t_s").size(), ref.column("t_s").size());
  EXPECT_NEAR(fast.column("t_s").back(), 600.0, 1e-9);
  const double slow_ca = ref.column("Ca_molal").back(), fast_ca = fast.column("Ca_molal").back();
  EXPECT_LT(fast_ca, slow_ca);
  EXPECT_GT(fast_ca, slow_ca / 3);
  std::printf("column effluent Ca after 3.75 pore volumes: %.5g mol/kg at 1.67e-4 m/s, %.5g at 5e-4 m/s\n", slow_ca, fast_ca);
}

// Baseline plus noise: no mechanism may be named.
TEST(Diagnosis, NullDataNamesNothing) {
  for (unsigned long seed : {1ul, 2ul}) {
    const Outcome o = hide_and_diagnose("none", seed);
    EXPECT_TRUE(o.diagnosis["named_cause"].is_null()) << "seed " << seed << ": " << o.diagnosis["verdict"];
  }
}

// The real solubilities (inputs/data/measured, Hou et al. 2013): the baseline over-predicts CO2 in
// NaCl brines by about 12 % (the issue measured +8 % on average over several data sets); the
// diagnosis names the activity model and the salting-out term fitted on one salinity lowers the
// held-out error on the other; so does the Pitzer model (pitzer.dat), with nothing fitted.
TEST(Diagnosis, HouSolubilitiesPointAtTheActivityModel) {
  rd::app::DiagnoseOptions d;
  d.study_file = std::string(REACTDEM_SOURCE_DIR_FOR_TESTS) + "/inputs/diagnose/co2_solubility_hou2013.yaml";
  d.out = scratch("hou2013");
  d.quiet = true;
  d.plot = false;
  const nlohmann::json j = rd::app::run_diagnosis(d);
  const double bias = j["baseline"]["observables"]["co2_molality"]["relative_bias"].get<double>();
  EXPECT_GT(bias, 0.05) << "the baseline was measured 12 % high";
  ASSERT_FALSE(j["named_cause"].is_null()) << j["verdict"];
  EXPECT_EQ(j["named_cause"], "activity_model");
  double test = 0;
  for (const auto& c : j["candidates"])
    if (c["mechanism"] == "activity_model") test = c["rmse_test"].get<double>();
  EXPECT_LT(test, 0.5 * j["rmse_test_baseline"].get<double>());
  EXPECT_GT(j["recovered"]["b"].get<double>(), 0.0) << "more salting-out than the database's";
  // The Pitzer model of pitzer.dat, with nothing fitted, is the other activity-model candidate: it
  // lowers the held-out error too (measured: 13.6 sigma against the baseline's 22.5), less than the
  // Setschenow term fitted on Hou's own other salinity (8.8).
  bool pitzer = false;
  for (const auto& c : j["candidates"])
    if (c["mechanism"] == "activity_model_pitzer") {
      pitzer = true;
      EXPECT_TRUE(c["significant"].get<bool>());
      EXPECT_LT(c["rmse_test"].get<double>(), 0.7 * j["rmse_test_baseline"].get<double>());
      EXPECT_GT(c["rmse_test"].get<double>(), test);
    }
  EXPECT_TRUE(pitzer) << "the Pitzer candidate was not tried";
}

// chemistry.pitzer_lambda replaces pitzer.dat's lambda(CO2, SO4-2) = 0.075 by
// a0 + a1 (1/T - 1/298.15 K) + a_T (T - 298.15 K).
// At a fixed CO2 fugacity the activity of CO2(aq) is fixed, so ln m(CO2) falls by exactly the rise
// of ln gamma_CO2, whose lambda term is 2 lambda m(SO4-2) (Harvie, Moller & Weare 1984, eq. 7): the
// change is 2 (lambda1 m1 - lambda0 m0) with each state's free sulfate, plus the change of CO2's
// own term 2 lambda(CO2, CO2) m_CO2 as m_CO2 moves (measured: the two agree to 1.8e-6 in ln m).
TEST(PitzerLambda, ShiftsLnGammaCO2ByTwoLambdaM) {
  const std::string base = std::string(REACTDEM_SOURCE_DIR_FOR_TESTS) + "/inputs/chem/co2_brines_pitzer.yaml";
  auto state = [&](const std::vector<std::string>& overrides) {
    auto doc = rd::ConfigDocument::from_file(base);
    doc->apply_override("brine.temperature=373.15 K");
    doc->apply_override("brine.molalities={Na: 2, Cl: 0, K: 0, S: 1}");
    for (const auto& o : overrides) doc->apply_override(o);
    rd::app::BatchScenario sc = rd::app::parse_batch_scenario(*doc);
    rd::chem::BrineRecipe r = sc.brine;
    r.co2_fugacity_atm = 50.0;
    const rd::chem::Brine b = rd::chem::make_brine(sc.chem->sys, r);
    return std::tuple{b.state.molality(sc.chem->sys, "CO2"), b.state.molality(sc.chem->sys, "SO4-2"),
                      b.state.molality(sc.chem->sys, "Na+")};
  };
  const auto [co2_0, so4_0, na_0] = state({});
  const double a0 = 0.15, a_t = -4e-4, a1 = 120.0;
  const double lambda1 = a0 + a1 * (1.0 / 373.15 - 1.0 / 298.15) + a_t * (373.15 - 298.15);
  const auto [co2_1, so4_1, na_1] =
      state({fmt::format("chemistry.pitzer_lambda={{CO2: {{SO4-2: {{a0: {}, a_T: {}, a1: {}}}}}}}", a0, a_t, a1)});
  // CO2's own term 2 lambda(CO2, CO2) m_CO2 moves with m_CO2: pitzer.dat's row "CO2 CO2 -1.34e-2 348
  // 0.803", lambda = a0 + a1 (1/T - 1/Tr) + a2 ln(T/Tr) (thermo_db.hpp).
  const double T = 373.15, Tr = 298.15, lambda_cc = -1.34e-2 + 348.0 * (1.0 / T - 1.0 / Tr) + 0.803 * std::log(T / Tr);
  const double expect = -2.0 * (lambda1 * so4_1 - 0.075 * so4_0) - 2.0 * lambda_cc * (co2_1 - co2_0);
  // Left out: zeta(CO2, Na+, SO4-2) m_Na (m1 - m0) = -0.015 x 2 x -6e-5 = 2e-6, 2e-5 of the effect.
  EXPECT_NEAR(std::log(co2_1 / co2_0), expect, 1e-4 * std::abs(expect)) << "free SO4 " << so4_0 << " -> " << so4_1;
  // chemistry.pitzer_zeta replaces zeta(CO2, Na+, SO4-2) = -0.015 the same way: ln gamma_CO2 carries
  // zeta m(Na+) m(SO4-2) (ibid.), so ln m(CO2) falls by the change of that product's term, with the
  // same own-term and lambda(CO2, SO4-2) corrections as m_CO2 and the free sulfate move. 1e-4 as above.
  const double z0 = 0.05, z_t = 2e-4, zeta1 = z0 + z_t * (T - Tr);
  const auto [co2_2, so4_2, na_2] =
      state({fmt::format("chemistry.pitzer_zeta={{CO2: {{Na+: {{SO4-2: {{a0: {}, a_T: {}}}}}}}}}", z0, z_t)});
  const double expect_z = -(zeta1 * na_2 * so4_2 - -0.015 * na_0 * so4_0) - 2.0 * 0.075 * (so4_2 - so4_0) -
                          2.0 * lambda_cc * (co2_2 - co2_0);
  EXPECT_NEAR(std::log(co2_2 / co2_0), expect_z, 1e-4 * std::abs(expect_z)) << "Na " << na_0 << " -> " << na_2;
  // The key needs the Pitzer model, and names a species the system lacks.
  auto err = [&](const std::string& db, const std::string& ion) {
    try {
      auto doc = rd::ConfigDocument::from_file(base);
      doc->apply_override("chemistry.database=" + db);
      if (db == "builtin") {  // the builtin database has no sulfur
        doc->apply_override("chemistry.components=[Na, Cl, C, Ca]");
        doc->apply_override("brine.molalities={Na: 1, Cl: 1}");
      }
      doc->apply_override("chemistry.pitzer_lambda={CO2: {" + ion + ": {a0: 0.1}}}");
      rd::app::parse_batch_scenario(*doc);
    } catch (const rd::InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  std::string m = err("builtin", "SO4-2");
  EXPECT_NE(m.find("chemistry.pitzer_lambda"), std::string::npos) << m;
  EXPECT_NE(m.find("needs the Pitzer activity model"), std::string::npos) << m;
  m = err("pitzer.dat", "SO4--");
  EXPECT_NE(m.find("species 'SO4--' is not in the chemical system"), std::string::npos) << m;
  // The zeta key names its own key and the species it lacks, and bounds its value.
  auto zeta_err = [&](const std::string& row) {
    try {
      auto doc = rd::ConfigDocument::from_file(base);
      doc->apply_override("chemistry.pitzer_zeta=" + row);
      rd::app::parse_batch_scenario(*doc);
    } catch (const rd::InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  m = zeta_err("{CO2: {Na+: {SO4--: {a0: 0.01}}}}");
  EXPECT_NE(m.find("chemistry.pitzer_zeta"), std::string::npos) << m;
  EXPECT_NE(m.find("species 'SO4--' is not in the chemical system"), std::string::npos) << m;
  m = zeta_err("{CO2: {Na+: {SO4-2: {a0: 0.9}}}}");
  EXPECT_NE(m.find("a0"), std::string::npos) << m;
}

// measured[].systematic is added in quadrature to each point's sigma: Toews' band (sigma 0.075 pH)
// with 0.04 systematic gives sqrt(0.075^2 + 0.04^2) = 0.085 in residuals.csv; the baseline's bias
// in sigma units falls by the same factor. A value outside 0-1 is refused with its key.
TEST(Diagnosis, SystematicUncertaintyAddsInQuadrature) {
  const std::string src = std::string(REACTDEM_SOURCE_DIR_FOR_TESTS);
  const fs::path dir = scratch("systematic");
  auto study = [&](const std::string& name, const std::string& extra) {
    const fs::path f = dir / name;
    std::ofstream(f) << "study: diagnose\nbaseline: " << src << "/inputs/chem/batch_calcite.yaml\nmeasured:\n"
                     << "  - {file: " << src << "/inputs/data/measured/ph_co2_water_toews1995_band.csv, kind: solubility, "
                     << "observables: [pH]" << extra << "}\nsplit: {method: alternate}\nmechanisms: [activity_model]\n";
    return f.string();
  };
  auto run = [&](const std::string& file) {
    rd::app::DiagnoseOptions d;
    d.study_file = file;
    d.out = dir / (fs::path(file).stem().string() + "_out");
    d.quiet = true;
    d.plot = false;
    return std::pair{rd::app::run_diagnosis(d), d.out};
  };
  const auto [plain, plain_dir] = run(study("plain.yaml", ""));
  const auto [sys, sys_dir] = run(study("systematic.yaml", ", systematic: 0.04"));
  const rd::test::Csv res = rd::test::read_csv((sys_dir / "residuals.csv").string());
  ASSERT_FALSE(res.rows.empty());
  EXPECT_NEAR(res.num(0, "sigma"), std::hypot(0.075, 0.04), 1e-6);
  const double b0 = plain["baseline"]["bias"].get<double>(), b1 = sys["baseline"]["bias"].get<double>();
  EXPECT_NEAR(b1, b0 * 0.075 / std::hypot(0.075, 0.04), 1e-9 * std::abs(b0));
  bool refused = false;
  try {
    run(study("bad.yaml", ", systematic: 2"));
  } catch (const rd::InputError& e) {
    refused = std::string(e.what()).find("systematic") != std::string::npos;
  }
  EXPECT_TRUE(refused);
}

// A hidden Pitzer lambda(CO2, SO4-2)(T) in NaCl, Na2SO4 and mixed brines at 323-423 K is named
// co2_sulfate_interaction (not the ionic-strength salting-out activity_model, which would act on
// the NaCl-only points too) and its a0 and a_T are recovered (expect_found: within 4 sigma).
TEST(Diagnosis, HiddenSulfateInteractionIsNamed) {
  const std::string study = std::string(REACTDEM_TEST_DIR) + "/data/diagnosis/sulfate/study.yaml";
  const Outcome o = hide_and_diagnose("co2_sulfate_interaction", 1, 0.01, study);
  expect_found(o, "co2_sulfate_interaction");
  // Per data set (one here): the held-out predictions of the named cause are closer to the data
  // than the baseline, and a mean absolute deviation is never below its bias.
  for (const auto& c : o.diagnosis["candidates"])
    if (c["mechanism"] == "co2_sulfate_interaction") {
      ASSERT_EQ(c["held_out_by_dataset"].size(), 1u);
      const auto& d = c["held_out_by_dataset"][0];
      EXPECT_EQ(d["points"].get<int>(), 18);
      EXPECT_LT(d["held_out"]["mean_abs"].get<double>(), 0.5 * d["baseline"]["mean_abs"].get<double>());
      EXPECT_GE(d["baseline"]["mean_abs"].get<double>(), std::abs(d["baseline"]["bias"].get<double>()));
    }
}

namespace {

/// The sulfate brines of tests/data/diagnosis/sulfate_curved (1 m Na2SO4 and 3 m NaCl + 1 m Na2SO4
/// at five temperatures, 5 and 15 MPa) synthesized at 1 % noise from the Pitzer brine baseline
/// with `hidden` inserted under its chemistry: section, diagnosed against the plain baseline with
/// `mechanisms`, leave one temperature out. Checks that `expected` is named over the linear
/// sulfate term by more than 10 BIC units ("very strong" evidence, Kass & Raftery 1995) and that
/// its parameters are recovered within 4 of their sigmas (expect_found's bound); returns the two
/// delta BIC.
std::pair<double, double> hidden_sulfate_term_is_named(const std::string& name, const std::string& hidden,
                                                       const std::string& mechanisms, const std::string& expected,
                                                       const std::map<std::string, double>& truth) {
  const fs::path dir = scratch(name);
  const std::string data = std::string(REACTDEM_TEST_DIR) + "/data/diagnosis/sulfate_curved";
  const std::string baseline = std::string(REACTDEM_SOURCE_DIR_FOR_TESTS) + "/inputs/chem/co2_brines_pitzer.yaml";
  EXPECT_TRUE(rd::test::synthesize_hidden_by_hand(dir, baseline, "chemistry:", hidden,
                                                  "{file: " + data + "/brines.csv, kind: solubility, observables: [co2_molality]}", 1))
      << "the baseline has no chemistry: line";
  std::ifstream tmpl(data + "/study.yaml");
  std::stringstream st;
  for (std::string line; std::getline(tmpl, line);) {
    if (line.rfind("baseline:", 0) == 0) line = "baseline: " + baseline;
    if (line.rfind("  - {file: brines.csv", 0) == 0) line = "  - {file: measured_0.csv, kind: solubility, observables: [co2_molality]}";
    if (line.rfind("mechanisms:", 0) == 0) line = "mechanisms: " + mechanisms;
    st << line << "\n";
  }
  std::ofstream(dir / "synthetic" / "study.yaml") << st.str() << "fit: {starts: 2, seed: 1}\n";
  const nlohmann::json j = rd::test::diagnose_quietly(dir / "synthetic" / "study.yaml", dir / "diagnosis");
  EXPECT_FALSE(j["named_cause"].is_null()) << j["verdict"];
  if (!j["named_cause"].is_null()) {
    EXPECT_EQ(j["named_cause"].get<std::string>(), expected) << j["verdict"];
  }
  double bic_linear = 0, bic_named = 0;
  for (const auto& c : j["candidates"]) {
    if (c["mechanism"] == "co2_sulfate_interaction") bic_linear = c["delta_bic"].get<double>();
    if (c["mechanism"] != expected) continue;
    bic_named = c["delta_bic"].get<double>();
    for (const auto& [p, value] : truth) {
      const double x = c["parameters"][p].get<double>(), sx = c["parameter_sigma"][p].get<double>();
      EXPECT_LE(std::abs(x - value), 4 * sx) << p << ": recovered " << x << " +- " << sx << ", hidden " << value;
    }
  }
  EXPECT_LT(bic_named, bic_linear - 10) << expected << " " << bic_named << ", linear " << bic_linear;
  return {bic_named, bic_linear};
}

}  // namespace

// A lambda(CO2, SO4-2) that falls steeply above 25 C and flattens towards 150 C (a0 0.15 kg/mol,
// a_T 2.5e-3 kg/(mol K), a1 400 kg K/mol: 0.109, 0.068 and 0.066 at 323, 373 and 423 K), hidden by
// hand: the curved term is named over the linear one, which cannot follow the bend, and its three
// parameters are recovered (the linearised sigma holds here as for the linear term: the model is
// smooth in the parameters over a sigma, and a1 and a_T, though correlated, are both determined
// by five temperatures). Measured: delta BIC -191.1 against -147.7.
TEST(Diagnosis, ACurvedSulfateTermIsToldFromALinearOne) {
  const auto [named, linear] = hidden_sulfate_term_is_named(
      "sulfate_curved", "  pitzer_lambda: {CO2: {SO4-2: {a0: 0.15, a_T: 2.5e-3, a1: 400}}}",
      "[co2_sulfate_interaction, co2_sulfate_interaction_curved]", "co2_sulfate_interaction_curved",
      {{"a0", 0.15}, {"a_T", 2.5e-3}, {"a1", 400.0}});
  std::printf("curved sulfate term: delta BIC curved %.1f, linear %.1f\n", named, linear);
}

// A ternary zeta(CO2, Na+, SO4-2) that rises with temperature (z0 -0.015 kg^2/mol^2 as pitzer.dat,
// z_T 3e-4 kg^2/(mol^2 K): +0.0225 at 423 K) beside a linear lambda (0.12, -8e-4), hidden by hand.
// The zeta term scales with m(Na+) m(SO4-2), 2 mol^2/kg^2 in 1 m Na2SO4 and 5 in 3 m NaCl + 1 m
// Na2SO4, so no lambda alone can follow both brines: the ternary term is named and its four
// parameters recovered.
TEST(Diagnosis, ATernarySulfateTermIsToldFromALinearOne) {
  const auto [named, linear] = hidden_sulfate_term_is_named(
      "sulfate_ternary",
      "  pitzer_lambda: {CO2: {SO4-2: {a0: 0.12, a_T: -8e-4}}}\n  pitzer_zeta: {CO2: {Na+: {SO4-2: {a0: -0.015, a_T: 3e-4}}}}",
      "[co2_sulfate_interaction, co2_sulfate_interaction_ternary]", "co2_sulfate_interaction_ternary",
      {{"a0", 0.12}, {"a_T", -8e-4}, {"z0", -0.015}, {"z_T", 3e-4}});
  std::printf("ternary sulfate term: delta BIC ternary %.1f, linear %.1f\n", named, linear);
}

// The pH of CO2-saturated water, Toews et al. 1995 (the band 2.80-2.95 at 70-200 atm, 25-70 C;
// inputs/data/measured/ph_co2_water_toews1995_band.csv): the baseline sits 0.1-0.4 above it (the
// issue's figure; measured 3.05-3.22), and no activity mechanism explains it (docs/diagnosis.md
// computes why none of the named causes could at a physical size).
TEST(Diagnosis, ToewsPhIsOverPredictedAndNoMechanismExplainsIt) {
  rd::app::DiagnoseOptions d;
  d.study_file = std::string(REACTDEM_SOURCE_DIR_FOR_TESTS) + "/inputs/diagnose/ph_toews1995.yaml";
  d.out = scratch("toews1995");
  d.quiet = true;
  d.plot = false;
  const nlohmann::json j = rd::app::run_diagnosis(d);
  const double bias = j["baseline"]["observables"]["pH"]["bias"].get<double>();
  EXPECT_GT(bias, 0.1);
  EXPECT_LT(bias, 0.4);
  EXPECT_TRUE(j["named_cause"].is_null()) << j["verdict"];
}
