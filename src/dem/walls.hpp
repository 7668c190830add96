// reactdem DEM: boundaries. Planar walls (fixed, velocity-driven or stress servo) and a
// cylindrical lateral wall split into n_z x n_theta segments, each a radial stress servo
// (10 x 12 in the seed paper, section 3.2), or a rigid cylinder (zero lateral strain).
//
// Servo rule (Itasca PFC "servo-control" of walls; Potyondy & Cundall 2004, section 3.1):
// v = G (sigma_measured - sigma_target), G = alpha A / (k_w dt), where k_w is the summed normal
// stiffness of the contacts on the wall and A its area. The wall then closes a fraction alpha of
// the stress error per step; alpha < 1 keeps the loop stable (alpha = 0.5 by default), and |v| is
// capped at v_max so an unloaded wall approaches at a bounded speed.
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <iterator>
#include <string>
#include <vector>

#include "common/constants.hpp"

namespace rd::dem {

enum class WallMode : std::uint8_t { fixed, velocity, servo };

/// What a planar wall is to the sample, set by whoever builds the walls (never guessed from a
/// normal): the lateral walls of a box and the two platens. The stress area, the sample extents,
/// the platens the cylinder segments follow and the lateral boundary of a test are found by role.
/// `none`: a wall outside the sample's frame (its stress area is the one its builder sets).
enum class WallRole : std::uint8_t { none = 0, x_low, x_high, y_low, y_high, bottom, top };
/// Role names; they are also the wall names the sample builder gives ("bottom", "top", "x_lo", ...).
inline constexpr const char* kWallRoleNames[] = {"none", "x_lo", "x_hi", "y_lo", "y_hi", "bottom", "top"};
/// The role called `name` (a kWallRoleNames entry), or none.
inline WallRole role_named(const std::string& name) {
  for (std::size_t r = 0; r < std::size(kWallRoleNames); ++r)
    if (name == kWallRoleNames[r]) return static_cast<WallRole>(r);
  return WallRole::none;
}
/// Axis of a role (0, 1, 2), -1 for none.
constexpr int axis_of(WallRole r) {
  return r == WallRole::none ? -1 : (static_cast<int>(r) - 1) / 2;
}
/// True for the wall at the low end of its axis (its normal points along +axis).
constexpr bool is_low_side(WallRole r) { return r != WallRole::none && (static_cast<int>(r) - 1) % 2 == 0; }

/// Servo settings shared by every servo-controlled wall.
struct ServoSettings {
  double alpha = 0.5;     ///< fraction of the stress error removed per step (-), 0 < alpha < 1
  double v_max = 0.5;     ///< velocity cap (m/s)
};

/// Infinite plane through `point` with unit `normal` pointing into the sample.
struct PlanarWall {
  std::string name;
  WallRole role = WallRole::none;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  WallMode mode = WallMode::fixed;
  double velocity = 0.0;       ///< prescribed speed along `normal` (m/s), velocity mode
  double target_stress = 0.0;  ///< servo target, compression positive (Pa)
  // State reported after each step:
  double force = 0.0;          ///< normal force the particles exert on the wall (N), compression +
  double stiffness = 0.0;      ///< summed normal contact stiffness on the wall (N/m)
  double stress = 0.0;         ///< force / area (Pa)
  double area = 0.0;           ///< loaded area used for stress (m^2), set by the driver geometry
  double current_velocity = 0.0;  ///< (m/s) along normal
};

/// Cylinder about the z axis through (cx, cy). Each segment (iz, itheta) has its own radius and
/// its own radial servo; it spans theta in [itheta, itheta+1) * 2 pi / n_theta and z in
/// [z_lo + iz h, z_lo + (iz+1) h] with h = (z_hi - z_lo)/n_z following the platens.
struct CylinderWall {
  double cx = 0.0, cy = 0.0;   ///< axis position (m)
  int n_z = 1, n_theta = 1;
  bool rigid = false;          ///< true: radii fixed (oedometer); false: each segment a servo
  double target_stress = 0.0;  ///< radial servo target, compression positive (Pa)
  double z_lo = 0.0, z_hi = 0.0;  ///< current axial extent (m), set from the platens each step
  std::vector<double> radius;     ///< per segment (m), index iz * n_theta + itheta
  std::vector<double> force;      ///< radial force on segment (N), compression +
  std::vector<double> stiffness;  ///< summed contact stiffness per segment (N/m)
  std::vector<double> stress;     ///< per segment (Pa)
  std::vector<double> velocity;   ///< radial velocity, outward + (m/s)

  int segments() const { return n_z * n_theta; }
  void init(double r0, int nz, int ntheta) {
    n_z = nz;
    n_theta = ntheta;
    radius.assign(static_cast<std::size_t>(nz * ntheta), r0);
    force.assign(radius.size(), 0.0);
    stiffness.assign(radius.size(), 0.0);
    stress.assign(radius.size(), 0.0);
    velocity.assign(radius.size(), 0.0);
  }
  /// Area of segment k (m^2): r_k * (2 pi / n_theta) * (z_hi - z_lo) / n_z.
  double segment_area(std::size_t k) const {
    return radius[k] * (2.0 * kPi / n_theta) * (z_hi - z_lo) / n_z;
  }
  /// Mean radial stress of the wall: total force over total area (Pa), compression positive.
  double mean_stress() const {
    double f = 0.0, a = 0.0;
    for (std::size_t k = 0; k < radius.size(); ++k) {
      f += force[k];
      a += segment_area(k);
    }
    return a > 0.0 ? f / a : 0.0;
  }
  double mean_radius() const {
    double s = 0.0;
    for (double r : radius) s += r;
    return radius.empty() ? 0.0 : s / static_cast<double>(radius.size());
  }
};

}  // namespace rd::dem
