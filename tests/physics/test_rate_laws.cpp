// Every registered rate law against hand-computed values (Palandri & Kharaka 2004 parameters from
// ../shared/reference/published.md; PWP 1978 constants), its sign near equilibrium, the P_CO2
// convention, the reductive hematite mechanism's stoichiometry, and the surface-area models.
#include <gtest/gtest.h>

#include "../chem_test_util.hpp"

#include <cmath>

#include "chem/batch.hpp"
#include "chem/brine.hpp"
#include "common/config.hpp"
#include "common/error.hpp"

using namespace rd::chem;

namespace {
ChemicalSystem make_system(const std::vector<std::string>& comps) { return rd::test::builtin_system(comps); }
/// What a rate law reads of a brine at 50 C (the brines of these tests), at saturation index `si`.
RateInput rate_input(const ChemicalSystem& sys, const Brine& b, double si) {
  RateInput in;
  in.sys = &sys;
  in.state = &b.state;
  in.temperature = 323.15;
  in.f_co2_atm = b.fugacity_co2_atm;
  in.phi_co2 = b.phi_co2;
  in.log10_omega = si;
  return in;
}
/// Hematite (1 mol, 10 m2) dissolving by the reductive CH4 mechanism alone (k = 1e-7 mol m-2 s-1
/// per unit CH4 activity, no affinity term) in a CO2-saturated 1 mol/kg NaCl brine holding
/// `ch4_molal` of C(-4) (0: none).
BatchProblem reductive_hematite(const ChemicalSystem& sys, double ch4_molal) {
  BrineRecipe r;
  r.molalities = {{"Na", 1.0}, {"Cl", 1.0}};
  if (ch4_molal > 0) r.molalities.push_back({"C(-4)", ch4_molal});
  r.co2_saturated = true;
  const Brine b = make_brine(sys, r);
  auto law = std::make_shared<TransitionStateRate>();
  law->affinity = false;
  law->mechanisms.push_back({"reductive", -7.0, 0.0, {{sys.species_index("CH4"), 1.0}}, 0.0, false});
  BatchProblem p = single_mineral_problem(sys, b.input, b.phi_co2, "Hematite", 1.0, 10.0, law);
  KineticReaction& k = p.reactions[0];
  k.name = "Hematite:reductive";
  parse_kinetic_reaction(sys, "Fe2O3", "Fe2O3 + 0.25 CH4 + 3.5 H+ = 2 Fe+2 + 0.25 CO3-2 + 2.25 H2O", k.nu, k.nu_w);
  return p;
}
}  // namespace

// k(T) = k25 exp(-Ea/R (1/T - 1/298.15)); values computed by hand (python, R = 8.31446261815324 J/mol/K, CODATA 2018 exact).
TEST(RateLaws, PalandriKharakaConstantsAt25And50C) {
  const auto cal = palandri_kharaka("calcite");
  ASSERT_EQ(cal->mechanisms.size(), 3u);
  // Relative 1e-12: the same closed-form expression, only round-off differs.
  EXPECT_NEAR(cal->mechanisms[0].k(298.15), 0.5011872336272722, 1e-12);
  EXPECT_NEAR(cal->mechanisms[0].k(323.15), 0.7855435473454743, 1e-12);
  EXPECT_NEAR(cal->mechanisms[1].k(323.15), 3.2248315243442143e-06, 1e-18);
  EXPECT_NEAR(cal->mechanisms[2].k(298.15), 0.0003311311214825911, 1e-16);
  EXPECT_NEAR(cal->mechanisms[2].k(323.15), 0.0009995247891968488, 1e-15);
  const auto hem = palandri_kharaka("hematite");
  ASSERT_EQ(hem->mechanisms.size(), 2u);
  EXPECT_NEAR(hem->mechanisms[0].k(323.15), 3.2154449746696515e-09, 1e-21);
  EXPECT_NEAR(hem->mechanisms[1].k(323.15), 1.9826273001419313e-14, 1e-26);
  const auto dol = palandri_kharaka("dolomite_disordered");
  EXPECT_NEAR(dol->mechanisms[0].k(323.15), 0.0019919618335410465, 1e-15);
  EXPECT_DOUBLE_EQ(dol->mechanisms[0].activities[0].second, 0.5);
  EXPECT_DOUBLE_EQ(dol->mechanisms[2].pco2_exponent, 0.5);
  EXPECT_THROW(palandri_kharaka("calcit"), rd::InputError);
}

// The full TST rate at a speciated state: A-free specific rate equals the hand sum
// k_a a_H + k_n + k_c f_CO2, times (1 - Omega); zero at equilibrium, negative above it.
TEST(RateLaws, TransitionStateRateAndAffinity) {
  const ChemicalSystem sys = make_system({"Na", "Cl", "C", "Ca"});
  BrineRecipe r;
  r.molalities = {{"Na", 1.0}, {"Cl", 1.0}};
  r.co2_saturated = true;
  const Brine b = make_brine(sys, r);
  const auto law = palandri_kharaka("calcite");
  RateInput in = rate_input(sys, b, 0.0);
  const double aH = std::pow(10.0, -b.state.ph());
  const double far = 0.7855435473454743 * aH + 3.2248315243442143e-06 + 0.0009995247891968488 * b.fugacity_co2_atm;
  in.log10_omega = -30.0;
  EXPECT_NEAR(law->specific_rate(in), far, 1e-12 * far);
  // PHREEQC's rate at this state (kinetics CSV, t = 0, A = 0.01 m2): 6.142883942e-4 mol/s.
  EXPECT_NEAR(0.01 * law->specific_rate(in), 6.142883942e-4, 1e-3 * 6.142883942e-4);
  in.log10_omega = 0.0;
  EXPECT_EQ(law->specific_rate(in), 0.0);
  in.log10_omega = 0.1;
  EXPECT_LT(law->specific_rate(in), 0.0);
  EXPECT_NEAR(law->specific_rate(in), far * (1.0 - std::pow(10.0, 0.1)), 1e-12 * far);
  // P_CO2 as partial pressure in bar: the carbonate term grows by 1.01325/phi.
  TransitionStateRate bar = *law;
  bar.pco2 = PCO2Convention::kPartialPressureBar;
  in.log10_omega = -30.0;
  const double carb_f = law->mechanism_rate(law->mechanisms[2], in);
  EXPECT_NEAR(bar.mechanism_rate(bar.mechanisms[2], in) / carb_f, 1.01325 / b.phi_co2, 1e-12);
  // q != 1 keeps the sign of (1 - Omega^p).
  TransitionStateRate q2 = *law;
  q2.q = 2.0;
  in.log10_omega = 0.2;
  EXPECT_NEAR(q2.specific_rate(in), -far * std::pow(std::pow(10.0, 0.2) - 1.0, 2.0), 1e-12 * far);
}

// PWP constants by hand: log k1 = 0.198 - 444/T, log k2 = 2.84 - 2177/T, log k3 = -1.10 - 1737/T
// (T > 25 C) or -5.86 - 317/T; rate in mol m-2 s-1 = 10 x mmol cm-2 s-1.
TEST(RateLaws, PlummerWigleyParkhurst) {
  EXPECT_NEAR(PwpRate::k1(298.15), 0.05114659222398846, 1e-15);
  EXPECT_NEAR(PwpRate::k2(323.15), 0.00012682079427183863, 1e-18);
  EXPECT_NEAR(PwpRate::k3(298.15), 1.19337460055458e-07, 1e-20);
  EXPECT_NEAR(PwpRate::k3(323.15), 3.3480138854369294e-07, 1e-20);
  const ChemicalSystem sys = make_system({"Na", "Cl", "C", "Ca"});
  BrineRecipe r;
  r.temperature = 298.15;
  r.pressure = 101325.0;
  r.co2_fugacity_atm = 1.0;
  r.co2_saturated = true;
  const Brine b = make_brine(sys, r);
  PwpRate law;
  law.co2 = sys.species_index("CO2");
  RateInput in;
  in.sys = &sys;
  in.state = &b.state;
  in.temperature = 298.15;
  in.log10_omega = -1.5;
  const double aH = std::pow(10.0, b.state.activity_log10(0));
  const double aC = std::pow(10.0, b.state.activity_log10(law.co2));
  const double hand = 10.0 * (0.05114659222398846 * aH + 3.453871865294162e-05 * aC +
                              1.19337460055458e-07 * std::exp(b.state.ln_aw)) * (1.0 - std::pow(10.0, -1.0));
  EXPECT_NEAR(law.specific_rate(in), hand, 1e-12 * hand);
  in.log10_omega = 0.0;
  EXPECT_EQ(law.specific_rate(in), 0.0);
}

// Reductive hematite dissolution consumes CH4 and yields Fe(II) in the written ratio (8 Fe per CH4),
// conserves every element, and leaves Fe(III) untouched when it is the only mechanism.
TEST(RateLaws, ReductiveHematiteConsumesReductant) {
  const ChemicalSystem sys = make_system({"Na", "Cl", "C", "Fe(3)", "Fe(2)", "C(-4)"});
  BatchProblem p = reductive_hematite(sys, 1e-3);
  p.times = {1e4, 1e6, 1e8};
  const BatchResult res = run_batch(p);
  const int fe2 = sys.basis_index("Fe(+2)"), fe3 = sys.basis_index("Fe(+3)"), ch4 = sys.basis_index("C(-4)");
  const Eigen::VectorXd T0 = component_totals(sys, res.records.front().state);
  const Eigen::VectorXd T1 = component_totals(sys, res.records.back().state);
  const double dfe = T1[fe2] - T0[fe2], dch4 = T0[ch4] - T1[ch4];
  // First order in CH4: n(t) = n0 exp(-0.25 k A gamma t / W) (gamma of CH4 and W nearly constant,
  // 1 % tolerance for their drift).
  const AqueousState& s0 = res.records.front().state;
  const double g = std::pow(10.0, s0.log_gamma[sys.species_index("CH4")]);
  const double expect_left = std::exp(-0.25 * 1e-7 * 10.0 * g * 1e6 / s0.water_kg);
  const Eigen::VectorXd T6 = component_totals(sys, res.records[2].state);
  EXPECT_NEAR(T6[ch4] / T0[ch4], expect_left, 0.01 * expect_left);
  EXPECT_GT(dch4, 0.99e-3);  // practically all of the reductant is used by 1e8 s
  // The ratio at 1e6 s, while CH4 is still plentiful (at depletion the totals are resolved only to
  // the integrator's absolute tolerance).
  EXPECT_NEAR((T6[fe2] - T0[fe2]) / (T0[ch4] - T6[ch4]), 8.0, 1e-9);
  EXPECT_NEAR(dfe / dch4, 8.0, 1e-6);
  EXPECT_NEAR(T1[fe3], T0[fe3], 1e-25);
  EXPECT_GT(T1[ch4], 0.0);  // the rate slows as CH4 runs out; it never overshoots
}

// The same mechanism in a brine without its reductant: CH4 and the product Fe(2) are both at the
// trace floor, so a finite-difference step of the extent either way would take one of them below
// zero. The Jacobian's step then shrinks to what the totals hold; before, the Jacobian failed at
// every try and CVODE stopped at t = 0 (h ~ 1e-48 s; the pore of a computed alteration with a
// CH4-free brine). With nothing to reduce, nothing dissolves: Fe(2) and C(-4) stay at the floor
// (1e-20 mol: the integrator's absolute tolerance bounds what a rate at the floor can move), and
// the elements are conserved.
TEST(RateLaws, AReductiveMechanismWithoutItsReductantRuns) {
  const ChemicalSystem sys = make_system({"Na", "Cl", "C", "Fe(3)", "Fe(2)", "C(-4)"});
  BatchProblem p = reductive_hematite(sys, 0.0);
  p.rtol = 1e-6;
  p.atol = 1e-20;
  p.times = {1e-3, 1.0, 1e4};
  const BatchResult res = run_batch(p);
  ASSERT_EQ(res.records.size(), 4u);
  const int fe2 = sys.basis_index("Fe(+2)"), ch4 = sys.basis_index("C(-4)");
  const Eigen::VectorXd T0 = component_totals(sys, res.records.front().state);
  const Eigen::VectorXd T1 = component_totals(sys, res.records.back().state);
  EXPECT_LT(T1[fe2], 1e-20);
  EXPECT_LT(T1[ch4], 1e-20);
  EXPECT_NEAR(T1[sys.basis_index("Na")], T0[sys.basis_index("Na")], 1e-15);
}

TEST(RateLaws, SurfaceAreaModels) {
  KineticMineral m;
  m.moles0 = 2.0;
  m.area0 = 3.0;
  m.area_model = AreaModel::kConstant;
  EXPECT_EQ(m.area(0.5), 3.0);
  m.area_model = AreaModel::kGrain;
  EXPECT_NEAR(m.area(0.25), 3.0 * std::pow(0.125, 2.0 / 3.0), 1e-15);  // (n/n0)^(2/3)
  EXPECT_EQ(m.area(0.0), 0.0);
  m.area_model = AreaModel::kSpecific;
  m.specific_area = 100.0;  // m2/kg
  m.molar_mass = 0.1000869;  // calcite, kg/mol
  EXPECT_NEAR(m.area(1.5), 100.0 * 0.1000869 * 1.5, 1e-12);
}

TEST(RateLaws, RegistryReadsConfigAndRejectsBadInput) {
  const ChemicalSystem sys = make_system({"Na", "Cl", "C", "Ca"});
  auto doc = rd::ConfigDocument::from_string(
      "rate:\n  model: transition_state\n  pco2: partial_pressure_bar\n  affinity: {p: 2, q: 1.5}\n"
      "  mechanisms:\n    - {name: acid, log10_k25: -0.3, activation_energy: 14.4 kJ/mol, activities: {H+: 1}}\n",
      "t.yaml");
  auto law = make_rate_law(doc->root().section("rate"), sys);
  auto* tst = dynamic_cast<TransitionStateRate*>(law.get());
  ASSERT_NE(tst, nullptr);
  EXPECT_EQ(tst->pco2, PCO2Convention::kPartialPressureBar);
  EXPECT_DOUBLE_EQ(tst->p, 2.0);
  EXPECT_DOUBLE_EQ(tst->mechanisms[0].activation_energy, 14400.0);
  auto bad = rd::ConfigDocument::from_string("rate: {mechanisms: [{log10_k25: -1, activities: {Hplus: 1}}]}\n", "b.yaml");
  try {
    make_rate_law(bad->root().section("rate"), sys);
    FAIL() << "no error";
  } catch (const rd::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("species 'Hplus' is not in the chemical system"), std::string::npos) << e.what();
  }
  auto pwp = rd::ConfigDocument::from_string("rate: {model: pwp}\n", "p.yaml");
  EXPECT_EQ(make_rate_law(pwp->root().section("rate"), sys)->model(), "pwp");
}

// The rate modifiers (RateModifiers, the diagnosis' model extensions) against their closed forms
// at one speciated state: each changes the specific rate by exactly its factor.
TEST(RateLaws, ModifiersMatchTheirClosedForms) {
  const ChemicalSystem sys = make_system({"Na", "Cl", "C", "Ca"});
  BrineRecipe r;
  r.molalities = {{"Na", 1.0}, {"Ca", 0.01}, {"Cl", 1.02}};
  r.co2_saturated = true;
  const Brine b = make_brine(sys, r);
  const RateInput in = rate_input(sys, b, -1.0);
  auto read = [&](const std::string& yaml) {
    auto doc = rd::ConfigDocument::from_string(yaml, "m.yaml");
    return make_rate_law(doc->root().section("rate"), sys);
  };
  const auto base = read("rate: {preset: palandri_kharaka_calcite}\n");
  const double r0 = base->specific_rate(in);
  ASSERT_GT(r0, 0.0);
  // Relative 1e-12: closed-form factors of the same expression, only round-off differs.
  const double tol = 1e-12;
  // Inhibition: r0 / (1 + a_Ca / K_I) with K_I = 10^-2.
  const int ca = sys.species_index("Ca+2");
  const double a_ca = std::pow(10.0, b.state.activity_log10(ca));
  const auto inh = read("rate: {preset: palandri_kharaka_calcite, inhibition: {species: Ca+2, log10_k: -2}}\n");
  EXPECT_NEAR(inh->specific_rate(in), r0 / (1.0 + a_ca / 1e-2), tol * r0);
  // Transport limit: r0 / (1 + r0 / r_max).
  const auto tl = read("rate: {preset: palandri_kharaka_calcite, transport_limit: {log10_max_rate: -5}}\n");
  EXPECT_NEAR(tl->specific_rate(in), r0 / (1.0 + r0 / 1e-5), tol * r0);
  // Activation-energy offset: every mechanism's k(T) times exp(-dEa/R (1/T - 1/298.15)).
  const auto ea = read("rate: {preset: palandri_kharaka_calcite, activation_energy_offset: 10 kJ/mol}\n");
  const double f = std::exp(-1e4 / 8.31446261815324 * (1.0 / 323.15 - 1.0 / 298.15));
  EXPECT_NEAR(ea->specific_rate(in), r0 * f, tol * r0 * f);
  // P_CO2 exponent 0.5 in the carbonate term: the carbonate mechanism's part changes by f_CO2^(0.5-1).
  const auto* pk = dynamic_cast<const TransitionStateRate*>(base.get());
  ASSERT_NE(pk, nullptr);
  const double aff = 1.0 - std::pow(10.0, -1.0);
  const double carb = pk->mechanism_rate(pk->mechanisms[2], in) * aff;
  const auto pc = read("rate: {preset: palandri_kharaka_calcite, pco2_exponent: 0.5}\n");
  EXPECT_NEAR(pc->specific_rate(in), r0 - carb + carb * std::pow(b.fugacity_co2_atm, -0.5), tol * r0);
  // A rate without a P_CO2 term refuses a P_CO2 exponent, naming the key.
  try {
    read("rate: {preset: palandri_kharaka_hematite, pco2_exponent: 0.5}\n");
    FAIL() << "expected an InputError";
  } catch (const rd::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("rate.pco2_exponent"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("no mechanism"), std::string::npos) << e.what();
  }
}

// The grain area model with any exponent: A = A0 (n/n0)^p.
TEST(RateLaws, GrainAreaExponent) {
  KineticMineral m;
  m.area_model = AreaModel::kGrain;
  m.moles0 = 2.0;
  m.area0 = 0.5;
  m.area_exponent = 1.5;
  EXPECT_NEAR(m.area(0.5), 0.5 * std::pow(0.25, 1.5), 1e-15);
  m.area_exponent = 0.0;
  EXPECT_DOUBLE_EQ(m.area(0.5), 0.5);
}

// The extra Setschenow salting-out of CO2(aq): at a fixed CO2 fugacity, log10 m(CO2) falls by b I
// exactly (a_CO2 = f K is fixed, gamma grows by 10^(b I)), the rest of the solution barely moves.
TEST(ChemModels, ExtraSaltingOutLowersCO2ByBI) {
  ChemicalSystem sys = make_system({"Na", "Cl", "C", "Ca"});
  BrineRecipe r;
  r.molalities = {{"Na", 2.0}, {"Cl", 2.0}};
  r.co2_fugacity_atm = 50.0;
  r.co2_saturated = true;
  const Brine b0 = make_brine(sys, r);
  const int co2 = sys.species_index("CO2");
  sys.extra_b.assign(sys.species.size(), 0.0);
  sys.extra_b_t.assign(sys.species.size(), 0.0);
  sys.extra_b[co2] = 0.05;
  sys.extra_b_t[co2] = 1e-4;
  const Brine b1 = make_brine(sys, r);
  const double bI = (0.05 + 1e-4 * (r.temperature - 298.15)) * b1.state.ionic_strength;
  // 1e-9 in log10 m: the speciation converges to 1e-12 scaled residual; I itself moves by < 1e-6.
  EXPECT_NEAR(b0.state.ln_m[co2] / std::log(10.0) - b1.state.ln_m[co2] / std::log(10.0), bI, 1e-6 * bI + 1e-9);
}
