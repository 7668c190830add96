#include "dem/boundary.hpp"

#include <algorithm>
#include <cmath>

namespace rd::dem {

SampleGeometry sample_geometry(const DemEngine& e) {
  const auto z = e.extent(2), x = e.extent(0), y = e.extent(1);
  SampleGeometry g{z.second - z.first, x.second - x.first, y.second - y.first, 0.0, e.sample_volume()};
  if (const CylinderWall* c = e.cylinder()) g.radius = c->mean_radius();
  return g;
}

double lateral_stress(const DemEngine& e) {
  if (const CylinderWall* c = e.cylinder()) return c->mean_stress();
  double s = 0.0;
  int n = 0;
  for (const auto& w : e.walls())
    if (std::fabs(w.normal.z()) < 0.5) {
      s += w.stress;
      ++n;
    }
  return n ? s / n : 0.0;
}

double axial_stress(const DemEngine& e) {
  double s = 0.0;
  int n = 0;
  for (const auto& w : e.walls())
    if (std::fabs(w.normal.z()) > 0.5) {
      s += w.stress;
      ++n;
    }
  return n ? s / n : 0.0;
}

void set_lateral(DemEngine& e, WallMode mode, double stress) {
  for (auto& w : e.walls_mut())
    if (std::fabs(w.normal.z()) < 0.5) {
      w.mode = mode;
      w.target_stress = stress;
    }
  if (CylinderWall* c = e.cylinder_mut()) {
    c->rigid = mode != WallMode::servo;
    c->target_stress = stress;
    if (c->rigid) std::fill(c->velocity.begin(), c->velocity.end(), 0.0);
  }
}

void set_platens(DemEngine& e, WallMode mode, double stress) {
  for (auto& w : e.walls_mut())
    if (std::fabs(w.normal.z()) > 0.5) {
      w.mode = mode;
      w.target_stress = stress;
    }
}

PlanarWall* find_wall(DemEngine& e, const std::string& name) {
  for (auto& w : e.walls_mut())
    if (w.name == name) return &w;
  return nullptr;
}

Strains strains(const SampleGeometry& ref, const SampleGeometry& now) {
  Strains s;
  s.axial = 1.0 - now.height / ref.height;
  if (ref.radius > 0.0) s.lateral = 1.0 - now.radius / ref.radius;
  else s.lateral = 1.0 - 0.5 * (now.width_x / ref.width_x + now.width_y / ref.width_y);
  s.volumetric = 1.0 - now.volume / ref.volume;
  return s;
}

}  // namespace rd::dem
