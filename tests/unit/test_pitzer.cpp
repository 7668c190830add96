// The Pitzer model (src/chem/pitzer.hpp) on pitzer.dat's parameters: measured mean activity and
// osmotic coefficients of NaCl and KCl, thermodynamic consistency (Gibbs-Duhem, symmetric second
// derivatives of one excess Gibbs energy), the MacInnes scale, and the E-theta integral.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "chem/pitzer.hpp"
#include "chem/water.hpp"
#include "common/constants.hpp"

using namespace rd::chem;

namespace {
const std::string kDb = std::string(REACTDEM_SHARED_DIR) + "/reference/phreeqc/databases/pitzer.dat";

struct Model {
  PitzerModel model;
  PitzerCoefficients coef;
  double a_phi = 0;
};

Model model(const std::vector<std::string>& sp, const std::vector<double>& z, double T = 298.15, bool macinnes = true) {
  ThermoDatabase db = read_phreeqc_database(kDb);
  db.pitzer_data.macinnes = macinnes;
  Model m;
  m.model = build_pitzer_model(db.pitzer_data, sp, z, kDb);
  pitzer_coefficients(m.model, T, m.coef);
  m.a_phi = water_properties(T, rd::kAtmosphere).dh_a * rd::kLn10 / 3.0;
  return m;
}

double activity(const Model& m, const std::vector<double>& mol, std::vector<double>& lng) {
  lng.assign(mol.size(), 0.0);
  return pitzer_activity(m.model, m.coef, m.a_phi, mol.data(), lng.data());
}
}  // namespace

// Mean activity and osmotic coefficients of single salts at 25 C against the measured values
// tabulated by Robinson & Stokes (1959, "Electrolyte Solutions", Appendix 8.10). pitzer.dat's NaCl
// and KCl parameters (Appelo 2015) are fitted to such data; 1 % on gamma+- and 0.5 % on phi is the
// scatter of the data sets a fit of this kind follows.
TEST(Pitzer, NaClAndKClAgainstRobinsonStokes) {
  struct Point {
    double m, gamma, phi;
  };
  const std::vector<Point> nacl{{0.1, 0.778, 0.932}, {1.0, 0.657, 0.936}, {2.0, 0.668, 0.983},
                                {3.0, 0.714, 1.045}, {4.0, 0.783, 1.116}, {6.0, 0.986, 1.271}};
  const std::vector<Point> kcl{{0.1, 0.770, 0.927}, {1.0, 0.604, 0.899}, {2.0, 0.573, 0.912},
                               {3.0, 0.569, 0.937}, {4.0, 0.577, 0.963}};
  for (const auto& [salt, pts] : {std::make_pair(std::string("Na+"), nacl), std::make_pair(std::string("K+"), kcl)}) {
    const Model m = model({salt, "Cl-"}, {1.0, -1.0});
    for (const auto& p : pts) {
      std::vector<double> lng;
      const double ln_aw = activity(m, {p.m, p.m}, lng);
      const double gamma = std::exp(0.5 * (lng[0] + lng[1]));
      const double phi = -ln_aw / (rd::kWaterMolarMass * 2.0 * p.m);
      EXPECT_NEAR(gamma, p.gamma, 0.01 * p.gamma) << salt << "Cl " << p.m << " mol/kg";
      EXPECT_NEAR(phi, p.phi, 0.005 * p.phi) << salt << "Cl " << p.m << " mol/kg";
    }
  }
}

// ln gamma is the gradient of one excess Gibbs energy: without the MacInnes shift the Hessian
// d ln gamma_i/d m_j is symmetric, and with it (an electroneutral change of an electroneutral
// solution) the Gibbs-Duhem relation (1/M_w) d ln a_w + sum_i m_i d ln gamma_i + sum_i dm_i = 0
// holds. Central differences of step 1e-6 mol/kg: truncation ~1e-12, rounding ~1e-10 relative.
TEST(Pitzer, OneGibbsEnergyGradientAndGibbsDuhem) {
  // A brine with every kind of term: Na, K, Ca, Mg, Cl, SO4, HCO3, CO3 and neutral CO2, at 80 C.
  const std::vector<std::string> sp{"Na+", "K+", "Ca+2", "Mg+2", "Cl-", "SO4-2", "HCO3-", "CO3-2", "CO2"};
  const std::vector<double> z{1, 1, 2, 2, -1, -2, -1, -2, 0};
  const std::vector<double> m0{2.0, 0.3, 0.2, 0.1, 2.53, 0.15, 0.05, 0.01, 0.8};  // electroneutral
  const Model plain = model(sp, z, 353.15, false);
  const Model scaled = model(sp, z, 353.15, true);
  ASSERT_GE(plain.model.ps_i.size(), 5u);
  ASSERT_GE(plain.model.la_n.size(), 5u);
  ASSERT_GE(plain.model.ze_n.size(), 1u);
  const double h = 1e-6;
  std::vector<double> lp, lm;
  double worst_sym = 0.0;
  std::vector<std::vector<double>> H(sp.size(), std::vector<double>(sp.size()));
  for (std::size_t j = 0; j < sp.size(); ++j) {
    std::vector<double> a = m0, b = m0;
    a[j] += h;
    b[j] -= h;
    activity(plain, a, lp);
    activity(plain, b, lm);
    for (std::size_t i = 0; i < sp.size(); ++i) H[i][j] = (lp[i] - lm[i]) / (2 * h);
  }
  for (std::size_t i = 0; i < sp.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      worst_sym = std::max(worst_sym, std::abs(H[i][j] - H[j][i]) / (std::abs(H[i][j]) + 1e-3));
  EXPECT_LT(worst_sym, 1e-6);
  // Gibbs-Duhem along an electroneutral direction (more NaCl, less CaCl2, some CO2).
  const std::vector<double> dm{0.2, 0.0, -0.05, 0.0, 0.1, 0.0, 0.0, 0.0, 0.07};
  for (const Model* m : {&plain, &scaled}) {
    std::vector<double> a = m0, b = m0, l0;
    for (std::size_t i = 0; i < sp.size(); ++i) {
      a[i] += h * dm[i];
      b[i] -= h * dm[i];
    }
    const double wa = activity(*m, a, lp), wb = activity(*m, b, lm);
    double lhs = (wa - wb) / (2 * h) / rd::kWaterMolarMass, scale = std::abs(lhs);
    for (std::size_t i = 0; i < sp.size(); ++i) {
      const double t = m0[i] * (lp[i] - lm[i]) / (2 * h);
      lhs += t + dm[i];
      scale += std::abs(t) + std::abs(dm[i]);
    }
    EXPECT_LT(std::abs(lhs), 1e-7 * scale) << (m == &plain ? "unscaled" : "MacInnes");
  }
}

// On the MacInnes scale gamma(Cl-) is gamma+-(KCl) in pure KCl: in a KCl solution both ions have
// it exactly; the scale moves every ion by its charge and leaves neutral combinations alone.
TEST(Pitzer, MacInnesScale) {
  const Model kcl = model({"K+", "Cl-"}, {1, -1});
  std::vector<double> lng;
  activity(kcl, {2.0, 2.0}, lng);
  EXPECT_NEAR(lng[0], lng[1], 1e-14);
  const std::vector<std::string> sp{"Na+", "Ca+2", "Cl-", "HCO3-"};
  const std::vector<double> z{1, 2, -1, -1}, m{1.0, 0.5, 1.9, 0.1};
  std::vector<double> a, b;
  const double wa = activity(model(sp, z, 323.15, true), m, a);
  const double wb = activity(model(sp, z, 323.15, false), m, b);
  EXPECT_EQ(wa, wb);
  const double shift = a[0] - b[0];
  EXPECT_GT(std::abs(shift), 0.01);
  for (std::size_t i = 0; i < sp.size(); ++i) EXPECT_NEAR(a[i] - b[i], z[i] * shift, 1e-13) << sp[i];
}

// The E-theta integral J(x): the table against the quadrature it is built from (relative 1e-9 in J,
// 1e-7 in x J'(x), the Hermite interpolation's error at step 0.0125 in ln x); the quadrature's J'(x)
// against a central difference of its J (relative 1e-6, plus the difference's rounding 1e-10/x).
// Limits (Pitzer 1975): J -> 0 as x -> 0, J ~ x/4 - 1 for large x.
TEST(Pitzer, EthetaIntegral) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(std::log(1e-6), std::log(5e3));
  double worst = 0, worst_p = 0;
  for (int k = 0; k < 400; ++k) {
    const double x = std::exp(u(rng));
    double j, jp, q, qp;
    etheta_j(x, j, jp);
    etheta_j_quadrature(x, q, qp);
    worst = std::max(worst, std::abs(j - q) / (1.0 + std::abs(q)));
    worst_p = std::max(worst_p, std::abs(jp - qp) * x / (1.0 + x * std::abs(qp)));
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_LT(worst_p, 1e-7);
  for (double x : {1e-3, 0.1, 1.0, 10.0, 100.0}) {
    double a, ap, b, bp, c, cp;
    etheta_j_quadrature(x, a, ap);
    etheta_j_quadrature(x * (1 + 1e-5), b, bp);
    etheta_j_quadrature(x * (1 - 1e-5), c, cp);
    EXPECT_NEAR(ap, (b - c) / (2e-5 * x), 1e-6 * std::abs(ap) + 1e-10 / x) << x;
  }
  double j0, jp0, j1, jp1;
  etheta_j(1e-5, j0, jp0);
  EXPECT_LT(std::abs(j0), 1e-8);
  etheta_j(4000.0, j1, jp1);
  EXPECT_NEAR(j1, 4000.0 / 4 - 1, 0.05);
  EXPECT_GT(jp1, 0.24);
}
