// reactdem DEM: the parallel-bond law (Potyondy & Cundall 2004, section 2.2, eqs. 5-14); see
// parallel_bond.hpp for the equations.
#include "dem/parallel_bond.hpp"

#include <cmath>

#include "common/constants.hpp"

namespace rd::dem {

using Vec3 = Eigen::Vector3d;

BondSection ParallelBondLaw::section(double R) {
  const double A = kPi * R * R, I = 0.25 * kPi * R * R * R * R;
  return {A, I, 2.0 * I};
}

std::uint8_t ParallelBondLaw::break_mode(double fn, const Vec3& fs, double mt, const Vec3& mb, double R,
                                         double sigma_c, double tau_c) {
  const BondSection s = section(R);
  // P&C 2004 eq. (12)-(13): sigma_max = -Fn/A + |Ms| R/I, tau_max = |Fs|/A + |Mn| R/J
  const double sigma = -fn / s.A + mb.norm() * R / s.I;
  const double tau = fs.norm() / s.A + std::fabs(mt) * R / s.J;
  const double rs = sigma / sigma_c, rt = tau / tau_c;
  if (rs >= 1.0 || rt >= 1.0) return rs >= rt ? 1 : 2;
  return 0;
}

BondLoad ParallelBondLaw::update(BondStore& b, Eigen::Index k, const BondKinematics& q, double dt) const {
  const Vec3 d = q.xb - q.xa;
  const double dist = d.norm();
  const Vec3 nrm = d / dist;
  // Rotate the stored shear force and bending moment with the bond: tilt of the normal plus
  // the mean spin about it (P&C 2004 sec. 2.2; as in PFC and LAMMPS bpm).
  const Vec3 tilt = b.n_prev.col(k).cross(nrm) + (0.5 * (q.wa + q.wb).dot(nrm) * dt) * nrm;
  Vec3 fs = b.fs.col(k), mb = b.mb.col(k);
  fs += tilt.cross(fs);
  mb += tilt.cross(mb);
  fs -= fs.dot(nrm) * nrm;
  mb -= mb.dot(nrm) * nrm;
  const double gap_half = 0.5 * (dist - q.Ra - q.Rb);
  // Branch vectors to the bond centre: ra = la n, rb = -lb n (one cross product each side, as
  // in the contact loop).
  const double la = q.Ra + gap_half, lb = q.Rb + gap_half;
  const Vec3 vr = (q.vb - q.va) - (la * q.wa + lb * q.wb).cross(nrm);
  const double vn = vr.dot(nrm);
  const Vec3 vt = vr - vn * nrm;
  const double R = b.radius[k];
  const BondSection s = section(R);
  const double knb = kn(q.Ra, q.Rb), ksb = knb / kn_kt;  // (Pa/m), P&C 2004 with L = Ri + Rj
  const Vec3 dw = (q.wb - q.wa) * dt;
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
  const Vec3 F = fn * nrm + fs;  // on b
  const Vec3 M = mt * nrm + mb;  // on b
  const Vec3 nxf = nrm.cross(F);
  out.force_b = F;
  out.torque_b = M - lb * nxf;
  out.torque_a = -la * nxf - M;
  return out;
}

double ParallelBondLaw::energy(const BondStore& b, Eigen::Index k, double Ri, double Rj) const {
  const BondSection s = section(b.radius[k]);
  const double knb = kn(Ri, Rj), ksb = knb / kn_kt;
  return b.fn[k] * b.fn[k] / (2.0 * knb * s.A) + b.fs.col(k).squaredNorm() / (2.0 * ksb * s.A) +
         b.mt[k] * b.mt[k] / (2.0 * ksb * s.J) + b.mb.col(k).squaredNorm() / (2.0 * knb * s.I);
}

void ParallelBondLaw::rescale(BondStore& b, Eigen::Index k, double radius) {
  const double s = radius / b.radius[k];
  b.fn[k] *= s * s;
  b.fs.col(k) *= s * s;
  b.mt[k] *= s * s * s * s;
  b.mb.col(k) *= s * s * s * s;
  b.radius[k] = radius;
}

std::pair<double, double> ParallelBondLaw::time_step_stiffness(double R, double Ri, double Rj, double r) const {
  const BondSection s = section(R);
  const double knb = kn(Ri, Rj);
  return {knb * s.A, knb * s.I + knb / kn_kt * s.A * r * r};
}

}  // namespace rd::dem
