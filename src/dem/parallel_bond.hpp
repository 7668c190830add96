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

namespace rd::dem {

struct BondSection {
  double A, I, J;  ///< area (m^2), bending (m^4) and polar (m^4) moments of the cement disc
};

/// The motion of the two bonded particles that the bond update reads.
struct BondKinematics {
  Eigen::Vector3d xa, xb, va, vb, wa, wb;  ///< positions (m), velocities (m/s), spins (rad/s)
  double Ra, Rb;                            ///< particle radii (m)
};

/// What one bond does to its particles this step.
struct BondLoad {
  Eigen::Vector3d force_b;   ///< force on particle j (N); particle i feels -force_b
  Eigen::Vector3d torque_a;  ///< torque on i (N m)
  Eigen::Vector3d torque_b;  ///< torque on j (N m)
  std::uint8_t brk;          ///< 0 intact, 1 tension, 2 shear (then the load is zero)
};

struct ParallelBondLaw {
  double E;      ///< bond modulus Eb (Pa)
  double kn_kt;  ///< kn/ks (-)

  explicit ParallelBondLaw(const BondParams& p) : E(p.E), kn_kt(p.kn_kt) {}

  static BondSection section(double R);
  /// Normal stiffness per area kn = Eb / (Ri + Rj) (Pa/m).
  double kn(double Ri, double Rj) const { return E / (Ri + Rj); }
  /// One explicit step of bond k: rotates the stored shear force and bending moment with the
  /// pair, adds the increments, stores them and the new normal in `b`, applies the break test.
  [[gnu::always_inline]] BondLoad update(BondStore& b, Eigen::Index k, const BondKinematics& kin, double dt) const;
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

inline BondSection ParallelBondLaw::section(double R) {
  const double A = kPi * R * R, I = 0.25 * kPi * R * R * R * R;
  return {A, I, 2.0 * I};
}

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

inline std::uint8_t ParallelBondLaw::break_mode(double fn, const Eigen::Vector3d& fs, double mt, const Eigen::Vector3d& mb, double R,
                                         double sigma_c, double tau_c) {
  // The test against the strengths needs no division by A (sigma_c, tau_c > 0).
  const double A = kPi * R * R;
  const double sc = sigma_c * A, tc = tau_c * A;
  const double inv_r = 1.0 / R;
  // A filter without square roots for the common case, an intact bond far from its strength:
  // sigma A = -Fn + 4 |Mb| / R < sc  <=>  16 |Mb|^2 / R^2 < (sc + Fn)^2 with sc + Fn > 0, and
  // tau A = |Fs| + 2 |Mt| / R < tc  <=>  |Fs|^2 < (tc - 2 |Mt| / R)^2 with the bracket > 0. Each
  // right side is lowered by 1e-12 of the magnitudes involved, far above the rounding of either
  // form (~1e-15), so the filter passes a bond only where the exact test below says intact too:
  // the decisions, and so the results, are those of the exact test alone.
  const double m_term = 2.0 * std::fabs(mt) * inv_r;
  const double s_room = sc + fn - 1e-12 * (sc + std::fabs(fn));
  const double t_room = tc - m_term - 1e-12 * (tc + m_term);
  if (s_room > 0.0 && t_room > 0.0 && 16.0 * mb.squaredNorm() * inv_r * inv_r < s_room * s_room &&
      fs.squaredNorm() < t_room * t_room)
    return 0;
  const auto [sigma_a, tau_a] = peak_stress_forces(fn, fs, mt, mb, R);
  if (sigma_a >= sc || tau_a >= tc) return sigma_a * tc >= tau_a * sc ? 1 : 2;  // the larger ratio decides
  return 0;
}

inline BondLoad ParallelBondLaw::update(BondStore& b, Eigen::Index k, const BondKinematics& q, double dt) const {
  const Eigen::Vector3d d = q.xb - q.xa;
  const double dist = d.norm();
  const Eigen::Vector3d nrm = d / dist;
  // Rotate the stored shear force and bending moment with the bond: tilt of the normal plus
  // the mean spin about it (P&C 2004 sec. 2.2; as in PFC and LAMMPS bpm).
  const Eigen::Vector3d tilt = b.n_prev.col(k).cross(nrm) + (0.5 * (q.wa + q.wb).dot(nrm) * dt) * nrm;
  Eigen::Vector3d fs = b.fs.col(k), mb = b.mb.col(k);
  fs += tilt.cross(fs);
  mb += tilt.cross(mb);
  fs -= fs.dot(nrm) * nrm;
  mb -= mb.dot(nrm) * nrm;
  const double gap_half = 0.5 * (dist - q.Ra - q.Rb);
  // Branch vectors to the bond centre: ra = la n, rb = -lb n (one cross product each side, as
  // in the contact loop).
  const double la = q.Ra + gap_half, lb = q.Rb + gap_half;
  const Eigen::Vector3d vr = (q.vb - q.va) - (la * q.wa + lb * q.wb).cross(nrm);
  const double vn = vr.dot(nrm);
  const Eigen::Vector3d vt = vr - vn * nrm;
  const double R = b.radius[k];
  const BondSection s = section(R);
  const double knb = kn(q.Ra, q.Rb), ksb = knb / kn_kt;  // (Pa/m), P&C 2004 with L = Ri + Rj
  const Eigen::Vector3d dw = (q.wb - q.wa) * dt;
  const double dwn = dw.dot(nrm);
  // P&C 2004 eq. (9)-(10): dFn = kn A dUn, dFs = -ks A dUs, dMn = -ks J dThn, dMs = -kn I dThs
  const double fn = b.fn[k] - knb * s.A * vn * dt;
  fs -= ksb * s.A * vt * dt;
  const double mt = b.mt[k] - ksb * s.J * dwn;
  mb -= knb * s.I * (dw - dwn * nrm);
  b.fn[k] = fn;
  b.fs.col(k) = fs;
  b.mt[k] = mt;
  b.mb.col(k) = mb;
  b.n_prev.col(k) = nrm;
  BondLoad out;
  out.brk = break_mode(fn, fs, mt, mb, R, b.sigma_c[k], b.tau_c[k]);
  if (out.brk) {
    out.force_b.setZero();
    out.torque_a.setZero();
    out.torque_b.setZero();
    return out;
  }
  const Eigen::Vector3d F = fn * nrm + fs;  // on b
  const Eigen::Vector3d M = mt * nrm + mb;  // on b
  const Eigen::Vector3d nxf = nrm.cross(F);
  out.force_b = F;
  out.torque_b = M - lb * nxf;
  out.torque_a = -la * nxf - M;
  return out;
}

}  // namespace rd::dem
