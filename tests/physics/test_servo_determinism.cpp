// Stress servo in steady state, and bit-identical results on 1 and 2 threads and on re-runs.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstring>
#include <random>

#include "dem/compression.hpp"
#include "dem/sample_builder.hpp"
#include "../test_util.hpp"

using namespace rd;
using dem::DemEngine;

namespace {
dem::DemParams params() {
  dem::DemParams p;
  p.density_scaling = 100;
  return p;
}
dem::SampleSpec small_box() {
  dem::SampleSpec s;
  s.shape = dem::SampleShape::box;
  s.box = Eigen::Vector3d(0.4e-3, 0.4e-3, 0.5e-3);
  s.seating_stress = 1e6;
  return s;
}
dem::SampleSpec small_cylinder() {
  dem::SampleSpec s = test::small_cylinder(0.45e-3, 0.6e-3, 3, 6);
  s.seating_stress = 1e6;
  return s;
}
}  // namespace

TEST(Servo, PlanarWallsHoldTargetStressWithinOnePercent) {
  DemEngine e(params());
  std::mt19937_64 rng(3);
  dem::build_sample(e, small_box(), rng);
  for (std::size_t w = 0; w < e.walls().size(); ++w) e.set_wall_control(w, {dem::WallMode::servo, 2e6, 0.0});
  e.run(20000);
  // Steady state: every wall, sampled over 2000 further steps, within 1 % of the target.
  double worst = 0.0;
  for (int k = 0; k < 20; ++k) {
    e.run(100);
    for (const auto& w : e.walls()) worst = std::fmax(worst, std::fabs(w.stress / 2e6 - 1.0));
  }
  EXPECT_LT(worst, 0.01);
  // The wall stress and the Love-Weber stress of the contacts agree in equilibrium.
  const auto m = e.measure();
  EXPECT_NEAR(m.stress_contacts(2, 2) / 2e6, 1.0, 0.02);  // residual unbalance + wall overlap geometry
}

TEST(Servo, CylinderSegmentsHoldConfiningStressDuringAxialLoading) {
  DemEngine e(params());
  std::mt19937_64 rng(5);
  dem::build_sample(e, small_cylinder(), rng);
  e.install_bonds(rng);
  dem::CompressionSpec c;
  c.confining_stress = 1e6;
  c.strain_rate = 20;
  c.strain_limit = 0.004;
  c.history_interval = 100;
  const auto res = dem::run_compression(e, c);
  ASSERT_GT(res.rows.size(), 5u);
  EXPECT_GT(res.rows.back().deviatoric_stress, 0.5e6);
  EXPECT_LT(res.max_confining_error, 0.02);  // the triaxial issue's bound on the mean lateral stress
}

namespace {
std::vector<double> run_small(int threads, unsigned seed) {
  omp_set_num_threads(threads);
  dem::DemParams p = params();
  p.parallel_min_items = 0;  // every loop on the team, however small the sample
  DemEngine e(p);
  std::mt19937_64 rng(seed);
  dem::build_sample(e, small_cylinder(), rng);
  e.install_bonds(rng);
  e.set_time_step(e.critical_time_step());
  dem::CompressionSpec c;
  c.confining_stress = 1e6;
  c.strain_rate = 50;
  c.strain_limit = 0.01;
  dem::run_compression(e, c);
  const auto& x = e.particles().x;
  std::vector<double> out(x.data(), x.data() + x.size());
  out.push_back(static_cast<double>(e.bonds().size()));
  out.push_back(e.time());
  omp_set_num_threads(omp_get_num_procs());
  return out;
}
}  // namespace

TEST(Determinism, BitIdenticalOnOneAndTwoThreadsAndOnRerun) {
  const auto a = run_small(1, 9), b = run_small(2, 9), c = run_small(2, 9);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)), 0) << "1 vs 2 threads";
  EXPECT_EQ(std::memcmp(b.data(), c.data(), b.size() * sizeof(double)), 0) << "re-run";
  const auto d = run_small(2, 10);
  EXPECT_NE(a.size() == d.size() ? std::memcmp(a.data(), d.data(), a.size() * sizeof(double)) : 1, 0)
      << "another seed must give another sample";
}
