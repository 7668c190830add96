// Triaxial curve metrics on synthetic curves with known answers.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "common/error.hpp"
#include "dem/curve_metrics.hpp"

using namespace rd::dem;

namespace {
struct Curve {
  std::vector<double> ea, q, el;
};
/// Linear rise (modulus E) to q_p at eps_p, linear drop to q_r at eps_r, flat residual to eps_end;
/// lateral strain -nu eps_a (expansion is negative, compression positive).
Curve brittle(double E, double eps_p, double eps_r, double q_r, double nu, double eps_end = 0.06, int n = 3001) {
  Curve c;
  const double qp = E * eps_p;
  for (int i = 0; i < n; ++i) {
    const double e = eps_end * i / (n - 1);
    double q;
    if (e <= eps_p) q = E * e;
    else if (e <= eps_r) q = qp + (q_r - qp) * (e - eps_p) / (eps_r - eps_p);
    else q = q_r;
    c.ea.push_back(e);
    c.q.push_back(q);
    c.el.push_back(-nu * e);
  }
  return c;
}
}  // namespace

TEST(CurveMetrics, BrittleCurvePeakModulusPoissonResidualAndBrittleness) {
  const double E = 2e9, ep = 0.01, er = 0.014, qr = 5e6, nu = 0.25;
  const Curve c = brittle(E, ep, er, qr, nu);
  const CurveMetrics m = curve_metrics(c.ea, c.q, c.el, 5, 0.02);
  EXPECT_NEAR(m.peak_q, E * ep, 1e-6 * E * ep);
  EXPECT_NEAR(m.strain_at_peak, ep, 2e-5);            // sample spacing 2e-5
  EXPECT_NEAR(m.young_modulus, E, 1e-9 * E);          // exact line
  EXPECT_NEAR(m.poisson_ratio, nu, 1e-9);
  ASSERT_TRUE(m.has_residual);
  EXPECT_NEAR(m.residual_q, qr, 0.01 * qr);           // start within 2 % band of the drop
  const double k_true = (qr - E * ep) / (er - ep);
  // The residual start is found where q enters a 2 % band: slope within a few % of the true drop.
  EXPECT_NEAR(m.k_ac / k_true, 1.0, 0.04);
  EXPECT_NEAR(m.bi_p1, (E * ep - qr) / (E * ep), 0.01);
  const double bip2 = std::log10(std::fabs(k_true) / 1e6) / 10;
  EXPECT_NEAR(m.bi_p2, bip2, 0.01);
  EXPECT_NEAR(m.bi_p, m.bi_p1 * m.bi_p2, 1e-15);
}

TEST(CurveMetrics, SteeperDropIsMoreBrittle) {
  const CurveMetrics a = curve_metrics(brittle(2e9, 0.01, 0.012, 5e6, 0.2).ea, brittle(2e9, 0.01, 0.012, 5e6, 0.2).q,
                                       brittle(2e9, 0.01, 0.012, 5e6, 0.2).el);
  const Curve slow = brittle(2e9, 0.01, 0.03, 5e6, 0.2);
  const CurveMetrics b = curve_metrics(slow.ea, slow.q, slow.el);
  EXPECT_GT(a.bi_p, b.bi_p);
}

TEST(CurveMetrics, DuctileCurveHasNoResidualStageAndZeroBrittleness) {
  Curve c;
  for (int i = 0; i < 500; ++i) {
    const double e = 0.05 * i / 499.0;
    c.ea.push_back(e);
    c.q.push_back(20e6 * (1 - std::exp(-e / 0.005)));  // hardening to a plateau, no drop
    c.el.push_back(-0.3 * e);
  }
  const CurveMetrics m = curve_metrics(c.ea, c.q, c.el);
  EXPECT_FALSE(m.has_residual);
  EXPECT_EQ(m.bi_p, 0.0);
  // Tangent at 50 % of the (end) peak: dq/de = q_inf / e0 * exp(-e/e0) where q = q_p / 2.
  const double e50 = -0.005 * std::log(1 - 0.5 * m.peak_q / 20e6);
  EXPECT_NEAR(m.young_modulus, 20e6 / 0.005 * std::exp(-e50 / 0.005), 0.05 * 4e9);
}

TEST(MohrCoulomb, RecoversCohesionAndFrictionAngle) {
  const double c = 3e6, phi = 35.0 * std::numbers::pi / 180;
  const double s = std::sin(phi);
  std::vector<double> s3{0.69e6, 6.9e6, 20.7e6}, q;
  for (double x : s3) q.push_back(2 * c * std::cos(phi) / (1 - s) + x * (1 + s) / (1 - s) - x);
  const MohrCoulomb mc = mohr_coulomb_fit(s3, q);
  EXPECT_NEAR(mc.cohesion, c, 1e-6 * c);
  EXPECT_NEAR(mc.friction_angle, phi, 1e-9);
  EXPECT_THROW(mohr_coulomb_fit({1e6}, {2e6}), rd::ModelError);
}
