// reactdem DEM: the loop over the parallel bonds (the law is parallel_bond.cpp), the particle ->
// bonds index the gather uses, and the removal of bonds (swap-and-pop, stable ids kept).
#include "common/buckets.hpp"
#include "dem/parallel.hpp"
#include "dem/parallel_bond.hpp"
#include "dem/rooms.hpp"
#include "dem/simd.hpp"

namespace rd::dem {

void rebuild_bond_index(DemState& s) {
  const std::size_t n = s.p.size();
  const BondStore& b = s.b;
  BondResults& r = s.bres;
  // Bonds in ascending bond index: fixed gather order. Item 2k is bond k's end i (code ~k), item
  // 2k + 1 its end j (code k).
  Buckets ends = bucket_items(2 * b.size(), n, [&](std::size_t e) { return e % 2 == 0 ? b.i[e / 2] : b.j[e / 2]; });
  r.pb_offset = std::move(ends.offset);
  r.pb_list = std::move(ends.item);
  for (std::int32_t& code : r.pb_list) code = code % 2 == 0 ? ~(code / 2) : code / 2;
  const auto nb = static_cast<Eigen::Index>(b.size());
  r.f.setZero(3, nb);
  r.ti.setZero(3, nb);
  r.tj.setZero(3, nb);
  r.brk.assign(b.size(), 0);
  r.dirty = false;
}

namespace {

// The bonds in packs of kLanes (simd.hpp), pack q holding bonds kLanes q .. kLanes q + kLanes - 1
// (the last pack repeats the last bond, whose lanes write the same values), so the grouping does
// not depend on the thread count. Each lane computes what the scalar law computes (same bits).
[[gnu::always_inline]] inline void bond_forces_impl(DemState& s) {
  const auto nb = static_cast<std::int64_t>(s.b.size());
  if (nb == 0) return;
  const double dt = s.clock.dt;
  const ParallelBondLaw law(s.params.bond);
  BondStore& b = s.b;
  BondResults& r = s.bres;
  // The loop is team_for_nowait's, written out: a lambda's body would be compiled once, for the
  // baseline, and not in the AVX2 copy of this function.
  const std::int64_t npack = (nb + kLanes - 1) / kLanes;
#pragma omp for schedule(static) nowait
  for (std::int64_t q = 0; q < npack; ++q) {
    Eigen::Index k[kLanes];
    BondKinematicsT<Pack> kin;
    BondStoredT<Pack> st;
    Pack R, sigma_c, tau_c;
    const Eigen::Index k0 = static_cast<Eigen::Index>(kLanes * q);
    // A full pack is four consecutive slots: its per-bond arrays load as packs (simd.hpp). The
    // last pack, if short, loads lane by lane. Either way the same values.
    const bool full = kLanes * q + kLanes <= nb;
    std::int32_t ends_a[kLanes], ends_b[kLanes];
    for (int l = 0; l < kLanes; ++l) {
      const std::int64_t kl = kLanes * q + l;
      k[l] = static_cast<Eigen::Index>(kl < nb ? kl : nb - 1);
      ends_a[l] = b.i[static_cast<std::size_t>(k[l])];
      ends_b[l] = b.j[static_cast<std::size_t>(k[l])];
      if (!full) {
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
    if (full) {
      st.fn = load_pack(b.fn.data() + k0);
      st.mt = load_pack(b.mt.data() + k0);
      st.fs = load_vec3_pack(b.fs.data() + 3 * k0);
      st.mb = load_vec3_pack(b.mb.data() + 3 * k0);
      st.n_prev = load_vec3_pack(b.n_prev.data() + 3 * k0);
      R = load_pack(b.radius.data() + k0);
      sigma_c = load_pack(b.sigma_c.data() + k0);
      tau_c = load_pack(b.tau_c.data() + k0);
    }
    const BondLoadT<Pack> load = law.advance(st, kin, R, dt);
    const auto holds = ParallelBondLaw::surely_holds(st.fn, st.fs, st.mt, st.mb, R, sigma_c, tau_c);
    if (full) {
      store_pack(b.fn.data() + k0, st.fn);
      store_pack(b.mt.data() + k0, st.mt);
      store_vec3_pack(b.fs.data() + 3 * k0, st.fs);
      store_vec3_pack(b.mb.data() + 3 * k0, st.mb);
      store_vec3_pack(b.n_prev.data() + 3 * k0, st.n_prev);
    }
    if (full && !any(holds == 0)) {  // every bond of the pack holds: its loads as packs
      for (int l = 0; l < kLanes; ++l) r.brk[static_cast<std::size_t>(k0 + l)] = 0;
      store_vec3_pack(r.f.data() + 3 * k0, load.force_b);
      store_vec3_pack(r.ti.data() + 3 * k0, load.torque_a);
      store_vec3_pack(r.tj.data() + 3 * k0, load.torque_b);
      continue;
    }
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
      } else {
        r.f.col(kl) = lane(load.force_b, l);
        r.ti.col(kl) = lane(load.torque_a, l);
        r.tj.col(kl) = lane(load.torque_b, l);
      }
    }
  }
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
  const auto k = static_cast<Eigen::Index>(b);
  const auto a = static_cast<Eigen::Index>(B.i[b]), c = static_cast<Eigen::Index>(B.j[b]);
  s.events.push_back({B.id[b], s.p.id[static_cast<std::size_t>(a)], s.p.id[static_cast<std::size_t>(c)], s.clock.t,
                      0.5 * (s.p.x.col(a) + s.p.x.col(c)), cause});
  ++s.broken[static_cast<std::size_t>(cause)];
  s.ids.slot_of_bid[static_cast<std::size_t>(B.id[b])] = -1;
  const std::size_t last = B.size() - 1;
  if (b != last) {
    B.move_slot(last, b);
    s.ids.slot_of_bid[static_cast<std::size_t>(B.id[b])] = static_cast<std::int64_t>(b);
    BondResults& r = s.bres;
    if (r.f.cols() > static_cast<Eigen::Index>(last)) {
      r.f.col(k) = r.f.col(static_cast<Eigen::Index>(last));
      r.ti.col(k) = r.ti.col(static_cast<Eigen::Index>(last));
      r.tj.col(k) = r.tj.col(static_cast<Eigen::Index>(last));
    }
  }
  B.resize(last);
  s.bres.dirty = true;
}

}  // namespace rd::dem
