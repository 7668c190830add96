// reactdem DEM: neighbour search. Linked cells of size >= 2 r_max + skin build a Verlet list
// (half list in CSR form: owner = the particle with the smaller stable id, partners sorted by id)
// of every pair closer than Ri + Rj + skin. The list is rebuilt when a particle or a wall has
// moved more than skin/2 since the last build (then no contact can be missed). Contact history
// is carried across rebuilds by the ordered stable-id pair.
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace rd::dem {

struct NeighborList {
  std::vector<std::int32_t> offset;   ///< CSR offsets over owner slots (size N + 1)
  std::vector<std::int32_t> partner;  ///< partner slot per entry
  // Reverse index: entries where a particle is the partner (for the deterministic gather).
  std::vector<std::int32_t> rev_offset;
  std::vector<std::int32_t> rev_entry;
  std::size_t entries() const { return partner.size(); }
};

/// Builds the half list. `max_cells` bounds the grid (the cell size grows if the packing's box
/// would need more cells); throws ModelError naming dem.neighbor.max_cells_per_particle if the
/// particles are spread so thinly that no grid within the bound is possible. `parallel`: search
/// on the OpenMP team (the list is the same as on one thread; a serial search was 21 % of a
/// 7,900-grain sample build on 2 threads, perf 2026-12-24).
void build_neighbor_list(const Eigen::Matrix3Xd& x, const Eigen::VectorXd& radius,
                         const std::vector<std::int64_t>& id, double skin, double max_cells_per_particle,
                         NeighborList& out, bool parallel = false);

}  // namespace rd::dem
