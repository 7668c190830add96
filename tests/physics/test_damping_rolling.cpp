// Local (Cundall) damping and rolling resistance against closed-form results.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "../test_util.hpp"

using namespace rd;
using dem::DemEngine;
using Eigen::Vector3d;

TEST(LocalDamping, AmplitudeRatioPerHalfCycleIsSqrtOneMinusAlphaOverOnePlusAlpha) {
  // A mass on a linear spring (one bonded grain against a fixed one, axial motion only). With
  // local damping F_d = -alpha |F| sign(v), the spring works at (1 - alpha) F towards the centre and
  // (1 + alpha) F away from it, so successive extremes satisfy A_{k+1} / A_k = sqrt((1-a)/(1+a))
  // exactly for the continuous system (Cundall 1987; Potyondy & Cundall 2004, eq. 1).
  for (double alpha : {0.05, 0.2, 0.7}) {
    auto p = test::undamped_linear();
    p.local_damping = alpha;
    DemEngine e(p);
    const double R = 40e-6;
    test::add_pair(e, R, 2 * R + 0.02 * R);
    e.set_fixed(0, true);
    e.add_bond(0, 1, dem::default_minerals::calcite, 1e30, 1e30);
    const double x0 = e.particles().x(0, 1);
    const double Rb = 0.5 * R, k = 1e9 * std::numbers::pi * Rb * Rb / (2 * R), m = e.particles().mass[1];
    const double period = 2 * std::numbers::pi * std::sqrt(m / k);
    e.set_time_step(period / 4000);  // first-order scheme: O(dt/T) = 2.5e-4 error in each ratio
    e.set_velocity(1, Vector3d(1e-3, 0, 0));
    std::vector<double> extremes;
    double prev = 0.0, prev2 = 0.0;
    for (long s = 0; s < 60000 && extremes.size() < 5; ++s) {
      e.step();
      const double u = e.particles().x(0, 1) - x0;
      if (s > 1 && std::fabs(prev) > std::fabs(prev2) && std::fabs(prev) >= std::fabs(u)) extremes.push_back(std::fabs(prev));
      prev2 = prev;
      prev = u;
    }
    ASSERT_EQ(extremes.size(), 5u) << "alpha " << alpha;
    // Peak-to-peak amplitudes: independent of where the centre lies (the incremental spring leads
    // the displacement by one step, which shifts the centre by ~omega dt of the amplitude).
    const double expect = std::sqrt((1 - alpha) / (1 + alpha));
    for (int k2 = 0; k2 < 3; ++k2) {
      const double p0 = extremes[k2] + extremes[k2 + 1], p1 = extremes[k2 + 1] + extremes[k2 + 2];
      EXPECT_NEAR(p1 / p0, expect, 2e-3) << "alpha " << alpha << " half-cycle " << k2;
    }
  }
}

TEST(RollingResistance, ElasticThenCappedAtMuRTimesRStarTimesFn) {
  // Pure relative rolling (counter-rotation, contact points at rest): M = -kr theta with
  // kr = 2.25 kn mu_r^2 R*^2 until |M| = mu_r R* Fn (Ai et al. 2011, type A).
  const double R = 50e-6, delta = 2e-7, mur = 0.1, w = 50.0, dt = 1e-9;
  auto p = test::undamped_linear(1e9, 0.5);
  std::get<dem::LinearLaw>(p.contact).mu_roll = mur;
  DemEngine e(p);
  test::add_pair(e, R, 2 * R - delta);
  e.set_fixed(0, true);
  e.set_fixed(1, true);
  e.set_spin(0, Vector3d(0, 0, -w));
  e.set_spin(1, Vector3d(0, 0, w));
  e.set_time_step(dt);
  const double kn = 1e9 * std::numbers::pi * R / 2, rs = 0.5 * R, kr = 2.25 * kn * mur * mur * rs * rs;
  const double mmax = mur * rs * kn * delta;
  e.run(10);
  const double theta = 2 * w * dt * 10;
  ASSERT_LT(kr * theta, mmax);
  // Torque on B is the rolling moment alone (normal force through the centres).
  EXPECT_NEAR(e.particles().torque(2, 1), -kr * theta, 1e-9 * kr * theta);
  e.run(static_cast<long>(2 * mmax / kr / (2 * w * dt)));
  EXPECT_NEAR(e.particles().torque(2, 1), -mmax, 1e-9 * mmax);
}

class SlidingLaw : public ::testing::TestWithParam<bool> {};

TEST_P(SlidingLaw, CoulombLimitHoldsForLinearAndHertz) {
  // A grain under gravity on a fixed grain whose surface moves (prescribed velocity): sliding at
  // |Ft| = mu Fn, for both contact laws.
  const bool hertz = GetParam();
  const double mu = 0.3, R = 50e-6, g = 1e4;
  auto p = test::undamped_linear(1e9, mu);
  if (hertz) {
    dem::HertzMindlinLaw h;
    h.mu = mu;
    p.contact = h;
  }
  p.gravity = Vector3d(0, 0, -g);
  DemEngine e(p);
  e.add_particle(Vector3d(0, 0, 0), R);
  e.add_particle(Vector3d(0, 0, 2 * R - 1e-8), R);
  e.set_fixed(0, true);
  e.set_velocity(0, Vector3d(0.5, 0, 0));
  e.set_time_step(1e-9);
  const double m = e.particles().mass[1];
  int sliding_steps = 0, contact_steps = 0;
  for (int s = 0; s < 3000; ++s) {
    e.set_position(0, e.particles().x.col(1) - Vector3d(0, 0, e.particles().x(2, 1)));
    const Vector3d n = (e.particles().x.col(1) - e.particles().x.col(0)).normalized();
    e.step();
    const Vector3d fc = e.particles().f.col(1) - m * p.gravity;
    const double fn = fc.dot(n), ft = (fc - fn * n).norm();
    if (fn <= 0.0) continue;
    ++contact_steps;
    EXPECT_LE(ft / fn, mu * (1 + 1e-12));
    if (ft / fn > mu * (1 - 1e-9)) ++sliding_steps;
  }
  // The grain bounces (no damping); while in contact the fast conveyor makes it slide.
  EXPECT_GT(contact_steps, 100);
  EXPECT_GT(sliding_steps, 0.9 * contact_steps);
}

INSTANTIATE_TEST_SUITE_P(Laws, SlidingLaw, ::testing::Values(false, true),
                         [](const auto& param_info) { return param_info.param ? std::string("hertz") : std::string("linear"); });
