// reactdem pore network: nearest-site queries between two point sets (a rebuilt network's pores
// and the previous network's, coupler/computed.cpp). CGAL 5.5 spatial searching (a k-d tree,
// Orthogonal_k_neighbor_search with k = 1), behind this function: no CGAL type leaves nearest.cpp.
// Units: whatever the points are in (m in the coupler).
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace rd::pore {

/// For every column of `queries`, the index of the nearest column of `sites` (Euclidean distance;
/// exact ties go to whichever the tree meets first, which depends only on the inputs). Throws
/// ModelError when `sites` is empty and `queries` is not.
std::vector<std::int32_t> nearest_sites(const Eigen::Matrix3Xd& sites, const Eigen::Matrix3Xd& queries);

}  // namespace rd::pore
