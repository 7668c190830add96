// Shared helpers for the physics tests: small hand-built systems.
#pragma once
#include <Eigen/Core>

#include "dem/engine.hpp"

namespace rd::test {

/// Parameters with no damping of any kind (energy and stiffness tests).
inline dem::DemParams undamped_linear(double E = 1e9, double mu = 0.5) {
  dem::DemParams p;
  dem::LinearLaw l;
  l.E = E;
  l.mu = mu;
  l.beta = 0.0;
  p.contact = l;
  p.local_damping = 0.0;
  p.bond.E = E;
  p.bond.sigma_c = 1e30;
  p.bond.tau_c = 1e30;
  p.bond.lambda = 1.0;
  return p;
}

/// Two equal spheres on the x axis, centres at -d/2 and +d/2.
inline void add_pair(dem::DemEngine& e, double R, double d) {
  e.add_particle(Eigen::Vector3d(-0.5 * d, 0, 0), R);
  e.add_particle(Eigen::Vector3d(0.5 * d, 0, 0), R);
}

}  // namespace rd::test
