// The narrow engine API the coupler uses: radius changes, removal, views, relax, history carry.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <numbers>
#include <random>

#include "../test_util.hpp"
#include "common/error.hpp"
#include "dem/sample_builder.hpp"

using namespace rd;
using dem::DemEngine;
using Eigen::Vector3d;

TEST(EngineApi, ParticleRadiusChangeUpdatesMassAndInertia) {
  DemEngine e(test::undamped_linear());
  e.add_particle(Vector3d::Zero(), 50e-6);
  e.set_particle_radius(0, 25e-6);
  const double m = 2650 * 4.0 / 3.0 * std::numbers::pi * std::pow(25e-6, 3);
  EXPECT_DOUBLE_EQ(e.particles().mass[0], m);
  EXPECT_DOUBLE_EQ(e.particles().inertia[0], 0.4 * m * 25e-6 * 25e-6);
  EXPECT_THROW(e.set_particle_radius(0, 0.0), ModelError);
}

TEST(EngineApi, RemovingAParticleRemovesItsBondsAndKeepsIds) {
  auto p = test::undamped_linear();
  DemEngine e(p);
  const double R = 40e-6;
  for (int i = 0; i < 4; ++i) e.add_particle(Vector3d(i * (2 * R + 1e-7), 0, 0), R);
  e.add_bond(0, 1, dem::Mineral::calcite, 1e30, 1e30);
  e.add_bond(1, 2, dem::Mineral::hematite, 1e30, 1e30);
  e.add_bond(2, 3, dem::Mineral::dolomite, 1e30, 1e30);
  e.set_time_step(1e-9);
  e.step();
  e.remove_particle(1);
  EXPECT_EQ(e.particles().size(), 3u);
  EXPECT_EQ(e.bonds().size(), 1u);
  EXPECT_EQ(e.events().size(), 2u);
  for (const auto& ev : e.events()) EXPECT_EQ(ev.cause, dem::BreakCause::removed);
  EXPECT_EQ(e.slot_of(1), -1);
  // Slots move (swap-and-pop, spatial sort); ids and slot_of() stay consistent.
  for (std::int64_t id : {0, 2, 3}) EXPECT_EQ(e.particles().id[static_cast<std::size_t>(e.slot_of(id))], id);
  const auto& b = e.bonds();
  EXPECT_EQ(e.particles().id[static_cast<std::size_t>(b.i[0])], 2);
  EXPECT_EQ(e.particles().id[static_cast<std::size_t>(b.j[0])], 3);
  EXPECT_EQ(b.cement[0], dem::Mineral::dolomite);
  e.run(10);  // still consistent
}

TEST(EngineApi, ContactHistorySurvivesNeighbourRebuild) {
  // A sticking contact carries its tangential spring across a forced rebuild: the next forces are
  // bit-identical to a run without the rebuild.
  auto run = [](bool rebuild) {
    DemEngine e(test::undamped_linear(1e9, 0.5));
    test::add_pair(e, 50e-6, 100e-6 - 2e-7);
    e.set_fixed(0, true);
  e.set_fixed(1, true);
    e.set_velocity(1, Vector3d(0, 1e-3, 0));
    e.set_time_step(1e-9);
    e.run(5);
    if (rebuild) e.invalidate_neighbors();
    e.run(5);
    return Vector3d(e.particles().f.col(1));
  };
  const Vector3d a = run(false), b = run(true);
  EXPECT_NE(a.y(), 0.0);
  EXPECT_EQ(std::memcmp(a.data(), b.data(), sizeof(double) * 3), 0);
}

TEST(EngineApi, CriticalTimeStepOfAPairMatchesOscillatorPeriod) {
  auto p = test::undamped_linear();
  p.time_step_safety = 1.0;
  DemEngine e(p);
  e.add_particle(Vector3d::Zero(), 50e-6);
  const double m = e.particles().mass[0], kn = 1e9 * std::numbers::pi * 50e-6 / 2;
  // One grain counted with 6 linear contacts: dt = sqrt(m / (6 kn)) (translation) or
  // sqrt(I / (6 kt R^2)) = sqrt(0.4 m * 2.5 / (6 kn)) (rotation): the smaller is translation.
  EXPECT_NEAR(e.critical_time_step(), std::sqrt(m / (6 * kn)), 1e-12 * std::sqrt(m / kn));
}

TEST(EngineApi, RelaxReachesTheUnbalancedForceTolerance) {
  dem::DemParams p;
  DemEngine e(p);
  std::mt19937_64 rng(2);
  dem::SampleSpec s;
  s.shape = dem::SampleShape::box;
  s.box = Eigen::Vector3d(0.35e-3, 0.35e-3, 0.35e-3);
  dem::build_sample(e, s, rng);
  for (std::size_t w = 0; w < e.walls().size(); ++w) e.set_wall_control(w, {dem::WallMode::servo, 1e6, 0.0});
  e.run(3000);
  for (std::size_t w = 0; w < e.walls().size(); ++w) e.set_wall_control(w, {dem::WallMode::fixed, 1e6, 0.0});
  const auto r = e.relax(1e-4, 200000);
  EXPECT_TRUE(r.converged);
  EXPECT_LT(e.unbalanced_ratio(), 1e-4);
  const auto m = e.measure();
  EXPECT_GT(m.coordination, 3.0);
  EXPECT_GT(m.porosity, 0.25);
  EXPECT_LT(m.porosity, 0.5);
}

TEST(EngineApi, SampleBuilderIsDeterministicAndReachesPorosity) {
  auto build = [](unsigned seed) {
    DemEngine e((dem::DemParams()));
    std::mt19937_64 rng(seed);
    dem::SampleSpec s;
    s.shape = dem::SampleShape::box;
    s.box = Eigen::Vector3d(0.35e-3, 0.35e-3, 0.35e-3);
    s.porosity = 0.40;
    const auto rep = dem::build_sample(e, s, rng);
    return std::make_pair(rep, Eigen::Matrix3Xd(e.particles().x));
  };
  const auto [r1, x1] = build(4);
  const auto [r2, x2] = build(4);
  EXPECT_EQ(r1.particles, r2.particles);
  EXPECT_TRUE(x1 == x2);
  // Radius expansion in a fixed box reaches the target porosity up to one grain's volume.
  EXPECT_NEAR(r1.porosity_packed, 0.40, 0.02);
}
