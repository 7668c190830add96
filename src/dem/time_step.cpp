#include "dem/time_step.hpp"

#include <cmath>
#include <limits>

#include "dem/parallel_bond.hpp"

namespace rd::dem {

double critical_time_step(const DemState& s) {
  const ParticleStore& p = s.p;
  const std::size_t n = p.size();
  if (n == 0) return 0.0;
  std::vector<double> kt(n, 0.0), kr(n, 0.0);
  // Reference contact stiffness: the particle against its mirror image at 1 % overlap.
  std::visit(
      [&](const auto& law) {
        const auto prepared = law.prepare();
        for (std::size_t i = 0; i < n; ++i) {
          const auto ii = static_cast<Eigen::Index>(i);
          const double r = p.radius[ii];
          const ContactCoeffs c = prepared.coeffs(r, r, 0.5 * r, 0.5 * s.dyn_mass(ii), 0.01 * r);
          kt[i] = 6.0 * c.kn;
          kr[i] = 6.0 * c.kt * r * r;
        }
      },
      s.params.contact);
  const ParallelBondLaw bond(s.params.bond);
  for (std::size_t k = 0; k < s.b.size(); ++k) {
    const auto a = static_cast<std::size_t>(s.b.i[k]), b = static_cast<std::size_t>(s.b.j[k]);
    const double Ra = p.radius[static_cast<Eigen::Index>(a)], Rb = p.radius[static_cast<Eigen::Index>(b)];
    for (std::size_t q : {a, b}) {
      const auto [ktr, krot] = bond.time_step_stiffness(s.b.radius[static_cast<Eigen::Index>(k)], Ra, Rb,
                                                        p.radius[static_cast<Eigen::Index>(q)]);
      kt[q] += ktr;
      kr[q] += krot;
    }
  }
  double dt = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    const auto ii = static_cast<Eigen::Index>(i);
    const double m = s.dyn_mass(ii), I = p.inertia[ii] * s.params.density_scaling;
    dt = std::fmin(dt, std::sqrt(m / kt[i]));
    dt = std::fmin(dt, std::sqrt(I / kr[i]));
  }
  return s.params.time_step_safety * dt;
}

}  // namespace rd::dem
