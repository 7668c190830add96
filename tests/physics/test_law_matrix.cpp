// The law matrix: every registered contact law (each alternative of dem::ContactLaw, found by
// index, so a law added to the variant joins these tests the day it is registered) and the
// parallel-bond law, checked for the traits the engine relies on:
//   - the normal-energy trait is the integral of the law's force (an undamped, frictionless
//     head-on collision conserves kinetic + stored energy; the leapfrog error is O(dt^2));
//   - the kn trait is the tangent stiffness dFn/d(delta) (the time step and the servos use it);
//   - the time step from the traits is stable (an undamped pair run at the automatic step for
//     many periods keeps its energy);
//   - Newton's third law and the moment balance (forces on a pair sum to zero);
//   - frame invariance (a rotated configuration gives the rotated forces and torques).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <utility>

#include "dem/parallel_bond.hpp"
#include "../test_util.hpp"

using namespace rd;
using dem::DemEngine;
using Eigen::Vector3d;

namespace {

template <std::size_t... I>
dem::ContactLaw law_by_index(std::size_t k, std::index_sequence<I...>) {
  dem::ContactLaw out;
  ((k == I ? (out = dem::ContactLaw(std::in_place_index<I>), 0) : 0), ...);
  return out;
}

/// The k-th registered law at its defaults, undamped, with friction mu and E = 1 GPa.
dem::ContactLaw law_number(std::size_t k, double mu) {
  dem::ContactLaw law = law_by_index(k, std::make_index_sequence<std::variant_size_v<dem::ContactLaw>>{});
  std::visit([&](auto& l) {
    l.E = 1e9;
    l.mu = mu;
    l.beta = 0.0;
    l.mu_roll = 0.0;
  }, law);
  return law;
}

dem::DemParams params_for(std::size_t k, double mu = 0.0) {
  dem::DemParams p = test::undamped_linear(1e9, mu);
  p.contact = law_number(k, mu);
  return p;
}

class ContactLawMatrix : public ::testing::TestWithParam<std::size_t> {};

TEST_P(ContactLawMatrix, NormalEnergyTraitIsTheIntegralOfTheForce) {
  const double R = 50e-6, v0 = 0.05;
  DemEngine e(params_for(GetParam()));
  test::add_pair(e, R, 2 * R + 1e-9);
  e.set_velocity(0, Vector3d(v0, 0, 0));
  e.set_velocity(1, Vector3d(-v0, 0, 0));
  e.set_time_step(0.05 * e.critical_time_step());
  const double e0 = e.kinetic_energy();
  double worst = 0.0, peak_elastic = 0.0;
  bool touched = false;
  for (int s = 0; s < 200000; ++s) {
    e.step();
    if (e.measure().contacts > 0) touched = true;
    else if (touched) break;  // the collision is over
    // Leapfrog velocities lag half a step: the energy balance uses the mean of the kinetic
    // energies at t - dt/2 and t + dt/2 only to O(dt^2); dt = critical / 20 keeps it below 1e-3.
    const double total = e.kinetic_energy() + e.elastic_energy();
    worst = std::fmax(worst, std::fabs(total / e0 - 1.0));
    peak_elastic = std::fmax(peak_elastic, e.elastic_energy());
  }
  EXPECT_GT(peak_elastic, 0.5 * e0) << "the collision must store most of the energy at its peak";
  EXPECT_LT(worst, 1e-2) << dem::name_of(e.params().contact);
  // After the collision the energy came back (elastic). The contact switches on and off between
  // steps, which costs O(dt / t_contact) of the energy (t_contact is about 60 steps here): 1e-2
  // bounds it with margin (measured 4e-5 linear, 2e-7 Hertz); a wrong energy trait shows above,
  // in the balance during contact (a 0.5 instead of Hertz's 0.4 misses by ~5 %).
  std::printf("post-collision kinetic energy / initial: %.8f\n", e.kinetic_energy() / e0);
  EXPECT_NEAR(e.kinetic_energy() / e0, 1.0, 1e-3);
}

TEST_P(ContactLawMatrix, KnTraitIsTheTangentStiffness) {
  const dem::ContactLaw law = law_number(GetParam(), 0.5);
  std::visit([](const auto& l) {
    const auto c = l.prepare();
    const double R = 50e-6, reff = 0.5 * R, m = 1e-9;
    for (double delta : {1e-8, 1e-7, 1e-6}) {
      const double h = 1e-4 * delta;  // central difference, error O(h^2 / delta^2) = 1e-8 relative
      const double f1 = c.coeffs(R, R, reff, m, delta + h).fn_elastic, f0 = c.coeffs(R, R, reff, m, delta - h).fn_elastic;
      EXPECT_NEAR((f1 - f0) / (2 * h) / c.coeffs(R, R, reff, m, delta).kn, 1.0, 1e-6) << "delta " << delta;
      EXPECT_GT(c.coeffs(R, R, reff, m, delta).kt, 0.0);
    }
  }, law);
}

TEST_P(ContactLawMatrix, AutomaticTimeStepIsStable) {
  // A sphere pressed between two fixed ones (overlap 1e-7 m each side) and pushed: it oscillates
  // in permanent contact for 5000 automatic steps, undamped.
  const double R = 50e-6, d = 2 * R - 1e-7;
  DemEngine e(params_for(GetParam()));
  for (int k = -1; k <= 1; ++k) e.add_particle(Vector3d(k * d, 0, 0), R);
  e.set_fixed(0, true);
  e.set_fixed(2, true);
  e.set_velocity(1, Vector3d(2e-4, 0, 0));
  e.step();
  const double e0 = e.kinetic_energy() + e.elastic_energy();
  double worst = 0.0;
  for (int s = 0; s < 5000; ++s) {
    e.step();
    worst = std::fmax(worst, std::fabs((e.kinetic_energy() + e.elastic_energy()) / e0 - 1.0));
  }
  // An unstable step grows the energy exponentially (orders of magnitude in 5000 steps); a stable
  // one keeps it within its O(dt^2) oscillation (percents at the safety factor 0.5).
  EXPECT_LT(worst, 0.2) << dem::name_of(e.params().contact);
  EXPECT_GT(e.time_step(), 0.0);
}

/// Three touching spheres with tangential and rolling motion: net force and torque about the
/// origin of one step, and the force on each particle.
struct Cluster {
  std::vector<Vector3d> x, f, t;
};
Cluster cluster_forces(const dem::DemParams& p, const Eigen::Matrix3d& rot) {
  DemEngine e(p);
  const double R = 50e-6;
  const Vector3d x[3] = {Vector3d(0, 0, 0), Vector3d(2 * R - 2e-7, 0, 0), Vector3d(R, 1.7 * R, 0.1 * R)};
  for (const auto& xi : x) e.add_particle(rot * xi, R);
  const Vector3d v[3] = {Vector3d(1e-3, 2e-3, 0), Vector3d(-1e-3, 0, 1e-3), Vector3d(0, -2e-3, 0)};
  const Vector3d w[3] = {Vector3d(0, 0, 30), Vector3d(10, 0, 0), Vector3d(0, 20, -10)};
  for (std::size_t i = 0; i < 3; ++i) {
    e.set_velocity(i, rot * v[i]);
    e.set_spin(i, rot * w[i]);
    e.set_fixed(i, true);  // prescribed motion: the forces come from the same kinematics
  }
  e.set_time_step(1e-9);
  e.run(4);
  Cluster c;
  for (std::int64_t id = 0; id < 3; ++id) c.x.push_back(e.particles().x.col(e.slot_of(id)));  // where the forces act
  e.step();
  for (std::int64_t id = 0; id < 3; ++id) {
    const auto s = e.slot_of(id);
    c.f.push_back(e.particles().f.col(s));
    c.t.push_back(e.particles().torque.col(s));
  }
  return c;
}

TEST_P(ContactLawMatrix, ForcesBalanceAndRotateWithTheFrame) {
  auto p = params_for(GetParam(), 0.3);
  std::visit([](auto& l) { l.mu_roll = 0.1; }, p.contact);
  const Eigen::Matrix3d rot = Eigen::AngleAxisd(0.7, Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Cluster a = cluster_forces(p, Eigen::Matrix3d::Identity()), b = cluster_forces(p, rot);
  Vector3d fsum = Vector3d::Zero();
  double fscale = 0.0;
  for (std::size_t i = 0; i < 3; ++i) {
    fsum += a.f[i];
    fscale = std::fmax(fscale, a.f[i].norm());
  }
  ASSERT_GT(fscale, 0.0);
  EXPECT_LT(fsum.norm(), 1e-12 * fscale) << "Newton's third law, to round-off";
  Vector3d msum = Vector3d::Zero();
  for (std::size_t i = 0; i < 3; ++i) msum += a.x[i].cross(a.f[i]) + a.t[i];
  EXPECT_LT(msum.norm(), 1e-10 * fscale * 50e-6) << "moment balance about the origin (contact points shared)";
  for (std::size_t i = 0; i < 3; ++i) {
    // Round-off of a rotated evaluation: 1e-9 of the largest force (sums of a few terms of
    // mixed magnitude, the tangential springs incremented over 5 steps).
    EXPECT_LT((rot * a.f[i] - b.f[i]).norm(), 1e-9 * fscale) << "particle " << i;
    EXPECT_LT((rot * a.t[i] - b.t[i]).norm(), 1e-9 * fscale * 50e-6) << "particle " << i;
  }
}

INSTANTIATE_TEST_SUITE_P(EveryLaw, ContactLawMatrix, ::testing::Range<std::size_t>(0, std::variant_size_v<dem::ContactLaw>),
                         [](const auto& law) { return std::string(dem::kContactLawNames[law.param]); });

// The parallel bond (the one registered bond law): the same traits.
TEST(BondLawMatrix, EnergyTraitMatchesTheWorkOfTheBondForces) {
  auto p = test::undamped_linear(1e9, 0.0);
  p.bond.lambda = 0.8;
  DemEngine e(p);
  const double R = 40e-6;
  test::add_pair(e, R, 2 * R + 1e-7);
  e.add_bond(0, 1, dem::default_minerals::calcite, 1e30, 1e30);
  e.set_velocity(1, Vector3d(2e-4, 1e-4, -1e-4));
  e.set_spin(0, Vector3d(5, -3, 8));
  e.set_time_step(0.05 * e.critical_time_step());
  const double e0 = e.kinetic_energy();
  double worst = 0.0;
  for (int s = 0; s < 20000; ++s) {
    e.step();
    worst = std::fmax(worst, std::fabs((e.kinetic_energy() + e.elastic_energy()) / e0 - 1.0));
  }
  EXPECT_LT(worst, 1e-2);  // O(dt^2) leapfrog oscillation at dt = critical / 20, as for the contacts
}

TEST(BondLawMatrix, AutomaticTimeStepIsStableAndBreakTestIsTheStrengthCriterion) {
  auto p = test::undamped_linear(1e9, 0.0);
  p.bond.lambda = 1.0;
  DemEngine e(p);
  const double R = 40e-6;
  test::add_pair(e, R, 2 * R);
  e.add_bond(0, 1, dem::default_minerals::calcite, 1e30, 1e30);
  e.set_velocity(1, Vector3d(1e-4, 2e-4, 0));
  e.set_spin(1, Vector3d(0, 30, 40));
  e.step();
  const double e0 = e.kinetic_energy() + e.elastic_energy();
  e.run(4000);
  EXPECT_LT(std::fabs((e.kinetic_energy() + e.elastic_energy()) / e0 - 1.0), 0.1);
  // break_mode: sigma = -Fn/A + |Mb| R/I against sigma_c, tau = |Fs|/A + |Mt| R/J against tau_c.
  const double Rb = 10e-6;
  const dem::BondSection s = dem::ParallelBondLaw::section(Rb);
  const double sc = 5e6, tc = 7e6;
  EXPECT_EQ(dem::ParallelBondLaw::break_mode(-0.999 * sc * s.A, Vector3d::Zero(), 0, Vector3d::Zero(), Rb, sc, tc), 0);
  EXPECT_EQ(dem::ParallelBondLaw::break_mode(-1.001 * sc * s.A, Vector3d::Zero(), 0, Vector3d::Zero(), Rb, sc, tc), 1);
  EXPECT_EQ(dem::ParallelBondLaw::break_mode(0, Vector3d(1.001 * tc * s.A, 0, 0), 0, Vector3d::Zero(), Rb, sc, tc), 2);
  EXPECT_EQ(dem::ParallelBondLaw::break_mode(0, Vector3d::Zero(), 1.001 * tc * s.J / Rb, Vector3d::Zero(), Rb, sc, tc), 2);
  EXPECT_EQ(dem::ParallelBondLaw::break_mode(0, Vector3d::Zero(), 0, Vector3d(0, 1.001 * sc * s.I / Rb, 0), Rb, sc, tc), 1);
}

}  // namespace
