// reactdem DEM: relaxation to static equilibrium (relax.hpp states the criterion and the methods).
#include <algorithm>
#include <cmath>

#include "dem/boundary.hpp"
#include "dem/engine.hpp"

namespace rd::dem {

double servo_error(const DemState& s) {
  double err = 0.0;
  for (const auto& w : s.bnd.walls)
    if (w.mode == WallMode::servo && w.target_stress > 0.0) err = std::fmax(err, std::fabs(w.stress / w.target_stress - 1.0));
  if (const auto& c = s.bnd.cylinder; c && !c->rigid && c->target_stress > 0.0)
    err = std::fmax(err, std::fabs(c->mean_stress() / c->target_stress - 1.0));
  return err;
}

namespace {

/// FIRE parameters (Bitzek et al. 2006, their recommended values): N_min = 5, f_inc = 1.1,
/// f_dec = 0.5, alpha_start = 0.1, f_alpha = 0.99; dt_max = 2 x the run's step (the run's step is
/// half the critical one: dt_max is the critical step itself, the explicit scheme's bound).
struct Fire {
  double alpha = 0.1, dt = 0.0, dt_max = 0.0;
  long positive = 0;
  static constexpr long kNmin = 5;
  static constexpr double kFinc = 1.1, kFdec = 0.5, kAlphaStart = 0.1, kFalpha = 0.99;

  /// One FIRE update of the velocities after a step: power P = F.v + T.omega over the free
  /// particles; P > 0: v <- (1 - alpha) v + alpha |v| F/|F| (and the spins), and after N_min such
  /// steps the step grows and alpha shrinks; P <= 0: the particles stop, the step halves.
  /// Returns the time step for the next step.
  double update(ParticleStore& p) {
    double P = 0.0, vv = 0.0, ff = 0.0, ww = 0.0, tt = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.flags[i] & kFixed) continue;
      const auto ii = static_cast<Eigen::Index>(i);
      P += p.f.col(ii).dot(p.v.col(ii)) + p.torque.col(ii).dot(p.omega.col(ii));
      vv += p.v.col(ii).squaredNorm();
      ff += p.f.col(ii).squaredNorm();
      ww += p.omega.col(ii).squaredNorm();
      tt += p.torque.col(ii).squaredNorm();
    }
    if (P > 0.0) {
      const double cv = ff > 0.0 ? alpha * std::sqrt(vv / ff) : 0.0, cw = tt > 0.0 ? alpha * std::sqrt(ww / tt) : 0.0;
      for (std::size_t i = 0; i < p.size(); ++i) {
        if (p.flags[i] & kFixed) continue;
        const auto ii = static_cast<Eigen::Index>(i);
        p.v.col(ii) = (1.0 - alpha) * p.v.col(ii) + cv * p.f.col(ii);
        p.omega.col(ii) = (1.0 - alpha) * p.omega.col(ii) + cw * p.torque.col(ii);
      }
      if (++positive > kNmin) {
        dt = std::fmin(dt * kFinc, dt_max);
        alpha *= kFalpha;
      }
    } else {
      for (std::size_t i = 0; i < p.size(); ++i) {
        if (p.flags[i] & kFixed) continue;
        p.v.col(static_cast<Eigen::Index>(i)).setZero();
        p.omega.col(static_cast<Eigen::Index>(i)).setZero();
      }
      positive = 0;
      dt *= kFdec;
      alpha = kAlphaStart;
    }
    return dt;
  }
};

}  // namespace

namespace {

/// Boundary strain from state `b` to state `a`, relative to the dimensions of `ref` (-): axial from
/// the platens, lateral from the cylinder radius or the two box widths, summed in absolute value.
double strain_between(const SampleGeometry& ref, const SampleGeometry& a, const SampleGeometry& b) {
  double e = ref.height > 0.0 ? std::fabs(a.height - b.height) / ref.height : 0.0;
  if (ref.radius > 0.0) e += std::fabs(a.radius - b.radius) / ref.radius;
  else {
    if (ref.width_x > 0.0) e += std::fabs(a.width_x - b.width_x) / ref.width_x;
    if (ref.width_y > 0.0) e += std::fabs(a.width_y - b.width_y) / ref.width_y;
  }
  return e;
}

}  // namespace

RelaxStats DemEngine::relax(const RelaxCriterion& crit) {
  RelaxStats r;
  const SampleGeometry g_start = sample_geometry(*this);
  SampleGeometry g_prev = g_start;
  int passes = 0;
  double ke_prev = kinetic_energy();
  const auto* cyl = cylinder();
  const double tol = cyl && !cyl->rigid ? crit.force_tolerance_segmented : crit.force_tolerance;
  // FIRE replaces the local damping while it runs; both come back afterwards.
  const bool fire = crit.method == RelaxMethod::fire;
  if (s_.clock.dt <= 0.0) s_.clock.dt = s_.params.time_step > 0.0 ? s_.params.time_step : critical_time_step();
  const double dt0 = s_.clock.dt, damping0 = s_.params.local_damping;
  Fire f;
  f.dt = dt0;
  f.dt_max = 2.0 * dt0;
  if (fire) s_.params.local_damping = 0.0;
  while (r.steps < crit.max_steps) {
    const long n = std::min(crit.check_interval, crit.max_steps - r.steps);
    if (fire) {
      for (long k = 0; k < n; ++k) {
        step();
        s_.clock.dt = f.update(s_.p);
      }
    } else {
      run(n);
    }
    r.steps += n;
    r.unbalanced_ratio = unbalanced_ratio();
    r.stress_error = servo_error(s_);
    const double ke = kinetic_energy();
    const bool calm = ke >= 0.9 * ke_prev || ke == 0.0;
    ke_prev = ke;
    const SampleGeometry g = sample_geometry(*this);
    const double total = strain_between(g_start, g, g_start), last = strain_between(g_start, g, g_prev);
    g_prev = g;
    r.boundary_motion = total > 0.0 ? last / total : 0.0;
    const bool at_rest = crit.boundary_motion_tolerance <= 0.0 || last <= crit.boundary_motion_tolerance * total;
    passes = (r.unbalanced_ratio < tol && r.stress_error < crit.stress_tolerance && at_rest) ? passes + 1 : 0;
    if (passes >= 2 && calm) {
      r.converged = true;
      break;
    }
  }
  s_.clock.dt = dt0;
  s_.params.local_damping = damping0;
  return r;
}

RelaxStats DemEngine::relax(double tolerance, long max_steps) {
  RelaxStats r;
  for (r.steps = 0; r.steps < max_steps;) {
    for (int k = 0; k < 10 && r.steps < max_steps; ++k, ++r.steps) step();
    r.unbalanced_ratio = unbalanced_ratio();
    if (r.unbalanced_ratio < tolerance) {
      r.converged = true;
      break;
    }
  }
  return r;
}

}  // namespace rd::dem
