// reactdem DEM: where a particle touches a wall, written once for each wall kind and used by the
// contact forces, the gather and the stress measurement.
#pragma once
#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "common/constants.hpp"
#include "dem/walls.hpp"

namespace rd::dem {

/// A particle against a wall: overlap delta (m, > 0 when touching), unit normal from the particle
/// centre to the wall, and the branch length R - delta/2 from the centre to the contact point (m).
struct WallTouch {
  double delta;
  Eigen::Vector3d n;
  double branch;
};

inline WallTouch plane_touch(const PlanarWall& w, const Eigen::Vector3d& x, double R) {
  const double delta = R - (x - w.point).dot(w.normal);
  return {delta, -w.normal, R - 0.5 * delta};
}

/// The cylinder segment (iz * n_theta + itheta) a particle centre faces.
inline int cylinder_segment(const CylinderWall& cy, const Eigen::Vector3d& x) {
  const double hz = (cy.z_hi - cy.z_lo) / cy.n_z;
  const double dth = 2.0 * kPi / cy.n_theta;
  double th = std::atan2(x.y() - cy.cy, x.x() - cy.cx);
  if (th < 0.0) th += 2.0 * kPi;
  const int it = std::min(cy.n_theta - 1, static_cast<int>(th / dth));
  const int iz = std::clamp(static_cast<int>((x.z() - cy.z_lo) / hz), 0, cy.n_z - 1);
  return iz * cy.n_theta + it;
}

/// Against segment `seg` of the cylinder; a centre on the axis (rho = 0) gets delta = -inf.
inline WallTouch cylinder_touch(const CylinderWall& cy, int seg, const Eigen::Vector3d& x, double R) {
  const double dx = x.x() - cy.cx, dy = x.y() - cy.cy;
  const double rho = std::hypot(dx, dy);
  if (rho == 0.0) return {-std::numeric_limits<double>::infinity(), Eigen::Vector3d::UnitX(), R};
  const double delta = rho + R - cy.radius[static_cast<std::size_t>(seg)];
  return {delta, Eigen::Vector3d(dx / rho, dy / rho, 0.0), R - 0.5 * delta};
}

}  // namespace rd::dem
