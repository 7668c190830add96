// reactdem DEM: spatial sort of the particle slots (cell order, z-major, ties by id), so that
// neighbours sit close in memory. The move goes through the particle field table
// (ParticleStore::permute), so no field can be left behind.
#include <algorithm>

#include "dem/rooms.hpp"

namespace rd::dem {

void sort_particles(DemState& s) {
  ParticleStore& p = s.p;
  const std::size_t n = p.size();
  if (n < 2) return;
  const Eigen::Vector3d lo = p.x.rowwise().minCoeff();
  const double cell = 2.0 * p.radius.maxCoeff() + s.skin();
  const Eigen::Vector3d ext = p.x.rowwise().maxCoeff() - lo;
  const auto nx = static_cast<std::uint64_t>(ext.x() / cell) + 1, ny = static_cast<std::uint64_t>(ext.y() / cell) + 1;
  std::vector<std::pair<std::uint64_t, std::size_t>> key(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto ii = static_cast<Eigen::Index>(i);
    const auto a = static_cast<std::uint64_t>((p.x(0, ii) - lo.x()) / cell);
    const auto b = static_cast<std::uint64_t>((p.x(1, ii) - lo.y()) / cell);
    const auto c = static_cast<std::uint64_t>((p.x(2, ii) - lo.z()) / cell);
    key[i] = {(c * ny + b) * nx + a, i};
  }
  std::sort(key.begin(), key.end(), [&](const auto& u, const auto& w) {
    return u.first != w.first ? u.first < w.first : p.id[u.second] < p.id[w.second];
  });
  bool identity = true;
  for (std::size_t k = 0; k < n && identity; ++k) identity = key[k].second == k;
  if (identity) return;
  std::vector<std::size_t> order(n);
  std::vector<std::int32_t> new_slot(n);
  for (std::size_t k = 0; k < n; ++k) {
    order[k] = key[k].second;
    new_slot[key[k].second] = static_cast<std::int32_t>(k);
  }
  p.permute(order);
  for (std::size_t k = 0; k < n; ++k) s.ids.slot_of_pid[static_cast<std::size_t>(p.id[k])] = static_cast<std::int64_t>(k);
  for (std::size_t k = 0; k < s.b.size(); ++k) {
    s.b.i[k] = new_slot[static_cast<std::size_t>(s.b.i[k])];
    s.b.j[k] = new_slot[static_cast<std::size_t>(s.b.j[k])];
  }
  s.bres.dirty = true;
  s.bres.groups_current = false;
}

}  // namespace rd::dem
