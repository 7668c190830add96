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
    if (is_lateral(w.role)) {
      s += w.stress;
      ++n;
    }
  return n ? s / n : 0.0;
}

double axial_stress(const DemEngine& e) {
  double s = 0.0;
  int n = 0;
  for (const auto& w : e.walls())
    if (is_platen(w.role)) {
      s += w.stress;
      ++n;
    }
  return n ? s / n : 0.0;
}

void set_lateral(DemEngine& e, WallMode mode, double stress) {
  for (std::size_t w = 0; w < e.walls().size(); ++w)
    if (is_lateral(e.walls()[w].role)) e.set_wall_control(w, {mode, stress, 0.0});
  e.set_cylinder_control(mode != WallMode::servo, stress);
}

void set_platens(DemEngine& e, WallMode mode, double stress) {
  for (std::size_t w = 0; w < e.walls().size(); ++w)
    if (is_platen(e.walls()[w].role)) e.set_wall_control(w, {mode, stress, 0.0});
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
