#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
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

/// Checks the reverse index of the crossing entries (crosses_blocks): each has one slot, under its
/// partner, in entry order; the others have none. Returns the count of crossing entries.
std::size_t expect_reverse_index(const NeighborList& nl, int n) {
  EXPECT_EQ(nl.rev_pos.size(), nl.entries());
  std::vector<int> seen(nl.cross_entries(), 0);
  std::vector<std::int32_t> last(static_cast<std::size_t>(n), -1);
  std::size_t cross = 0;
  for (int i = 0; i < n; ++i)
    for (int e = nl.offset[static_cast<std::size_t>(i)]; e < nl.offset[static_cast<std::size_t>(i) + 1]; ++e) {
      const auto j = static_cast<std::size_t>(nl.partner[static_cast<std::size_t>(e)]);
      const std::int32_t slot = nl.rev_pos[static_cast<std::size_t>(e)];
      if (!crosses_blocks(i, static_cast<std::int32_t>(j), nl.block_shift)) {
        EXPECT_EQ(slot, -1) << "entry " << e << " lies within one block";
        continue;
      }
      ++cross;
      EXPECT_GE(slot, nl.rev_offset[j]);
      EXPECT_LT(slot, nl.rev_offset[j + 1]);
      EXPECT_GT(slot, last[j]);  // entry order within a partner
      last[j] = slot;
      if (slot >= 0 && static_cast<std::size_t>(slot) < seen.size()) ++seen[static_cast<std::size_t>(slot)];
    }
  EXPECT_EQ(cross, nl.cross_entries());
  EXPECT_EQ(std::count(seen.begin(), seen.end(), 1), static_cast<long>(cross));
  return cross;
}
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
  // No pair blocks at n = 600: every entry crosses and has its slot in the reverse index.
  ASSERT_EQ(nl.block_shift, -1);
  expect_reverse_index(nl, n);
  EXPECT_EQ(nl.cross_entries(), nl.entries());
}

// Above kPairBlocksMinGrains the reverse index holds the entries that cross blocks only (blocks of
// 2^12 slots at 20,000 grains); those within a block have none.
TEST(NeighborList, TheReverseIndexHoldsTheEntriesAcrossPairBlocks) {
  const int n = 20000;
  const RandomPacking pk(n, 3);
  NeighborList nl;
  build_neighbor_list(pk.x, pk.r, pk.id, 5e-6, 8.0, nl);
  ASSERT_EQ(nl.block_shift, 12);
  const std::size_t cross = expect_reverse_index(nl, n);
  EXPECT_GT(cross, 0u);
  EXPECT_LT(cross, nl.entries());
}

TEST(NeighborList, PairBlocksGrowWithTheSampleBetweenTheirBounds) {
  EXPECT_EQ(pair_block_shift(0), -1);
  EXPECT_EQ(pair_block_shift(988), -1);                       // the default sample: no blocks
  EXPECT_EQ(pair_block_shift(kPairBlocksMinGrains - 1), -1);
  EXPECT_EQ(pair_block_shift(kPairBlocksMinGrains), 10);      // 4096 / 4 = 1024
  EXPECT_EQ(pair_block_shift(8000), 10);                      // the paper's sample: 2000 -> 1024
  EXPECT_EQ(pair_block_shift(8192), 11);
  EXPECT_EQ(pair_block_shift(20000), 12);
  EXPECT_EQ(pair_block_shift(64000), 13);                     // 16000 -> the largest block, 8192
  EXPECT_EQ(pair_block_shift(10000000), 13);
  EXPECT_TRUE(crosses_blocks(3, 4, -1));
  EXPECT_FALSE(crosses_blocks(4095, 0, 12));
  EXPECT_TRUE(crosses_blocks(4095, 4096, 12));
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
    EXPECT_EQ(par.rev_pos, serial.rev_pos) << threads << " threads";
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
