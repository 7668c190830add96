// reactdem DEM: the loop over the parallel bonds (the law is parallel_bond.cpp), the bonds by pair
// block and the particle -> bonds index the gather uses, and the removal of bonds (swap-and-pop,
// stable ids kept). With pair blocks (neighbor.hpp) a bond within one block adds its loads to both
// particles in the loop, on the block's thread after the block's pair loads, in ascending bond
// slot; a bond across blocks (every bond, below kPairBlocksMinGrains) leaves them in BondResults
// for the gather (gather.hpp). Blocks depend on N alone, so the sums and their order do not depend
// on the thread count.
#include <algorithm>

#include "common/buckets.hpp"
#include "dem/neighbor.hpp"
#include "dem/parallel.hpp"
#include "dem/parallel_bond.hpp"
#include "dem/rooms.hpp"
#include "dem/simd.hpp"

namespace rd::dem {

namespace {

/// The group of bond k: the pair block q of both its ends, or nq where they lie in two blocks
/// (every bond, without blocks).
inline std::size_t bond_group(const BondStore& b, std::size_t k, int sh, std::size_t nq) {
  return crosses_blocks(b.i[k], b.j[k], sh) ? nq : static_cast<std::size_t>(b.i[k] >> sh);
}

inline std::size_t block_count(const DemState& s, int sh) {
  return sh < 0 ? 0 : ((s.p.size() + (std::size_t{1} << sh) - 1) >> sh);
}

/// BondResults::group_start read off the store: the groups' starts if the store is grouped in
/// ascending group order, else empty.
std::vector<std::int32_t> scan_groups(const DemState& s) {
  const int sh = s.pairs.nl.block_shift;
  const std::size_t nq = block_count(s, sh), nb = s.b.size();
  std::vector<std::int32_t> start(nq + 2, 0);
  std::size_t g = 0;
  for (std::size_t k = 0; k < nb; ++k) {
    const std::size_t q = bond_group(s.b, k, sh, nq);
    if (q < g) return {};
    while (g < q) start[++g] = static_cast<std::int32_t>(k);
  }
  while (g < nq + 1) start[++g] = static_cast<std::int32_t>(nb);
  return start;
}

}  // namespace

void rebuild_bond_index(DemState& s) {
  const std::size_t n = s.p.size(), nb = s.b.size();
  const BondStore& b = s.b;
  BondResults& r = s.bres;
  const int sh = s.pairs.nl.block_shift;
  // The store grouped by pair block (group q: the bonds with both ends in block q; group nq: those
  // across blocks, every bond without blocks), so each block's bonds are consecutive slots and
  // load as packs. A store out of that order is regrouped by the stable counting sort of
  // common/buckets.hpp: a grouped store stays as it is (a restored state groups to the same
  // slots); without blocks nothing moves.
  r.group_start = scan_groups(s);
  if (r.group_start.empty()) {
    const std::size_t nq = block_count(s, sh);
    const Buckets by = bucket_items(nb, nq + 1, [&](std::size_t k) { return bond_group(b, k, sh, nq); });
    s.b.permute(std::vector<std::size_t>(by.item.begin(), by.item.end()));
    for (std::size_t k = 0; k < nb; ++k) s.ids.slot_of_bid[static_cast<std::size_t>(b.id[k])] = static_cast<std::int64_t>(k);
    r.group_start = by.offset;
  }
  r.groups_current = true;
  const std::vector<std::int32_t>& g = r.group_start;
  const std::size_t nq = g.size() - 2;
  // The bonds across blocks, slots g[nq] .. nb, in ascending slot: fixed gather order. Item 2c is
  // their c-th bond's end i (code ~k), item 2c + 1 its end j (code k).
  const std::int32_t c0 = g[nq];
  Buckets ends = bucket_items(2 * (nb - static_cast<std::size_t>(c0)), n, [&](std::size_t e) {
    const std::size_t k = static_cast<std::size_t>(c0) + e / 2;
    return e % 2 == 0 ? b.i[k] : b.j[k];
  });
  r.pb_offset = std::move(ends.offset);
  r.pb_list = std::move(ends.item);
  for (std::int32_t& code : r.pb_list) {
    const std::int32_t k = c0 + code / 2;
    code = code % 2 == 0 ? ~k : k;
  }
  // Every bond's results are written by the next bond loop before anything reads them: resized,
  // not cleared (a shrink keeps the allocation's start; a break step rebuilds this index).
  const auto cols = static_cast<Eigen::Index>(nb);
  r.f.conservativeResize(3, cols);
  r.ti.conservativeResize(3, cols);
  r.tj.conservativeResize(3, cols);
  r.brk.assign(nb, 0);
  r.dirty = false;
}

namespace {

// The bonds in slots first .. first + nl - 1 in packs of kLanes (simd.hpp), pack q holding slots
// first + kLanes q .. first + kLanes q + kLanes - 1 (the last pack repeats the last bond, whose
// lanes write the same values), so the grouping does not depend on the thread count. Each lane
// computes what the scalar law computes (same bits). Every bond's results go to BondResults (f,
// ti, tj, brk); `Direct`: the bonds lie within the calling thread's pair blocks, and each intact
// one also adds its loads to both particles' sums, lane by lane in slot order (after the block's
// pair loads).
template <bool Direct>
[[gnu::always_inline]] inline void bonds_on_packs(DemState& s, const ParallelBondLaw& law, std::int64_t first,
                                                  std::int64_t q0, std::int64_t q1, std::int64_t nl) {
  const double dt = s.clock.dt;
  BondStore& b = s.b;
  BondResults& r = s.bres;
  ParticleStore& p = s.p;
  for (std::int64_t q = q0; q < q1; ++q) {
    Eigen::Index k[kLanes];
    BondKinematicsT<Pack> kin;
    BondStoredT<Pack> st;
    Pack R, sigma_c, tau_c;
    const std::int64_t valid = std::min<std::int64_t>(kLanes, nl - kLanes * q);
    std::int32_t ends_a[kLanes], ends_b[kLanes];
    for (int l = 0; l < kLanes; ++l) {
      k[l] = static_cast<Eigen::Index>(first + kLanes * q + (l < valid ? l : valid - 1));
      ends_a[l] = b.i[static_cast<std::size_t>(k[l])];
      ends_b[l] = b.j[static_cast<std::size_t>(k[l])];
    }
    // A full pack is four consecutive slots: its per-bond arrays load as packs (simd.hpp). The
    // last pack, if short, loads lane by lane. Either way the same values.
    const bool full = valid == kLanes;
    const Eigen::Index k0 = k[0];
    if (full) {
      st.fn = load_pack(b.fn.data() + k0);
      st.mt = load_pack(b.mt.data() + k0);
      st.fs = load_vec3_pack(b.fs.data() + 3 * k0);
      st.mb = load_vec3_pack(b.mb.data() + 3 * k0);
      st.n_prev = load_vec3_pack(b.n_prev.data() + 3 * k0);
      R = load_pack(b.radius.data() + k0);
      sigma_c = load_pack(b.sigma_c.data() + k0);
      tau_c = load_pack(b.tau_c.data() + k0);
    } else {
      for (int l = 0; l < kLanes; ++l) {
        st.fn[l] = b.fn[k[l]];
        st.mt[l] = b.mt[k[l]];
        set_lane(st.fs, l, b.fs.col(k[l]));
        set_lane(st.mb, l, b.mb.col(k[l]));
        set_lane(st.n_prev, l, b.n_prev.col(k[l]));
        R[l] = b.radius[k[l]];
        sigma_c[l] = b.sigma_c[k[l]];
        tau_c[l] = b.tau_c[k[l]];
      }
    }
    {  // the two ends' motion from the motion rows (simd.hpp)
      const MotionPack ma = gather_motion(s.motion_rows.data(), ends_a);
      const MotionPack mb = gather_motion(s.motion_rows.data(), ends_b);
      kin.xa = ma.x, kin.va = ma.v, kin.wa = ma.w, kin.Ra = ma.r;
      kin.xb = mb.x, kin.vb = mb.v, kin.wb = mb.w, kin.Rb = mb.r;
    }
    const BondLoadT<Pack> load = law.advance(st, kin, R, dt);
    const auto holds = ParallelBondLaw::surely_holds(st.fn, st.fs, st.mt, st.mb, R, sigma_c, tau_c);
    bool all_hold = !any(holds == 0);
    if (full) {
      store_pack(b.fn.data() + k0, st.fn);
      store_pack(b.mt.data() + k0, st.mt);
      store_vec3_pack(b.fs.data() + 3 * k0, st.fs);
      store_vec3_pack(b.mb.data() + 3 * k0, st.mb);
      store_vec3_pack(b.n_prev.data() + 3 * k0, st.n_prev);
    }
    if (full && all_hold) {  // every bond of the pack holds: its loads as packs
      for (int l = 0; l < kLanes; ++l) r.brk[static_cast<std::size_t>(k0 + l)] = 0;
      store_vec3_pack(r.f.data() + 3 * k0, load.force_b);
      store_vec3_pack(r.ti.data() + 3 * k0, load.torque_a);
      store_vec3_pack(r.tj.data() + 3 * k0, load.torque_b);
    } else {
      for (int l = 0; l < kLanes; ++l) {
        const Eigen::Index kl = k[l];
        if (!full) {
          b.fn[kl] = st.fn[l];
          b.mt[kl] = st.mt[l];
          b.fs.col(kl) = lane(st.fs, l);
          b.mb.col(kl) = lane(st.mb, l);
          b.n_prev.col(kl) = lane(st.n_prev, l);
        }
        // P&C 2004 eqs. (12)-(13) on the updated loads; a broken bond carries nothing this step
        // (it is removed after the step).
        const std::uint8_t brk = holds[l] ? 0
                                          : ParallelBondLaw::break_mode(st.fn[l], lane(st.fs, l), st.mt[l], lane(st.mb, l), R[l],
                                                                        sigma_c[l], tau_c[l]);
        r.brk[static_cast<std::size_t>(kl)] = brk;
        if (brk) {
          r.f.col(kl).setZero();
          r.ti.col(kl).setZero();
          r.tj.col(kl).setZero();
          if (l < valid) all_hold = false;
        } else {
          r.f.col(kl) = lane(load.force_b, l);
          r.ti.col(kl) = lane(load.torque_a, l);
          r.tj.col(kl) = lane(load.torque_b, l);
        }
      }
    }
    if constexpr (Direct) {
      for (int l = 0; l < valid; ++l) {
        if (!all_hold && r.brk[static_cast<std::size_t>(k[l])]) continue;
        const Eigen::Vector3d F = lane(load.force_b, l);
        p.f.col(ends_a[l]) -= F;
        p.torque.col(ends_a[l]) += lane(load.torque_a, l);
        p.f.col(ends_b[l]) += F;
        p.torque.col(ends_b[l]) += lane(load.torque_b, l);
      }
    }
  }
}

[[gnu::always_inline]] inline void bond_forces_impl(DemState& s) {
  if (s.b.size() == 0) return;
  const ParallelBondLaw law(s.params.bond);
  const std::vector<std::int32_t>& g = s.bres.group_start;  // grouped by rebuild_bond_index
  const std::size_t nq = g.size() - 2;
  const int sh = s.pairs.nl.block_shift;  // the groups' blocks (rebuilt with the list)
  if (sh >= 0) {  // the bonds within the calling thread's blocks (the pair loop's split)
    const auto n = static_cast<std::int64_t>(s.p.size());
    const auto [lo, hi] = team_share(n, s.pairs.nl.offset, sh);
    const std::size_t q_lo = lo == n ? nq : static_cast<std::size_t>(lo) >> sh;  // lo, hi: block starts, or n
    const std::size_t q_hi = hi == n ? nq : static_cast<std::size_t>(hi) >> sh;
    const std::int64_t nl = g[q_hi] - g[q_lo];
    if (nl > 0) bonds_on_packs<true>(s, law, g[q_lo], 0, (nl + kLanes - 1) / kLanes, nl);
  }
  // The bonds across blocks, shared out by packs (their loads are gathered per particle). The
  // loop is team_for_nowait's, written out: a lambda's body would be compiled once, for the
  // baseline, and not in the AVX2 copy of this function.
  const std::int64_t c0 = g[nq], nc = static_cast<std::int64_t>(s.b.size()) - c0;
  const std::int64_t npack = (nc + kLanes - 1) / kLanes;
#pragma omp for schedule(static) nowait
  for (std::int64_t q = 0; q < npack; ++q) bonds_on_packs<false>(s, law, c0, q, q + 1, nc);
}

void bond_forces_baseline(DemState& s) { bond_forces_impl(s); }
REACTDEM_TARGET_AVX2 void bond_forces_avx2(DemState& s) { bond_forces_impl(s); }

}  // namespace

void bond_forces(DemState& s) {
  // As the pair loop (pair_forces.cpp): AVX2 without FMA where the CPU has it, same bits.
  static const bool avx2 = cpu_has_avx2();
  if (avx2) bond_forces_avx2(s);
  else bond_forces_baseline(s);
}

void remove_bond(DemState& s, std::size_t b, BreakCause cause) {
  BondStore& B = s.b;
  BondResults& r = s.bres;
  const auto a = static_cast<Eigen::Index>(B.i[b]), c = static_cast<Eigen::Index>(B.j[b]);
  s.events.push_back({B.id[b], s.p.id[static_cast<std::size_t>(a)], s.p.id[static_cast<std::size_t>(c)], s.clock.t,
                      0.5 * (s.p.x.col(a) + s.p.x.col(c)), cause});
  ++s.broken[static_cast<std::size_t>(cause)];
  s.ids.slot_of_bid[static_cast<std::size_t>(B.id[b])] = -1;
  const std::size_t last = B.size() - 1;
  const auto move = [&](std::size_t from, std::size_t to) {
    if (from == to) return;
    B.move_slot(from, to);
    s.ids.slot_of_bid[static_cast<std::size_t>(B.id[to])] = static_cast<std::int64_t>(to);
    if (r.f.cols() > static_cast<Eigen::Index>(from)) {
      const auto f = static_cast<Eigen::Index>(from), t = static_cast<Eigen::Index>(to);
      r.f.col(t) = r.f.col(f);
      r.ti.col(t) = r.ti.col(f);
      r.tj.col(t) = r.tj.col(f);
    }
  };
  if (!r.groups_current) {
    r.group_start = scan_groups(s);
    r.groups_current = true;
  }
  std::vector<std::int32_t>& g = r.group_start;
  if (g.empty()) {
    move(last, b);  // swap-and-pop on a store out of group order
    r.groups_current = false;  // which may now be in order: the next removal reads it off again
  } else {
    // Swap-and-pop group by group, so the store stays grouped: the last bond of b's group fills
    // b's slot, the last of the next group the slot so freed, ..., and the last slot goes. Without
    // blocks there is one group: plain swap-and-pop.
    const auto q = static_cast<std::size_t>(std::upper_bound(g.begin(), g.end(), static_cast<std::int32_t>(b)) - g.begin()) - 1;
    std::size_t hole = b;
    for (std::size_t k = q + 1; k < g.size(); ++k) {
      const auto tail = static_cast<std::size_t>(g[k] - 1);
      move(tail, hole);
      hole = tail;
      --g[k];
    }
  }
  B.resize(last);
  r.dirty = true;
}

}  // namespace rd::dem
