// reactdem DEM: the particle-particle contact loop over the half neighbour list (owner = the
// particle of lower id). Every touching entry writes the force on the partner, the torque on the
// partner and the torque on the owner into its own slots; the gather (gather.hpp) takes each
// particle's sums in a fixed order (its own entries, then the entries where it is the partner),
// so the result does not depend on the thread count. Runs inside the step's parallel
// region (parallel.hpp) without a closing barrier: the bond and wall loops that follow do not read
// what it writes.
#include "dem/contact_kernel.hpp"
#include "dem/parallel.hpp"
#include "dem/rooms.hpp"

namespace rd::dem {
namespace {

template <bool Rolling, class Law>
void pair_forces_impl(DemState& s, const Law& full_law) {
  const typename Law::Prepared law = full_law.prepare();
  const ParticleStore& p = s.p;
  PairState& ps = s.pairs;
  const NeighborList& nl = ps.nl;
  const auto n = static_cast<std::int64_t>(p.size());
  const double dt = s.clock.dt;
  const bool lim = s.params.limit_damping;
  const double scale = s.params.density_scaling;
  const auto [lo, hi] = team_share(n, nl.offset);
  const std::int32_t e0 = nl.offset[static_cast<std::size_t>(lo)], e1 = nl.offset[static_cast<std::size_t>(hi)];
  // Pass 1, over the thread's entries as one flat range: which pairs touch. The hit list is
  // written without a branch (the index is stored, the count advances by the test), so the
  // outcome of the distance test, which follows the packing at random, is never predicted; a
  // lost contact (rare) clears its history and its stored force and torques.
  std::int32_t* const hit = ps.hit.data() + e0;
  std::int32_t nh = 0;
  for (std::int32_t e = e0; e < e1; ++e) {
    const auto ue = static_cast<std::size_t>(e);
    const std::int32_t i = ps.owner[ue], j = nl.partner[ue];
    const double sum = p.radius[i] + p.radius[j];
    const bool touching = (p.x.col(j) - p.x.col(i)).squaredNorm() < sum * sum;
    hit[nh] = e;
    nh += touching;
    if (ps.touch[ue] > static_cast<std::uint8_t>(touching)) {  // contact lost: history and stored loads go
      ps.touch[ue] = 0;
      ps.us.col(e).setZero();
      if constexpr (Rolling) ps.ur.col(e).setZero();
      ps.pf.col(e).setZero();  // the gather adds every entry: zero where not touching
      ps.ptj.col(e).setZero();
      ps.pti.col(e).setZero();
    }
  }
  // Pass 2, over the touching entries: the contact law. Each writes its entry's slots only (the
  // force and torque on the partner, the torque on the owner); the owner's sums are taken in the
  // gather, in entry order.
  for (std::int32_t k = 0; k < nh; ++k) {
    const std::int32_t e = hit[k];
    const auto ue = static_cast<std::size_t>(e);
    const std::int32_t i = ps.owner[ue], j = nl.partner[ue];
    const Vec3 xi = p.x.col(i);
    const Vec3 d = p.x.col(j) - xi;
    const double Ri = p.radius[i], Rj = p.radius[j];
    const double sum = Ri + Rj;
    const double dist = std::sqrt(d.squaredNorm());
    const Vec3 nrm = d / dist;
    const double delta = sum - dist;
    // Branch vectors to the contact point: ri = li n, rj = -lj n. Both cross products of a side
    // share n, so one cross product serves each pair: w_i x r_i + ... = (li wi + lj wj) x n and
    // r_i x F = li (n x F), r_j x F = -lj (n x F).
    const double li = Ri - 0.5 * delta, lj = Rj - 0.5 * delta;
    const Vec3 wi = p.omega.col(i), wj = p.omega.col(j);
    const Vec3 vr = (p.v.col(j) - p.v.col(i)) - (li * wi + lj * wj).cross(nrm);
    const double mi = p.mass[i] * scale, mj = p.mass[j] * scale;
    Vec3 us = ps.us.col(e), ur, F, M;
    if constexpr (Rolling) ur = ps.ur.col(e);
    double kn;
    contact_kernel<Rolling>(law, lim, Ri, Rj, Ri * Rj / sum, mi * mj / (mi + mj), delta, nrm, vr, wj - wi, dt, us, ur, F, M, kn);
    ps.us.col(e) = us;
    if constexpr (Rolling) ps.ur.col(e) = ur;
    ps.touch[ue] = 1;
    ps.pf.col(e) = F;
    const Vec3 nxf = nrm.cross(F);
    if constexpr (Rolling) {
      ps.pti.col(e) = li * nxf + M;
      ps.ptj.col(e) = M - lj * nxf;
    } else {
      ps.pti.col(e) = li * nxf;
      ps.ptj.col(e) = -lj * nxf;
    }
  }
}

}  // namespace

void pair_forces(DemState& s) {
  std::visit(
      [&](const auto& law) {
        if (law.mu_roll > 0.0) pair_forces_impl<true>(s, law);
        else pair_forces_impl<false>(s, law);
      },
      s.params.contact);
}

}  // namespace rd::dem
