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
  // Pair blocks: the slots in blocks of 2^block_shift (pair_block_shift: from N alone, never from
  // the thread count); -1: no blocks, every entry counts as crossing. The pair loop adds an
  // entry's load to both ends at once where owner and partner share a block; it parks the load on
  // the partner of a crossing entry in a slot of the reverse index, and the gather adds those after
  // the loop (pair_forces.cpp, gather.hpp).
  int block_shift = -1;
  // Reverse index of the cross-block entries: those where a particle is the partner, in entry
  // order, are slots rev_offset[j] .. rev_offset[j + 1] (CSR over partner slots); rev_pos[e] is
  // entry e's slot there, -1 for an entry within one block.
  std::vector<std::int32_t> rev_offset;
  std::vector<std::int32_t> rev_pos;
  std::size_t entries() const { return partner.size(); }
  std::size_t cross_entries() const { return rev_offset.empty() ? 0 : static_cast<std::size_t>(rev_offset.back()); }
};

/// Samples of fewer grains run without pair blocks: every load is parked and gathered, the order
/// of the sums before blocks existed. Blocks pay where the loads' memory traffic outgrows the
/// caches and where two threads share the loads: on one core 64,000 grains ran 14 % faster with
/// them; at 8,000 grains (blocks of 1,024) 2.6 % faster on one thread and 12 % on two (bench_dem
/// hertz 3000, three interleaved rounds, 2026-12-25 sixth session); at 988 grains (blocks of 128)
/// no faster, so the small samples of the tests keep the bits they had.
inline constexpr std::size_t kPairBlocksMinGrains = 4096;

/// log2 of the pair block size for n particles, -1 below kPairBlocksMinGrains: n/4 rounded down
/// to a power of two, at least kPairBlocksMinGrains / 4 = 2^10, at most 2^13. Four blocks or
/// more, so a team of up to four threads each gets whole blocks (more threads than blocks wait);
/// blocks up to 8,192 slots, so that most contacts lie within a block: in the cell order of the
/// slots (spatial_sort.cpp) 9 % of the contacts cross blocks at 64,000 grains (a Morton order
/// would make it 6 %, but it was 9 % slower at 8,000).
int pair_block_shift(std::size_t n);

/// Whether the pair of slots i, j crosses blocks of 2^shift (always, without blocks).
[[gnu::always_inline]] inline bool crosses_blocks(std::int32_t i, std::int32_t j, int shift) {
  return shift < 0 || (i >> shift) != (j >> shift);
}

/// Builds the half list. `max_cells` bounds the grid (the cell size grows if the packing's box
/// would need more cells); throws ModelError naming dem.neighbor.max_cells_per_particle if the
/// particles are spread so thinly that no grid within the bound is possible. `parallel`: search
/// on the OpenMP team (the list is the same as on one thread; a serial search was 21 % of a
/// 7,900-grain sample build on 2 threads, perf 2026-12-24).
void build_neighbor_list(const Eigen::Matrix3Xd& x, const Eigen::VectorXd& radius,
                         const std::vector<std::int64_t>& id, double skin, double max_cells_per_particle,
                         NeighborList& out, bool parallel = false);

}  // namespace rd::dem
