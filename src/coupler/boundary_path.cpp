#include "coupler/boundary_path.hpp"

#include <algorithm>
#include <cmath>

#include "common/error.hpp"
#include "dem/boundary.hpp"

namespace rd::coupler {

RelaxStats apply_path(dem::DemEngine& e, const BoundaryPath& path, const RelaxCriterion& crit) {
  const std::int64_t bottom = e.wall_with_role(dem::WallRole::bottom), top = e.wall_with_role(dem::WallRole::top);
  if (bottom < 0 || top < 0) throw ModelError("an alteration path needs the bottom and top platens (build the sample first)");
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
  add(e.relax(crit));
  if (path.kind == PathKind::oedometric) {
    // Zero lateral strain from here on; the bottom platen is the fixed reference.
    dem::set_lateral(e, dem::WallMode::fixed, 0.0);
    e.set_wall_control(static_cast<std::size_t>(bottom), {dem::WallMode::fixed, path.sigma_v, 0.0});
    add(e.relax(crit));
  }
  return total;
}

}  // namespace rd::coupler
