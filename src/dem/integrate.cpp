// reactdem DEM: time integration, leapfrog (Cundall & Strack 1979, as in PFC):
//   v(t + dt/2) = v(t - dt/2) + dt (F + F_damp) / m,   x(t + dt) = x(t) + dt v(t + dt/2),
//   omega likewise with the torque and I, orientation q(t + dt) = exp(dt omega / 2) q(t);
// local damping (Cundall 1987; P&C 2004 eq. 1): F_damp,k = -alpha |F_k| sign(v_k) per component.
// Masses and inertias are the physical ones times the density-scaling factor. Each particle first
// gathers its force and torque (gather.hpp), in the same loop.
#include <Eigen/Geometry>

#include "dem/gather.hpp"
#include "dem/parallel.hpp"
#include "dem/rooms.hpp"

namespace rd::dem {
namespace {

inline Eigen::Vector3d sgn(const Eigen::Vector3d& v) {
  return Eigen::Vector3d((v.x() > 0) - (v.x() < 0), (v.y() > 0) - (v.y() < 0), (v.z() > 0) - (v.z() < 0));
}

}  // namespace

void integrate(DemState& s, int& moved) {
  ParticleStore& p = s.p;
  const auto n = static_cast<std::int64_t>(p.size());
  const double dt = s.clock.dt, alpha = s.params.local_damping, scale = s.params.density_scaling;
  const double sk = s.pairs.skin;
  const double lim2 = 0.25 * sk * sk;
  const Eigen::Matrix3Xd& x_ref = s.pairs.x_ref;
  const bool orientation = s.params.track_orientation;
  // The pair loop's split (the same slots on the same thread); the region's end is the barrier.
  team_share_nowait(n, s.pairs.nl.offset, s.pairs.nl.block_shift, [&](std::int64_t i) {
    Eigen::Vector3d f = p.f.col(i), t = p.torque.col(i);
    gather_particle(s, static_cast<std::size_t>(i), f, t);
    p.f.col(i) = f;
    p.torque.col(i) = t;
    Eigen::Vector3d v = p.v.col(i), w = p.omega.col(i);
    if (!(p.flags[static_cast<std::size_t>(i)] & kFixed)) {  // fixed: moves with its prescribed v, omega
      const double m = p.mass[i] * scale, I = p.inertia[i] * scale;
      if (alpha > 0.0) {
        f -= alpha * f.cwiseAbs().cwiseProduct(sgn(v));
        t -= alpha * t.cwiseAbs().cwiseProduct(sgn(w));
      }
      v += dt / m * f;
      w += dt / I * t;
      p.v.col(i) = v;
      p.omega.col(i) = w;
    }
    p.x.col(i) += dt * v;
    // Quaternion: q <- exp(dt w / 2) q, with cos h and sin h / h (h = |w| dt / 2) to third order
    // (the rotation per step is < 1e-3 rad in any stable run: error < 1e-13), then renormalised.
    const double wn2 = orientation ? w.squaredNorm() : 0.0;
    if (wn2 > 0.0) {
      const double h2 = 0.25 * wn2 * dt * dt, c = 1.0 - 0.5 * h2, sh = 0.5 * dt * (1.0 - h2 / 6.0);
      const Eigen::Quaterniond dq(c, sh * w.x(), sh * w.y(), sh * w.z());
      Eigen::Quaterniond q(p.q(0, i), p.q(1, i), p.q(2, i), p.q(3, i));
      q = (dq * q).normalized();
      p.q.col(i) << q.w(), q.x(), q.y(), q.z();
    }
    if ((p.x.col(i) - x_ref.col(i)).squaredNorm() > lim2) {
#pragma omp atomic write
      moved = 1;
    }
  });
}

}  // namespace rd::dem
