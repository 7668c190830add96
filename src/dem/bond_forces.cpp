// reactdem DEM: the loop over the parallel bonds (the law is parallel_bond.cpp), the particle ->
// bonds index the gather uses, and the removal of bonds (swap-and-pop, stable ids kept).
#include "common/buckets.hpp"
#include "dem/parallel.hpp"
#include "dem/parallel_bond.hpp"
#include "dem/rooms.hpp"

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

void bond_forces(DemState& s) {
  const auto nb = static_cast<std::int64_t>(s.b.size());
  if (nb == 0) return;
  const double dt = s.clock.dt;
  const ParallelBondLaw law(s.params.bond);
  const ParticleStore& p = s.p;
  BondStore& b = s.b;
  BondResults& r = s.bres;
  team_for_nowait(nb, [&](std::int64_t k) {
    const std::int32_t a = b.i[static_cast<std::size_t>(k)], c = b.j[static_cast<std::size_t>(k)];
    const BondKinematics kin{p.x.col(a), p.x.col(c), p.v.col(a), p.v.col(c), p.omega.col(a), p.omega.col(c), p.radius[a], p.radius[c]};
    const BondLoad load = law.update(b, k, kin, dt);
    r.brk[static_cast<std::size_t>(k)] = load.brk;
    r.f.col(k) = load.force_b;
    r.ti.col(k) = load.torque_a;
    r.tj.col(k) = load.torque_b;
  });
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
