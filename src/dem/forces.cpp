// reactdem DEM: all forces of a step and the deterministic gather: each particle adds, in a fixed
// order, the entries where it is the partner, then its bonds (ascending bond slot); the walls act
// last, serially, in wall and candidate order. No force is summed in thread order, so results are
// bit-identical for any number of threads.
#include "dem/parallel.hpp"
#include "dem/rooms.hpp"

namespace rd::dem {

void compute_forces(DemState& s) {
  if (s.bres.dirty) rebuild_bond_index(s);
  pair_forces(s);
  bond_forces(s);
  boundary_forces(s);
  ParticleStore& p = s.p;
  const NeighborList& nl = s.pairs.nl;
  const PairState& ps = s.pairs;
  const BondResults& br = s.bres;
  const auto n = static_cast<std::int64_t>(p.size());
  parallel_for(n, s.params.parallel_min_items, [&](std::int64_t i) {
    Eigen::Vector3d f = p.f.col(i), t = p.torque.col(i);
    for (std::int32_t r = nl.rev_offset[static_cast<std::size_t>(i)]; r < nl.rev_offset[static_cast<std::size_t>(i) + 1]; ++r) {
      const std::int32_t e = nl.rev_entry[static_cast<std::size_t>(r)];
      if (!ps.touch[static_cast<std::size_t>(e)]) continue;
      f += ps.pf.col(e);
      t += ps.ptj.col(e);
    }
    for (std::int32_t r = br.pb_offset[static_cast<std::size_t>(i)]; r < br.pb_offset[static_cast<std::size_t>(i) + 1]; ++r) {
      const std::int32_t code = br.pb_list[static_cast<std::size_t>(r)];
      if (code < 0) {
        f -= br.f.col(~code);
        t += br.ti.col(~code);
      } else {
        f += br.f.col(code);
        t += br.tj.col(code);
      }
    }
    p.f.col(i) = f;
    p.torque.col(i) = t;
  });
  apply_boundary_forces(s);
}

}  // namespace rd::dem
