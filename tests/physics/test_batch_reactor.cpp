// Batch reactor: its end states against independent equilibrium calculations (closed and open to
// CO2), its finite-difference Jacobian against a central difference, and the per-cell speciation:
// bit-identical on 1 and 2 threads. Fixed-pH speciation.
#include <gtest/gtest.h>

#include "../chem_test_util.hpp"
#include <omp.h>

#include <cmath>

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
