// reactdem DEM: the particle-particle contact loop. Each particle evaluates its half of the
// neighbour list (partners of higher id), writes the force and torque on the partner into the
// entry's slot and its own sums into its row; the gather (gather.hpp) adds the partner slots in a
// fixed order, so the result does not depend on the thread count. Runs inside the step's parallel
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
  ParticleStore& p = s.p;
  PairState& ps = s.pairs;
  const NeighborList& nl = ps.nl;
  const auto n = static_cast<std::int64_t>(p.size());
  const double dt = s.clock.dt;
  const bool lim = s.params.limit_damping;
  const double scale = s.params.density_scaling;
  const Vec3 g = s.params.gravity;
  team_share_nowait(n, nl.offset, [&](std::int64_t i) {
    const Vec3 xi = p.x.col(i), vi = p.v.col(i), wi = p.omega.col(i);
    const double Ri = p.radius[i], mi = p.mass[i] * scale;
    Vec3 fi = p.mass[i] * g, ti = Vec3::Zero();
    for (std::int32_t e = nl.offset[static_cast<std::size_t>(i)]; e < nl.offset[static_cast<std::size_t>(i) + 1]; ++e) {
      const std::int32_t j = nl.partner[static_cast<std::size_t>(e)];
      const Vec3 d = p.x.col(j) - xi;
      const double Rj = p.radius[j];
      const double sum = Ri + Rj;
      const double d2 = d.squaredNorm();
      if (d2 >= sum * sum) {
        if (ps.touch[static_cast<std::size_t>(e)]) {  // contact lost: history and stored force go
          ps.touch[static_cast<std::size_t>(e)] = 0;
          ps.us.col(e).setZero();
          if constexpr (Rolling) ps.ur.col(e).setZero();
          ps.pf.col(e).setZero();  // the gather adds every entry: zero where not touching
          ps.ptj.col(e).setZero();
        }
        continue;
      }
      const double dist = std::sqrt(d2);
      const Vec3 nrm = d / dist;
      const double delta = sum - dist;
      // Branch vectors to the contact point: ri = li n, rj = -lj n. Both cross products of a side
      // share n, so one cross product serves each pair: w_i x r_i + ... = (li wi + lj wj) x n and
      // r_i x F = li (n x F), r_j x F = -lj (n x F).
      const double li = Ri - 0.5 * delta, lj = Rj - 0.5 * delta;
      const Vec3 wj = p.omega.col(j);
      const Vec3 vr = (p.v.col(j) - vi) - (li * wi + lj * wj).cross(nrm);
      const double mj = p.mass[j] * scale;
      Vec3 us = ps.us.col(e), ur, F, M;
      if constexpr (Rolling) ur = ps.ur.col(e);
      double kn;
      contact_kernel<Rolling>(law, lim, Ri, Rj, Ri * Rj / sum, mi * mj / (mi + mj), delta, nrm, vr, wj - wi, dt, us, ur, F, M, kn);
      ps.us.col(e) = us;
      if constexpr (Rolling) ps.ur.col(e) = ur;
      ps.touch[static_cast<std::size_t>(e)] = 1;
      fi -= F;
      ps.pf.col(e) = F;
      const Vec3 nxf = nrm.cross(F);
      if constexpr (Rolling) {
        ti -= li * nxf + M;
        ps.ptj.col(e) = M - lj * nxf;
      } else {
        ti -= li * nxf;
        ps.ptj.col(e) = -lj * nxf;
      }
    }
    p.f.col(i) = fi;
    p.torque.col(i) = ti;
  });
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
