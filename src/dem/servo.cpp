// reactdem DEM: wall servos (walls.hpp states the rule: Itasca PFC servo-control, Potyondy &
// Cundall 2004 section 3.1, v = G (sigma - sigma_target), G = alpha A / (k_w dt), |v| <= v_max)
// and the cylinder segments that follow the platens.
#include <algorithm>
#include <cmath>
#include <limits>

#include "common/constants.hpp"
#include "dem/measure.hpp"
#include "dem/rooms.hpp"

namespace rd::dem {

void follow_platens(DemState& s) {
  if (!s.bnd.cylinder) return;
  // The lateral segments span the platens (the walls with the bottom and top roles).
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto& w : s.bnd.walls) {
    if (w.role == WallRole::bottom) lo = std::fmin(lo, w.point.z());
    else if (w.role == WallRole::top) hi = std::fmax(hi, w.point.z());
  }
  if (std::isfinite(lo) && std::isfinite(hi)) {
    s.bnd.cylinder->z_lo = lo;
    s.bnd.cylinder->z_hi = hi;
  }
}

void update_servos(DemState& s) {
  const double dt = s.clock.dt;
  const ServoSettings& sv = s.params.servo;
  const double sk = s.pairs.skin;
  std::vector<PlanarWall>& walls = s.bnd.walls;
  std::optional<CylinderWall>& cylinder = s.bnd.cylinder;
  // Areas for the stress of each planar wall: the cross-section normal to its role's axis (a
  // wall without a role keeps the area its builder set).
  for (std::size_t w = 0; w < walls.size(); ++w) {
    PlanarWall& wl = walls[w];
    const int ax = axis_of(wl.role);
    if (ax >= 0 && cylinder) {
      const double r = cylinder->mean_radius();
      wl.area = kPi * r * r;
    } else if (ax >= 0) {
      const auto e1 = extent(s, (ax + 1) % 3), e2 = extent(s, (ax + 2) % 3);
      wl.area = (e1.second - e1.first) * (e2.second - e2.first);
    }
    wl.stress = wl.area > 0.0 ? wl.force / wl.area : 0.0;
    if (wl.mode == WallMode::velocity) {
      wl.current_velocity = wl.velocity;
    } else if (wl.mode == WallMode::servo) {
      // Positive velocity moves the wall into the sample; too little stress pushes it in.
      double v;
      if (wl.stiffness > 0.0) v = sv.alpha * wl.area * (wl.target_stress - wl.stress) / (wl.stiffness * dt);
      else v = sv.v_max;
      wl.current_velocity = std::clamp(v, -sv.v_max, sv.v_max);
    } else {
      wl.current_velocity = 0.0;
    }
    wl.point += wl.current_velocity * dt * wl.normal;
    if (w < s.bnd.wall_ref.size() && std::fabs(wl.point.dot(wl.normal) - s.bnd.wall_ref[w]) > 0.5 * sk) s.clock.need_rebuild = true;
  }
  if (!cylinder) return;
  CylinderWall& cy = *cylinder;
  double k_mean = 0.0;
  for (double k : cy.stiffness) k_mean += k;
  k_mean /= static_cast<double>(std::max(1, cy.segments()));
  for (int seg = 0; seg < cy.segments(); ++seg) {
    const auto k = static_cast<std::size_t>(seg);
    const double area = cy.segment_area(k);
    cy.stress[k] = area > 0.0 ? cy.force[k] / area : 0.0;
    if (cy.rigid) {
      cy.velocity[k] = 0.0;
      continue;
    }
    // Outward motion (v > 0) when the stress exceeds the target. A segment with few or no
    // contacts (facing a shear band or a void) uses a quarter of the mean segment stiffness, so it
    // approaches at a speed set by the stress it misses instead of at v_max (no bang-bang).
    const double k_eff = std::fmax(cy.stiffness[k], 0.25 * k_mean);
    double v;
    if (k_eff > 0.0) v = sv.alpha * area * (cy.stress[k] - cy.target_stress) / (k_eff * dt);
    else v = -sv.v_max;
    // Retreat may be faster than approach: moving away cannot create contacts, so it cannot
    // overshoot into the sample (a failing sample pushes its lateral wall out quickly).
    cy.velocity[k] = std::clamp(v, -sv.v_max, 10.0 * sv.v_max);
    cy.radius[k] += cy.velocity[k] * dt;
    if (k < s.bnd.cyl_ref.size() && std::fabs(cy.radius[k] - s.bnd.cyl_ref[k]) > 0.5 * sk) s.clock.need_rebuild = true;
  }
}

}  // namespace rd::dem
