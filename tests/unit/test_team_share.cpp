// The split of the slots among the threads of the DEM step (dem/parallel.hpp, team_share): every
// thread count covers [0, n) once with contiguous ranges in thread order, each range's slots plus
// entries within one slot's weight of an equal share, and one thread (or no parallel region) gets
// everything. The split only balances the work: results do not depend on it (Determinism tests).
#include <gtest/gtest.h>
#include <omp.h>

#include <cstdint>
#include <random>
#include <utility>
#include <vector>

#include "dem/parallel.hpp"

namespace {

std::vector<std::int32_t> random_offsets(std::int64_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> per(0, 12);  // neighbour entries per owner, 0-12 as in dense packings
  std::vector<std::int32_t> off(static_cast<std::size_t>(n) + 1, 0);
  for (std::int64_t i = 0; i < n; ++i) off[static_cast<std::size_t>(i) + 1] = off[static_cast<std::size_t>(i)] + per(rng);
  return off;
}

std::vector<std::pair<std::int64_t, std::int64_t>> shares(std::int64_t n, const std::vector<std::int32_t>& off, int threads) {
  std::vector<std::pair<std::int64_t, std::int64_t>> out(static_cast<std::size_t>(threads));
#pragma omp parallel num_threads(threads)
  {
    // Each thread asks for its own share; a machine may give fewer threads than asked.
    if (omp_get_num_threads() == threads) out[static_cast<std::size_t>(omp_get_thread_num())] = rd::dem::team_share(n, off);
  }
  return out;
}

}  // namespace

TEST(TeamShare, OutsideARegionOneThreadGetsEverySlot) {
  const auto off = random_offsets(1000, 1);
  const auto [lo, hi] = rd::dem::team_share(1000, off);
  EXPECT_EQ(lo, 0);
  EXPECT_EQ(hi, 1000);
}

TEST(TeamShare, RangesTileTheSlotsAndBalanceSlotsPlusEntries) {
  omp_set_dynamic(0);
  for (const std::int64_t n : {1, 7, 100, 8000}) {
    const auto off = random_offsets(n, static_cast<unsigned>(n));
    const double total = static_cast<double>(n + off.back());
    for (const int threads : {1, 2, 3, 4}) {
      const auto s = shares(n, off, threads);
      std::int64_t next = 0;
      for (int t = 0; t < threads; ++t) {
        const auto [lo, hi] = s[static_cast<std::size_t>(t)];
        EXPECT_EQ(lo, next) << "n " << n << ", " << threads << " threads, thread " << t;
        EXPECT_LE(lo, hi);
        next = hi;
        // A range's weight is at most one slot's weight (1 + 12 entries) away from total / threads.
        const double weight = static_cast<double>(hi - lo + off[static_cast<std::size_t>(hi)] - off[static_cast<std::size_t>(lo)]);
        EXPECT_NEAR(weight, total / threads, 13.0) << "n " << n << ", " << threads << " threads, thread " << t;
      }
      EXPECT_EQ(next, n) << "n " << n << ", " << threads << " threads";
    }
  }
}

TEST(TeamShare, WithoutEntriesTheSlotsAreSplitEvenly) {
  const std::vector<std::int32_t> off(101, 0);  // 100 slots, no entries
  const auto s = shares(100, off, 4);
  for (int t = 0; t < 4; ++t) EXPECT_EQ(s[static_cast<std::size_t>(t)].second - s[static_cast<std::size_t>(t)].first, 25);
}
