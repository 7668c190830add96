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
#include "dem/simd.hpp"

namespace rd::dem {

using Vec3 = Eigen::Vector3d;

/// Projects a history vector onto the current tangent plane (the contact frame rotated by less
/// than 1e-3 rad in a step; as LAMMPS gran/*/history does, the length is not restored: the loss is
/// second order in the rotation per step).
template <class V>
[[gnu::always_inline]] inline void project_into_plane(V& u, const V& n) { u -= dot(u, n) * n; }

/// One contact (T = double, V = Vec3) or kLanes contacts side by side (T = Pack, V = Vec3P; the
/// branches are selects, each lane computes what the scalar code computes): the law's normal
/// force, incremental tangential spring with Coulomb limit, and optional rolling resistance. `n`
/// points from body i to body j, `vr` is the velocity of j relative to i at the contact point,
/// `wrel` = omega_j - omega_i. Returns the force on j, the rolling moment on j and the normal
/// tangent stiffness.
template <bool Rolling, class Law, class T, class V>
[[gnu::always_inline]] inline void contact_kernel(const Law& law, bool limit_damping, T ri, T rj, T reff, T meff, T delta,
                                                  const V& n, const V& vr, const V& wrel, double dt, V& us, V& ur,
                                                  V& force_j, V& mroll_j, T& kn) {
  const ContactCoeffsT<T> c = law.coeffs(ri, rj, reff, meff, delta);
  kn = c.kn;
  const T zero = T{} * 0.0;
  const T vn = dot(vr, n);
  const V vt = vr - vn * n;
  T fn = c.fn_elastic - c.gn * vn;
  if (limit_damping) fn = pick(fn < 0.0, zero, fn);
  project_into_plane(us, n);
  us += dt * vt;
  V ft = -c.kt * us - c.gt * vt;
  const T fmax = law.mu * pick(fn > 0.0, fn, zero);
  const T ft2 = squared_norm(ft);
  const auto slide = ft2 > fmax * fmax;
  if (any(slide)) {
    const V ft_s = pick(ft2 > 0.0, fmax / root(ft2), zero) * ft;
    ft = pick(slide, ft_s, ft);
    us = pick(slide, V(-(ft + c.gt * vt) / c.kt), us);  // spring stretched to the sliding limit
  }
  force_j = fn * n + ft;
  if constexpr (Rolling) {
    project_into_plane(ur, n);
    const V wt = wrel - dot(wrel, n) * n;
    ur += dt * wt;
    const T kr = 2.25 * c.kn * law.mu_roll * law.mu_roll * reff * reff;
    V m = -kr * ur;
    const T mmax = law.mu_roll * reff * pick(fn > 0.0, fn, zero);
    const T m2 = squared_norm(m);
    const auto roll = m2 > mmax * mmax;
    if (any(roll)) {
      const V m_s = pick(m2 > 0.0, mmax / root(m2), zero) * m;
      m = pick(roll, m_s, m);
      ur = pick(roll, V(-m / kr), ur);
    }
    mroll_j = m;
  } else {
    mroll_j = zero_vec3(zero);
  }
}

}  // namespace rd::dem
