// Batch reactor: its end states against independent equilibrium calculations (closed and open to
// CO2), its finite-difference Jacobian against a central difference, and the per-cell speciation:
// bit-identical on 1 and 2 threads. Fixed-pH speciation.
#include <gtest/gtest.h>

#include "../chem_test_util.hpp"
#include <omp.h>

#include <cmath>
#include <cstdio>

#include "chem/batch.hpp"
#include "chem/brine.hpp"
#include "common/error.hpp"

using namespace rd::chem;

namespace {
ChemicalSystem make_system() { return rd::test::builtin_system(); }

BatchProblem calcite_problem(const ChemicalSystem& sys, const Brine& b, bool open) {
  BatchProblem p = single_mineral_problem(sys, b.input, b.phi_co2, "Calcite", 1.0, 0.01, palandri_kharaka("calcite"));
  p.open_co2 = open;
  p.co2_fugacity_atm = b.fugacity_co2_atm;
  p.times = {1.0, 1e2, 1e4, 1e6};
  return p;
}

BrineRecipe co2_brine() {
  BrineRecipe r;
  r.molalities = {{"Na", 1.0}, {"Cl", 1.0}};
  r.co2_saturated = true;
  return r;
}
}  // namespace

// Open to CO2(g) at the saturation fugacity, kinetic calcite ends where the equilibrium calculation
// with CO2(g) and calcite together ends (PHREEQC's equilibrium_phreeqc_50C.csv row: Ca 0.040972);
// closed, it ends at the closed-system equilibrium (the PHREEQC kinetics end member, Ca 0.0406724).
// Tolerance 1e-5 relative: the kinetic end state is equilibrium to SI ~ 1e-12, but the open reactor
// holds f_CO2 at the initial brine's value while the equilibrium calculation lets the gas's y_H2O
// follow the water activity (a 2e-6 relative effect on Ca here).
TEST(BatchReactor, EndStatesAreTheEquilibria) {
  const ChemicalSystem sys = make_system();
  const Brine b = make_brine(sys, co2_brine());
  BrineRecipe eq = co2_brine();
  eq.equilibrate_with = {"Calcite"};
  const Brine e = make_brine(sys, eq);
  const int ca = sys.basis_index("Ca");
  const double ca_open_eq = component_totals(sys, e.state)[ca] / e.state.water_kg;
  const BatchResult open = run_batch(calcite_problem(sys, b, true));
  const auto& so = open.records.back().state;
  EXPECT_NEAR(component_totals(sys, so)[ca] / so.water_kg, ca_open_eq, 1e-5 * ca_open_eq);
  EXPECT_NEAR(ca_open_eq, 0.040972, 5e-3 * 0.040972);
  EXPECT_NEAR(open.records.back().f_co2_atm, b.fugacity_co2_atm, 1e-9 * b.fugacity_co2_atm);
  EXPECT_GT(so.xi[0], 0.0);  // CO2 drawn from the gas as calcite dissolves
  const BatchResult closed = run_batch(calcite_problem(sys, b, false));
  const auto& sc = closed.records.back().state;
  EXPECT_NEAR(component_totals(sys, sc)[ca] / sc.water_kg, 0.0406724, 1e-3 * 0.0406724);
  EXPECT_LT(component_totals(sys, sc)[ca], component_totals(sys, so)[ca]);
}

// The Jacobian CVODE gets (forward differences along the speciation's linear response) against a
// central difference of fully re-solved rates with a larger step h = 1e-3 max(y, 1e-5 mol): agreement
// to 1e-4 relative (the reference's truncation error ~(h/y)^2 = 1e-6, its solver noise ~1e-13 of the
// rate / (J h) < 1e-5; the forward difference's ~1e-5 (h/y) and ~5e-7 (linearisation)), far from
// and near equilibrium.
TEST(BatchReactor, FiniteDifferenceJacobian) {
  const ChemicalSystem sys = make_system();
  const Brine b = make_brine(sys, co2_brine());
  const BatchProblem p = calcite_problem(sys, b, false);
  for (double y : {1e-6, 0.02, 0.04}) {
    Eigen::VectorXd yy(1);
    yy[0] = y;
    const double J = batch_jacobian(p, yy)(0, 0);
    const double h = 1e-3 * std::max(y, 1e-5);
    Eigen::VectorXd a = yy, c = yy;
    a[0] += h;
    c[0] -= h;
    const double ref = (batch_rates(p, a)[0] - batch_rates(p, c)[0]) / (2 * h);
    EXPECT_NEAR(J, ref, 1e-4 * std::abs(ref)) << "y = " << y;
    EXPECT_LT(J, 0.0);  // dissolution slows as the solution fills up
  }
}

// Acid hematite dissolution (Palandri & Kharaka 2004) holds its product Fe(3) at trace level: in a
// pore of the paper chemistry the acid extent sits near equilibrium at ~1e-13 mol Fe(3) per kg, where
// 1e-5 of the mineral's typical extent (7 mol here, as a pore's 7e-11 mol on 1e-11 kg of water) is 14
// times the Fe(3) total. The Jacobian must then be a slope, not a secant over that range (it was 37-63
// times too steep at 0.7-1.2 of the equilibrium extent, and CVODE's Newton iteration failed 20,988 times in 3 coupled steps of the paper
// chemistry on computed_oedometric.yaml's box). Reference: the central difference of re-solved rates
// with h = 1e-3 of the extent (truncation ~(h/y)^2 = 1e-6). Bound: near the trace limit Omega ~ T^2, so
// the secant over the one doubling of the Fe(3) total the increment is shrunk to is 1.5 times the slope
// at its start (3 c T^2 / T against 2 c T), and never below it (the rate is concave down in T).
TEST(BatchReactor, TheJacobianOfATraceProductIsASlope) {
  const ChemicalSystem sys = rd::test::builtin_system({"Na", "Cl", "C", "Ca", "Fe(3)"});
  BrineRecipe pore = co2_brine();  // a pore's brine at the start (inputs/entrada/alteration_oedometric.yaml)
  pore.co2_fugacity_atm = 0.1;
  pore.equilibrate_with = {"Calcite"};
  const Brine b = make_brine(sys, pore);
  BatchProblem p = single_mineral_problem(sys, b.input, b.phi_co2, "Hematite", 7.0, 50.0, palandri_kharaka("hematite"));
  p.atol = 1e-16;  // a pore's 1e-27 mol on 1e-11 kg of water
  // The equilibrium extent (rate 0), by bisection in log y; the slope matters near it, where
  // Newton moves (far below it Omega << 1, J is ~0 and hardly enters the iteration).
  auto rate = [&](double y) { return batch_rates(p, Eigen::VectorXd::Constant(1, y))[0]; };
  double lo = 1e-20, hi = 1e-8;
  ASSERT_GT(rate(lo), 0.0);
  ASSERT_LT(rate(hi), 0.0);
  for (int i = 0; i < 80; ++i) (rate(std::sqrt(lo * hi)) > 0.0 ? lo : hi) = std::sqrt(lo * hi);
  const double y_eq = std::sqrt(lo * hi);
  EXPECT_LT(2.0 * y_eq, 1e-12);  // Fe(3) at trace level: the increment would more than double it
  for (double y : {0.7 * y_eq, 1.2 * y_eq}) {
    Eigen::VectorXd yy(1);
    yy[0] = y;
    const double J = batch_jacobian(p, yy)(0, 0);
    const double h = 1e-3 * y;
    Eigen::VectorXd a = yy, c = yy;
    a[0] += h;
    c[0] -= h;
    const double ref = (batch_rates(p, a)[0] - batch_rates(p, c)[0]) / (2 * h);
    ASSERT_LT(ref, 0.0) << "y = " << y;
    std::printf("y_eq %.4g mol, y/y_eq %.2f: J / slope %.4f\n", y_eq, y / y_eq, J / ref);
    EXPECT_GE(J / ref, 1.0 - 1e-3) << "y = " << y;  // 1e-3: the reference's own truncation and noise, with margin
    EXPECT_LE(J / ref, 1.5 + 1e-2) << "y = " << y;  // 1e-2: Omega's departure from T^2 (hydrolysis shares) and the linearised shrink
  }
}

// Cells are independent: 1 and 2 threads give bit-identical states.
TEST(Speciation, CellsBitIdenticalOnOneAndTwoThreads) {
  const ChemicalSystem sys = make_system();
  const Brine b = make_brine(sys, co2_brine());
  std::vector<SpeciationInput> in(200, b.input);
  const int ca = sys.basis_index("Ca"), c = sys.basis_index("C");
  for (std::size_t i = 0; i < in.size(); ++i) {
    in[i].totals[ca] += 1e-4 * static_cast<double>(i);
    in[i].totals[c] += 1e-4 * static_cast<double>(i);
  }
  std::vector<AqueousState> s1(in.size(), b.state), s2(in.size(), b.state);
  const int t0 = omp_get_max_threads();
  omp_set_num_threads(1);
  speciate_cells(sys, in, s1);
  omp_set_num_threads(2);
  speciate_cells(sys, in, s2);
  omp_set_num_threads(t0);
  for (std::size_t i = 0; i < in.size(); ++i) {
    ASSERT_EQ(s1[i].ln_m.size(), s2[i].ln_m.size());
    for (int k = 0; k < s1[i].ln_m.size(); ++k) ASSERT_EQ(s1[i].ln_m[k], s2[i].ln_m[k]) << i;
  }
  // And a bad cell is named.
  in[17].totals[ca] = -1.0;
  std::vector<AqueousState> s3(in.size());
  try {
    speciate_cells(sys, in, s3);
    FAIL() << "a negative total was accepted";
  } catch (const rd::ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("cell 17"), std::string::npos) << e.what();
  }
}

// Fixed pH replaces the charge balance: the pH is the given one; balancing the charge it implies
// (OH- in excess at pH 8) gives back pH 8 (the two modes are one set of equations). Tolerance: the
// charge residual is converged to 1e-12 of sum |z| m (0.2 mol/kg), i.e. 2e-13 mol/kg against
// m(OH-) = 1.3e-6, which moves the pH by up to 2e-13/(ln 10 x 1.3e-6) = 7e-8; 1e-7.
TEST(Speciation, FixedPhOption) {
  const ChemicalSystem sys = make_system();
  BrineRecipe r;
  r.temperature = 298.15;
  r.pressure = 101325.0;
  r.molalities = {{"Na", 0.1}, {"Cl", 0.1}};
  r.ph = 8.0;
  const Brine b = make_brine(sys, r);
  EXPECT_NEAR(b.state.ph(), 8.0, 1e-7);  // b.state is the closed-system re-speciation
  const double q = b.input.charge / b.state.water_kg;
  EXPECT_LT(q, 0.0);
  EXPECT_NEAR(q, b.state.molality(sys, "H+") - b.state.molality(sys, "OH-"), 1e-3 * std::abs(q));
  SpeciationInput balanced = b.input;  // charge = the implied one, no fixed pH
  AqueousState s;
  speciate(sys, balanced, s);
  EXPECT_NEAR(s.ph(), 8.0, 1e-7);
}

// A kinetic cell advanced in steps equals one integration of the batch reactor over the same time
// when the area follows the amount (grain model A = A0 (n/n0)^(2/3)): the area law must refer to the
// amount at which A0 was given, not to the amount at the start of each step. 1e-3 mol of calcite
// on 0.01 m2 in CO2-saturated brine dissolves most of itself in 2e4 s, so the area shrinks by half
// (n/n0 ~ 0.35) and a law that forgot n0 would dissolve several per cent more. Tolerance 1e-6
// relative: both integrate the same ODE with rtol 1e-9; the stepped cell restarts CVODE 40 times
// (each restart's first steps add a local error ~ rtol).
TEST(BatchReactor, SteppedCellEqualsOneIntegrationUnderTheGrainAreaLaw) {
  const ChemicalSystem sys = make_system();
  const Brine b = make_brine(sys, co2_brine());
  BatchProblem p = single_mineral_problem(sys, b.input, b.phi_co2, "Calcite", 1e-3, 0.01, palandri_kharaka("calcite"));
  p.minerals[0].area_model = AreaModel::kGrain;
  const double t_end = 2;
  p.times = {t_end};
  const BatchResult whole = run_batch(p);
  const double ref = whole.records.back().extents[0];
  ASSERT_GT(ref, 0.5e-3) << "the test needs most of the calcite to dissolve";
  KineticCell cell(p);
  double stepped = 0.0;
  for (int k = 0; k < 40; ++k) stepped += cell.advance(t_end / 40)[0];
  std::printf("grain law: one integration %.9g mol, 40 steps %.9g mol\n", ref, stepped);
  EXPECT_NEAR(stepped / ref, 1.0, 1e-6);
  EXPECT_NEAR(cell.moles(0), 1e-3 - stepped, 1e-15);
}

// The porosity area law A = A0 (phi/phi0)^q (n/n0)^p, phi = phi0 + Vm (n0 - n) / V_b (issue 13; the
// form of PFLOTRAN's SURFACE_AREA_POROSITY_POWER with SURFACE_AREA_VOL_FRAC_POWER): at every output
// time the reactor's rate is the specific rate at that state times the area computed here by hand
// from the extent (to 1e-12: the same arithmetic in another order), dissolution opens the pores and
// so dissolves faster than the grain law with the same p, and a stepped cell integrates the same
// law as one run. Calcite 1e-3 mol in 1 kg of brine at phi0 0.1 in V_b = 1e-5 m^3 (given, not the
// water's 1e-2 m^3, so that the 3.7e-8 m^3 dissolved moves phi by 3.7e-3), Vm 36.9 cm3/mol.
TEST(BatchReactor, PorosityAreaLawAgainstItsFormula) {
  const ChemicalSystem sys = make_system();
  const Brine b = make_brine(sys, co2_brine());
  const std::shared_ptr<const RateLaw> law = palandri_kharaka("calcite");
  BatchProblem p = single_mineral_problem(sys, b.input, b.phi_co2, "Calcite", 1e-3, 0.01, law);
  p.minerals[0].area_model = AreaModel::kPorosity;
  p.minerals[0].porosity_exponent = 2.0 / 3.0;
  p.minerals[0].area_exponent = 2.0 / 3.0;
  p.minerals[0].molar_volume = 36.9e-6;
  p.porosity0 = 0.1;
  p.bulk_volume = 1e-5;  // small, so that dissolving 1e-3 mol (3.7e-8 m^3) moves phi visibly
  p.times = {0.5, 1.0, 2.0};
  const BatchResult r = run_batch(p);
  for (const auto& rec : r.records) {
    if (rec.t == 0) continue;
    const double xi = rec.extents[0], n = 1e-3 - xi;
    const double phi = 0.1 + 36.9e-6 * xi / 1e-5;
    const double area = 0.01 * std::pow(phi / 0.1, 2.0 / 3.0) * std::pow(n / 1e-3, 2.0 / 3.0);
    RateInput ri;
    ri.sys = &sys;
    ri.state = &rec.state;
    ri.temperature = p.initial.temperature;
    ri.log10_omega = rec.si[p.minerals[0].phase];
    ri.f_co2_atm = rec.f_co2_atm;
    ri.phi_co2 = p.phi_co2;
    EXPECT_NEAR(rec.rates[0], law->specific_rate(ri) * area, 1e-12 * rec.rates[0]) << "t = " << rec.t;
  }
  BatchProblem g = p;
  g.minerals[0].area_model = AreaModel::kGrain;
  const BatchResult rg = run_batch(g);
  std::printf("porosity law %.6g mol, grain law %.6g mol at 2 s\n", r.records.back().extents[0], rg.records.back().extents[0]);
  EXPECT_GT(r.records.back().extents[0], rg.records.back().extents[0] * (1 + 1e-3));
  // Stepped: as one integration (1e-6, as for the grain law above).
  KineticCell cell(p);
  double stepped = 0.0;
  for (int k = 0; k < 40; ++k) stepped += cell.advance(2.0 / 40)[0];
  EXPECT_NEAR(stepped / r.records.back().extents[0], 1.0, 1e-6);
  // Without phi0 or a molar volume the model is refused, naming what is missing.
  BatchProblem bad = p;
  bad.porosity0 = 0;
  EXPECT_THROW(run_batch(bad), rd::InputError);
  bad = p;
  bad.minerals[0].molar_volume = 0;
  try {
    run_batch(bad);
    FAIL() << "a porosity law without a molar volume ran";
  } catch (const rd::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("molar volume"), std::string::npos) << e.what();
  }
}
