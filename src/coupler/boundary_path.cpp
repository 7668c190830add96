#include "coupler/boundary_path.hpp"

#include <algorithm>
#include <cmath>

#include "common/error.hpp"
#include "dem/boundary.hpp"

namespace rd::coupler {

double servo_error(const dem::DemEngine& e) {
  double err = 0.0;
  for (const auto& w : e.walls())
    if (w.mode == dem::WallMode::servo && w.target_stress > 0.0) err = std::fmax(err, std::fabs(w.stress / w.target_stress - 1.0));
  if (const auto* c = e.cylinder(); c && !c->rigid && c->target_stress > 0.0)
    err = std::fmax(err, std::fabs(c->mean_stress() / c->target_stress - 1.0));
  return err;
}

RelaxStats relax_quasi_static(dem::DemEngine& e, const RelaxCriterion& crit) {
  RelaxStats r;
  int passes = 0;
  double ke_prev = e.kinetic_energy();
  const auto* cyl = e.cylinder();
  const double tol = cyl && !cyl->rigid ? crit.force_tolerance_segmented : crit.force_tolerance;
  while (r.steps < crit.max_steps) {
    const long n = std::min(crit.check_interval, crit.max_steps - r.steps);
    e.run(n);
    r.steps += n;
    r.unbalanced_ratio = e.unbalanced_ratio();
    r.stress_error = servo_error(e);
    const double ke = e.kinetic_energy();
    const bool calm = ke >= 0.9 * ke_prev || ke == 0.0;
    ke_prev = ke;
    passes = (r.unbalanced_ratio < tol && r.stress_error < crit.stress_tolerance) ? passes + 1 : 0;
    if (passes >= 2 && calm) {
      r.converged = true;
      break;
    }
  }
  return r;
}

RelaxStats apply_path(dem::DemEngine& e, const BoundaryPath& path, const RelaxCriterion& crit) {
  dem::PlanarWall* bottom = dem::find_wall(e, "bottom");
  dem::PlanarWall* top = dem::find_wall(e, "top");
  if (!bottom || !top) throw ModelError("an alteration path needs platens named 'bottom' and 'top' (build the sample first)");
  if (!(path.sigma_v > 0.0)) throw InputError("the alteration path needs an axial stress > 0 Pa");
  RelaxStats total;
  auto add = [&](const RelaxStats& s) {
    total.steps += s.steps;
    total.converged = s.converged;
    total.unbalanced_ratio = s.unbalanced_ratio;
    total.stress_error = s.stress_error;
  };
  // Consolidation: the stresses the path holds, with every boundary a servo.
  const double lateral = path.kind == PathKind::triaxial ? path.sigma_h
                         : path.kind == PathKind::isotropic ? path.sigma_v
                         : (path.initial_k0 > 0.0 ? path.initial_k0 * path.sigma_v : 0.0);
  dem::set_platens(e, dem::WallMode::servo, path.sigma_v);
  if (lateral > 0.0) dem::set_lateral(e, dem::WallMode::servo, lateral);
  else dem::set_lateral(e, dem::WallMode::fixed, 0.0);
  add(relax_quasi_static(e, crit));
  if (path.kind == PathKind::oedometric) {
    // Zero lateral strain from here on; the bottom platen is the fixed reference.
    dem::set_lateral(e, dem::WallMode::fixed, 0.0);
    bottom->mode = dem::WallMode::fixed;
    add(relax_quasi_static(e, crit));
  }
  return total;
}

}  // namespace rd::coupler
