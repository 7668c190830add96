// reactdem DEM: relaxation to static equilibrium (relax.hpp states the criterion and the methods).
#include <algorithm>
#include <cmath>

#include "dem/engine.hpp"

namespace rd::dem {

double servo_error(const DemState& s) {
  double err = 0.0;
  for (const auto& w : s.bnd.walls)
    if (w.mode == WallMode::servo && w.target_stress > 0.0) err = std::fmax(err, std::fabs(w.stress / w.target_stress - 1.0));
  if (const auto& c = s.bnd.cylinder; c && !c->rigid && c->target_stress > 0.0)
    err = std::fmax(err, std::fabs(c->mean_stress() / c->target_stress - 1.0));
  return err;
}

RelaxStats DemEngine::relax(const RelaxCriterion& crit) {
  RelaxStats r;
  int passes = 0;
  double ke_prev = kinetic_energy();
  const auto* cyl = cylinder();
  const double tol = cyl && !cyl->rigid ? crit.force_tolerance_segmented : crit.force_tolerance;
  while (r.steps < crit.max_steps) {
    const long n = std::min(crit.check_interval, crit.max_steps - r.steps);
    run(n);
    r.steps += n;
    r.unbalanced_ratio = unbalanced_ratio();
    r.stress_error = servo_error(s_);
    const double ke = kinetic_energy();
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

RelaxStats DemEngine::relax(double tolerance, long max_steps) {
  RelaxStats r;
  for (r.steps = 0; r.steps < max_steps;) {
    for (int k = 0; k < 10 && r.steps < max_steps; ++k, ++r.steps) step();
    r.unbalanced_ratio = unbalanced_ratio();
    if (r.unbalanced_ratio < tolerance) {
      r.converged = true;
      break;
    }
  }
  return r;
}

}  // namespace rd::dem
