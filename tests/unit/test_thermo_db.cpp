// PHREEQC-format database reader against values read off the files by hand.
#include <gtest/gtest.h>

#include <array>

#include <cmath>
#include <fstream>

#include "chem/thermo_db.hpp"
#include "common/error.hpp"

using namespace rd::chem;

namespace {
const std::string kDb = std::string(REACTDEM_SHARED_DIR) + "/reference/phreeqc/databases/";
}

TEST(ThermoDb, ReadsPhreeqcDat) {
  const ThermoDatabase db = read_phreeqc_database(kDb + "phreeqc.dat");
  ASSERT_NE(db.master_of("Ca"), nullptr);
  EXPECT_EQ(db.master_of("Ca")->species, "Ca+2");
  EXPECT_DOUBLE_EQ(db.master_of("Ca")->element_gfw, 40.08);
  ASSERT_NE(db.master_of("Fe(+3)"), nullptr);
  EXPECT_DOUBLE_EQ(db.master_of("Fe(+3)")->alkalinity, -2.0);
  EXPECT_GT(db.species.size(), 200u);
  EXPECT_GT(db.phases.size(), 50u);

  // Ca+2 + CO3-2 = CaCO3, -log_k 3.224, -delta_h 3.545 kcal, -analytic (4 terms).
  const AqueousSpecies* cc = db.aqueous("CaCO3");
  ASSERT_NE(cc, nullptr);
  EXPECT_EQ(cc->reaction.size(), 3u);
  EXPECT_DOUBLE_EQ(cc->log_k.log_k25, 3.224);
  EXPECT_DOUBLE_EQ(cc->log_k.delta_h, 3.545 * 4184.0);
  EXPECT_TRUE(cc->log_k.has_analytic);
  EXPECT_DOUBLE_EQ(cc->log_k.analytic[3], 485.818);
  EXPECT_EQ(cc->charge, 0.0);
  const AqueousSpecies* oh = db.aqueous("OH-");  // H2O = OH- + H+
  ASSERT_NE(oh, nullptr);
  EXPECT_EQ(oh->charge, -1.0);
  EXPECT_DOUBLE_EQ(oh->log_k.log_k25, -14.0);
  const AqueousSpecies* co2aq = db.aqueous("CO2");  // CO3-2 + 2 H+ = CO2 + H2O
  ASSERT_NE(co2aq, nullptr);
  EXPECT_EQ(co2aq->reaction.size(), 4u);
  const AqueousSpecies* na = db.aqueous("Na+");
  ASSERT_NE(na, nullptr);
  EXPECT_TRUE(na->primary);
  ASSERT_TRUE(na->gamma.has_value());  // the second -gamma line of Na+ wins (4.08 0.082)
  EXPECT_DOUBLE_EQ((*na->gamma)[0], 4.08);
  EXPECT_EQ(na->vm.size(), 10u);

  // Calcite: -log_k -8.45 and -analytic -67.87 -5.1813e-2 0 30.25746. By hand, the expression gives
  // -67.87 - 0.051813 * 298.15 + 30.25746 * log10(298.15) = -8.448 at 25 C and -8.685 at 50 C.
  const Phase* cal = db.phase("Calcite");
  ASSERT_NE(cal, nullptr);
  EXPECT_EQ(cal->formula, "CaCO3");
  EXPECT_NEAR(cal->log_k.at(298.15), -8.448, 1e-3);
  EXPECT_NEAR(cal->log_k.at(323.15), -8.685, 1e-3);
  EXPECT_NEAR(cal->molar_volume, 36.9e-6, 1e-12);

  // Hematite: van't Hoff from -log_k -4.008, -delta_h -30.845 kcal: at 50 C
  // -4.008 - (-30.845 * 4184) / (8.3145 ln 10) (1/323.15 - 1/298.15) = -5.757.
  const Phase* hem = db.phase("Hematite");
  ASSERT_NE(hem, nullptr);
  EXPECT_FALSE(hem->log_k.has_analytic);
  EXPECT_NEAR(hem->log_k.at(323.15), -5.757, 2e-3);
  ASSERT_EQ(hem->reaction.size(), 4u);
  EXPECT_EQ(hem->reaction[1].species, "H+");
  EXPECT_DOUBLE_EQ(hem->reaction[1].coef, 6.0);
  EXPECT_DOUBLE_EQ(hem->reaction[2].coef, -2.0);

  // CO2(g): critical constants (Peng-Robinson), P_c in atm in the file.
  const Phase* co2 = db.phase("CO2(g)");
  ASSERT_NE(co2, nullptr);
  EXPECT_DOUBLE_EQ(co2->t_c, 304.2);
  EXPECT_NEAR(co2->p_c, 72.86 * 101325.0, 1e-6);
  EXPECT_DOUBLE_EQ(co2->omega, 0.225);
  bool binary = false;
  for (const auto& g : db.gas_binary) binary = binary || (g.gas1 == "H2O(g)" && g.gas2 == "CO2(g)" && g.k12 == 0.19);
  EXPECT_TRUE(binary);

  // Skipped keywords and options are reported once each, never silently.
  bool exchange = false, dw = false;
  for (const auto& w : db.warnings) {
    exchange = exchange || w.find("keyword EXCHANGE_MASTER_SPECIES") != std::string::npos;
    dw = dw || w.find("option -dw in SOLUTION_SPECIES") != std::string::npos;
  }
  EXPECT_TRUE(exchange);
  EXPECT_TRUE(dw);
}

TEST(ThermoDb, ReadsLlnlAndPitzer) {
  const ThermoDatabase llnl = read_phreeqc_database(kDb + "llnl.dat");
  EXPECT_NE(llnl.phase("Calcite"), nullptr);
  EXPECT_NE(llnl.phase("Hematite"), nullptr);
  EXPECT_GT(llnl.species.size(), 1000u);
  const ThermoDatabase pz = read_phreeqc_database(kDb + "pitzer.dat");
  EXPECT_NE(pz.phase("Calcite"), nullptr);
  EXPECT_TRUE(pz.pitzer);
  for (const auto& w : pz.warnings) EXPECT_EQ(w.find("keyword PITZER"), std::string::npos) << w;
  // The PITZER block as written (rows counted with awk): 54 B0, 48 B1, 8 B2, 32 C0, 30 THETA, 27 LAMBDA,
  // 10 ZETA, 59 PSI.
  std::array<int, 8> n{};
  for (const auto& p : pz.pitzer_data.parameters) ++n[static_cast<std::size_t>(p.kind)];
  EXPECT_EQ(n, (std::array<int, 8>{54, 48, 8, 32, 30, 27, 10, 59}));
  // Na+ Cl- B0 with all six coefficients of the temperature function.
  bool nacl = false;
  for (const auto& p : pz.pitzer_data.parameters)
    if (p.kind == PitzerKind::kB0 && p.species == std::vector<std::string>{"Cl-", "Na+"}) {
      nacl = true;
      EXPECT_EQ(p.a, (std::array<double, 6>{7.534e-2, 9598.4, 35.48, -5.8731e-2, 1.798e-5, -5e5}));
    }
  EXPECT_TRUE(nacl);
  EXPECT_TRUE(pz.pitzer_data.use_etheta);
  EXPECT_TRUE(pz.pitzer_data.macinnes);
}

// PITZER input errors name the line and say what is wrong.
TEST(ThermoDb, PitzerBlockErrors) {
  const std::string head = "SOLUTION_MASTER_SPECIES\nNa Na+ 0 Na 23\nSOLUTION_SPECIES\nNa+ = Na+\nPITZER\n";
  auto message = [&](const std::string& body) {
    try {
      parse_phreeqc_database(head + body, "p.dat");
    } catch (const rd::InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(message("-MU\n CO2 CO2 CO2 1e-3\n").find("p.dat:6: PITZER -MU (neutral-neutral-ion terms) is not implemented"),
            std::string::npos);
  EXPECT_NE(message(" Na+ Cl- 0.07\n").find("p.dat:6: PITZER row 'Na+ Cl- 0.07' before any -B0"), std::string::npos);
  EXPECT_NE(message("-B0\n Na+ Cl-\n").find("p.dat:7: a PITZER -b0 row needs 2 species and 1 to 6 coefficients"),
            std::string::npos);
  EXPECT_NE(message("-B0\n Na+ Cl- x\n").find("p.dat:7: expected a number for a Pitzer coefficient, found 'x'"),
            std::string::npos);
  EXPECT_NE(message("-GAMMA\n").find("unknown PITZER option -GAMMA"), std::string::npos);
  const ThermoDatabase ok = parse_phreeqc_database(head + "-use_etheta false\n-MacInnes false\n-B0\n Na+ Cl- 0.07 1\n", "p.dat");
  EXPECT_FALSE(ok.pitzer_data.use_etheta);
  EXPECT_FALSE(ok.pitzer_data.macinnes);
  ASSERT_EQ(ok.pitzer_data.parameters.size(), 1u);
  EXPECT_EQ(ok.pitzer_data.parameters[0].line, 9);
}

TEST(ThermoDb, ChargeFromName) {
  EXPECT_EQ(charge_of("Ca+2"), 2.0);
  EXPECT_EQ(charge_of("CO3-2"), -2.0);
  EXPECT_EQ(charge_of("HCO3-"), -1.0);
  EXPECT_EQ(charge_of("H+"), 1.0);
  EXPECT_EQ(charge_of("e-"), -1.0);
  EXPECT_EQ(charge_of("Fe(OH)2+"), 1.0);
  EXPECT_EQ(charge_of("H2O"), 0.0);
  EXPECT_EQ(charge_of("CO2"), 0.0);
}

TEST(ThermoDb, MalformedNumberNamesFileAndLine) {
  const std::string text = "PHASES\nCalcite\n\tCaCO3 = CO3-2 + Ca+2\n\t-log_k -8.4x\n";
  try {
    parse_phreeqc_database(text, "my.dat");
    FAIL();
  } catch (const rd::InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("my.dat:4"), std::string::npos) << m;
    EXPECT_NE(m.find("expected a number for log_k, found '-8.4x'"), std::string::npos) << m;
  }
}

namespace {
std::string refusal(const std::string& text) {
  try {
    parse_phreeqc_database(text, "my.dat");
  } catch (const rd::InputError& e) {
    return e.what();
  }
  return "accepted";
}
}  // namespace

// Issue 12's fuzzing cases: a non-finite constant, a doubled '=', an element or charge imbalance
// are refused with the file and line; a file that is no database says so.
TEST(ThermoDb, BadReactionsAndConstantsAreRefusedWithTheLine) {
  const std::string head = "SOLUTION_SPECIES\n";
  EXPECT_NE(refusal(head + "CO3-2 + H+ = HCO3-\n\t-log_k nan\n").find("my.dat:3: log_k is 'nan', not a finite number"),
            std::string::npos);
  EXPECT_NE(refusal(head + "CO3-2 + H+ = HCO3-\n\t-log_k inf\n").find("not a finite number"), std::string::npos);
  EXPECT_NE(refusal(head + "CO3-2 + H+ = = HCO3-\n").find("more than one '='"), std::string::npos);
  const std::string el = refusal(head + "CO3-2 + 2H+ = HCO3-\n\t-log_k 10.3\n");
  EXPECT_NE(el.find("my.dat:2: the reaction of HCO3- is not balanced in"), std::string::npos) << el;
  const std::string ch = refusal(head + "CO3-2 + H = HCO3-\n\t-log_k 10.3\n");
  EXPECT_NE(ch.find("not balanced in charge"), std::string::npos) << ch;
  // A term subtracted on its side ("- H2O", pitzer.dat's Akermanite) is read with its sign.
  const ThermoDatabase ok = parse_phreeqc_database(
      "PHASES\nAkermanite\n\tCa2MgSi2O7 + 6 H+ = Mg+2 + 2 Ca+2 + 2 H4SiO4 - H2O\n\tlog_k 45.23\n", "my.dat");
  ASSERT_EQ(ok.phases.size(), 1u);
  EXPECT_EQ(ok.phases[0].reaction.back().species, "H2O");
  EXPECT_EQ(ok.phases[0].reaction.back().coef, 1.0);  // right side (-1) times subtracted (-1)
}

TEST(ThermoDb, AFileThatIsNoDatabaseSaysSo) {
  const std::string file = ::testing::TempDir() + "not_a_database.dat";
  {
    std::ofstream out(file);
    out << "hello world\n";
  }
  try {
    read_phreeqc_database(file);
    FAIL();
  } catch (const rd::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not a PHREEQC-format database"), std::string::npos) << e.what();
  }
}
