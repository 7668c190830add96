#include <gtest/gtest.h>
#include <omp.h>

#include <random>
#include <set>

#include "dem/neighbor.hpp"

using namespace rd::dem;

namespace {
/// n spheres at random in a 1 mm cube, radii 20-50 um, ids not in slot order.
struct RandomPacking {
  Eigen::Matrix3Xd x;
  Eigen::VectorXd r;
  std::vector<std::int64_t> id;
  RandomPacking(int n, unsigned seed) : x(3, n), r(n), id(static_cast<std::size_t>(n)) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1e-3), ur(20e-6, 50e-6);
    for (int i = 0; i < n; ++i) {
      x.col(i) = Eigen::Vector3d(u(rng), u(rng), u(rng));
      r[i] = ur(rng);
      id[static_cast<std::size_t>(i)] = (i * 7919) % n;
    }
  }
};
}  // namespace

TEST(NeighborList, MatchesBruteForceAndIsOrderedById) {
  const int n = 600;
  const RandomPacking pk(n, 1);
  const Eigen::Matrix3Xd& x = pk.x;
  const Eigen::VectorXd& r = pk.r;
  const std::vector<std::int64_t>& id = pk.id;
  const double skin = 5e-6;
  NeighborList nl;
  build_neighbor_list(x, r, id, skin, 8.0, nl);
  std::set<std::pair<int, int>> brute, got;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      if (id[static_cast<std::size_t>(i)] < id[static_cast<std::size_t>(j)] && (x.col(i) - x.col(j)).norm() < r[i] + r[j] + skin)
        brute.insert({i, j});
  for (int i = 0; i < n; ++i) {
    std::int64_t last = -1;
    for (int e = nl.offset[static_cast<std::size_t>(i)]; e < nl.offset[static_cast<std::size_t>(i) + 1]; ++e) {
      const int j = nl.partner[static_cast<std::size_t>(e)];
      got.insert({i, j});
      EXPECT_GT(id[static_cast<std::size_t>(j)], last);
      last = id[static_cast<std::size_t>(j)];
    }
  }
  EXPECT_EQ(got, brute);
  // Reverse index lists every entry once, under its partner.
  std::size_t rev = 0;
  for (int j = 0; j < n; ++j)
    for (int k = nl.rev_offset[static_cast<std::size_t>(j)]; k < nl.rev_offset[static_cast<std::size_t>(j) + 1]; ++k) {
      EXPECT_EQ(nl.partner[static_cast<std::size_t>(nl.rev_entry[static_cast<std::size_t>(k)])], j);
      ++rev;
    }
  EXPECT_EQ(rev, nl.entries());
}

// The search on the team gives the same list as on one thread, on any thread count (3 threads:
// ranges of unequal length, one thread with more owners than another).
TEST(NeighborList, TheParallelSearchGivesTheSerialList) {
  const int n = 2000;
  const RandomPacking pk(n, 2);
  NeighborList serial;
  build_neighbor_list(pk.x, pk.r, pk.id, 5e-6, 8.0, serial, false);
  ASSERT_GT(serial.entries(), static_cast<std::size_t>(n));  // a dense enough packing to test anything
  const int saved = omp_get_max_threads();
  for (int threads : {2, 3}) {
    omp_set_num_threads(threads);
    NeighborList par;
    build_neighbor_list(pk.x, pk.r, pk.id, 5e-6, 8.0, par, true);
    EXPECT_EQ(par.offset, serial.offset) << threads << " threads";
    EXPECT_EQ(par.partner, serial.partner) << threads << " threads";
    EXPECT_EQ(par.rev_offset, serial.rev_offset) << threads << " threads";
    EXPECT_EQ(par.rev_entry, serial.rev_entry) << threads << " threads";
  }
  omp_set_num_threads(saved);
}

TEST(NeighborList, SpreadOutParticlesStillBuildWithinTheCellBudget) {
  Eigen::Matrix3Xd x(3, 3);
  x.col(0) = Eigen::Vector3d(0, 0, 0);
  x.col(1) = Eigen::Vector3d(10.0, 0, 0);
  x.col(2) = Eigen::Vector3d(0, 10.0, 10.0);
  Eigen::VectorXd r = Eigen::VectorXd::Constant(3, 1e-5);
  NeighborList nl;
  build_neighbor_list(x, r, {0, 1, 2}, 1e-6, 8.0, nl);
  EXPECT_EQ(nl.entries(), 0u);
}
