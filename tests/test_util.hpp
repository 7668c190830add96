// Shared helpers for the physics tests: small hand-built systems.
#pragma once
#include <Eigen/Core>

#include "dem/engine.hpp"
#include "dem/sample_builder.hpp"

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

/// A small cylindrical sample spec (diameter d, height h, nz x ntheta lateral segments).
inline dem::SampleSpec small_cylinder(double d, double h, int nz, int ntheta) {
  dem::SampleSpec s;
  s.shape = dem::SampleShape::cylinder;
  s.diameter = d;
  s.height = h;
  s.n_z = nz;
  s.n_theta = ntheta;
  return s;
}

}  // namespace rd::test
