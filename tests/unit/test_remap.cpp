// The rebuild's remap of pore solutions (coupler/remap.hpp): the mapping conserves every component
// and the free water to round-off, mixes where pores merge, splits where one pore becomes several,
// and books the water exchange; an unchanged network maps bit for bit as the per-kg copy did.
#include <gtest/gtest.h>

#include <cmath>

#include "common/error.hpp"
#include "coupler/remap.hpp"

using rd::coupler::PoreContent;
using rd::coupler::remap_solutions;

namespace {
PoreContent content(double ca, double c, double w_mol, double q) {
  PoreContent p;
  p.totals = Eigen::VectorXd(3);
  p.totals << 0.0, ca, c;
  p.water_moles = w_mol;
  p.charge = q;
  return p;
}
}  // namespace

TEST(Remap, AnUnchangedNetworkMapsBitForBit) {
  const std::vector<PoreContent> old{content(1e-3, 2e-2, 55.5, 1e-18), content(3e-3, 1e-2, 50.0, -2e-18)};
  const std::vector<double> fw{0.99, 0.91}, nw{1.0, 0.9};
  const auto r = remap_solutions(old, fw, {0, 1}, {0, 1}, nw);
  for (std::size_t j = 0; j < 2; ++j) {
    const double f = nw[j] / fw[j];  // the per-kg copy of the nearest pore, as before 2026-12-24
    EXPECT_EQ(r.content[j].totals, (f * old[j].totals).eval());
    EXPECT_EQ(r.content[j].water_moles, f * old[j].water_moles);
    EXPECT_EQ(r.content[j].charge, f * old[j].charge);
  }
  // 1e-15: the differences of decimal fractions carry ~1e-17 of rounding each.
  EXPECT_NEAR(r.water_change_kg, 0.0, 1e-15);
  EXPECT_NEAR(r.gross_exchange_kg, 0.02, 1e-15);
}

// Old pores 0, 1, 2 -> new pores A, B, C: A and B both pick old 0 (a split, waters 1 : 3), C picks
// old 2, old 1 is picked by none (merged away: it joins its nearest new pore, C). What the new
// pores receive sums to what the old held (1e-15: a few additions of positive terms), the split
// halves carry old 0's composition, C the mixture of old 1 and 2; after the scaling to each pore's
// own water the change of every total is sum_j (w_j - F_j) c_j, bounded by max c x the gross
// exchange. The per-kg copy of the nearest pore would have lost old 1's content entirely.
TEST(Remap, ConservesMixesAndSplits) {
  const std::vector<PoreContent> old{content(1e-3, 2e-2, 55.5, 0.0), content(4e-3, 1e-2, 55.0, 0.0),
                                     content(2e-3, 3e-2, 56.0, 0.0)};
  const std::vector<double> fw{1.0, 0.5, 0.8};
  const std::vector<double> nw{0.3, 0.9, 1.2};  // A, B, C
  const auto r = remap_solutions(old, fw, {0, 0, 2}, {0, 2, 2}, nw);
  ASSERT_EQ(r.content.size(), 3u);
  // Received water: A 1/4 and B 3/4 of old 0's; C old 1's and old 2's.
  EXPECT_NEAR(r.received_water_kg[0], 0.25, 1e-15);
  EXPECT_NEAR(r.received_water_kg[1], 0.75, 1e-15);
  EXPECT_NEAR(r.received_water_kg[2], 1.3, 1e-15);
  Eigen::VectorXd before = Eigen::VectorXd::Zero(3), unscaled = Eigen::VectorXd::Zero(3), expected = Eigen::VectorXd::Zero(3);
  for (const auto& p : old) before += p.totals;
  double cmax = 0.0;
  for (std::size_t i = 0; i < old.size(); ++i) cmax = std::fmax(cmax, old[i].totals[1] / fw[i]);
  for (std::size_t j = 0; j < 3; ++j) {
    const double F = r.received_water_kg[j];
    const Eigen::VectorXd back = (F / nw[j]) * r.content[j].totals;  // what pore j received
    unscaled += back;
    expected += (nw[j] - F) * back / F;
  }
  EXPECT_LT((unscaled - before).lpNorm<Eigen::Infinity>(), 1e-15 * before.lpNorm<Eigen::Infinity>());
  EXPECT_LT((r.solute_change_mol - expected).lpNorm<Eigen::Infinity>(), 1e-15);
  EXPECT_LE(std::fabs(r.solute_change_mol[1]), cmax * r.gross_exchange_kg);
  // Compositions per kg: the split carries old 0's, C the mixture (4e-3 + 2e-3) / (0.5 + 0.8).
  EXPECT_NEAR(r.content[0].totals[1] / nw[0], 1e-3, 1e-18);
  EXPECT_NEAR(r.content[1].totals[1] / nw[1], 1e-3, 1e-18);
  EXPECT_NEAR(r.content[2].totals[1] / nw[2], 6e-3 / 1.3, 1e-18);
  EXPECT_NEAR(r.water_change_kg, (0.3 + 0.9 + 1.2) - (1.0 + 0.5 + 0.8), 1e-15);
}

TEST(Remap, InconsistentSizesAreAnError) {
  const std::vector<PoreContent> old{content(1e-3, 2e-2, 55.5, 0.0)};
  EXPECT_THROW(remap_solutions(old, {1.0}, {0, 0}, {0}, {1.0}), rd::ModelError);
}
