// reactdem DEM: the contact kernel shared by particle-particle and particle-wall contacts: the
// law's normal force with its dashpot, the incremental tangential spring with Coulomb limit
// (Cundall & Strack 1979), and the optional elastic-plastic rolling resistance (Ai, Chen, Rotter &
// Ooi 2011, Powder Technol. 206:269, type A, eqs. 9-12; kr = 2.25 kn mu_r^2 R*^2 after Iwashita &
// Oda 1998, |Mr| <= mu_r R* Fn). The normal and tangential parts come from the law's coefficients
// (contact_laws.hpp), so every registered law gets the same sub-models.
#pragma once
#include <Eigen/Core>
#include <cmath>

#include "dem/contact_laws.hpp"

namespace rd::dem {

using Vec3 = Eigen::Vector3d;

/// Projects a history vector onto the current tangent plane (the contact frame rotated by less
/// than 1e-3 rad in a step; as LAMMPS gran/*/history does, the length is not restored: the loss is
/// second order in the rotation per step).
[[gnu::always_inline]] inline void project_into_plane(Vec3& u, const Vec3& n) { u -= u.dot(n) * n; }

/// One contact: the law's normal force, incremental tangential spring with Coulomb limit, and
/// optional rolling resistance. `n` points from body i to body j, `vr` is the velocity of j
/// relative to i at the contact point, `wrel` = omega_j - omega_i. Returns the force on j, the
/// rolling moment on j and the normal tangent stiffness.
template <bool Rolling, class Law>
[[gnu::always_inline]] inline void contact_kernel(const Law& law, bool limit_damping, double ri, double rj, double reff, double meff,
                           double delta, const Vec3& n, const Vec3& vr, const Vec3& wrel, double dt, Vec3& us,
                           Vec3& ur, Vec3& force_j, Vec3& mroll_j, double& kn) {
  const ContactCoeffs c = law.coeffs(ri, rj, reff, meff, delta);
  kn = c.kn;
  const double vn = vr.dot(n);
  const Vec3 vt = vr - vn * n;
  double fn = c.fn_elastic - c.gn * vn;
  if (limit_damping && fn < 0.0) fn = 0.0;
  project_into_plane(us, n);
  us += vt * dt;
  Vec3 ft = -c.kt * us - c.gt * vt;
  const double fmax = law.mu * (fn > 0.0 ? fn : 0.0);
  const double ft2 = ft.squaredNorm();
  if (ft2 > fmax * fmax) {
    ft *= (ft2 > 0.0 ? fmax / std::sqrt(ft2) : 0.0);
    us = -(ft + c.gt * vt) / c.kt;  // spring stretched to the sliding limit
  }
  force_j = fn * n + ft;
  if constexpr (Rolling) {
    project_into_plane(ur, n);
    const Vec3 wt = wrel - wrel.dot(n) * n;
    ur += wt * dt;
    const double kr = 2.25 * c.kn * law.mu_roll * law.mu_roll * reff * reff;
    Vec3 m = -kr * ur;
    const double mmax = law.mu_roll * reff * (fn > 0.0 ? fn : 0.0);
    const double m2 = m.squaredNorm();
    if (m2 > mmax * mmax) {
      m *= (m2 > 0.0 ? mmax / std::sqrt(m2) : 0.0);
      ur = -m / kr;
    }
    mroll_j = m;
  } else {
    mroll_j.setZero();
  }
}

}  // namespace rd::dem
