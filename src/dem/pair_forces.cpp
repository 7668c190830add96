// reactdem DEM: the particle-particle contact loop over the half neighbour list (owner = the
// particle of lower id). Above kPairBlocksMinGrains the slots fall in pair blocks (neighbor.hpp),
// each one thread's (the split of team_share is block-aligned). A touching entry subtracts its
// reaction from the owner's sums and, where the partner lies in the owner's block, adds the load
// to the partner's sums at once, in entry order; a crossing entry (every entry, below the
// threshold) parks the load on the partner in its reverse slot, which the gather (gather.hpp)
// adds after the loop in entry order. Blocks depend on N alone, so the sums and their order do
// not depend on the thread count. Adding within the block halves the memory traffic of those
// entries: 64,000 grains ran 14-21 % faster on one core (docs/dem.md, "Pair blocks"). Every
// entry's force is also written in entry order (PairState::pf) for the measurements. Runs inside
// the step's parallel region (parallel.hpp) without a closing barrier: the bond and wall loops that
// follow do not read what it writes. The particles' motion comes from the motion rows (simd.hpp).
#include "dem/contact_kernel.hpp"
#include "dem/parallel.hpp"
#include "dem/rooms.hpp"
#include "dem/simd.hpp"

namespace rd::dem {
namespace {

/// The contact law on the hits hit[0 .. nh) in packs of kLanes (simd.hpp; the last pack repeats
/// the last hit, whose lanes write the same values into its slots and are not summed again). Each
/// hit subtracts its reaction from the owner's sums; `Cross` false: the hits lie within a block
/// and add their load to the partner's sums; true: they cross blocks and park it in the entry's
/// reverse slot. The hits are in entry order, so every particle takes its loads in entry order.
template <bool Rolling, bool Cross, class Prepared>
[[gnu::always_inline]] inline void law_on_hits(DemState& s, const Prepared& law, const std::int32_t* hit, std::int32_t nh) {
  ParticleStore& p = s.p;
  PairState& ps = s.pairs;
  const NeighborList& nl = ps.nl;
  const double dt = s.clock.dt;
  const bool lim = s.params.limit_damping;
  const double scale = s.params.density_scaling;
  for (std::int32_t k0 = 0; k0 < nh; k0 += kLanes) {
    std::int32_t e[kLanes], i[kLanes], j[kLanes];
    Vec3P us, ur;
    for (int l = 0; l < kLanes; ++l) {
      e[l] = hit[k0 + l < nh ? k0 + l : nh - 1];
      const auto ue = static_cast<std::size_t>(e[l]);
      i[l] = ps.owner[ue];
      j[l] = nl.partner[ue];
      set_lane(us, l, ps.us.col(e[l]));
      if constexpr (Rolling) set_lane(ur, l, ps.ur.col(e[l]));
    }
    const MotionPack a = gather_motion(s.motion_rows.data(), i);
    const MotionPack b = gather_motion(s.motion_rows.data(), j);
    const Vec3P &xi = a.x, &xj = b.x, &vi = a.v, &vj = b.v, &wi = a.w, &wj = b.w;
    const Pack &Ri = a.r, &Rj = b.r, &mi = a.m, &mj = b.m;
    const Vec3P d = xj - xi;
    const Pack sum = Ri + Rj;
    const Pack dist = root(squared_norm(d));
    const Vec3P nrm = Pack(1.0 / dist) * d;  // one division, not three
    const Pack delta = sum - dist;
    // Branch vectors to the contact point: ri = li n, rj = -lj n. Both cross products of a side
    // share n, so one cross product serves each pair: w_i x r_i + ... = (li wi + lj wj) x n and
    // r_i x F = li (n x F), r_j x F = -lj (n x F).
    const Pack li = Ri - 0.5 * delta, lj = Rj - 0.5 * delta;
    const Vec3P vr = (vj - vi) - cross(li * wi + lj * wj, nrm);
    const Pack msi = mi * scale, msj = mj * scale;
    Vec3P F, M;
    Pack kn;
    contact_kernel<Rolling>(law, lim, Ri, Rj, Ri * Rj / sum, msi * msj / (msi + msj), delta, nrm, vr, wj - wi, dt, us, ur, F, M, kn);
    const Vec3P nxf = cross(nrm, F);
    Vec3P ti, tj;
    if constexpr (Rolling) {
      ti = li * nxf + M;
      tj = M - lj * nxf;
    } else {
      ti = li * nxf;
      tj = -lj * nxf;
    }
    const int valid = nh - k0 < kLanes ? nh - k0 : kLanes;
    for (int l = 0; l < kLanes; ++l) {
      const std::int32_t el = e[l];
      const Vec3 Fl = lane(F, l);
      ps.us.col(el) = lane(us, l);
      if constexpr (Rolling) ps.ur.col(el) = lane(ur, l);
      ps.pf.col(el) = Fl;
      if constexpr (Cross) {
        const std::int32_t r = nl.rev_pos[static_cast<std::size_t>(el)];
        ps.xf.col(r) = Fl;
        ps.xtj.col(r) = lane(tj, l);
      }
      if (l < valid) {
        p.f.col(i[l]) -= Fl;
        p.torque.col(i[l]) -= lane(ti, l);
        if constexpr (!Cross) {
          p.f.col(j[l]) += Fl;
          p.torque.col(j[l]) += lane(tj, l);
        }
      }
    }
  }
}

/// Pass 1 of the pair loop over the entries [e0, e1): which pairs touch, in two hit lists (within
/// a block: hit, nh; across blocks: hit_x, nx). Both are written without a branch (the index is
/// stored, the count advances by the test), so neither the distance test nor the block test,
/// which follow the packing at random, is ever predicted; a lost contact (rare) clears its history
/// and its stored loads. `Blocks` false: no pair blocks, every hit crosses and goes to hit (the
/// block test costs nothing, hit_x is not used).
template <bool Rolling, bool Blocks>
[[gnu::always_inline]] inline void find_hits(DemState& s, std::int32_t e0, std::int32_t e1, std::int32_t* hit, std::int32_t* hit_x,
                                             std::int32_t& nh, std::int32_t& nx) {
  const ParticleStore& p = s.p;
  PairState& ps = s.pairs;
  const NeighborList& nl = ps.nl;
  const int sh = nl.block_shift;
  for (std::int32_t e = e0; e < e1; ++e) {
    const auto ue = static_cast<std::size_t>(e);
    const std::int32_t i = ps.owner[ue], j = nl.partner[ue];
    const double sum = p.radius[i] + p.radius[j];
    const bool touching = (p.x.col(j) - p.x.col(i)).squaredNorm() < sum * sum;
    if constexpr (Blocks) {
      const bool across = crosses_blocks(i, j, sh);
      hit[nh] = e;
      nh += touching & !across;
      hit_x[nx] = e;
      nx += touching & across;
    } else {
      hit[nh] = e;
      nh += touching;
    }
    if (ps.touch[ue] > static_cast<std::uint8_t>(touching)) {  // contact lost: history and stored loads go
      ps.us.col(e).setZero();
      if constexpr (Rolling) ps.ur.col(e).setZero();
      ps.pf.col(e).setZero();
      if (const std::int32_t r = nl.rev_pos[ue]; r >= 0) {  // the gather adds every slot: zero where not touching
        ps.xf.col(r).setZero();
        ps.xtj.col(r).setZero();
      }
    }
    ps.touch[ue] = static_cast<std::uint8_t>(touching);
  }
}

template <bool Rolling, class Law>
[[gnu::always_inline]] inline void pair_forces_impl(DemState& s, const Law& full_law) {
  const typename Law::Prepared law = full_law.prepare();
  ParticleStore& p = s.p;
  PairState& ps = s.pairs;
  const NeighborList& nl = ps.nl;
  const auto n = static_cast<std::int64_t>(p.size());
  const Vec3 g = s.params.gravity;
  const int sh = nl.block_shift;
  const auto [lo, hi] = team_share(n, nl.offset, sh);
  // Each particle's sums start from its weight; the hits add their loads below.
  for (std::int64_t i = lo; i < hi; ++i) {
    p.f.col(i) = p.mass[i] * g;
    p.torque.col(i).setZero();
  }
  const std::int32_t e0 = nl.offset[static_cast<std::size_t>(lo)], e1 = nl.offset[static_cast<std::size_t>(hi)];
  // Pass 1, over the thread's entries as one flat range (find_hits).
  std::int32_t* const hit = ps.hit.data() + e0;
  std::int32_t nh = 0, nx = 0;
  if (sh < 0) {  // no blocks: every hit parks its load
    find_hits<Rolling, false>(s, e0, e1, hit, nullptr, nh, nx);
    law_on_hits<Rolling, true>(s, law, hit, nh);
    return;
  }
  std::int32_t* const hit_x = ps.hit_cross.data() + e0;
  find_hits<Rolling, true>(s, e0, e1, hit, hit_x, nh, nx);
  // Pass 2, the law on the pairs within blocks; pass 3 on those across (their owners' reactions
  // after the block's loads: the order is fixed by the blocks, which do not depend on the thread
  // count).
  law_on_hits<Rolling, false>(s, law, hit, nh);
  law_on_hits<Rolling, true>(s, law, hit_x, nx);
}

// The loop compiled twice: for the x86-64 baseline (a pack is two SSE2 registers) and for AVX2
// (one register), chosen at run time. AVX2 without FMA: the same IEEE operations in the same
// order, so both give the same bits (the benchmark's digests agree).
template <bool Rolling, class Law>
void pair_forces_baseline(DemState& s, const Law& law) { pair_forces_impl<Rolling>(s, law); }
template <bool Rolling, class Law>
REACTDEM_TARGET_AVX2 void pair_forces_avx2(DemState& s, const Law& law) { pair_forces_impl<Rolling>(s, law); }

}  // namespace

void pair_forces(DemState& s) {
  static const bool avx2 = cpu_has_avx2();
  std::visit(
      [&](const auto& law) {
        if (law.mu_roll > 0.0) avx2 ? pair_forces_avx2<true>(s, law) : pair_forces_baseline<true>(s, law);
        else avx2 ? pair_forces_avx2<false>(s, law) : pair_forces_baseline<false>(s, law);
      },
      s.params.contact);
}

}  // namespace rd::dem
