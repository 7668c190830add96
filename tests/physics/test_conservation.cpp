// Conservation without damping or friction: energy, linear and angular momentum.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "../test_util.hpp"

using namespace rd;
using dem::DemEngine;
using Eigen::Vector3d;

namespace {
/// A 3 x 3 x 3 cluster of equal bonded grains 0.2 um apart, with random velocities and spins small
/// enough that no contact forms (no walls, no damping): a purely elastic bonded system.
DemEngine bonded_cluster(unsigned seed) {
  auto p = test::undamped_linear(1e9, 0.0);
  p.bond.lambda = 0.8;
  p.bond.gap_tolerance = 0.05;
  DemEngine e(p);
  const double R = 40e-6;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) e.add_particle(Vector3d(i, j, k) * (2 * R + 0.2e-6), R);
  for (std::size_t i = 0; i < e.particles().size(); ++i) {
    e.set_velocity(i, 1e-3 * Vector3d(u(rng), u(rng), u(rng)));
    e.set_spin(i, 20.0 * Vector3d(u(rng), u(rng), u(rng)));
  }
  std::mt19937_64 r2(seed);
  e.install_bonds(r2);
  e.set_time_step(0.2 * e.critical_time_step() / p.time_step_safety);
  return e;
}
}  // namespace

TEST(Conservation, EnergyDriftOver1e5StepsIsBounded) {
  DemEngine e = bonded_cluster(7);
  ASSERT_EQ(e.bonds().size(), 54u);  // the nearest-neighbour pairs of the 3 x 3 x 3 grid
  auto window_energy = [&](int n) {
    double s = 0.0;
    for (int k = 0; k < n; ++k) {
      e.step();
      s += e.kinetic_energy() + e.elastic_energy();
    }
    return s / n;
  };
  const double e0 = window_energy(2000);
  e.run(96000);
  const double e1 = window_energy(2000);
  EXPECT_EQ(e.measure().contacts, 0);  // contact onset is not energy-conserving; none may form
  // Leapfrog is symplectic: a linear elastic system has no secular energy drift, only a bounded
  // O((omega dt)^2) oscillation (dt = 0.2 of the critical step), which 2000-step window means
  // average out. The incremental bond rotation (P&C) is exact only to first order in the rotation
  // per step (omega dt ~ 1e-8 rad here), so any drift above 1e-4 of the energy is an error.
  EXPECT_LT(std::fabs(e1 - e0) / e0, 1e-4);
}

TEST(Conservation, LinearAndAngularMomentumToRoundOff) {
  DemEngine e = bonded_cluster(11);
  const Vector3d p0 = e.linear_momentum(), L0 = e.angular_momentum();
  double pscale = 0.0, lscale = 0.0;
  for (std::size_t i = 0; i < e.particles().size(); ++i) {
    pscale += e.particles().mass[static_cast<Eigen::Index>(i)] * e.particles().v.col(static_cast<Eigen::Index>(i)).norm();
    lscale += e.particles().inertia[static_cast<Eigen::Index>(i)] * e.particles().omega.col(static_cast<Eigen::Index>(i)).norm();
  }
  e.run(10000);
  // Pair forces and torques are applied as exact opposites about a common contact point, so only
  // floating-point round-off (1e-16 per operation, 1e4 steps, 27 grains) can change the totals.
  EXPECT_LT((e.linear_momentum() - p0).norm(), 1e-10 * pscale);
  EXPECT_LT((e.angular_momentum() - L0).norm(), 1e-10 * (lscale + pscale * 1e-4));
}
