// One parallel bond against the beam formulas and the failure criteria of Potyondy & Cundall
// (2004) (equations in ../shared/reference/published.md): A = pi R^2, I = pi R^4/4, J = pi R^4/2,
// kn_bar = Eb / L with L = Ri + Rj, ks_bar = kn_bar / (kN/kT).
//   axial   F = Eb A u / L         shear   F = ks_bar A u
//   bending M = Eb I theta / L     twist   M = ks_bar J theta
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "../test_util.hpp"

using namespace rd;
using dem::DemEngine;
using Eigen::Vector3d;

namespace {
constexpr double R = 40e-6;         // grain radius (m)
constexpr double gap = 0.02 * R;    // bonded across a small gap: no contact force
constexpr double L = 2 * R;         // Ri + Rj
constexpr double E = 1e9;

struct Pair {
  DemEngine e;
  explicit Pair(const dem::DemParams& p) : e(p) {
    test::add_pair(e, R, 2 * R + gap);
    e.set_fixed(0, true);
  e.set_fixed(1, true);  // both move as prescribed
    e.add_bond(0, 1, dem::default_minerals::calcite, p.bond.sigma_c, p.bond.tau_c);
    e.set_time_step(1e-9);
  }
  Vector3d force_on_b() const { return e.particles().f.col(1); }
  Vector3d torque_on_b() const { return e.particles().torque.col(1); }
};

dem::DemParams bond_params(double lambda = 0.5) {
  auto p = test::undamped_linear(E);
  p.bond.lambda = lambda;
  p.bond.kn_kt = 2.5;
  return p;
}
}  // namespace

TEST(ParallelBond, RadiusFollowsTheChosenRule) {
  for (auto rule : {dem::BondRadiusRule::mean, dem::BondRadiusRule::min}) {
    auto p = bond_params(0.6);
    p.bond.rule = rule;
    DemEngine e(p);
    e.add_particle(Vector3d(0, 0, 0), 30e-6);
    e.add_particle(Vector3d(81e-6, 0, 0), 50e-6);
    e.add_bond(0, 1, dem::default_minerals::calcite, 1e30, 1e30);
    const double expect = rule == dem::BondRadiusRule::mean ? 0.6 * 40e-6 : 0.6 * 30e-6;
    EXPECT_DOUBLE_EQ(e.bonds().radius[0], expect);
  }
}

TEST(ParallelBond, AxialStiffnessIsEAOverL) {
  const auto p = bond_params();
  Pair s(p);
  const double v = 1e-4, n = 50;
  s.e.set_velocity(1, Vector3d(v, 0, 0));  // pull apart
  s.e.run(static_cast<long>(n));
  const double Rb = 0.5 * (R + R) * 0.5, A = kPi * Rb * Rb, u = v * 1e-9 * n;
  // Tension pulls b back towards a: F_x = -E A u / L. Tolerance: round-off of 50 increments.
  EXPECT_NEAR(s.force_on_b().x(), -E * A * u / L, 1e-9 * E * A * u / L);
  EXPECT_NEAR(s.e.bonds().fn[0], -E * A * u / L, 1e-9 * E * A * u / L);
}

TEST(ParallelBond, ShearStiffnessIsKsA) {
  const auto p = bond_params();
  Pair s(p);
  const double v = 1e-4, n = 50;
  s.e.set_velocity(1, Vector3d(0, v, 0));
  s.e.run(static_cast<long>(n));
  const double Rb = 0.5 * R, A = kPi * Rb * Rb, u = v * 1e-9 * n, ks = E / L / 2.5;
  // The bond axis tilts by u/L ~ 1e-8: the geometric error is (u/L)^2, far below 1e-9.
  EXPECT_NEAR(s.force_on_b().y(), -ks * A * u, 1e-9 * ks * A * u);
}

TEST(ParallelBond, BendingStiffnessIsEIOverL) {
  const auto p = bond_params();
  Pair s(p);
  // Counter-rotation about z: pure relative bending, contact points do not move.
  const double w = 10.0, n = 40;
  s.e.set_spin(0, Vector3d(0, 0, -w));
  s.e.set_spin(1, Vector3d(0, 0, w));
  s.e.run(static_cast<long>(n));
  const double Rb = 0.5 * R, I = kPi * std::pow(Rb, 4) / 4, theta = 2 * w * 1e-9 * n;
  EXPECT_NEAR(s.e.bonds().mb(2, 0), -E * I * theta / L, 1e-9 * E * I * theta / L);
  EXPECT_NEAR(s.torque_on_b().z(), -E * I * theta / L, 1e-6 * E * I * theta / L);
}

TEST(ParallelBond, TwistStiffnessIsKsJ) {
  const auto p = bond_params();
  Pair s(p);
  const double w = 10.0, n = 40;
  s.e.set_spin(0, Vector3d(-w, 0, 0));
  s.e.set_spin(1, Vector3d(w, 0, 0));
  s.e.run(static_cast<long>(n));
  const double Rb = 0.5 * R, J = kPi * std::pow(Rb, 4) / 2, theta = 2 * w * 1e-9 * n, ks = E / L / 2.5;
  EXPECT_NEAR(s.e.bonds().mt[0], -ks * J * theta, 1e-9 * ks * J * theta);
  EXPECT_NEAR(s.torque_on_b().x(), -ks * J * theta, 1e-9 * ks * J * theta);
}

namespace {
/// Pulls (axis 0) or shears (axis 1) until the bond breaks; returns the displacement at the break.
double displacement_at_break(dem::DemParams p, int axis, double shrink_to, dem::BreakCause* cause) {
  Pair s(p);
  if (shrink_to > 0) s.e.set_bond_radius(0, shrink_to);
  const double v = 1e-3;
  Vector3d vel = Vector3d::Zero();
  vel[axis] = v;
  s.e.set_velocity(1, vel);
  for (long k = 0; k < 10'000'000 && s.e.bonds().size() == 1; ++k) s.e.step();
  EXPECT_EQ(s.e.events().size(), 1u);
  *cause = s.e.events().at(0).cause;
  return v * s.e.time();
}
}  // namespace

TEST(ParallelBond, BreaksInTensionAtSigmaC) {
  auto p = bond_params();
  p.bond.sigma_c = 5e6;
  p.bond.tau_c = 1e30;
  dem::BreakCause cause{};
  const double u = displacement_at_break(p, 0, 0.0, &cause);
  // sigma = E u / L reaches sigma_c at u_f = sigma_c L / E; the break is detected at the first
  // force evaluation past it: within one step of displacement (v dt = 1e-12 m).
  const double uf = p.bond.sigma_c * L / E;
  EXPECT_EQ(cause, dem::BreakCause::tension);
  EXPECT_GE(u, uf - 1e-15);
  EXPECT_LE(u, uf + 1e-3 * 1e-9 + 1e-15);
}

TEST(ParallelBond, BreaksInShearAtTauC) {
  auto p = bond_params();
  p.bond.sigma_c = 1e30;
  p.bond.tau_c = 0.5e6;  // u_f = 1e-7 m: the bond tilts 1.3e-3 rad, a 1e-6 relative effect
  dem::BreakCause cause{};
  const double u = displacement_at_break(p, 1, 0.0, &cause);
  const double ks = E / L / 2.5, uf = p.bond.tau_c / ks;  // tau = ks u
  EXPECT_EQ(cause, dem::BreakCause::shear);
  EXPECT_GE(u, uf - 1e-15);
  EXPECT_LE(u, uf + 1e-3 * 1e-9 + 1e-15);
}

TEST(ParallelBond, ThinnerBondFailsAtForceScaledByAreaRatio) {
  // Strength is a stress: after shrinking the radius to Rb, the failure force scales as (Rb/Rb0)^2.
  auto p = bond_params();
  p.bond.sigma_c = 5e6;
  p.bond.tau_c = 1e30;
  const double Rb0 = 0.5 * R;
  for (double ratio : {1.0, 0.5, 0.25}) {
    Pair s(p);
    if (ratio < 1.0) s.e.set_bond_radius(0, ratio * Rb0);
    s.e.set_velocity(1, Vector3d(1e-3, 0, 0));
    double fmax = 0.0;
    while (s.e.bonds().size() == 1) {
      s.e.step();
      fmax = std::fmax(fmax, -s.force_on_b().x());
    }
    const double expect = p.bond.sigma_c * kPi * Rb0 * Rb0 * ratio * ratio;
    // The largest force seen lies within one step below the failure force: v dt / u_f = 2.5e-6.
    EXPECT_NEAR(fmax / expect, 1.0, 1e-5) << "ratio " << ratio;
  }
}

TEST(ParallelBond, ShrinkingRescalesStoredForceAndBelowMinimumDissolves) {
  auto p = bond_params();
  p.bond.removal_fraction = 0.05;
  Pair s(p);
  s.e.set_velocity(1, Vector3d(1e-4, 1e-4, 0));
  s.e.set_spin(1, Vector3d(0, 0, 5.0));
  s.e.run(20);
  const double fn = s.e.bonds().fn[0], mb = s.e.bonds().mb(2, 0), fs = s.e.bonds().fs(1, 0);
  const double Rb0 = s.e.bonds().radius[0];
  ASSERT_TRUE(s.e.set_bond_radius(0, 0.5 * Rb0));
  EXPECT_DOUBLE_EQ(s.e.bonds().fn[0], fn * 0.25);
  EXPECT_DOUBLE_EQ(s.e.bonds().fs(1, 0), fs * 0.25);
  EXPECT_DOUBLE_EQ(s.e.bonds().mb(2, 0), mb * 0.0625);
  EXPECT_FALSE(s.e.set_bond_radius(0, 0.04 * Rb0));
  EXPECT_EQ(s.e.bonds().size(), 0u);
  ASSERT_EQ(s.e.events().size(), 1u);
  EXPECT_EQ(s.e.events()[0].cause, dem::BreakCause::dissolved);
  EXPECT_EQ(s.e.measure().bonds_broken[static_cast<std::size_t>(dem::BreakCause::dissolved)], 1);
}

TEST(ParallelBond, RotatedPairGivesRotatedForcesAndMoments) {
  // Frame invariance: the same loading history expressed in a rotated frame gives Q F, Q M.
  const Eigen::Matrix3d Q = Eigen::AngleAxisd(0.7, Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  auto run = [&](const Eigen::Matrix3d& rot) {
    const auto p = bond_params();
    DemEngine e(p);
    e.add_particle(rot * Vector3d(-0.5 * (2 * R + gap), 0, 0), R);
    e.add_particle(rot * Vector3d(0.5 * (2 * R + gap), 0, 0), R);
    e.set_fixed(0, true);
  e.set_fixed(1, true);
    e.set_velocity(1, rot * Vector3d(2e-4, -1e-4, 3e-4));
    e.set_spin(1, rot * Vector3d(3.0, 1.0, -2.0));
    e.set_spin(0, rot * Vector3d(-1.0, 0.5, 0.0));
    e.add_bond(0, 1, dem::default_minerals::calcite, 1e30, 1e30);
    e.set_time_step(1e-9);
    e.run(200);
    return std::make_pair(Vector3d(e.particles().f.col(1)), Vector3d(e.particles().torque.col(1)));
  };
  const auto [f0, t0] = run(Eigen::Matrix3d::Identity());
  const auto [f1, t1] = run(Q);
  // Round-off in the rotated coordinates over 200 incremental updates: 1e-9 of the magnitude.
  EXPECT_LT((f1 - Q * f0).norm(), 1e-9 * f0.norm());
  EXPECT_LT((t1 - Q * t0).norm(), 1e-9 * t0.norm());
}
