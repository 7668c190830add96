// Shared helpers for the pore-network tests: lattice packings with known geometry.
#pragma once
#include <Eigen/Core>
#include <cmath>

#include "pore/packing.hpp"

namespace rd::test {

/// Which lattice neighbours a cubic packing bonds.
enum class LatticeBonds { none, along_x, all };

/// n^3 spheres of radius a on a cubic lattice of spacing 2a (touching), walls at the tangent
/// planes; bonds of cement radius rb (m) between the chosen neighbours; grains mineral 0
/// ("quartz"), bonds mineral 1 ("calcite").
inline pore::Packing cubic_packing(int n, double a, LatticeBonds bonds = LatticeBonds::none, double rb = 0) {
  pore::Packing p;
  p.centre.resize(3, n * n * n);
  p.radius = Eigen::VectorXd::Constant(n * n * n, a);
  int k = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int l = 0; l < n; ++l, ++k) {
        p.centre.col(k) = Eigen::Vector3d(a + 2 * a * i, a + 2 * a * j, a + 2 * a * l);
        p.id.push_back(k);
      }
  for (int q = 0; bonds != LatticeBonds::none && q < k; ++q)
    for (int s = q + 1; s < k; ++s)
      if (std::abs((p.centre.col(q) - p.centre.col(s)).norm() - 2 * a) < 1e-9 * a &&
          (bonds == LatticeBonds::all || std::abs(p.centre(0, q) - p.centre(0, s)) > a)) {
        p.bond_id.push_back(static_cast<std::int64_t>(p.bond_id.size()));
        p.bond_i.push_back(q);
        p.bond_j.push_back(s);
      }
  p.bond_radius = Eigen::VectorXd::Constant(static_cast<Eigen::Index>(p.bond_id.size()), rb);
  p.mineral_names = {"quartz", "calcite"};
  p.grain_mineral.assign(static_cast<std::size_t>(k), 0);
  p.bond_mineral.assign(p.bond_id.size(), 1);
  p.box.lo = Eigen::Vector3d::Zero();
  p.box.hi = Eigen::Vector3d::Constant(2 * a * n);
  p.region = pore::Region::from_box(p.box);
  return p;
}

}  // namespace rd::test
