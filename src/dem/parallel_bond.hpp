// reactdem DEM: the parallel-bond law, every part of it in one room.
// Physics: Potyondy & Cundall (2004), IJRMMS 41:1329, section 2.2 (their eqs. 5-14; restated in
// ../shared/reference/published.md):
//   section from the cement radius R:  A = pi R^2, I = pi R^4 / 4, J = pi R^4 / 2;
//   stiffnesses per area:              kn = Eb / (Ri + Rj) (Pa/m, the seed paper's L = Ri + Rj),
//                                      ks = kn / (kn/ks);
//   increments (eqs. 9-10):            dFn = -kn A dUn (compression +), dFs = -ks A dUs,
//                                      dMt = -ks J dTheta_n, dMb = -kn I dTheta_s;
//   break test (eqs. 12-13):           sigma = -Fn/A + |Mb| R/I >= sigma_c (tension),
//                                      tau = |Fs|/A + |Mt| R/J >= tau_c (shear);
//   energy:                            Fn^2/(2 kn A) + |Fs|^2/(2 ks A) + Mt^2/(2 ks J) + |Mb|^2/(2 kn I);
//   shrink (dissolution) R -> s R:     the stored force scales with the area (s^2), the moments
//                                      with the inertia (s^4): the cement that carried load is gone;
//                                      stress corrosion (Potyondy 2007) keeps the loads instead
//                                      (DemEngine::set_bond_radius's load_radius);
//   time-step stiffness per particle:  translational kn A, rotational kn I + ks A r^2.
// The cement-ring volume V(Rb) and its wetted area A(Rb) are geometry shared with the pore
// network, so they live once in pore/geometry (pore::cement_ring), not here: dem and pore must not
// include each other (DESIGN.md).
#pragma once
#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <utility>

#include "dem/bonds.hpp"
#include "common/constants.hpp"
#include "dem/params.hpp"
#include "dem/simd.hpp"

namespace rd::dem {

template <class T>
struct BondSectionT {
  T A, I, J;  ///< area (m^2), bending (m^4) and polar (m^4) moments of the cement disc
};
using BondSection = BondSectionT<double>;

/// T: double for one bond, Pack for kLanes bonds side by side (simd.hpp).
/// The motion of the two bonded particles that the bond update reads.
template <class T>
struct BondKinematicsT {
  Vec3T<T> xa, xb, va, vb, wa, wb;  ///< positions (m), velocities (m/s), spins (rad/s)
  T Ra, Rb;                          ///< particle radii (m)
};

/// The loads a bond stores between steps (P&C 2004 eqs. 9-10 are increments on them).
template <class T>
struct BondStoredT {
  T fn;               ///< normal force, compression positive (N)
  T mt;               ///< twisting moment on j about n (N m)
  Vec3T<T> fs, mb;    ///< shear force (N) and bending moment (N m) on j
  Vec3T<T> n_prev;    ///< unit normal of the previous step
};

/// What one bond does to its particles this step, if it holds.
template <class T>
struct BondLoadT {
  Vec3T<T> force_b;   ///< force on particle j (N); particle i feels -force_b
  Vec3T<T> torque_a;  ///< torque on i (N m)
  Vec3T<T> torque_b;  ///< torque on j (N m)
};

struct ParallelBondLaw {
  double E;      ///< bond modulus Eb (Pa)
  double kn_kt;  ///< kn/ks (-)

  explicit ParallelBondLaw(const BondParams& p) : E(p.E), kn_kt(p.kn_kt) {}

  template <class T>
  static BondSectionT<T> section(T R) {
    const T A = kPi * R * R, I = 0.25 * kPi * R * R * R * R;
    return {A, I, 2.0 * I};
  }
  /// Normal stiffness per area kn = Eb / (Ri + Rj) (Pa/m).
  template <class T>
  T kn(T Ri, T Rj) const { return E / (Ri + Rj); }
  /// One explicit step of a bond of cement radius R (m): rotates the stored shear force and
  /// bending moment with the pair, adds the increments (eqs. 9-10), updates `st` (loads and the
  /// new normal) and returns the loads on the particles. The break test is separate
  /// (holds / break_mode), on the updated loads.
  template <class T>
  [[gnu::always_inline]] BondLoadT<T> advance(BondStoredT<T>& st, const BondKinematicsT<T>& kin, T R, double dt) const;
  /// A test without square roots that passes only bonds the exact test (break_mode) finds
  /// intact: true, or per lane, where the bond surely holds; where it fails, break_mode decides.
  template <class T>
  [[gnu::always_inline]] static auto surely_holds(T fn, const Vec3T<T>& fs, T mt, const Vec3T<T>& mb, T R, T sigma_c, T tau_c);
  /// The peak stresses of P&C 2004 eqs. (12)-(13) times the area A: {sigma A, tau A} (N), with
  /// sigma the largest tensile normal stress on the disc's rim (tension positive) and tau the
  /// largest shear stress.
  static std::pair<double, double> peak_stress_forces(double fn, const Eigen::Vector3d& fs, double mt,
                                                      const Eigen::Vector3d& mb, double R);
  /// The peak stresses {sigma, tau} (Pa) of bond k at its stored loads and current radius.
  static std::pair<double, double> peak_stresses(const BondStore& b, Eigen::Index k);
  /// 0 intact, 1 tension, 2 shear: the larger of sigma/sigma_c and tau/tau_c decides.
  static std::uint8_t break_mode(double fn, const Eigen::Vector3d& fs, double mt, const Eigen::Vector3d& mb,
                                 double R, double sigma_c, double tau_c);
  /// Elastic energy stored in bond k (J).
  double energy(const BondStore& b, Eigen::Index k, double Ri, double Rj) const;
  /// Sets the cement radius of bond k to `radius` (m), scaling the stored loads (s^2, s^4).
  static void rescale(BondStore& b, Eigen::Index k, double radius);
  /// Translational (N/m) and rotational (N m/rad) stiffness bond k adds to a particle of radius r.
  std::pair<double, double> time_step_stiffness(double R, double Ri, double Rj, double r) const;
  /// Bond radius (m) from the two particle radii by the rule (seed paper eq. 1, or P&C's min).
  static double radius_for(const BondParams& p, double ri, double rj) {
    return p.rule == BondRadiusRule::mean ? p.lambda * 0.5 * (ri + rj) : p.lambda * (ri < rj ? ri : rj);
  }
};


// ---- inline: called for every bond at every step

inline std::pair<double, double> ParallelBondLaw::peak_stress_forces(double fn, const Eigen::Vector3d& fs, double mt,
                                                                     const Eigen::Vector3d& mb, double R) {
  // P&C 2004 eq. (12)-(13): sigma_max = -Fn/A + |Ms| R/I, tau_max = |Fs|/A + |Mn| R/J. With
  // R/I = 4/(A R) and R/J = 2/(A R): sigma A = -Fn + 4 |Ms| / R, tau A = |Fs| + 2 |Mn| / R.
  const double inv_r = 1.0 / R;
  return {-fn + 4.0 * mb.norm() * inv_r, fs.norm() + 2.0 * std::fabs(mt) * inv_r};
}

inline std::pair<double, double> ParallelBondLaw::peak_stresses(const BondStore& b, Eigen::Index k) {
  const double R = b.radius[k];
  const auto [sa, ta] = peak_stress_forces(b.fn[k], b.fs.col(k), b.mt[k], b.mb.col(k), R);
  const double A = kPi * R * R;
  return {sa / A, ta / A};
}

template <class T>
inline auto ParallelBondLaw::surely_holds(T fn, const Vec3T<T>& fs, T mt, const Vec3T<T>& mb, T R, T sigma_c, T tau_c) {
  // sigma A = -Fn + 4 |Mb| / R < sc  <=>  16 |Mb|^2 / R^2 < (sc + Fn)^2 with sc + Fn > 0, and
  // tau A = |Fs| + 2 |Mt| / R < tc  <=>  |Fs|^2 < (tc - 2 |Mt| / R)^2 with the bracket > 0. Each
  // right side is lowered by 1e-12 of the magnitudes involved, far above the rounding of either
  // form (~1e-15), so the test passes a bond only where the exact one says intact too: the
  // decisions, and so the results, are those of the exact test alone.
  const T A = kPi * R * R;
  const T sc = sigma_c * A, tc = tau_c * A;
  const T inv_r = 1.0 / R;
  const T abs_mt = pick(mt < 0.0, T(-mt), mt), abs_fn = pick(fn < 0.0, T(-fn), fn);
  const T m_term = 2.0 * abs_mt * inv_r;
  const T s_room = sc + fn - 1e-12 * (sc + abs_fn);
  const T t_room = tc - m_term - 1e-12 * (tc + m_term);
  return (s_room > 0.0) & (t_room > 0.0) & (16.0 * squared_norm(mb) * inv_r * inv_r < s_room * s_room) &
         (squared_norm(fs) < t_room * t_room);
}

inline std::uint8_t ParallelBondLaw::break_mode(double fn, const Eigen::Vector3d& fs, double mt, const Eigen::Vector3d& mb, double R,
                                         double sigma_c, double tau_c) {
  if (surely_holds(fn, fs, mt, mb, R, sigma_c, tau_c)) return 0;
  // The test against the strengths needs no division by A (sigma_c, tau_c > 0).
  const auto [sigma_a, tau_a] = peak_stress_forces(fn, fs, mt, mb, R);
  const double A = kPi * R * R;
  const double sc = sigma_c * A, tc = tau_c * A;
  if (sigma_a >= sc || tau_a >= tc) return sigma_a * tc >= tau_a * sc ? 1 : 2;  // the larger ratio decides
  return 0;
}

template <class T>
inline BondLoadT<T> ParallelBondLaw::advance(BondStoredT<T>& st, const BondKinematicsT<T>& q, T R, double dt) const {
  using V = Vec3T<T>;
  const V d = q.xb - q.xa;
  const T dist = root(squared_norm(d));
  const V nrm = T(1.0 / dist) * d;  // one division, not three
  // Rotate the stored shear force and bending moment with the bond: tilt of the normal plus
  // the mean spin about it (P&C 2004 sec. 2.2; as in PFC and LAMMPS bpm).
  const V tilt = cross(st.n_prev, nrm) + T(0.5 * dot(V(q.wa + q.wb), nrm) * dt) * nrm;
  V fs = st.fs + cross(tilt, st.fs), mb = st.mb + cross(tilt, st.mb);
  fs -= dot(fs, nrm) * nrm;
  mb -= dot(mb, nrm) * nrm;
  const T gap_half = 0.5 * (dist - q.Ra - q.Rb);
  // Branch vectors to the bond centre: ra = la n, rb = -lb n (one cross product each side, as
  // in the contact loop).
  const T la = q.Ra + gap_half, lb = q.Rb + gap_half;
  const V vr = V(q.vb - q.va) - cross(V(la * q.wa + lb * q.wb), nrm);
  const T vn = dot(vr, nrm);
  const V vt = vr - vn * nrm;
  const BondSectionT<T> s = section(R);
  const T knb = kn(q.Ra, q.Rb), ksb = knb / kn_kt;  // (Pa/m), P&C 2004 with L = Ri + Rj
  const V dw = dt * V(q.wb - q.wa);
  const T dwn = dot(dw, nrm);
  // P&C 2004 eq. (9)-(10): dFn = kn A dUn, dFs = -ks A dUs, dMn = -ks J dThn, dMs = -kn I dThs
  st.fn = st.fn - knb * s.A * vn * dt;
  st.fs = fs - dt * V(T(ksb * s.A) * vt);
  st.mt = st.mt - ksb * s.J * dwn;
  st.mb = mb - T(knb * s.I) * V(dw - dwn * nrm);
  st.n_prev = nrm;
  const V F = st.fn * nrm + st.fs;  // on b
  const V M = st.mt * nrm + st.mb;  // on b
  const V nxf = cross(nrm, F);
  return {F, V(-la * nxf - M), V(M - lb * nxf)};  // force_b, torque_a, torque_b
}

}  // namespace rd::dem
