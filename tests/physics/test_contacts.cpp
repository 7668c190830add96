// Two-sphere contact physics against analytic results.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "../test_util.hpp"

using namespace rd;
using dem::DemEngine;
using Eigen::Vector3d;

namespace {

/// Force on particle 1 after one force evaluation at the initial (static) configuration.
Vector3d static_force(const dem::DemParams& p, double R, double delta) {
  DemEngine e(p);
  test::add_pair(e, R, 2 * R - delta);
  e.set_time_step(1e-12);
  e.step();
  return e.particles().f.col(1);
}

}  // namespace

TEST(LinearContact, NormalForceIsKnTimesOverlap) {
  // PFC deformability form kn = E pi rc^2 / (Ri + Rj), rc = min(Ri, Rj): for equal R, kn = E pi R / 2.
  const double E = 2e9, R = 40e-6, delta = 1e-7;
  const auto p = test::undamped_linear(E);
  const Vector3d f = static_force(p, R, delta);
  const double kn = E * std::numbers::pi * R * R / (2 * R);
  EXPECT_NEAR(f.x(), kn * delta, 1e-12 * kn * delta);  // one multiplication: round-off only
  EXPECT_EQ(f.y(), 0.0);
  EXPECT_EQ(f.z(), 0.0);
}

TEST(LinearContact, UnequalRadiiUseMinOrMeanConvention) {
  const double E = 1e9, Ri = 30e-6, Rj = 50e-6, delta = 2e-7;
  for (bool mean : {false, true}) {
    auto p = test::undamped_linear(E);
    std::get<dem::LinearLaw>(p.contact).rc_mean = mean;
    DemEngine e(p);
    e.add_particle(Vector3d(0, 0, 0), Ri);
    e.add_particle(Vector3d(Ri + Rj - delta, 0, 0), Rj);
    e.set_time_step(1e-12);
    e.step();
    const double rc = mean ? 0.5 * (Ri + Rj) : Ri;
    const double kn = E * std::numbers::pi * rc * rc / (Ri + Rj);
    EXPECT_NEAR(e.particles().f(0, 1), kn * delta, 1e-12 * kn * delta) << "mean=" << mean;
  }
}

TEST(HertzContact, ForceScalesWithOverlapToThePowerOneAndAHalf) {
  // Hertz (Johnson 1985, eq. 4.22): F = 4/3 E* sqrt(R*) delta^1.5, E* = E / (2 (1 - nu^2)).
  dem::DemParams p = test::undamped_linear();
  dem::HertzMindlinLaw h;
  h.E = 1e9;
  h.nu = 0.3;
  p.contact = h;
  const double R = 50e-6;
  const double f1 = static_force(p, R, 1e-7).x(), f2 = static_force(p, R, 2e-7).x(), f4 = static_force(p, R, 4e-7).x();
  EXPECT_NEAR(f2 / f1, std::pow(2.0, 1.5), 1e-12);
  EXPECT_NEAR(f4 / f1, 8.0, 1e-12);
  const double es = h.E / (2 * (1 - h.nu * h.nu));
  EXPECT_NEAR(f1, 4.0 / 3.0 * es * std::sqrt(0.5 * R) * std::pow(1e-7, 1.5), 1e-12 * f1);
}

class Restitution : public ::testing::TestWithParam<double> {};

namespace {
/// Coefficient of restitution of a head-on collision, with dt = t_c / steps_per_contact.
double measured_restitution(double e_target, double steps_per_contact) {
  auto p = test::undamped_linear(1e9, 0.0);
  std::get<dem::LinearLaw>(p.contact).beta = dem::damping_ratio_from_restitution(e_target);
  DemEngine e(p);
  const double R = 50e-6, v0 = 0.1;
  test::add_pair(e, R, 2 * R + 1e-7);
  e.set_velocity(0, Vector3d(v0, 0, 0));
  e.set_velocity(1, Vector3d(-v0, 0, 0));
  // Contact duration t_c = pi / sqrt(k/m* (1 - beta^2)).
  const double m = e.particles().mass[0], kn = 1e9 * std::numbers::pi * R / 2;
  const double beta = std::get<dem::LinearLaw>(p.contact).beta;
  const double tc = std::numbers::pi / std::sqrt(kn / (0.5 * m) * (1 - beta * beta));
  e.set_time_step(tc / steps_per_contact);
  // Approach (gap 1e-7 m at 0.2 m/s), the contact and a margin: the pair separates.
  e.run(static_cast<long>(1e-7 / (2 * v0) / e.time_step() + 2 * steps_per_contact));
  EXPECT_GT((e.particles().x.col(1) - e.particles().x.col(0)).norm(), 2 * R);
  return (e.particles().v(0, 1) - e.particles().v(0, 0)) / (2 * v0);
}
}  // namespace

TEST_P(Restitution, LinearDashpotMatchesAnalyticCoefficient) {
  // Linear spring-dashpot: e = exp(-pi beta / sqrt(1 - beta^2)) (Poeschel & Schwager 2005, eq. 3.21),
  // exact for a contact that ends when the overlap returns to zero (no force clamp, LAMMPS default).
  // The dashpot sees the half-step velocity, so the scheme is first order in dt/t_c: the error must
  // stay below dt/t_c and halve when dt halves.
  const double e_target = GetParam();
  const double err1 = std::fabs(measured_restitution(e_target, 1000) - e_target);
  const double err2 = std::fabs(measured_restitution(e_target, 2000) - e_target);
  EXPECT_LT(err1, 1.0 / 1000);
  EXPECT_LT(err2, 1.0 / 2000);
  if (err1 > 1e-7) {
    EXPECT_NEAR(err1 / err2, 2.0, 0.2);  // first-order convergence
  }
}

INSTANTIATE_TEST_SUITE_P(Coefficients, Restitution, ::testing::Values(0.2, 0.5, 0.8, 0.95, 1.0));

TEST(Friction, SlidingForceIsMuTimesNormalForce) {
  // Sphere B resting under gravity on a fixed sphere A whose surface moves tangentially
  // (prescribed velocity): B slides, and |Ft| = mu Fn exactly (Coulomb limit).
  const double mu = 0.4, R = 50e-6, g = 1e4;
  auto p = test::undamped_linear(1e9, mu);
  p.gravity = Vector3d(0, 0, -g);
  DemEngine e(p);
  e.add_particle(Vector3d(0, 0, 0), R);
  const double m = 2650 * 4.0 / 3.0 * std::numbers::pi * R * R * R;
  const double kn = 1e9 * std::numbers::pi * R / 2;
  e.add_particle(Vector3d(0, 0, 2 * R - m * g / kn), R);  // at static overlap
  e.set_fixed(0, true);
  e.set_velocity(0, Vector3d(1.0, 0, 0));
  e.set_position(0, Vector3d(0, 0, 0));
  e.set_time_step(1e-9);
  for (int s = 0; s < 20; ++s) {
    // Keep A under B: the conveyor surface slides, its centre stays put.
    e.set_position(0, e.particles().x.col(1) - Vector3d(0, 0, e.particles().x(2, 1)));
    const Vector3d n = (e.particles().x.col(1) - e.particles().x.col(0)).normalized();  // at the force evaluation
    e.step();
    const Vector3d fc = e.particles().f.col(1) - m * p.gravity;  // contact force on B
    const double fn = fc.dot(n);
    const double ft = (fc - fn * n).norm();
    ASSERT_GT(fn, 0.0);
    EXPECT_NEAR(ft / fn, mu, 1e-9) << "step " << s;  // round-off of the rescaling only
  }
}

TEST(Friction, StickingForceIsSpringBelowTheLimit) {
  // Small tangential displacement u (below the Coulomb limit): Ft = kt u, kt = kn / (kN/kT).
  const double R = 50e-6, delta = 1e-7, v = 1e-3, dt = 1e-9;
  auto p = test::undamped_linear(1e9, 0.5);
  DemEngine e(p);
  test::add_pair(e, R, 2 * R - delta);
  e.set_fixed(0, true);
  e.set_fixed(1, true);
  e.set_velocity(1, Vector3d(0, v, 0));
  e.set_time_step(dt);
  const int n = 10;
  e.run(n - 1);
  const Vector3d nrm = (e.particles().x.col(1) - e.particles().x.col(0)).normalized();  // at the last evaluation
  e.step();
  // The tangential spring holds the relative displacement of the force evaluations 0..n-1.
  const double kn = 1e9 * std::numbers::pi * R / 2, kt = kn / 2.5;
  const double u = v * dt * n;
  const Vector3d f = e.particles().f.col(1);
  const Vector3d ft = f - f.dot(nrm) * nrm;
  // The frame rotates by u/R ~ 1e-7 rad: the spring's projection changes it by (u/R)^2 ~ 1e-14.
  EXPECT_NEAR(ft.norm(), kt * u, 1e-9 * kt * u);
  EXPECT_LT(ft.y(), 0.0);
  EXPECT_LT(kt * u, 0.5 * kn * delta);
}
