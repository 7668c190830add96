// Checkpoints of the DEM engine: a run resumed from a checkpoint equals the uninterrupted run bit
// for bit (positions, velocities, spins, bond forces and moments, contact history, walls, servo
// state, events), through neighbour rebuilds and bond breaks on both sides of the checkpoint; a
// damaged buffer is refused with the field it failed at.
#include <gtest/gtest.h>

#include <omp.h>

#include <algorithm>
#include <cstring>
#include <random>

#include "common/error.hpp"
#include "dem/boundary.hpp"
#include "dem/checkpoint.hpp"
#include "dem/compression.hpp"
#include "dem/neighbor.hpp"
#include "../test_util.hpp"

using namespace rd;
using dem::DemEngine;

namespace {

dem::DemParams params() {
  dem::DemParams p;
  p.density_scaling = 100.0;
  p.bond.sigma_c = p.bond.tau_c = 4e6;  // weak: bonds break during the loading
  p.bond.strength_cv = 0.3;
  std::visit([](auto& l) { l.mu_roll = 0.05; }, p.contact);  // rolling history is carried too
  p.track_orientation = true;                                  // and the orientations
  p.parallel_min_items = 0;                                    // every loop on the team
  return p;
}

/// A small bonded cylinder under servo confinement with the top platen driven down.
DemEngine loaded_sample() {
  DemEngine e(params());
  std::mt19937_64 rng(11);
  dem::SampleSpec s = test::small_cylinder(0.4e-3, 0.6e-3, 2, 6);
  dem::build_sample(e, s, rng);
  e.install_bonds(rng);
  dem::set_lateral(e, dem::WallMode::servo, 1e6);
  const auto top = static_cast<std::size_t>(e.wall_with_role(dem::WallRole::top));
  e.set_wall_control(top, {dem::WallMode::velocity, 0.0, 0.05});
  return e;
}

void expect_same_state(const DemEngine& a, const DemEngine& b) {
  // The byte images cover every field of the state; equal images mean a bit-identical state.
  const std::vector<char> ca = a.checkpoint(), cb = b.checkpoint();
  ASSERT_EQ(ca.size(), cb.size());
  EXPECT_EQ(std::memcmp(ca.data(), cb.data(), ca.size()), 0);
  // And the fields a user reads, directly (so a field missing from the image still fails here).
  EXPECT_EQ(a.time(), b.time());
  EXPECT_EQ(a.steps(), b.steps());
  EXPECT_TRUE(a.particles().x == b.particles().x);
  EXPECT_TRUE(a.particles().v == b.particles().v);
  EXPECT_TRUE(a.particles().omega == b.particles().omega);
  EXPECT_TRUE(a.particles().q == b.particles().q);
  EXPECT_TRUE(a.bonds().fn == b.bonds().fn);
  EXPECT_TRUE(a.bonds().fs == b.bonds().fs);
  EXPECT_TRUE(a.bonds().mb == b.bonds().mb);
  EXPECT_EQ(a.events().size(), b.events().size());
  ASSERT_EQ(a.walls().size(), b.walls().size());
  for (std::size_t w = 0; w < a.walls().size(); ++w) {
    EXPECT_EQ(a.walls()[w].point, b.walls()[w].point);
    EXPECT_EQ(a.walls()[w].stress, b.walls()[w].stress);
  }
  const dem::CylinderWall* ca_cyl = a.cylinder();
  const dem::CylinderWall* cb_cyl = b.cylinder();
  ASSERT_TRUE(ca_cyl != nullptr && cb_cyl != nullptr);
  EXPECT_EQ(ca_cyl->radius, cb_cyl->radius);
  EXPECT_EQ(a.neighbor_rebuilds(), b.neighbor_rebuilds());
}

TEST(Checkpoint, ResumedRunEqualsTheUninterruptedRunBitForBit) {
  DemEngine straight = loaded_sample();
  straight.run(1500);
  const std::vector<char> bytes = straight.checkpoint();
  const std::size_t broken_before = straight.events().size();
  const long rebuilds_before = straight.neighbor_rebuilds();
  straight.run(1500);
  ASSERT_GT(straight.events().size(), broken_before) << "bonds must break after the checkpoint";
  ASSERT_GT(straight.neighbor_rebuilds(), rebuilds_before) << "the lists must be rebuilt after the checkpoint";

  DemEngine resumed(dem::DemParams{});  // other parameters: the checkpoint brings its own
  resumed.restore(bytes);
  resumed.run(1500);
  expect_same_state(straight, resumed);
}

TEST(Checkpoint, StaleForcesOfLostContactsInAnImageAreDropped) {
  // The gather adds every neighbour entry, so an entry not in contact must hold zero force and
  // torque. Images written before 2026-12-18 (same format) kept a lost contact's last force there:
  // reading one must clear it, or the resumed run would feel forces of contacts that are gone.
  DemEngine a = loaded_sample();
  a.run(800);
  dem::DemState s = dem::read_checkpoint(a.checkpoint());
  std::size_t stale = 0;
  for (std::size_t e = 0; e < s.pairs.touch.size(); ++e)
    if (!s.pairs.touch[e]) {
      s.pairs.pf.col(static_cast<Eigen::Index>(e)) = Eigen::Vector3d(1e-3, -2e-3, 3e-3);  // N
      if (const std::int32_t r = s.pairs.nl.rev_pos[e]; r >= 0) {
        s.pairs.xf.col(r) = Eigen::Vector3d(1e-3, -2e-3, 3e-3);    // N
        s.pairs.xtj.col(r) = Eigen::Vector3d(1e-9, 1e-9, -1e-9);   // N m
      }
      ++stale;
    }
  ASSERT_GT(stale, 0u) << "the sample must have neighbour entries not in contact";
  DemEngine b(dem::DemParams{});
  b.restore(dem::write_checkpoint(s));
  a.run(300);
  b.run(300);
  expect_same_state(a, b);
}

TEST(Checkpoint, RoundTripIsExactAndRelaxAfterResumeMatches) {
  DemEngine a = loaded_sample();
  a.run(500);
  const auto bytes = a.checkpoint();
  DemEngine b(dem::DemParams{});
  b.restore(bytes);
  EXPECT_EQ(b.checkpoint(), bytes);
  dem::RelaxCriterion crit;
  crit.max_steps = 2000;
  const auto ra = a.relax(crit), rb = b.relax(crit);
  EXPECT_EQ(ra.steps, rb.steps);
  expect_same_state(a, b);
}

TEST(Checkpoint, DamagedBuffersAreRefusedWithTheField) {
  DemEngine a = loaded_sample();
  a.run(10);
  const auto bytes = a.checkpoint();
  DemEngine b(dem::DemParams{});
  auto message = [&](std::vector<char> buf) {
    try {
      b.restore(buf);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  const std::string truncated = message(std::vector<char>(bytes.begin(), bytes.begin() + static_cast<long>(bytes.size() / 2)));
  EXPECT_NE(truncated.find("checkpoint field"), std::string::npos) << truncated;
  EXPECT_NE(truncated.find("with --overwrite"), std::string::npos) << truncated;
  auto with_byte = [&](std::size_t k, char c) {
    std::string img(bytes.begin(), bytes.end());
    img.replace(k, 1, 1, c);
    return std::vector<char>(img.begin(), img.end());
  };
  EXPECT_NE(message(with_byte(0, 'X')).find("not a reactdem DEM checkpoint"), std::string::npos);
  const std::string version = message(with_byte(8, 99));
  EXPECT_NE(version.find("format 99"), std::string::npos) << version;
  std::vector<char> trailing = bytes;
  trailing.push_back(0);
  EXPECT_NE(message(trailing).find("follow the end"), std::string::npos);
  // Parked pair loads that do not match the list (rev_pos beyond the crossing entries).
  dem::DemState bad = dem::read_checkpoint(bytes);
  ASSERT_FALSE(bad.pairs.nl.rev_pos.empty());
  bad.pairs.nl.rev_pos[0] = static_cast<std::int32_t>(bad.pairs.nl.cross_entries()) + 5;
  const std::string parked = message(dem::write_checkpoint(bad));
  EXPECT_NE(parked.find("checkpoint field 'pairs.xf'"), std::string::npos) << parked;
  EXPECT_NE(parked.find("parked pair loads do not match the neighbour list"), std::string::npos) << parked;
  // The engine that refused a buffer keeps its state.
  b.restore(bytes);
  EXPECT_EQ(b.checkpoint(), bytes);
}

/// 26^3 = 17,576 spheres (radii 47.5-52.5 um) on a lattice of 99.9 um between six fixed walls: the
/// overlaps push the lattice apart, so contacts form, load and are lost. Above
/// dem::kPairBlocksMinGrains: the pair loop runs in pair blocks.
DemEngine pressed_lattice(const dem::DemParams& base = dem::DemParams{}) {
  dem::DemParams p = base;
  p.parallel_min_items = 0;
  p.local_damping = 0.0;
  DemEngine e(p);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> jitter(-1.0, 1.0);
  const int m = 26;
  const double a = 99.9e-6, r0 = 50e-6;
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j)
      for (int k = 0; k < m; ++k)
        e.add_particle(Eigen::Vector3d(a * (i + 0.5 + 0.02 * jitter(rng)), a * (j + 0.5 + 0.02 * jitter(rng)), a * (k + 0.5)),
                       r0 * (1.0 + 0.05 * jitter(rng)));
  const double L = a * m;
  auto wall = [&](dem::WallRole role, Eigen::Vector3d pt, Eigen::Vector3d n) {
    dem::PlanarWall w;
    w.role = role;
    w.point = pt;
    w.normal = n;
    e.add_wall(w);
  };
  wall(dem::WallRole::x_low, Eigen::Vector3d::Zero(), {1, 0, 0});
  wall(dem::WallRole::x_high, Eigen::Vector3d(L, 0, 0), {-1, 0, 0});
  wall(dem::WallRole::y_low, Eigen::Vector3d::Zero(), {0, 1, 0});
  wall(dem::WallRole::y_high, Eigen::Vector3d(0, L, 0), {0, -1, 0});
  wall(dem::WallRole::bottom, Eigen::Vector3d::Zero(), {0, 0, 1});
  wall(dem::WallRole::top, Eigen::Vector3d(0, 0, L), {0, 0, -1});
  return e;
}

/// The engine make() returns, run `steps` on 1, 2 and 3 threads: the three checkpoints.
template <class Make>
std::vector<std::vector<char>> images_on_1_2_3_threads(const Make& make, long steps) {
  const int saved = omp_get_max_threads();
  std::vector<std::vector<char>> images;
  for (int threads : {1, 2, 3}) {
    omp_set_num_threads(threads);
    DemEngine e = make();
    e.run(steps);
    images.push_back(e.checkpoint());
  }
  omp_set_num_threads(saved);
  return images;
}

/// make() run `first` steps, checkpointed, restored into a fresh engine and run `rest` more equals
/// the uninterrupted run, whose image is `want`; `between` acts on both at the checkpoint.
template <class Make, class Between = void (*)(DemEngine&)>
void expect_resume_matches(const Make& make, long first, long rest, const std::vector<char>& want,
                           Between between = [](DemEngine&) {}) {
  DemEngine straight = make();
  straight.run(first);
  const std::vector<char> half = straight.checkpoint();
  between(straight);
  straight.run(rest);
  DemEngine resumed(dem::DemParams{});
  resumed.restore(half);
  between(resumed);
  resumed.run(rest);
  EXPECT_EQ(resumed.checkpoint(), straight.checkpoint());
  EXPECT_EQ(straight.checkpoint(), want);
}

// From kPairBlocksMinGrains (4,096 grains) the pair loop adds the loads within a pair block at
// once and parks those across blocks (docs/dem.md, "Pair blocks"): the state is the same bits on
// 1, 2 and 3 threads, and a run resumed from a checkpoint equals the uninterrupted one.
TEST(Checkpoint, PairBlocksGiveTheSameBitsOnAnyThreadCountAndAfterAResume) {
  const std::vector<std::vector<char>> images = images_on_1_2_3_threads([] { return pressed_lattice(); }, 150);
  const dem::DemState st = dem::read_checkpoint(images[0]);
  ASSERT_EQ(st.pairs.nl.block_shift, 12);  // 17,576 / 4 -> blocks of 4,096
  ASSERT_GT(st.pairs.nl.cross_entries(), 0u);
  ASSERT_LT(st.pairs.nl.cross_entries(), st.pairs.nl.entries());
  std::size_t touching = 0;
  for (const std::uint8_t t : st.pairs.touch) touching += t;
  ASSERT_GT(touching, 17576u);  // the lattice is pressed: most neighbours touch
  EXPECT_EQ(images[1], images[0]) << "2 threads";
  EXPECT_EQ(images[2], images[0]) << "3 threads";
  expect_resume_matches([] { return pressed_lattice(); }, 80, 70, images[0]);
}

// With pair blocks a bond whose ends share a block adds its loads in the bond loop, on the block's
// thread; the others are gathered (bond_forces.cpp). The pressed lattice with its touching pairs
// bonded, weak enough that some bonds break (swap-and-pop) and the slots are re-sorted at the list
// rebuilds: the same bits on 1, 2 and 3 threads, and after a resume.
TEST(Checkpoint, BondsWithinPairBlocksGiveTheSameBitsOnAnyThreadCountAndAfterAResume) {
  dem::DemParams p;
  p.bond.sigma_c = p.bond.tau_c = 5e7;  // Pa: 3.9 % of the bonds break in the 150 steps (at 20 MPa, 93 %)
  const auto bonded = [&] {
    DemEngine e = pressed_lattice(p);
    std::mt19937_64 rng(9);
    e.install_bonds(rng);
    return e;
  };
  const std::vector<std::vector<char>> images = images_on_1_2_3_threads(bonded, 150);
  const std::size_t installed = bonded().bonds().size();
  const dem::DemState st = dem::read_checkpoint(images[0]);
  ASSERT_GT(installed, 17576u);
  EXPECT_LT(st.b.size(), installed) << "no bond broke";
  EXPECT_GT(st.b.size(), installed / 2);
  ASSERT_EQ(st.pairs.nl.block_shift, 12);
  EXPECT_EQ(images[1], images[0]) << "2 threads";
  EXPECT_EQ(images[2], images[0]) << "3 threads";
  expect_resume_matches(bonded, 80, 70, images[0]);
  // Bonds dissolved at once after the restore: the removals read the store's grouping off the
  // state (it is not stored), so they move the same slots as in the uninterrupted run.
  const auto dissolve = [](DemEngine& e) {
    std::vector<std::int64_t> ids;
    for (std::size_t k = 0; k < e.bonds().size(); k += 97) ids.push_back(e.bonds().id[k]);
    EXPECT_EQ(e.set_bond_radii(ids, std::vector<double>(ids.size(), 0.0)), ids.size());
  };
  DemEngine whole = bonded();
  whole.run(80);
  dissolve(whole);
  whole.run(70);
  expect_resume_matches(bonded, 80, 70, whole.checkpoint(), dissolve);
}

// Newton's third law per bond, within and across pair blocks: on a bonded lattice without touching
// pairs or walls, shaken, each particle's force after a step is its weight plus the loads of its
// bonds (engine.bond_forces(): +f on j, -f on i), each bond counted once at both ends, whichever
// loop applied it. Summed here in another order, so equal to the rounding of ~12 terms (1e-12 of
// the largest bond force; a missing or doubled bond is off by a whole bond force).
TEST(Checkpoint, EveryBondLoadsBothEndsOnceWithinAndAcrossPairBlocks) {
  dem::DemParams p;
  p.parallel_min_items = 0;
  p.local_damping = 0.0;
  p.gravity = Eigen::Vector3d(0.0, 0.0, -9.81);
  DemEngine e(p);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int m = 26;
  const double a = 100.5e-6, r0 = 50e-6;  // gaps 0.5 um +- 0.2 um: bonded (< 2.5 um), not touching
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j)
      for (int k = 0; k < m; ++k) e.add_particle(Eigen::Vector3d(a * (i + 0.5), a * (j + 0.5), a * (k + 0.5)), r0 * (1.0 + 0.002 * u(rng)));
  e.install_bonds(rng);
  ASSERT_EQ(e.bonds().size(), static_cast<std::size_t>(3 * m * m * (m - 1)));
  for (std::size_t i = 0; i < e.particles().size(); ++i) e.set_velocity(i, Eigen::Vector3d(u(rng), u(rng), u(rng)) * 1e-3);
  const int saved = omp_get_max_threads();
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    e.run(3);
    const auto& P = e.particles();
    const auto& B = e.bonds();
    const Eigen::Matrix3Xd& bf = e.bond_forces();
    Eigen::Matrix3Xd want(3, static_cast<Eigen::Index>(P.size()));
    for (std::size_t i = 0; i < P.size(); ++i) want.col(static_cast<Eigen::Index>(i)) = P.mass[static_cast<Eigen::Index>(i)] * p.gravity;
    double fmax = 0.0;
    for (std::size_t k = 0; k < B.size(); ++k) {
      const Eigen::Vector3d f = bf.col(static_cast<Eigen::Index>(k));
      want.col(B.i[k]) -= f;
      want.col(B.j[k]) += f;
      fmax = std::max(fmax, f.norm());
    }
    ASSERT_GT(fmax, 0.0);
    EXPECT_LT((P.f.leftCols(want.cols()) - want).cwiseAbs().maxCoeff(), 1e-12 * fmax) << threads << " threads";
  }
  omp_set_num_threads(saved);
  // Both kinds were there: the state has pair blocks, so bonds within them and across them.
  const dem::DemState st = dem::read_checkpoint(e.checkpoint());
  ASSERT_EQ(st.pairs.nl.block_shift, 12);
  std::size_t across = 0;
  for (std::size_t k = 0; k < st.b.size(); ++k) across += dem::crosses_blocks(st.b.i[k], st.b.j[k], 12);
  EXPECT_GT(across, 0u);
  EXPECT_LT(across, st.b.size() / 2);
}

}  // namespace

// The compression test in chunks (dem/compression.hpp): stopped after consolidation and again in
// the loading, its state saved with the engine's and loaded into fresh objects, it ends where the
// uninterrupted test does, row for row; and a saved test of another specification is refused.
TEST(Checkpoint, CompressionTestResumedMidwayEqualsTheWholeTest) {
  dem::CompressionSpec spec;
  spec.confining_stress = 1e6;
  spec.strain_rate = 20.0;
  spec.strain_limit = 0.006;
  spec.history_interval = 100;
  spec.consolidation_tolerance = 1e-3;  // a few chunks of consolidation
  const DemEngine base = [] {
    DemEngine e(params());
    std::mt19937_64 rng(11);
    dem::build_sample(e, test::small_cylinder(0.4e-3, 0.6e-3, 2, 6), rng);
    e.install_bonds(rng);
    return e;
  }();
  DemEngine whole = base;
  const dem::CompressionResult full = dem::run_compression(whole, spec);
  ASSERT_GT(full.rows.size(), 10u);

  DemEngine e = base;
  dem::CompressionTest t(spec);
  std::vector<char> engine_bytes, test_bytes;
  int chunks = 0;
  for (const int stop_at : {2, 10}) {  // after one consolidation chunk, then in the loading
    while (chunks < stop_at && t.advance(e)) ++chunks;
    if (stop_at == 2) {
      EXPECT_FALSE(t.loading()) << "the first stop must fall in the consolidation";
    }
    engine_bytes = e.checkpoint();
    test_bytes = t.save();
    DemEngine fresh(dem::DemParams{});
    fresh.restore(engine_bytes);
    dem::CompressionTest again(spec);
    again.load(test_bytes);
    e = std::move(fresh);
    t = std::move(again);
  }
  EXPECT_TRUE(t.loading()) << "the second stop must fall in the loading";
  while (t.advance(e)) {
  }
  const dem::CompressionResult& r = t.result();
  ASSERT_EQ(r.rows.size(), full.rows.size());
  EXPECT_EQ(std::memcmp(r.rows.data(), full.rows.data(), r.rows.size() * sizeof(dem::CompressionRow)), 0);
  EXPECT_EQ(r.consolidation_steps, full.consolidation_steps);
  EXPECT_EQ(r.max_confining_error_to_peak, full.max_confining_error_to_peak);
  expect_same_state(whole, e);

  dem::CompressionSpec other = spec;
  other.strain_rate = 10.0;
  dem::CompressionTest wrong(other);
  try {
    wrong.load(test_bytes);
    FAIL() << "a test of another specification was loaded";
  } catch (const InputError& err) {
    EXPECT_NE(std::string(err.what()).find("another specification"), std::string::npos) << err.what();
  }
  const std::vector<char> cut(test_bytes.begin(), test_bytes.begin() + static_cast<long>(test_bytes.size() / 2));
  EXPECT_THROW(dem::CompressionTest(spec).load(cut), InputError);
}

// Issue 12: the sample build checkpoints midway. A build advanced in uneven chunks, saved (engine
// checkpoint and builder state) and restored into fresh objects every few chunks, ends bit for bit
// where the uninterrupted build_sample ends, on both seating paths (servo consolidation, and the
// radius-multiplier bisection in a fixed container).
TEST(Checkpoint, SampleBuildResumedMidwayEqualsTheWholeBuild) {
  for (const bool by_radius : {false, true}) {
    SCOPED_TRACE(by_radius ? "seat_by_radius" : "servo consolidation");
    dem::SampleSpec spec = test::small_cylinder(0.4e-3, 0.6e-3, 2, 6);
    spec.seat_by_radius = by_radius;
    DemEngine whole(params());
    std::mt19937_64 rng_whole(5);
    const dem::BuildReport full = dem::build_sample(whole, spec, rng_whole);

    DemEngine e(params());
    std::mt19937_64 rng(5);
    dem::SampleBuilder b(spec, e.params().contact);
    b.start(e, rng);
    int chunks = 0, restores = 0;
    std::vector<std::string> stages;
    while (!b.advance(e, 137 + 40 * (chunks % 5), [&](const std::string& s, double) { stages.push_back(s); })) {
      if (++chunks % 3 != 0) continue;
      const std::vector<char> engine_bytes = e.checkpoint(), build_bytes = b.save();
      DemEngine fresh(params());
      dem::SampleBuilder again(spec, fresh.params().contact);
      fresh.restore(engine_bytes);
      again.load(build_bytes);
      e = std::move(fresh);
      b = std::move(again);
      ++restores;
    }
    EXPECT_GT(restores, 5) << "the build must be cut several times";
    EXPECT_EQ(stages.back(), by_radius ? "seating" : "consolidation");
    expect_same_state(whole, e);
    EXPECT_EQ(b.report().steps, full.steps);
    EXPECT_EQ(b.report().porosity_packed, full.porosity_packed);
    EXPECT_EQ(b.report().porosity_consolidated, full.porosity_consolidated);
    EXPECT_EQ(b.report().unconverged_relaxes, full.unconverged_relaxes);
    EXPECT_EQ(b.report().consolidated, full.consolidated);
    EXPECT_EQ(rng(), rng_whole());  // the build draws only at its start: the bonds see the same stream
  }
  // A damaged or foreign state is refused with the field.
  dem::SampleSpec spec = test::small_cylinder(0.4e-3, 0.6e-3, 2, 6);
  DemEngine e(params());
  std::mt19937_64 rng(5);
  dem::SampleBuilder b(spec, e.params().contact);
  b.start(e, rng);
  b.advance(e, 100);
  const std::vector<char> bytes = b.save();
  const std::vector<char> cut(bytes.begin(), bytes.begin() + static_cast<long>(bytes.size() / 2));
  try {
    dem::SampleBuilder(spec, e.params().contact).load(cut);
    FAIL() << "a truncated build state was loaded";
  } catch (const InputError& err) {
    EXPECT_NE(std::string(err.what()).find("build."), std::string::npos) << err.what();
  }
  EXPECT_THROW(dem::SampleBuilder(spec, e.params().contact).load(e.checkpoint()), InputError);
}
