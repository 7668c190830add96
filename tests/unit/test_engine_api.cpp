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
  e.add_bond(0, 1, dem::default_minerals::calcite, 1e30, 1e30);
  e.add_bond(1, 2, dem::default_minerals::hematite, 1e30, 1e30);
  e.add_bond(2, 3, dem::default_minerals::dolomite, 1e30, 1e30);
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
  EXPECT_EQ(b.cement[0], dem::default_minerals::dolomite);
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

// The coupler's seams: stable bond ids through breaks and removals, batched mutations with one
// rebuild, and the snapshot by id.
TEST(EngineApi, BondIdsSurviveRemovalsAndBatchesAndTheSnapshotIsById) {
  DemEngine e(test::undamped_linear());
  const double R = 40e-6;
  for (int k = 0; k < 5; ++k) e.add_particle(Vector3d(k * 2 * R, 0, 0), R);  // a touching chain
  std::vector<std::int64_t> bond_ids;
  for (std::size_t k = 0; k + 1 < 5; ++k) bond_ids.push_back(e.add_bond(k, k + 1, dem::default_minerals::calcite, 1e30, 1e30));
  EXPECT_EQ(bond_ids, (std::vector<std::int64_t>{0, 1, 2, 3}));
  e.step();
  // Bond 1 dissolves (below removal_fraction of its radius), bond 2 thins: one call.
  const double rb = e.bonds().radius[e.bond_slot_of(2)];
  EXPECT_EQ(e.set_bond_radii({1, 2}, {1e-12, 0.5 * rb}), 1u);
  EXPECT_EQ(e.bond_slot_of(1), -1);
  ASSERT_GE(e.bond_slot_of(2), 0);
  EXPECT_DOUBLE_EQ(e.bonds().radius[e.bond_slot_of(2)], 0.5 * rb);
  EXPECT_EQ(e.bonds().id[static_cast<std::size_t>(e.bond_slot_of(3))], 3);
  // Particles 0 and 4 leave together (their bonds 0 and 3 with cause "removed"), one rebuild.
  const long rebuilds = e.neighbor_rebuilds();
  e.remove_particles({0, 4});
  EXPECT_EQ(e.neighbor_rebuilds(), rebuilds + 1);
  EXPECT_EQ(e.slot_of(0), -1);
  EXPECT_EQ(e.slot_of(4), -1);
  EXPECT_EQ(e.bond_slot_of(0), -1);
  EXPECT_EQ(e.bond_slot_of(3), -1);
  ASSERT_EQ(e.events().size(), 3u);
  EXPECT_EQ(e.events()[0].cause, dem::BreakCause::dissolved);
  const dem::Snapshot s = e.snapshot();
  EXPECT_EQ(s.id, (std::vector<std::int64_t>{1, 2, 3}));
  for (std::size_t k = 0; k < s.id.size(); ++k)
    EXPECT_EQ(s.x.col(static_cast<Eigen::Index>(k)), e.particles().x.col(e.slot_of(s.id[k])));
  EXPECT_EQ(s.bond_id, (std::vector<std::int64_t>{2}));
  EXPECT_EQ(s.bond_i, (std::vector<std::int64_t>{2}));
  EXPECT_EQ(s.bond_j, (std::vector<std::int64_t>{3}));
  EXPECT_DOUBLE_EQ(s.bond_radius[0], 0.5 * rb);
  // Unknown ids are refused with the id named.
  try {
    e.remove_particles({0});
    FAIL() << "a removed id was accepted";
  } catch (const ModelError& err) {
    EXPECT_NE(std::string(err.what()).find("particle id 0"), std::string::npos) << err.what();
  }
  EXPECT_THROW(e.set_bond_radii({1}, {1e-6}), ModelError);
  EXPECT_THROW(e.set_bond_radii({2, 2}, {1e-6, 1e-6}), ModelError);
  EXPECT_THROW(e.remove_particles({2, 2}), ModelError);
  EXPECT_THROW(e.set_particle_radii({1, 2}, {R, -1.0}), ModelError);
  EXPECT_EQ(e.particles().size(), 3u);  // a refused batch changes nothing
  EXPECT_DOUBLE_EQ(e.particles().radius[e.slot_of(1)], R);
  EXPECT_DOUBLE_EQ(e.bonds().radius[e.bond_slot_of(2)], 0.5 * rb);
}

// Minerals are ids into the parameters' table (issue 11: no chemistry vocabulary in the DEM). A
// table of other names and order remaps every grain and cement by name; a table lacking a mineral
// the state holds is refused and leaves the state as it was; ids outside the table are refused.
TEST(EngineApi, MineralTableRemapsByNameAndRefusesMissingNames) {
  auto p = test::undamped_linear();
  p.minerals = {"quartz", "siderite", "calcite"};
  DemEngine e(p);
  const double R = 40e-6;
  e.add_particle(Vector3d(0, 0, 0), R, 0);
  e.add_particle(Vector3d(2 * R, 0, 0), R, 2);
  e.add_bond(0, 1, 1, 1e30, 1e30);
  EXPECT_THROW(e.add_particle(Vector3d(4 * R, 0, 0), R, 3), ModelError);
  EXPECT_THROW(e.add_bond(0, 1, 7, 1e30, 1e30), ModelError);
  auto q = p;
  q.minerals = {"calcite", "quartz", "siderite"};
  e.set_params(q);
  const auto slot = [&](std::int64_t id) { return static_cast<std::size_t>(e.slot_of(id)); };
  EXPECT_EQ(e.particles().mineral[slot(0)], 1);  // quartz
  EXPECT_EQ(e.particles().mineral[slot(1)], 0);  // calcite
  EXPECT_EQ(e.bonds().cement[0], 2);             // siderite
  auto r = q;
  r.minerals = {"quartz", "calcite"};
  try {
    e.set_params(r);
    ADD_FAILURE() << "a table without siderite was accepted";
  } catch (const ModelError& err) {
    EXPECT_NE(std::string(err.what()).find("cement of 'siderite'"), std::string::npos) << err.what();
  }
  EXPECT_EQ(e.params().minerals, q.minerals);
  EXPECT_EQ(e.bonds().cement[0], 2);
  auto empty = p;
  empty.minerals.clear();
  EXPECT_THROW(DemEngine{empty}, ModelError);
}
