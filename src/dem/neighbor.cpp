#include "dem/neighbor.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <cmath>

#include "common/buckets.hpp"
#include "common/error.hpp"

namespace rd::dem {

void build_neighbor_list(const Eigen::Matrix3Xd& x, const Eigen::VectorXd& radius,
                         const std::vector<std::int64_t>& id, double skin, double max_cells_per_particle,
                         NeighborList& out, bool parallel) {
  const auto n = static_cast<std::int32_t>(x.cols());
  out.offset.assign(static_cast<std::size_t>(n) + 1, 0);
  out.partner.clear();
  out.rev_offset.assign(static_cast<std::size_t>(n) + 1, 0);
  out.rev_pos.clear();
  out.block_shift = pair_block_shift(static_cast<std::size_t>(n));
  if (n == 0) return;

  const Eigen::Vector3d lo = x.rowwise().minCoeff(), hi = x.rowwise().maxCoeff();
  const double rmax = radius.maxCoeff();
  double cell = 2.0 * rmax + skin;
  const Eigen::Vector3d ext = (hi - lo).cwiseMax(cell);
  // Bound the grid: cells <= max_cells_per_particle * N (grow the cell if needed).
  const double budget = std::max(8.0, max_cells_per_particle * n);
  while ((std::floor(ext.x() / cell) + 1) * (std::floor(ext.y() / cell) + 1) * (std::floor(ext.z() / cell) + 1) >
         budget) {
    cell *= 1.26;
  }
  if (!std::isfinite(cell) || cell > 1e3 * (ext.maxCoeff() + 1.0))
    throw ModelError(fmt::format("neighbour grid cannot be built (particle extent {:g} m); raise "
                                 "dem.neighbor.max_cells_per_particle or check for particles that escaped",
                                 ext.maxCoeff()));
  const int nx = static_cast<int>(std::floor(ext.x() / cell)) + 1;
  const int ny = static_cast<int>(std::floor(ext.y() / cell)) + 1;
  const int nz = static_cast<int>(std::floor(ext.z() / cell)) + 1;
  const double inv = 1.0 / cell;
  std::vector<std::int32_t> cell_of(static_cast<std::size_t>(n));
  auto cidx = [&](int a, int b, int c) { return (static_cast<std::size_t>(c) * ny + b) * nx + a; };
  for (std::int32_t i = 0; i < n; ++i) {
    const int a = std::min(nx - 1, static_cast<int>((x(0, i) - lo.x()) * inv));
    const int b = std::min(ny - 1, static_cast<int>((x(1, i) - lo.y()) * inv));
    const int c = std::min(nz - 1, static_cast<int>((x(2, i) - lo.z()) * inv));
    cell_of[static_cast<std::size_t>(i)] = static_cast<std::int32_t>(cidx(a, b, c));
  }
  const Buckets grid = bucket_items(static_cast<std::size_t>(n), static_cast<std::size_t>(nx) * ny * nz,
                                    [&](std::size_t i) { return cell_of[i]; });
  const std::vector<std::int32_t>& head = grid.offset;
  const std::vector<std::int32_t>& sorted = grid.item;

  // The owners in contiguous ranges, one per thread, each range's partners in its own buffer; the
  // buffers are joined in range order. The list is the same for any thread count: each owner's
  // partners depend on the positions only, and the ranges keep the owners in slot order.
  std::vector<std::vector<std::int32_t>> part;
  std::vector<std::int32_t> range_start;
#pragma omp parallel if (parallel)
  {
#pragma omp single
    {
      const auto nt = static_cast<std::size_t>(omp_get_num_threads());
      part.resize(nt);
      range_start.resize(nt + 1);
      for (std::size_t t = 0; t <= nt; ++t)
        range_start[t] = static_cast<std::int32_t>(static_cast<std::int64_t>(n) * static_cast<std::int64_t>(t) / static_cast<std::int64_t>(nt));
    }  // the single's barrier: every thread sees part and range_start
    const auto me = static_cast<std::size_t>(omp_get_thread_num());
    std::vector<std::int32_t>& mine = part[me];
    mine.reserve(static_cast<std::size_t>(range_start[me + 1] - range_start[me]) * 8);
    std::vector<std::pair<std::int64_t, std::int32_t>> cand;
    for (std::int32_t i = range_start[me]; i < range_start[me + 1]; ++i) {
      cand.clear();
      const std::size_t ci = static_cast<std::size_t>(cell_of[static_cast<std::size_t>(i)]);
      const int a = static_cast<int>(ci % nx), b = static_cast<int>((ci / nx) % ny), c = static_cast<int>(ci / (nx * ny));
      const Eigen::Vector3d xi = x.col(i);
      const double ri = radius[i];
      const std::int64_t idi = id[static_cast<std::size_t>(i)];
      for (int dc = -1; dc <= 1; ++dc) {
        const int cc = c + dc;
        if (cc < 0 || cc >= nz) continue;
        for (int db = -1; db <= 1; ++db) {
          const int bb = b + db;
          if (bb < 0 || bb >= ny) continue;
          for (int da = -1; da <= 1; ++da) {
            const int aa = a + da;
            if (aa < 0 || aa >= nx) continue;
            const std::size_t k = cidx(aa, bb, cc);
            for (std::int32_t s = head[k]; s < head[k + 1]; ++s) {
              const std::int32_t j = sorted[static_cast<std::size_t>(s)];
              const std::int64_t idj = id[static_cast<std::size_t>(j)];
              const double cut = ri + radius[j] + skin;
              // One branch on both tests, taken by about 1 candidate in 10: the id test alone was a
              // coin toss for the branch predictor (half the candidates have the larger id).
              if ((idj > idi) & ((x.col(j) - xi).squaredNorm() < cut * cut)) cand.emplace_back(idj, j);
            }
          }
        }
      }
      std::sort(cand.begin(), cand.end());
      for (const auto& pr : cand) mine.push_back(pr.second);
      out.offset[static_cast<std::size_t>(i) + 1] = static_cast<std::int32_t>(mine.size());  // within the range
    }
  }
  std::size_t total = 0;
  for (const auto& v : part) total += v.size();
  out.partner.reserve(total);
  for (std::size_t t = 0; t < part.size(); ++t) {
    const auto base = static_cast<std::int32_t>(out.partner.size());
    for (std::int32_t i = range_start[t]; i < range_start[t + 1]; ++i) out.offset[static_cast<std::size_t>(i) + 1] += base;
    out.partner.insert(out.partner.end(), part[t].begin(), part[t].end());
  }

  // Reverse CSR of the cross-block entries: for each particle, those where it is the partner, in
  // entry order; each entry's slot in it (-1 within a block).
  const int sh = out.block_shift;
  out.rev_pos.assign(out.partner.size(), -1);
  std::vector<std::int32_t> cross;
  for (std::int32_t i = 0; i < n; ++i)
    for (std::int32_t e = out.offset[static_cast<std::size_t>(i)]; e < out.offset[static_cast<std::size_t>(i) + 1]; ++e)
      if (crosses_blocks(i, out.partner[static_cast<std::size_t>(e)], sh)) cross.push_back(e);
  Buckets rev = bucket_items(cross.size(), static_cast<std::size_t>(n),
                             [&](std::size_t c) { return out.partner[static_cast<std::size_t>(cross[c])]; });
  out.rev_offset = std::move(rev.offset);
  for (std::size_t r = 0; r < rev.item.size(); ++r)
    out.rev_pos[static_cast<std::size_t>(cross[static_cast<std::size_t>(rev.item[r])])] = static_cast<std::int32_t>(r);
}

int pair_block_shift(std::size_t n) {
  if (n < kPairBlocksMinGrains) return -1;
  int sh = 0;  // the smallest block, kPairBlocksMinGrains / 4
  while ((std::size_t{4} << sh) < kPairBlocksMinGrains) ++sh;
  while (sh < 13 && (std::size_t{1} << (sh + 1)) * 4 <= n) ++sh;
  return sh;
}

}  // namespace rd::dem
