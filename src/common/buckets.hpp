// reactdem common: a stable counting sort of items into buckets, the index behind every CSR
// "bucket -> items" list of the project (neighbour cells and reverse entries, particle -> bonds,
// particle -> wall candidates, pore -> cells). Written once so that each list's order is the same
// rule: buckets ascending, the items of a bucket in the order they were given.
#pragma once
#include <cstddef>
#include <cstdint>
#include <numeric>
#include <vector>

namespace rd {

/// Items grouped by bucket: the items of bucket b are item[offset[b]] .. item[offset[b + 1] - 1],
/// in ascending item order.
struct Buckets {
  std::vector<std::int32_t> offset;  ///< size n_buckets + 1
  std::vector<std::int32_t> item;    ///< size n_items
};

/// Groups the items 0 .. n_items - 1 by bucket_of(item), a value in [0, n_buckets).
template <class BucketOf>
Buckets bucket_items(std::size_t n_items, std::size_t n_buckets, BucketOf&& bucket_of) {
  Buckets out;
  out.offset.assign(n_buckets + 1, 0);
  for (std::size_t k = 0; k < n_items; ++k) ++out.offset[static_cast<std::size_t>(bucket_of(k)) + 1];
  std::partial_sum(out.offset.begin(), out.offset.end(), out.offset.begin());
  out.item.assign(n_items, 0);
  std::vector<std::int32_t> fill(out.offset.begin(), out.offset.end() - 1);
  for (std::size_t k = 0; k < n_items; ++k)
    out.item[static_cast<std::size_t>(fill[static_cast<std::size_t>(bucket_of(k))]++)] = static_cast<std::int32_t>(k);
  return out;
}

}  // namespace rd
