// reactdem chemistry against PHREEQC 3 on phreeqc.dat (../shared/reference/phreeqc/cases/, computed
// with PHREEQC 3, October 2025 release, by the *.pqi inputs kept beside the results), and against
// measured pH of CO2-saturated water (Toews, Shroll & Wai 1995, Anal. Chem. 67:4040).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "chem/batch.hpp"
#include "chem/brine.hpp"
#include "common/error.hpp"
#include "reference_csv.hpp"

using namespace rd::chem;

namespace {
const std::string kRef = std::string(REACTDEM_SHARED_DIR) + "/reference/phreeqc/";

using rd::test::Csv;
using rd::test::read_csv;

ChemicalSystem phreeqc_system(const std::vector<std::string>& comps, const std::string& extra = "") {
  ThermoDatabase db = read_phreeqc_database(kRef + "databases/phreeqc.dat");
  if (!extra.empty()) merge_phreeqc_definitions(db, extra);
  SystemOptions o;
  o.components = comps;
  return build_system(db, o);
}

// First time at which f reaches `level`, log-linear between samples.
double crossing(const std::vector<double>& t, const std::vector<double>& f, double level) {
  for (std::size_t i = 1; i < t.size(); ++i)
    if (f[i] >= level && f[i - 1] < level && t[i - 1] > 0) {
      const double w = (level - f[i - 1]) / (f[i] - f[i - 1]);
      return std::exp(std::log(t[i - 1]) + w * std::log(t[i] / t[i - 1]));
    }
  return NAN;
}

BrineRecipe reference_brine(double P, double nacl) {
  BrineRecipe r;
  r.temperature = 323.15;
  r.pressure = P;
  r.molalities = {{"Na", nacl}, {"Cl", nacl}};
  r.co2_saturated = true;
  return r;
}

struct KineticRun {
  std::vector<double> t, ca, fe;
  BatchResult res;
};

KineticRun run_mineral(const ChemicalSystem& sys, const std::string& phase, const std::string& preset, double area,
                       double rtol, const std::vector<double>& times) {
  const Brine b = make_brine(sys, reference_brine(1e7, 1.0));
  BatchProblem p = single_mineral_problem(sys, b.input, b.phi_co2, phase, 1.0, area, palandri_kharaka(preset));
  p.times = times;
  p.rtol = rtol;
  p.atol = 1e-22;
  KineticRun out;
  out.res = run_batch(p);
  const int ca = sys.basis_index("Ca");
  const int fe = std::max({sys.basis_index("Fe(+3)"), sys.basis_index("Fh"), sys.basis_index("Fe")});
  for (const auto& r : out.res.records) {
    const Eigen::VectorXd T = component_totals(sys, r.state);
    out.t.push_back(r.t);
    out.ca.push_back(ca > 0 ? T[ca] / r.state.water_kg : 0.0);
    out.fe.push_back(fe > 0 ? T[fe] / r.state.water_kg : 0.0);
  }
  return out;
}

std::vector<double> reference_times(const Csv& c) {
  std::vector<double> t;
  for (std::size_t r = 0; r < c.rows.size(); ++r)
    if (c.num(r, "t_s") > 0) t.push_back(c.num(r, "t_s"));
  return t;
}
}  // namespace

// CO2 solubility and pH at 50 C, 1-20 MPa, 0-3 mol/kg NaCl, with and without calcite (24 states).
// Tolerances from the issue: CO2 molality within 0.5 %, pH within 0.01; Ca within 0.5 % (the same
// speciation accuracy).
TEST(PhreeqcEquilibrium, Co2SolubilityAndPhAt50C) {
  const ChemicalSystem sys = phreeqc_system({"Na", "Cl", "C", "Ca"});
  const Csv c = read_csv(kRef + "cases/equilibrium_phreeqc_50C.csv");
  ASSERT_EQ(c.rows.size(), 24u);
  double worst_co2 = 0, worst_ph = 0;
  for (std::size_t r = 0; r < c.rows.size(); ++r) {
    BrineRecipe rec = reference_brine(c.num(r, "P_MPa") * 1e6, c.num(r, "NaCl_molal"));
    if (c.num(r, "calcite") > 0) rec.equilibrate_with = {"Calcite"};
    const Brine b = make_brine(sys, rec);
    const double co2 = b.state.molality(sys, "CO2") + 2.0 * b.state.molality(sys, "(CO2)2");
    const double ref_co2 = c.num(r, "mCO2_solubility");
    const double rel = std::abs(co2 / ref_co2 - 1.0);
    const double dph = std::abs(b.state.ph() - c.num(r, "pH"));
    worst_co2 = std::max(worst_co2, rel);
    worst_ph = std::max(worst_ph, dph);
    EXPECT_LT(rel, 0.005) << "row " << r << ": CO2 " << co2 << " vs PHREEQC " << ref_co2;
    EXPECT_LT(dph, 0.01) << "row " << r << ": pH " << b.state.ph() << " vs PHREEQC " << c.num(r, "pH");
    EXPECT_NEAR(b.phi_co2, c.num(r, "phi_CO2"), 1e-3 * c.num(r, "phi_CO2")) << "row " << r;
    if (c.num(r, "calcite") > 0) {
      const double ca = component_totals(sys, b.state)[sys.basis_index("Ca")] / b.state.water_kg;
      EXPECT_NEAR(ca, c.num(r, "Ca_molal"), 0.005 * c.num(r, "Ca_molal")) << "row " << r;
    }
  }
  RecordProperty("worst_co2_relative", std::to_string(worst_co2));
  RecordProperty("worst_pH", std::to_string(worst_ph));
  std::printf("PHREEQC equilibrium grid: worst CO2 deviation %.3f %%, worst pH deviation %.4f\n", 100 * worst_co2, worst_ph);
}

// The same 24 states on llnl.dat with the Peng-Robinson constants that PHREEQC's input adds for
// CO2(g) and H2O(g) (cases/equil_llnl.pqi, merged as extra definitions). Two PHREEQC conventions
// matter: no pressure term in log K for a database with LLNL_AQUEOUS_MODEL_PARAMETERS (no molar
// volumes there, not even water's), and the H2O-CO2 k_ij of Soreide & Whitson (0.19) where the
// database has no GAS_BINARY_PARAMETERS. Before both, pH was low by up to 0.038, CO2 by 1.4 %, Ca high
// by 6 % and y_H2O 2.5-5 times PHREEQC's. Tolerances: the (0.01 pH, 0.5 % CO2 and Ca), and
// a tenth of them, at 2-5 times the rounding of PHREEQC's printed 4-5 digits, for what this model
// now achieves (y_H2O within 0.5 %).
TEST(PhreeqcEquilibrium, LlnlWithPengRobinsonAt50C) {
  ThermoDatabase db = read_phreeqc_database(kRef + "databases/llnl.dat");
  merge_phreeqc_definitions(db, kRef + "cases/equil_llnl.pqi");
  SystemOptions o;
  o.components = {"Na", "Cl", "C", "Ca"};
  const ChemicalSystem sys = build_system(db, o);
  const Csv c = read_csv(kRef + "cases/equilibrium_llnl_50C.csv");
  ASSERT_EQ(c.rows.size(), 24u);
  double worst_co2 = 0, worst_ph = 0, worst_ca = 0, worst_y = 0;
  for (std::size_t r = 0; r < c.rows.size(); ++r) {
    BrineRecipe rec = reference_brine(c.num(r, "P_MPa") * 1e6, c.num(r, "NaCl_molal"));
    if (c.num(r, "calcite") > 0) rec.equilibrate_with = {"Calcite"};
    const Brine b = make_brine(sys, rec);
    const double co2 = std::abs(b.state.molality(sys, "CO2") / c.num(r, "mCO2_solubility") - 1.0);
    const double dph = std::abs(b.state.ph() - c.num(r, "pH"));
    const double dy = std::abs(b.y_h2o / c.num(r, "y_H2O") - 1.0);
    worst_co2 = std::max(worst_co2, co2);
    worst_ph = std::max(worst_ph, dph);
    worst_y = std::max(worst_y, dy);
    EXPECT_LT(co2, 0.0005) << "row " << r;
    EXPECT_LT(dph, 0.001) << "row " << r;
    EXPECT_LT(dy, 0.005) << "row " << r << ": y_H2O " << b.y_h2o << " vs " << c.num(r, "y_H2O");
    if (c.num(r, "calcite") > 0) {
      const double ca = component_totals(sys, b.state)[sys.basis_index("Ca")] / b.state.water_kg;
      const double dca = std::abs(ca / c.num(r, "Ca_molal") - 1.0);
      worst_ca = std::max(worst_ca, dca);
      EXPECT_LT(dca, 0.0005) << "row " << r << ": Ca " << ca << " vs " << c.num(r, "Ca_molal");
    }
  }
  std::printf("llnl.dat vs PHREEQC: worst CO2 %.4f %%, pH %.5f, Ca %.4f %%, y_H2O %.3f %%\n", 100 * worst_co2, worst_ph,
              100 * worst_ca, 100 * worst_y);
}

// Batch calcite (A = 0.01 m2): t50, t99 and final Ca within 1 % of PHREEQC (issue tolerance).
TEST(PhreeqcKinetics, CalciteClosedA001) {
  const ChemicalSystem sys = phreeqc_system({"Na", "Cl", "C", "Ca"});
  const Csv c = read_csv(kRef + "cases/kinetics_calcite_A0.01_closed_phreeqc.csv");
  std::vector<double> rt, rca;
  for (std::size_t r = 0; r < c.rows.size(); ++r) {
    rt.push_back(c.num(r, "t_s"));
    rca.push_back(c.num(r, "Ca_molal"));
  }
  const double ref_final = rca.back();
  const double ref_t50 = crossing(rt, rca, 0.5 * ref_final), ref_t99 = crossing(rt, rca, 0.99 * ref_final);
  EXPECT_NEAR(ref_t50, 34.56, 0.05);  // the values the reference README states
  EXPECT_NEAR(ref_t99, 140.2, 0.2);
  const KineticRun k = run_mineral(sys, "Calcite", "calcite", 0.01, 1e-9, reference_times(c));
  const double fin = k.ca.back();
  const double t50 = crossing(k.t, k.ca, 0.5 * fin), t99 = crossing(k.t, k.ca, 0.99 * fin);
  EXPECT_NEAR(fin, ref_final, 0.01 * ref_final);
  EXPECT_NEAR(t50, ref_t50, 0.01 * ref_t50);
  EXPECT_NEAR(t99, ref_t99, 0.01 * ref_t99);
  EXPECT_NEAR(k.res.records.back().state.ph(), c.num(c.rows.size() - 1, "pH"), 0.01);
  // The whole curve, where Ca is above 1e-6 mol/kg: within 1 %.
  for (std::size_t i = 1; i < k.t.size() && i < rca.size(); ++i)
    if (rca[i] > 1e-6) {
      EXPECT_NEAR(k.ca[i], rca[i], 0.01 * rca[i]) << "t = " << k.t[i];
    }
  std::printf("calcite: final Ca %.7g (PHREEQC %.7g), t50 %.4g s (%.4g), t99 %.4g s (%.4g)\n", fin, ref_final, t50,
              ref_t50, t99, ref_t99);
}

// Batch hematite with the case's own redox-free Fe(III) ("Fh") definitions, read from the PHREEQC
// input itself: final Fe and t50 within 2 % (issue tolerance).
TEST(PhreeqcKinetics, HematiteClosedA1NoRedox) {
  const ChemicalSystem sys =
      phreeqc_system({"Na", "Cl", "C", "Fh"}, kRef + "cases/kin_hematite_A1_closed_phreeqcNR.pqi");
  const Csv c = read_csv(kRef + "cases/kinetics_hematite_A1_closed_phreeqcNR.csv");
  std::vector<double> rt, rfe;
  for (std::size_t r = 0; r < c.rows.size(); ++r) {
    rt.push_back(c.num(r, "t_s"));
    rfe.push_back(c.num(r, "Fe_molal"));
  }
  ThermoDatabase extra = read_phreeqc_database(kRef + "cases/kin_hematite_A1_closed_phreeqcNR.pqi");
  ASSERT_NE(extra.phase("HematiteNR"), nullptr);
  const KineticRun k = run_mineral(sys, "HematiteNR", "hematite", 1.0, 1e-9, reference_times(c));
  const double fin = k.fe.back(), ref = rfe.back();
  EXPECT_NEAR(fin, 5.03e-10, 0.02 * 5.03e-10);
  EXPECT_NEAR(fin, ref, 0.02 * ref);
  const double t50 = crossing(k.t, k.fe, 0.5 * fin), rt50 = crossing(rt, rfe, 0.5 * ref);
  EXPECT_NEAR(t50, rt50, 0.02 * rt50);
  std::printf("hematite: final Fe %.5g (PHREEQC %.5g), t50 %.4g s (%.4g)\n", fin, ref, t50, rt50);
}

// The same hematite case under redox equilibrium (SystemOptions::redox: pe a master variable,
// Fe(II)/Fe(III), O2/H2O and CH4/CO2 coupled through e-), against PHREEQC's run of it
// (cases/kin_hematite_A1_closed_phreeqc_redox.pqi). Hematite releases Fe(III); the electrons that
// turn part of it into Fe(II) come from water (O2), so at the end 4 m(O2) = m(Fe(II)) and pe follows
// from Fe(III)/Fe(II). Tolerances: total Fe and Fe(III) and t50 within 2 % (the issue's, as for the
// redox-free case); Fe(II), 700 times smaller and set by the same balance, within 5 %; pe within
// 0.05 (PHREEQC's own end states scatter by 0.005 between output times).
TEST(PhreeqcKinetics, HematiteClosedA1Redox) {
  ThermoDatabase db = read_phreeqc_database(kRef + "databases/phreeqc.dat");
  SystemOptions o;
  o.components = {"Na", "Cl", "C", "Fe"};
  o.redox = true;
  const ChemicalSystem sys = build_system(db, o);
  ASSERT_GE(sys.electron, 0);
  const Csv c = read_csv(kRef + "cases/kinetics_hematite_A1_closed_phreeqc_redox.csv");
  const KineticRun k = run_mineral(sys, "Hematite", "hematite", 1.0, 1e-9, reference_times(c));
  const auto& fin = k.res.records.back().state;
  const Eigen::VectorXd v = valence_totals(sys, fin);
  auto valence = [&](const std::string& name) {
    for (std::size_t r = 0; r < sys.valences.size(); ++r)
      if (sys.valences[r] == name) return v[static_cast<Eigen::Index>(r)] / fin.water_kg;
    ADD_FAILURE() << "no valence " << name;
    return std::nan("");
  };
  const std::size_t last = c.rows.size() - 1;
  const double fe = component_totals(sys, fin)[sys.basis_index("Fe")] / fin.water_kg;
  const double fe2 = valence("Fe(+2)"), fe3 = valence("Fe(+3)");
  std::printf("hematite redox: Fe %.5g (PHREEQC %.5g), Fe(2) %.4g (%.4g), Fe(3) %.5g (%.5g), pH %.5f (%.5f), pe %.3f (%.3f)\n",
              fe, c.num(last, "Fe_molal"), fe2, c.num(last, "Fe2_molal"), fe3, c.num(last, "Fe3_molal"), fin.ph(),
              c.num(last, "pH"), fin.pe(sys), c.num(last, "pe"));
  EXPECT_NEAR(fe, c.num(last, "Fe_molal"), 0.02 * c.num(last, "Fe_molal"));
  EXPECT_NEAR(fe3, c.num(last, "Fe3_molal"), 0.02 * c.num(last, "Fe3_molal"));
  EXPECT_NEAR(fe2, c.num(last, "Fe2_molal"), 0.05 * c.num(last, "Fe2_molal"));
  EXPECT_NEAR(fe2 + fe3, fe, 1e-12 * fe);
  // The electrons of Fe(II) come from water: Fe(II) = 4 O2 - 2 H2 - 8 CH4 (the initial brine holds
  // ~1e-30 mol of electrons), to the Newton tolerance on the e- balance (1e-12 of its terms).
  const double o2 = fin.molality(sys, "O2"), h2 = fin.molality(sys, "H2"), ch4 = fin.molality(sys, "CH4");
  EXPECT_NEAR(fe2, 4 * o2 - 2 * h2 - 8 * ch4, 1e-9 * fe);
  EXPECT_NEAR(fin.pe(sys), c.num(last, "pe"), 0.05);
  EXPECT_NEAR(fin.ph(), c.num(last, "pH"), 0.001);
  // Where the 4 % in Fe(II) comes from. At one pH, ionic strength, T and P every Fe(III) species is
  // an Fe(II) species times 10^pe (Fe+2 = Fe+3 + e-), so Fe(II)/Fe(III) at PHREEQC's pe is ours times
  // 10^(pe_ours - pe_PHREEQC): the Fe couple, its complexes and activities are checked exactly,
  // whatever the electron count. Tolerance 0.1 %: PHREEQC's pH and ionic strength equal ours to 1e-5
  // here, and the phreeqc.dat states agree to 1e-4 (PhreeqcEquilibrium.Co2SolubilityAndPhAt50C).
  const double pe_ours = fin.pe(sys), pe_ref = c.num(last, "pe");
  const double ratio_at_ref_pe = fe2 / fe3 * std::pow(10.0, pe_ours - pe_ref);
  const double ratio_ref = c.num(last, "Fe2_molal") / c.num(last, "Fe3_molal");
  EXPECT_NEAR(ratio_at_ref_pe, ratio_ref, 1e-3 * ratio_ref);
  // What is left is the electron count, and PHREEQC's does not hold at this level (it carries the
  // electrons in its H and O balances, ~111 and ~55 mol). From its own output: (a) at t = 0.002 s
  // its electrons are at least its Fe(II) (1.1e-14 mol/kg; O2 at pe 2.3 is ~1e-56); by t = 0.0126 s,
  // at pe 13.1, they are at most Fe(II) + 2 H2 + 8 CH4 (H2 and CH4 scaled from our final state by
  // 10^(-2 dpe) and 10^(-8 dpe) at the same pH): they fell by > 1e-14 mol/kg while only hematite,
  // which moves no electrons, reacted. (b) After t = 800 s Fe(III) is constant to 1e-5 (hematite at
  // equilibrium) while Fe(II) wanders by 1.5 %, nothing reacting. Our Fe(II), 2.8e-14 mol/kg above
  // PHREEQC's (5 x that in electrons: dFe(II) = dE / 5 at fixed Fe(III)), lies within that scatter's
  // order; ours conserves the electrons to 1e-12 (above).
  auto row_at = [&](double t) {
    std::size_t r = 0;
    while (r + 1 < c.rows.size() && c.num(r, "t_s") < t * (1 - 1e-9)) ++r;
    return r;
  };
  const std::size_t ra = row_at(0.001995262315), rb = row_at(0.01258925412);
  const double dpe_b = c.num(rb, "pe") - pe_ours;
  const double reduced_b = 2 * h2 * std::pow(10.0, -2 * dpe_b) + 8 * ch4 * std::pow(10.0, -8 * dpe_b);
  const double electron_drop = c.num(ra, "Fe2_molal") - (c.num(rb, "Fe2_molal") + reduced_b);
  double fe2_lo = 1e300, fe2_hi = 0, fe3_lo = 1e300, fe3_hi = 0;
  for (std::size_t r = row_at(800.0); r < c.rows.size(); ++r) {
    fe2_lo = std::min(fe2_lo, c.num(r, "Fe2_molal"));
    fe2_hi = std::max(fe2_hi, c.num(r, "Fe2_molal"));
    fe3_lo = std::min(fe3_lo, c.num(r, "Fe3_molal"));
    fe3_hi = std::max(fe3_hi, c.num(r, "Fe3_molal"));
  }
  std::printf("hematite redox: Fe(II)/Fe(III) at PHREEQC's pe %.6g (PHREEQC %.6g); PHREEQC's electrons fall by %.3g "
              "mol/kg between t = %.4g and %.4g s; after 800 s its Fe(III) spans %.2g, its Fe(II) %.3g (relative); ours "
              "- PHREEQC's Fe(II) %.3g mol/kg\n",
              ratio_at_ref_pe, ratio_ref, electron_drop, c.num(ra, "t_s"), c.num(rb, "t_s"), fe3_hi / fe3_lo - 1,
              fe2_hi / fe2_lo - 1, fe2 - c.num(last, "Fe2_molal"));
  EXPECT_GT(electron_drop, 1e-14);
  EXPECT_LT(fe3_hi / fe3_lo - 1, 1e-5);
  EXPECT_GT(fe2_hi / fe2_lo - 1, 0.01);
  std::vector<double> rt, rfe;
  for (std::size_t r = 0; r < c.rows.size(); ++r) {
    rt.push_back(c.num(r, "t_s"));
    rfe.push_back(c.num(r, "Fe_molal"));
  }
  const double t50 = crossing(k.t, k.fe, 0.5 * k.fe.back()), rt50 = crossing(rt, rfe, 0.5 * rfe.back());
  EXPECT_NEAR(t50, rt50, 0.02 * rt50);
}

// Redox equilibrium against the textbook value for water in equilibrium with air: pe = 20.78 +
// log10(p_O2/atm)/4 - pH at 25 C (Stumm & Morgan 1996, "Aquatic Chemistry", eq. 8.41), so 13.61 at
// pH 7 and p_O2 = 0.21 atm. Tolerance 0.02: the spread of log K(O2(g) + 4 H+ + 4 e- = 2 H2O)
// between compilations (83.1 there, 83.18 in phreeqc.dat) over 4.
TEST(Redox, AirSaturatedWaterHasTheTextbookPe) {
  SystemOptions o;
  o.components = {"Na", "Cl"};
  o.redox = true;
  const ChemicalSystem sys = build_system(read_phreeqc_database(kRef + "databases/phreeqc.dat"), o);
  SpeciationInput in;
  in.temperature = 298.15;
  in.pressure = 101325.0;
  in.totals = Eigen::VectorXd::Constant(sys.n_basis(), kTraceTotal);
  in.totals[sys.basis_index("Na")] = in.totals[sys.basis_index("Cl")] = 1e-3;
  in.totals[sys.electron] = 0.0;
  in.fixed_ph = 7.0;
  in.constraints = {{sys.phase_index("O2(g)"), std::log10(0.21)}};
  AqueousState st;
  speciate(sys, in, st);
  EXPECT_NEAR(st.ph(), 7.0, 1e-9);
  EXPECT_NEAR(st.pe(sys), 20.78 + std::log10(0.21) / 4 - 7.0, 0.02);
  // The oxygen dissolved: 0.21 atm x K_H(O2), K_H = 10^-2.8983 mol/(kg atm) as phreeqc.dat prints it
  // (2.65e-4 mol/kg); its analytic expression, which applies, gives 10^-2.8924 (1.4 % more): 2 %.
  EXPECT_NEAR(st.molality(sys, "O2"), 2.65e-4, 0.02 * 2.65e-4);
}

// A database without redox couples (pitzer.dat keeps H2, O2, CH4 as uncoupled "gas" elements)
// refuses redox equilibrium with the reason and the fix.
TEST(Redox, RefusedWithoutRedoxCouples) {
  SystemOptions o;
  o.components = {"Na", "Cl", "C"};
  o.redox = true;
  try {
    build_system(read_phreeqc_database(kRef + "databases/pitzer.dat"), o);
    FAIL() << "accepted";
  } catch (const rd::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("redox equilibrium needs species that take up and give off electrons"),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("redox: false"), std::string::npos) << e.what();
  }
}

// The time scale of a constant-area rate is 1/A exactly: doubling A halves t50 and t99, to the
// integrator's tolerance (rtol 1e-10 -> relative differences well below 1e-5).
TEST(PhreeqcKinetics, TimeToEquilibriumScalesAsOneOverArea) {
  const ChemicalSystem sys = phreeqc_system({"Na", "Cl", "C", "Ca"});
  std::vector<double> times;
  for (int i = 0; i <= 120; ++i) times.push_back(1e-2 * std::pow(10.0, i / 20.0));
  const KineticRun a = run_mineral(sys, "Calcite", "calcite", 0.01, 1e-10, times);
  std::vector<double> half;
  for (double t : times) half.push_back(0.5 * t);
  const KineticRun b = run_mineral(sys, "Calcite", "calcite", 0.02, 1e-10, half);
  // Same states at t and t/2.
  for (std::size_t i = 1; i < a.t.size(); ++i) {
    EXPECT_NEAR(b.ca[i], a.ca[i], 1e-5 * a.ca[i] + 1e-15) << a.t[i];
  }
}

// Tolerance convergence: halving rtol changes the calcite answer by far less than the stated 1 %
// accuracy (here: < 1e-4 relative in t50 and final Ca); elements and charge are conserved to 1e-10.
TEST(BatchReactor, ToleranceConvergenceAndConservation) {
  const ChemicalSystem sys = phreeqc_system({"Na", "Cl", "C", "Ca"});
  std::vector<double> times;
  for (int i = 0; i <= 90; ++i) times.push_back(1e-3 * std::pow(10.0, i / 10.0));
  const KineticRun a = run_mineral(sys, "Calcite", "calcite", 0.01, 1e-8, times);
  const KineticRun b = run_mineral(sys, "Calcite", "calcite", 0.01, 5e-9, times);
  const double fa = a.ca.back(), fb = b.ca.back();
  EXPECT_NEAR(fa, fb, 1e-4 * fb);
  const double ta = crossing(a.t, a.ca, 0.5 * fa), tb = crossing(b.t, b.ca, 0.5 * fb);
  EXPECT_NEAR(ta, tb, 1e-4 * tb);
  const Eigen::VectorXd e0 = element_totals(sys, a.res.records.front().state);
  const int nb = sys.n_basis();
  const int cal = sys.phase_index("Calcite");
  for (const auto& r : a.res.records) {
    Eigen::VectorXd moved(nb + 1);
    moved.head(nb) = sys.phase_nu.row(cal).transpose() * r.extents[0];
    moved[nb] = sys.phase_nu_w[cal] * r.extents[0];
    const Eigen::VectorXd now = element_totals(sys, r.state);
    const Eigen::VectorXd d = now - e0 - sys.basis_composition * moved;
    for (int e = 0; e < d.size(); ++e)
      EXPECT_LT(std::abs(d[e]), 1e-10 * std::max(std::abs(now[e]), std::abs(e0[e]))) << sys.elements[e] << " t " << r.t;
    double scale = 0;
    for (int i = 0; i < static_cast<int>(sys.species.size()); ++i) scale += std::abs(sys.z[i]) * std::exp(r.state.ln_m[i]);
    EXPECT_LT(std::abs(solution_charge(sys, r.state)), 1e-10 * scale * r.state.water_kg);
  }
}

// pH of CO2-saturated pure water at 25-70 C and 7-20 MPa. Measured 2.80-2.95 (Toews et al. 1995,
// indicator method, RSD < 1.5 %); PHREEQC on phreeqc.dat gives 3.05-3.12 (issue 4). The values are
// printed beside both; asserted: the plausibility bound 2.7 < pH < 3.3, and the known sign of the
// model's bias (above the measurements: it is PHREEQC's model, see PhreeqcEquilibrium).
TEST(ToewsComparison, PhOfCo2SaturatedWater) {
  const ChemicalSystem sys = phreeqc_system({"Na", "Cl", "C", "Ca"});
  for (double tc : {25.0, 50.0, 70.0})
    for (double pm : {7.0, 10.0, 20.0}) {
      BrineRecipe r;
      r.temperature = tc + 273.15;
      r.pressure = pm * 1e6;
      r.co2_saturated = true;
      const double ph = make_brine(sys, r).state.ph();
      std::printf("CO2-saturated water %4.0f C %4.0f MPa: pH %.3f (measured 2.80-2.95; PHREEQC 3.05-3.12)\n", tc, pm, ph);
      EXPECT_GT(ph, 2.7);
      EXPECT_LT(ph, 3.3);
      EXPECT_GT(ph, 2.95);
    }
}
