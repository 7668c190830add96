// Chemistry core: water properties, formula parsing, system building, activity models, speciation
// and Peng-Robinson, each against an independent number.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <optional>

#include "chem/brine.hpp"
#include "chem/peng_robinson.hpp"
#include "chem/small_lu.hpp"
#include "chem/speciation.hpp"
#include "chem/water.hpp"
#include "common/error.hpp"

using namespace rd::chem;

namespace {
const std::string kDb = std::string(REACTDEM_SHARED_DIR) + "/reference/phreeqc/databases/";
ChemicalSystem phreeqc(const std::vector<std::string>& comps) {
  SystemOptions o;
  o.components = comps;
  return build_system(read_phreeqc_database(kDb + "phreeqc.dat"), o);
}
}  // namespace

// Density against IAPWS-95 (Wagner & Pruss 2002, Table 13.1): 997.05 kg/m3 at 25 C, 988.03 at 50 C
// (0.1 MPa); 992.5 at 50 C and 10 MPa. The PHREEQC fit is stated to about 0.05 %: tolerance 0.1 %.
// Permittivity 78.4 at 25 C (Bradley & Pitzer 1979 Table II: 78.41); Debye-Hueckel A and B against
// llnl.dat's tabulation at 25 C (0.5114, 0.3288; EQ3/6 data, Helgeson & Kirkham 1974): 0.5 %.
TEST(Water, DensityPermittivityDebyeHueckel) {
  const WaterProperties w25 = water_properties(298.15, 101325.0);
  EXPECT_NEAR(w25.density, 997.05, 1.0);
  EXPECT_NEAR(water_properties(323.15, 101325.0).density, 988.03, 1.0);
  EXPECT_NEAR(water_properties(323.15, 1e7).density, 992.5, 1.0);
  EXPECT_NEAR(w25.eps_r, 78.41, 0.1);
  EXPECT_NEAR(w25.dh_a, 0.5114, 0.005 * 0.5114);
  EXPECT_NEAR(w25.dh_b, 0.3288, 0.005 * 0.3288);
  // Saturation pressure at 100 C is 1 atm (by the fit's construction: 0.5 %).
  EXPECT_NEAR(water_properties(373.15, 101325.0).p_sat, 101325.0, 0.005 * 101325.0);
}

TEST(Formula, ElementCounts) {
  auto f = [](const std::string& s) {
    std::map<std::string, double> m;
    for (const auto& [e, c] : parse_formula(s)) m[e] = c;
    return m;
  };
  EXPECT_EQ(f("CaHCO3+"), (std::map<std::string, double>{{"C", 1}, {"Ca", 1}, {"H", 1}, {"O", 3}}));
  EXPECT_EQ(f("(CO2)2"), (std::map<std::string, double>{{"C", 2}, {"O", 4}}));
  EXPECT_EQ(f("Fe2(OH)2+4"), (std::map<std::string, double>{{"Fe", 2}, {"H", 2}, {"O", 2}}));
  EXPECT_EQ(f("CaMg(CO3)2"), (std::map<std::string, double>{{"C", 2}, {"Ca", 1}, {"Mg", 1}, {"O", 6}}));
  EXPECT_EQ(f("CaSO4:2H2O"), (std::map<std::string, double>{{"Ca", 1}, {"H", 4}, {"O", 6}, {"S", 1}}));
  EXPECT_TRUE(f("e-").empty());
}

// Issue 12: one spelling of a valence state in everything a user reads (PHREEQC's input spelling),
// whatever the database writes; the element and valence parsers read both spellings alike.
TEST(Formula, ValenceLabelIsOneSpelling) {
  EXPECT_EQ(valence_label("Fe(+3)"), "Fe(3)");
  EXPECT_EQ(valence_label("Fe(3)"), "Fe(3)");
  EXPECT_EQ(valence_label("C(+4)"), "C(4)");
  EXPECT_EQ(valence_label("C(-4)"), "C(-4)");
  EXPECT_EQ(valence_label("Na"), "Na");
  for (const char* s : {"Fe(+3)", "Fe(3)"}) {
    double v = 0.0;
    EXPECT_TRUE(valence_of(s, v));
    EXPECT_EQ(v, 3.0);
    EXPECT_EQ(element_of(s), "Fe");
  }
}

TEST(System, RewritesSpeciesIntoTheBasis) {
  const ChemicalSystem sys = phreeqc({"Na", "Cl", "C", "Ca"});
  // (CO2)2 = 2 CO2 = 2 (CO3-2 + 2 H+ - H2O).
  const int d = sys.species_index("(CO2)2");
  ASSERT_GE(d, 0);
  EXPECT_DOUBLE_EQ(sys.nu(d, sys.basis_index("C")), 2.0);
  EXPECT_DOUBLE_EQ(sys.nu(d, 0), 4.0);
  EXPECT_DOUBLE_EQ(sys.nu_w[d], -2.0);
  // No redox species (CH4 needs e-) without C(-4) as a component.
  EXPECT_LT(sys.species_index("CH4"), 0);
  // log K of formation at 25 C, 1 atm: CO2 = 16.681 (analytic ~ 16.68); OH-: -14.
  Conditions c;
  evaluate_conditions(sys, 298.15, 101325.0, 0.0, c);
  EXPECT_NEAR(c.log_k[sys.species_index("OH-")], -14.0, 0.01);
  EXPECT_NEAR(c.log_k[sys.species_index("CO2")], 16.681, 0.01);
  EXPECT_NEAR(c.log_k[d], -1.78 + 2 * 16.681, 0.02);
  // Pressure lowers log K by dV (P - 1 atm)/(RT ln 10): for calcite dV < 0 -> log K rises with P.
  Conditions hp;
  evaluate_conditions(sys, 298.15, 1e7, 0.0, hp);
  const int cal = sys.phase_index("Calcite");
  EXPECT_GT(hp.phase_log_k[cal], c.phase_log_k[cal]);
  EXPECT_NEAR(c.phase_log_k[cal], -8.448, 2e-3);  // analytic expression at 25 C (see test_thermo_db)
  // Redox-decoupled Fe(III) and Fe(II) are separate components.
  const ChemicalSystem fe = phreeqc({"Cl", "Fe(3)", "Fe(2)"});
  EXPECT_GT(fe.basis_index("Fe(+3)"), 0);
  EXPECT_GT(fe.basis_index("Fe(+2)"), 0);
  EXPECT_GE(fe.species_index("FeOH+2"), 0);
}

TEST(System, UnknownComponentOrPhaseNamesTheFix) {
  try {
    phreeqc({"Na", "Chlorine"});
    FAIL();
  } catch (const rd::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("component 'Chlorine' has no SOLUTION_MASTER_SPECIES entry"), std::string::npos);
  }
  SystemOptions o;
  o.components = {"Na", "Cl"};
  o.phases = {"Calcite"};
  EXPECT_THROW(build_system(read_phreeqc_database(kDb + "phreeqc.dat"), o), rd::InputError);
}

// Activity models against hand evaluation at I = 0.5 with A = 0.5, B = 0.33 (Truesdell-Jones, Davies,
// Setschenow); the analytic derivative against a central difference (1e-7).
TEST(Activity, FormulasAndDerivatives) {
  ChemicalSystem sys;
  sys.z = {2.0, -1.0, 0.0};
  sys.gamma_kind = {0, 1, 2};
  sys.gamma_a = {5.0, 0.0, 0.0};
  sys.gamma_b = {0.165, 0.0, 0.1};
  Conditions c;
  c.dh_a = 0.5;
  c.dh_b = 0.33;
  const double I = 0.5, s = std::sqrt(I);
  double lg, d;
  activity_coefficient(sys, c, 0, I, lg, d);
  EXPECT_NEAR(lg, -0.5 * 4 * s / (1 + 0.33 * 5 * s) + 0.165 * I, 1e-14);
  activity_coefficient(sys, c, 1, I, lg, d);
  EXPECT_NEAR(lg, -0.5 * (s / (1 + s) - 0.3 * I), 1e-14);
  activity_coefficient(sys, c, 2, I, lg, d);
  EXPECT_NEAR(lg, 0.1 * I, 1e-15);
  for (int i = 0; i < 3; ++i) {
    double a, b, da;
    activity_coefficient(sys, c, i, I + 1e-6, a, da);
    activity_coefficient(sys, c, i, I - 1e-6, b, da);
    activity_coefficient(sys, c, i, I, lg, d);
    EXPECT_NEAR(d, (a - b) / 2e-6, 1e-7) << i;
  }
}

// Pure water at 25 C: pH = -log K_w / 2 with phreeqc.dat's analytic log K_w (-13.995 at 25 C);
// activity corrections at I = 1e-7 shift it by < 2e-4.
// A NaCl solution: mass and charge balances hold to 1e-12.
TEST(Speciation, PureWaterAndBalances) {
  const ChemicalSystem sys = phreeqc({"Na", "Cl", "C", "Ca"});
  BrineRecipe r;
  r.temperature = 298.15;
  r.pressure = 101325.0;
  const Brine w = make_brine(sys, r);
  const double log_kw = w.state.cond.log_k[sys.species_index("OH-")];
  EXPECT_NEAR(log_kw, -14.0, 0.01);
  EXPECT_NEAR(w.state.ph(), -0.5 * log_kw, 2e-4);
  r.molalities = {{"Na", 0.5}, {"Cl", 0.5}, {"Ca", 0.01}, {"C", 0.02}};
  r.molalities.push_back({"Cl", 0.0});
  const Brine b = make_brine(sys, r);
  const Eigen::VectorXd T = component_totals(sys, b.state);
  EXPECT_NEAR(T[sys.basis_index("Na")], 0.5, 1e-12);
  EXPECT_NEAR(T[sys.basis_index("C")], 0.02, 1e-13);
  double scale = 0;
  for (int i = 0; i < static_cast<int>(sys.species.size()); ++i) scale += std::abs(sys.z[i]) * std::exp(b.state.ln_m[i]);
  // The recipe is not neutral (Ca 0.01, CO3 0.02): charge-balancing on H+ gives its net charge.
  EXPECT_NEAR(solution_charge(sys, b.state), b.input.charge, 1e-12 * scale);
  // Warm start from the converged state: converges at once to the same state.
  AqueousState again = b.state;
  speciate(sys, b.input, again);
  EXPECT_LE(again.iterations, 2);
  EXPECT_NEAR(again.ph(), b.state.ph(), 1e-10);
}

// Peng-Robinson: phi -> 1 in the ideal-gas limit; pure CO2 at 50 C and 10 MPa gives the density
// within 8 % of NIST's 384 kg/m3 (Span & Wagner 1996; PR's known error near the critical point is a
// few per cent), and phi = 0.618 as PHREEQC's 0.61843 for the nearly pure gas (0.1 %).
TEST(PengRobinson, IdealLimitAndCo2At10MPa) {
  const std::vector<PrComponent> co2{{304.2, 72.86, 0.225}};
  const auto low = peng_robinson_ln_phi(co2, {1.0}, {0.0}, 323.15, 1e-3);
  EXPECT_LT(std::abs(low[0]), 1e-4);
  double vm = 0;
  const auto hp = peng_robinson_ln_phi(co2, {1.0}, {0.0}, 323.15, 98.6923, &vm);
  const double rho = 0.0440095 / (vm * 1e-3);
  EXPECT_NEAR(rho, 384.0, 0.08 * 384.0);
  EXPECT_NEAR(std::exp(hp[0]), 0.61843, 2e-3);
}

// Starts without the dissolved components of the minerals held at equilibrium (pure water with
// calcite; calcite with dolomite; goethite whose Fe(III) hydrolysis hides it by ~20 orders of
// magnitude at pH 10; a fixed pH of 12): each converges, every mineral ends at SI = 0 (1e-9), and
// calcite alone dissolves stoichiometrically (Ca = C) to the closed-system pH of 9.9 +- 0.1
// (Stumm & Morgan 1996, Aquatic Chemistry, calcite in pure water without CO2 exchange).
TEST(Speciation, HardStartsFromAbsentComponents) {
  const ChemicalSystem sys = phreeqc({"Na", "Cl", "C", "Ca", "Mg", "Fe(3)"});
  struct Case {
    std::vector<std::string> minerals;
    double nacl;
    std::optional<double> ph;
  };
  const std::vector<Case> cases{{{"Calcite"}, 0.0, std::nullopt},
                                {{"Calcite", "Dolomite"}, 0.5, std::nullopt},
                                {{"Calcite", "Goethite", "Dolomite"}, 0.1, std::nullopt},
                                {{"Calcite"}, 0.1, 12.0},
                                {{"Hematite"}, 0.0, std::nullopt}};
  for (const auto& c : cases) {
    BrineRecipe r;
    r.temperature = 298.15;
    r.pressure = 101325.0;
    r.molalities = {{"Na", c.nacl}, {"Cl", c.nacl}};
    r.equilibrate_with = c.minerals;
    r.ph = c.ph;
    Brine b;
    ASSERT_NO_THROW(b = make_brine(sys, r)) << c.minerals[0] << " +" << c.minerals.size() - 1;
    const Eigen::VectorXd si = saturation_indices(sys, b.state);
    for (const auto& m : c.minerals) EXPECT_NEAR(si[sys.phase_index(m)], 0.0, 1e-9) << m;
  }
  BrineRecipe pure;
  pure.temperature = 298.15;
  pure.pressure = 101325.0;
  pure.equilibrate_with = {"Calcite"};
  const Brine b = make_brine(sys, pure);
  const Eigen::VectorXd T = component_totals(sys, b.state);
  EXPECT_NEAR(T[sys.basis_index("Ca")], T[sys.basis_index("C")], 1e-12);
  EXPECT_NEAR(b.state.ph(), 9.9, 0.1);
}

// The speciation's small LU against Eigen's PartialPivLU: the same pivots (largest magnitude in
// the column), so on random 12 x 12 systems, and on one that needs every row exchanged (a
// permuted triangle), the solutions agree to rounding: |x - x_eigen| <= 1e3 eps |x| (the condition
// numbers of these matrices are below 1e3, checked). A singular matrix gives non-finite values,
// which is what the Newton callers test for.
// The speciation's Jacobian of the balance sums, A diag(m) D, from the system's flat term list
// (ChemicalSystem::jacobian_terms and _i) against the dense product of the same matrices: D has
// the structure the speciation gives it (a basis species' own column 1; nu's row, d ln m/dI and
// nu_w for the others), m and d ln m/dI are arbitrary. Both sum a few exact small-integer
// products per entry: 1e-14 relative to the entry's absolute sum.
TEST(System, JacobianTermsAreTheDenseProduct) {
  for (const auto& comps : {std::vector<std::string>{"Na", "Cl", "C", "Ca"}, std::vector<std::string>{"Cl", "Fe(3)", "Fe(2)", "S(6)"}}) {
    const ChemicalSystem sys = phreeqc(comps);
    const int nb = sys.n_basis(), ns = static_cast<int>(sys.species.size());
    std::srand(11);
    const Eigen::VectorXd m = (Eigen::VectorXd::Random(ns).array() + 1.5).matrix();
    Eigen::MatrixXd D = Eigen::MatrixXd::Zero(ns, nb + 2);
    for (int i = 0; i < ns; ++i) {
      if (i < nb) {
        D(i, i) = 1.0;
        continue;
      }
      for (int j = 0; j < nb; ++j) D(i, j) = sys.nu(i, j);
      D(i, nb) = 0.3 * std::sin(1.0 + i);
      D(i, nb + 1) = sys.nu_w[i];
    }
    const Eigen::MatrixXd dense = sys.balance * m.asDiagonal() * D;
    const Eigen::MatrixXd scale = sys.balance.cwiseAbs() * m.asDiagonal() * D.cwiseAbs();
    Eigen::MatrixXd listed = Eigen::MatrixXd::Zero(nb + 3, nb + 2);
    for (const auto& t : sys.jacobian_terms) listed.data()[t.at] += t.a * m[t.species] * t.d;
    for (const auto& t : sys.jacobian_terms_i) listed.data()[t.at] += t.a * m[t.species] * D(t.species, nb);
    for (Eigen::Index c = 0; c < dense.cols(); ++c)
      for (Eigen::Index r = 0; r < dense.rows(); ++r)
        EXPECT_NEAR(listed(r, c), dense(r, c), 1e-14 * scale(r, c) + 1e-300) << comps[1] << " entry " << r << ", " << c;
    EXPECT_FALSE(sys.jacobian_terms_i.empty());
  }
}

TEST(SmallLU, SolvesAsEigenDoesAndFlagsSingular) {
  std::srand(7);
  for (int trial = 0; trial < 20; ++trial) {
    const int n = 4 + trial % 11;  // 4..12: the loops of compile-time length; 13, 14: of run-time length
    Eigen::MatrixXd a = Eigen::MatrixXd::Random(n, n) + 3.0 * Eigen::MatrixXd::Identity(n, n);
    if (trial == 0) {  // a permuted lower triangle: the largest entry of each column in another row
      a = Eigen::MatrixXd::Zero(n, n);
      for (int i = 0; i < n; ++i)
        for (int j = 0; j <= i; ++j) a((i + 1) % n, j) = 1.0 + i + 0.1 * j;
    }
    const Eigen::VectorXd b = Eigen::VectorXd::Random(n);
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(a);
    ASSERT_LT(svd.singularValues()(0) / svd.singularValues()(n - 1), 1e3) << trial;
    SmallLU lu;
    lu.compute(a);
    const Eigen::VectorXd x = lu.solve(b);
    const Eigen::VectorXd xe = a.partialPivLu().solve(b);
    EXPECT_LE((x - xe).norm(), 1e3 * 2.2e-16 * xe.norm()) << trial;
    EXPECT_LE((a * x - b).norm(), 1e3 * 2.2e-16 * a.norm() * x.norm()) << trial;
  }
  Eigen::MatrixXd s = Eigen::MatrixXd::Identity(5, 5);
  s.row(3) = s.row(1);  // two equal rows
  SmallLU lu;
  lu.compute(s);
  EXPECT_FALSE(lu.solve(Eigen::VectorXd::Ones(5)).allFinite());
}
