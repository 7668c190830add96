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
//   time-step stiffness per particle:  translational kn A, rotational kn I + ks A r^2.
// The cement-ring volume V(Rb) and its wetted area A(Rb) are geometry shared with the pore
// network, so they live once in pore/geometry (pore::cement_ring), not here: dem and pore must not
// include each other (DESIGN.md).
#pragma once
#include <Eigen/Core>
#include <cstdint>

#include "dem/bonds.hpp"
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
  BondLoad update(BondStore& b, Eigen::Index k, const BondKinematics& kin, double dt) const;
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

}  // namespace rd::dem
