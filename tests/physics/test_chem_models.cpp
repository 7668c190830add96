// CO2 solubility by Duan & Sun (2003) against published values, and the B-dot activity model of
// llnl.dat against its own tables.
#include <gtest/gtest.h>

#include <cmath>

#include "chem/brine.hpp"
#include "chem/duan_sun.hpp"

using namespace rd::chem;

namespace {
const std::string kDb = std::string(REACTDEM_SHARED_DIR) + "/reference/phreeqc/databases/";
}

// Spycher & Pruess model values used as expected results by GEOS's unit tests (0.15 mol/kg NaCl;
// ../shared/reference/published.md), as CO2 mole fractions x = m/(m + 55.508 + 2 m_NaCl). Duan & Sun
// state about 7 % against data; Spycher & Pruess fit the same data: the two must agree within 7 %.
TEST(DuanSun, AgreesWithSpycherPruessWithinTheModelAccuracy) {
  struct Point { double T, P, x; };
  const Point pts[] = {{323.15, 1e6, 3.3277e-3}, {323.15, 5e6, 1.36880e-2}, {323.15, 1e7, 1.98936e-2},
                       {353.15, 1e7, 1.54456e-2}, {283.15, 1e7, 3.01769e-2}};
  for (const auto& p : pts) {
    const DuanSunResult r = duan_sun_solubility(p.T, p.P, 0.15, 0.15);
    const double x = r.m_co2 / (r.m_co2 + 55.508 + 0.3);
    EXPECT_NEAR(x, p.x, 0.07 * p.x) << "T " << p.T << " P " << p.P;
    std::printf("Duan-Sun %.2f K %.0f MPa: x %.4e (Spycher-Pruess %.4e, %+.1f %%)\n", p.T, p.P / 1e6, x, p.x,
                100 * (x / p.x - 1));
  }
}

// Against PHREEQC on phreeqc.dat at 50 C and 10 MPa (an independent model) within the 7 % of Duan &
// Sun at 0 and 1 mol/kg NaCl; at 3 mol/kg the two salting-out models part by about 10 % (printed, not
// asserted: neither is the measurement). Solubility falls with NaCl; the fugacity coefficient is
// close to Peng-Robinson's 0.618 (within 5 %).
TEST(DuanSun, BesidePhreeqcAndSaltingOut) {
  const double ref[3] = {1.131264, 0.97192, 0.717412};  // mCO2_solubility at 10 MPa, 0/1/3 m NaCl
  double prev = 1e9;
  for (int k = 0; k < 3; ++k) {
    const double na = k == 0 ? 0.0 : (k == 1 ? 1.0 : 3.0);
    const DuanSunResult r = duan_sun_solubility(323.15, 1e7, na, na);
    if (k < 2) {
      EXPECT_NEAR(r.m_co2, ref[k], 0.07 * ref[k]) << na;
    }
    std::printf("Duan-Sun 50 C 10 MPa %.0f m NaCl: %.4f mol/kg (PHREEQC phreeqc.dat %.4f, %+.1f %%)\n", na, r.m_co2,
                ref[k], 100 * (r.m_co2 / ref[k] - 1));
    EXPECT_LT(r.m_co2, prev);
    prev = r.m_co2;
    EXPECT_NEAR(r.phi_co2, 0.618, 0.05 * 0.618);
  }
  // The brine option sets the speciated CO2 molality to Duan & Sun's.
  SystemOptions o;
  o.components = {"Na", "Cl", "C", "Ca"};
  const ChemicalSystem sys = build_system(read_phreeqc_database(kDb + "phreeqc.dat"), o);
  BrineRecipe rec;
  rec.molalities = {{"Na", 1.0}, {"Cl", 1.0}};
  rec.co2_saturated = true;
  rec.co2_model = "duan_sun";
  const Brine b = make_brine(sys, rec);
  const double m = b.state.molality(sys, "CO2") + 2 * b.state.molality(sys, "(CO2)2");
  EXPECT_NEAR(m, b.duan_sun_m_co2, 1e-9 * m);
  EXPECT_GT(b.state.ph(), 2.9);
  EXPECT_LT(b.state.ph(), 3.3);
}

// llnl.dat selects B-dot; A, B and Bdot are the tabulated values at 25 C and linear between table
// temperatures; CO2's Drummond (1981) coefficient at I = 1, 50 C by hand:
// ln g = (-1.0312 + 0.0012806 T + 255.9/T) I - (0.4445 - 0.001606 T) I/(1 + I) = 0.211758.
TEST(BDot, LlnlTablesAndDrummondCo2) {
  SystemOptions o;
  o.components = {"Na", "Cl", "C"};
  const ChemicalSystem sys = build_system(read_phreeqc_database(kDb + "llnl.dat"), o);
  EXPECT_EQ(sys.activity, ActivityModel::kBDot);
  Conditions c;
  evaluate_conditions(sys, 298.15, 101325.0, 0.0, c);
  EXPECT_NEAR(c.dh_a, 0.5114, 1e-12);
  EXPECT_NEAR(c.dh_b, 0.3288, 1e-12);
  EXPECT_NEAR(c.bdot, 0.041, 1e-12);
  evaluate_conditions(sys, 323.15, 101325.0, 0.0, c);
  EXPECT_NEAR(c.dh_a, 0.5114 + (0.5465 - 0.5114) * 25.0 / 35.0, 1e-12);
  const int co2 = sys.species_index("CO2");
  ASSERT_GE(co2, 0);
  double lg, d;
  activity_coefficient(sys, c, co2, 1.0, lg, d);
  EXPECT_NEAR(lg * std::log(10.0), 0.211758, 2e-6);
  // An ion: -A z^2 sqrt(I)/(1 + B a sqrt(I)) + Bdot I with llnl's ion size for Na+ (4 Angstrom).
  const int na = sys.species_index("Na+");
  activity_coefficient(sys, c, na, 0.5, lg, d);
  const double s = std::sqrt(0.5);
  EXPECT_NEAR(lg, -c.dh_a * s / (1 + c.dh_b * sys.gamma_a[na] * s) + c.bdot * 0.5, 1e-14);
  EXPECT_DOUBLE_EQ(sys.gamma_a[na], 4.0);
}

// Duan et al. (2006) phi(CO2) is continuous over the model's whole range: between the critical
// temperature (304.13 K) and 305 K the region boundary had no value (NaN), which put 25 atm at
// 31.0-31.2 C into the liquid-like region (phi 1.68 against 0.88 at 30.9 and 32 C). Scanned at 0.05 K
// steps from 273 to 533 K at 1-2000 bar, the largest step between neighbours is 1.8 % (measured:
// the steep near-critical isobars at 73-74 bar) and at most 1.4 % elsewhere, at Duan et al.'s own
// region boundaries (340 and 435 K), which their piecewise fit does not join exactly; the bound
// 2.5 % sits above both and 36 times below the defect.
TEST(ChemModels, DuanPhiIsContinuousAcrossTheWholeRange) {
  const double p25 = 25.0 * 1.01325;
  EXPECT_NEAR(duan_2006_phi_co2(304.25, p25) / duan_2006_phi_co2(304.05, p25), 1.0, 0.01);
  EXPECT_NEAR(duan_2006_phi_co2(304.35, p25) / duan_2006_phi_co2(305.15, p25), 1.0, 0.01);
  for (double P : {1.0, 10.0, 25.3, 50.0, 73.0, 74.0, 80.0, 100.0, 200.0, 500.0, 1000.0, 2000.0}) {
    double prev = duan_2006_phi_co2(273.15, P);
    for (double T = 273.2; T <= 533.15; T += 0.05) {
      const double f = duan_2006_phi_co2(T, P);
      ASSERT_TRUE(std::isfinite(f)) << "T " << T << " P " << P;
      ASSERT_NEAR(f / prev, 1.0, 0.025) << "T " << T << " K, P " << P << " bar";
      prev = f;
    }
  }
}

// Duan & Sun outside its stated range (ionic strength above 4.3 mol/kg) is said, never silent;
// inside it nothing is said. So are the activity models outside theirs (chem::activity_model_warnings).
TEST(DuanSun, WarnsOutsideItsValidity) {
  SystemOptions o;
  o.components = {"Na", "Cl", "C", "Ca"};
  const ChemicalSystem sys = build_system(read_phreeqc_database(kDb + "phreeqc.dat"), o);
  BrineRecipe rec;
  rec.co2_saturated = true;
  rec.co2_model = "duan_sun";
  rec.molalities = {{"Na", 1.0}, {"Cl", 1.0}};
  EXPECT_TRUE(make_brine(sys, rec).warnings.empty());
  rec.molalities = {{"Na", 5.0}, {"Cl", 5.0}};
  const Brine b = make_brine(sys, rec);
  // Duan & Sun's own range, and phreeqc.dat's activity model (stated to seawater's ionic strength).
  ASSERT_EQ(b.warnings.size(), 2u);
  EXPECT_NE(b.warnings[0].find("above its validated 4.3 mol/kg"), std::string::npos) << b.warnings[0];
  EXPECT_NE(b.warnings[1].find("activity model wateq used at ionic strength 5.00 mol/kg"), std::string::npos)
      << b.warnings[1];
  // The Pitzer model has no such limit in ionic strength; outside 0-200 C it warns.
  const ChemicalSystem pz = build_system(read_phreeqc_database(kDb + "pitzer.dat"), o);
  EXPECT_TRUE(make_brine(pz, rec).warnings.size() == 1u) << "only Duan & Sun's";
  rec.co2_model = "phreeqc";
  rec.temperature = 483.15;
  const Brine hot = make_brine(pz, rec);
  ASSERT_EQ(hot.warnings.size(), 1u);
  EXPECT_NE(hot.warnings[0].find("outside pitzer.dat's 0-200 C and 1-1000 atm"), std::string::npos) << hot.warnings[0];
}

// A trace component never makes a solve fail: on llnl.dat, CO2-saturated 1.5-3 mol/kg NaCl at
// 70-90 C with Fe(3), Ca and Mg among the components (at trace totals) did not converge (exit 3);
// the temperature continuation reaches it, and the traces change nothing: pH and CO2 equal the
// solve without them (Na, Cl, C, Ca) to the speciation's convergence (1e-9 relative, from the
// 1e-12 scaled residual).
TEST(Speciation, TraceFe3DoesNotMakeLlnlFail) {
  const auto db = read_phreeqc_database(kDb + "llnl.dat");
  SystemOptions with, without;
  with.components = {"Na", "Cl", "C", "Ca", "Mg", "Fe(3)"};
  without.components = {"Na", "Cl", "C", "Ca"};
  const ChemicalSystem a = build_system(db, with), b = build_system(db, without);
  for (double T : {343.15, 353.15, 363.15})
    for (double m : {1.5, 3.0}) {
      BrineRecipe r;
      r.temperature = T;
      r.pressure = 1e6;
      r.molalities = {{"Na", m}, {"Cl", m}};
      r.co2_saturated = true;
      const Brine x = make_brine(a, r), y = make_brine(b, r);
      EXPECT_NEAR(x.state.ph(), y.state.ph(), 1e-9) << T << " K, " << m << " m";
      EXPECT_NEAR(x.state.molality(a, "CO2") / y.state.molality(b, "CO2"), 1.0, 1e-9) << T << " K, " << m << " m";
    }
}
