#include "dem/engine.hpp"
#include "common/constants.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "common/error.hpp"

namespace rd::dem {
namespace {

using Vec3 = Eigen::Vector3d;
// Below this many items a loop runs on one thread: a parallel region costs more than the work.
// (Results do not depend on it: every loop writes its own slots.)
constexpr std::int64_t kParallelMin = 512;

/// Runs f(i) for i in [0, n): on the OpenMP team (dynamic chunks of 64: the cores of a shared
/// machine do not run at the same speed, and grains near walls have fewer neighbours) when n is
/// large, serially otherwise. Every f(i) writes its own slots only, so the result does not depend
/// on the thread count or the schedule.
template <class F>
inline void parallel_for(std::int64_t n, F&& f) {
  if (n > kParallelMin) {
#pragma omp parallel for schedule(dynamic, 64)
    for (std::int64_t i = 0; i < n; ++i) f(i);
  } else {
    for (std::int64_t i = 0; i < n; ++i) f(i);
  }
}

/// As parallel_for; returns true if any f(i) returned true.
template <class F>
inline bool parallel_any(std::int64_t n, F&& f) {
  int any = 0;
  if (n > kParallelMin) {
#pragma omp parallel for schedule(dynamic, 64) reduction(max : any)
    for (std::int64_t i = 0; i < n; ++i) any = std::max(any, f(i) ? 1 : 0);
  } else {
    for (std::int64_t i = 0; i < n; ++i) any = std::max(any, f(i) ? 1 : 0);
  }
  return any != 0;
}

inline std::uint64_t pair_key(std::int64_t a, std::int64_t b) {
  return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint64_t>(b);
}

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

inline Vec3 sgn(const Vec3& v) {
  return Vec3((v.x() > 0) - (v.x() < 0), (v.y() > 0) - (v.y() < 0), (v.z() > 0) - (v.z() < 0));
}

}  // namespace

DemEngine::DemEngine(DemParams params) : params_(std::move(params)) {}

// ----------------------------------------------------------------------------- set-up

std::int64_t DemEngine::add_particle(const Vec3& x, double radius, Mineral mineral) {
  if (!(radius > 0.0)) throw ModelError(fmt::format("particle radius must be > 0 m, got {:g}", radius));
  const std::size_t k = p_.size();
  p_.resize(k + 1);
  const std::int64_t id = next_pid_++;
  p_.id[k] = id;
  p_.x.col(static_cast<Eigen::Index>(k)) = x;
  p_.mineral[k] = mineral;
  slot_of_id_.push_back(static_cast<std::int64_t>(k));
  set_particle_radius(k, radius);
  need_rebuild_ = true;
  return id;
}

std::size_t DemEngine::add_wall(const PlanarWall& wall) {
  PlanarWall w = wall;
  w.normal.normalize();
  walls_.push_back(w);
  need_rebuild_ = true;
  return walls_.size() - 1;
}

void DemEngine::set_cylinder(const CylinderWall& cyl) {
  cylinder_ = cyl;
  need_rebuild_ = true;
}

double DemEngine::bond_radius_for(double ri, double rj) const {
  return params_.bond.rule == BondRadiusRule::mean ? params_.bond.lambda * 0.5 * (ri + rj)
                                                   : params_.bond.lambda * std::fmin(ri, rj);
}

std::size_t DemEngine::add_bond(std::size_t a, std::size_t b, Mineral cement, double sigma_c, double tau_c,
                               double radius, double radius0) {
  if (p_.id[a] > p_.id[b]) std::swap(a, b);
  const auto ia = static_cast<Eigen::Index>(a), ib = static_cast<Eigen::Index>(b);
  const std::size_t k = b_.size();
  b_.resize(k + 1);
  const auto kk = static_cast<Eigen::Index>(k);
  b_.id[k] = next_bid_++;
  b_.i[k] = static_cast<std::int32_t>(a);
  b_.j[k] = static_cast<std::int32_t>(b);
  const Vec3 d = p_.x.col(ib) - p_.x.col(ia);
  b_.length0[kk] = d.norm();
  b_.n_prev.col(kk) = d / d.norm();
  b_.radius0[kk] = radius0 > 0.0 ? radius0 : bond_radius_for(p_.radius[ia], p_.radius[ib]);
  b_.radius[kk] = radius > 0.0 ? radius : b_.radius0[kk];
  b_.sigma_c[kk] = sigma_c;
  b_.tau_c[kk] = tau_c;
  b_.cement[k] = cement;
  bonds_dirty_ = true;
  return k;
}

std::size_t DemEngine::install_bonds(std::mt19937_64& rng) {
  if (need_rebuild_) rebuild(collect_history());
  const BondParams& bp = params_.bond;
  std::normal_distribution<double> unit(0.0, 1.0);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  double total_fraction = 0.0;
  for (double f : bp.cement_fraction) total_fraction += f;
  std::size_t count = 0;
  // Existing bonds are not duplicated.
  std::vector<std::uint64_t> have;
  for (std::size_t k = 0; k < b_.size(); ++k)
    have.push_back(pair_key(p_.id[static_cast<std::size_t>(b_.i[k])], p_.id[static_cast<std::size_t>(b_.j[k])]));
  std::sort(have.begin(), have.end());
  for (std::size_t i = 0; i + 1 < nl_.offset.size(); ++i) {
    for (std::int32_t e = nl_.offset[i]; e < nl_.offset[i + 1]; ++e) {
      const auto j = static_cast<std::size_t>(nl_.partner[static_cast<std::size_t>(e)]);
      const auto ii = static_cast<Eigen::Index>(i), jj = static_cast<Eigen::Index>(j);
      const double gap = (p_.x.col(jj) - p_.x.col(ii)).norm() - p_.radius[ii] - p_.radius[jj];
      if (gap >= bp.gap_tolerance * std::fmin(p_.radius[ii], p_.radius[jj]) && gap > 0.0) continue;
      if (std::binary_search(have.begin(), have.end(), pair_key(p_.id[i], p_.id[j]))) continue;
      // Draws only for the options that are on, so the default streams stay as they were.
      if (bp.bonded_fraction < 1.0 && u01(rng) >= bp.bonded_fraction) continue;
      // Strengths: normal distribution truncated at 10 % of the mean (P&C 2004 use mean +- std).
      const double s = std::fmax(0.1, 1.0 + bp.strength_cv * unit(rng));
      const double t = std::fmax(0.1, 1.0 + bp.strength_cv * unit(rng));
      Mineral cement = bp.cement;
      if (total_fraction > 0.0) {
        double u = u01(rng) * total_fraction;
        for (std::size_t m = 0; m < bp.cement_fraction.size(); ++m) {
          if (u < bp.cement_fraction[m] || m + 1 == bp.cement_fraction.size()) {
            cement = static_cast<Mineral>(m);
            break;
          }
          u -= bp.cement_fraction[m];
        }
      }
      double rb = 0.0;
      if (bp.area_cv > 0.0) {
        // Lognormal factor of mean 1: sigma^2 = ln(1 + cv^2), mu = -sigma^2 / 2.
        const double s2 = std::log1p(bp.area_cv * bp.area_cv);
        const double factor = std::exp(-0.5 * s2 + std::sqrt(s2) * unit(rng));
        rb = std::fmin(bond_radius_for(p_.radius[ii], p_.radius[jj]) * std::sqrt(factor), std::fmin(p_.radius[ii], p_.radius[jj]));
      }
      add_bond(i, j, cement, bp.sigma_c * s, bp.tau_c * t, rb, rb);
      ++count;
    }
  }
  return count;
}

void DemEngine::set_time_step(double dt) {
  if (!(dt > 0.0)) throw ModelError(fmt::format("time step must be > 0 s, got {:g}", dt));
  dt_ = dt;
}

double DemEngine::skin() const {
  if (params_.skin > 0.0) return params_.skin;
  return p_.size() ? 0.1 * p_.radius.mean() : 0.0;
}

double DemEngine::critical_time_step() const {
  const std::size_t n = p_.size();
  if (n == 0) return 0.0;
  std::vector<double> kt(n, 0.0), kr(n, 0.0);
  const double kn_kt_contact = std::visit(
      [](const auto& l) {
        if constexpr (std::is_same_v<std::decay_t<decltype(l)>, LinearLaw>) return l.kn_kt;
        else return 1.0;
      },
      params_.contact);
  // Reference contact stiffness: the particle against its mirror image at 1 % overlap.
  for (std::size_t i = 0; i < n; ++i) {
    const double r = p_.radius[static_cast<Eigen::Index>(i)];
    const ContactCoeffs c = std::visit(
        [&](const auto& l) { return l.coeffs(r, r, 0.5 * r, 0.5 * dyn_mass(i), 0.01 * r); }, params_.contact);
    kt[i] = 6.0 * c.kn;
    kr[i] = 6.0 * c.kn / kn_kt_contact * r * r;
  }
  const double kn_kt = params_.bond.kn_kt;
  for (std::size_t k = 0; k < b_.size(); ++k) {
    const auto a = static_cast<std::size_t>(b_.i[k]), b = static_cast<std::size_t>(b_.j[k]);
    const double rb = b_.radius[static_cast<Eigen::Index>(k)];
    const double knb = params_.bond.E / (p_.radius[static_cast<Eigen::Index>(a)] + p_.radius[static_cast<Eigen::Index>(b)]);
    const double A = kPi * rb * rb, I = 0.25 * kPi * rb * rb * rb * rb;
    for (std::size_t s : {a, b}) {
      const double r = p_.radius[static_cast<Eigen::Index>(s)];
      kt[s] += knb * A;
      kr[s] += knb * I + knb / kn_kt * A * r * r;
    }
  }
  double dt = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    const double m = dyn_mass(i), I = p_.inertia[static_cast<Eigen::Index>(i)] * params_.density_scaling;
    dt = std::fmin(dt, std::sqrt(m / kt[i]));
    dt = std::fmin(dt, std::sqrt(I / kr[i]));
  }
  return params_.time_step_safety * dt;
}

// ----------------------------------------------------------------------------- coupler API

bool DemEngine::set_bond_radius(std::size_t bond, double radius) {
  if (bond >= b_.size()) throw ModelError(fmt::format("bond index {} out of range ({} bonds)", bond, b_.size()));
  const auto k = static_cast<Eigen::Index>(bond);
  if (radius < params_.bond.removal_fraction * b_.radius0[k] || !(radius > 0.0)) {
    remove_bond(bond, BreakCause::dissolved);
    return false;
  }
  const double s = radius / b_.radius[k];
  b_.fn[k] *= s * s;
  b_.fs.col(k) *= s * s;
  b_.mt[k] *= s * s * s * s;
  b_.mb.col(k) *= s * s * s * s;
  b_.radius[k] = radius;
  return true;
}

void DemEngine::set_particle_radius(std::size_t slot, double radius) {
  if (!(radius > 0.0)) throw ModelError(fmt::format("particle radius must be > 0 m, got {:g}; remove the particle instead", radius));
  const auto k = static_cast<Eigen::Index>(slot);
  p_.radius[k] = radius;
  p_.mass[k] = params_.density * 4.0 / 3.0 * kPi * radius * radius * radius;
  p_.inertia[k] = 0.4 * p_.mass[k] * radius * radius;
  need_rebuild_ = true;
}

std::int64_t DemEngine::slot_of(std::int64_t id) const {
  if (id < 0 || id >= static_cast<std::int64_t>(slot_of_id_.size())) return -1;
  return slot_of_id_[static_cast<std::size_t>(id)];
}

void DemEngine::remove_bond(std::size_t b, BreakCause cause) {
  const auto k = static_cast<Eigen::Index>(b);
  const auto a = static_cast<Eigen::Index>(b_.i[b]), c = static_cast<Eigen::Index>(b_.j[b]);
  events_.push_back({b_.id[b], p_.id[static_cast<std::size_t>(a)], p_.id[static_cast<std::size_t>(c)], t_,
                     0.5 * (p_.x.col(a) + p_.x.col(c)), cause});
  ++broken_[static_cast<std::size_t>(cause)];
  const std::size_t last = b_.size() - 1;
  if (b != last) {
    b_.move_slot(last, b);
    if (bf_.cols() > static_cast<Eigen::Index>(last)) {
      bf_.col(k) = bf_.col(static_cast<Eigen::Index>(last));
      bti_.col(k) = bti_.col(static_cast<Eigen::Index>(last));
      btj_.col(k) = btj_.col(static_cast<Eigen::Index>(last));
    }
  }
  b_.resize(last);
  bonds_dirty_ = true;
}

void DemEngine::remove_particle(std::size_t slot) {
  if (slot >= p_.size()) throw ModelError(fmt::format("particle slot {} out of range ({} particles)", slot, p_.size()));
  const HistoryKeyed h = collect_history();
  // Its bonds leave first (descending order keeps the indices of the others valid).
  for (std::size_t k = b_.size(); k-- > 0;)
    if (static_cast<std::size_t>(b_.i[k]) == slot || static_cast<std::size_t>(b_.j[k]) == slot)
      remove_bond(k, BreakCause::removed);
  const std::size_t last = p_.size() - 1;
  slot_of_id_[static_cast<std::size_t>(p_.id[slot])] = -1;
  if (slot != last) {
    p_.move_slot(last, slot);
    slot_of_id_[static_cast<std::size_t>(p_.id[slot])] = static_cast<std::int64_t>(slot);
    for (std::size_t k = 0; k < b_.size(); ++k) {
      if (static_cast<std::size_t>(b_.i[k]) == last) b_.i[k] = static_cast<std::int32_t>(slot);
      if (static_cast<std::size_t>(b_.j[k]) == last) b_.j[k] = static_cast<std::int32_t>(slot);
    }
  }
  p_.resize(last);
  bonds_dirty_ = true;
  rebuild(h);
}

// ----------------------------------------------------------------------------- neighbours

DemEngine::HistoryKeyed DemEngine::collect_history() const {
  HistoryKeyed h;
  const std::size_t n = nl_.offset.empty() ? 0 : nl_.offset.size() - 1;
  const bool valid = n == p_.size() && static_cast<Eigen::Index>(nl_.entries()) == us_.cols();
  if (valid) {
    std::vector<std::pair<std::uint64_t, std::size_t>> keyed;
    for (std::size_t i = 0; i < n; ++i)
      for (std::int32_t e = nl_.offset[i]; e < nl_.offset[i + 1]; ++e) {
        const auto ee = static_cast<Eigen::Index>(e);
        if (us_.col(ee).squaredNorm() > 0.0 || ur_.col(ee).squaredNorm() > 0.0)
          keyed.emplace_back(pair_key(p_.id[i], p_.id[static_cast<std::size_t>(nl_.partner[static_cast<std::size_t>(e)])]),
                             static_cast<std::size_t>(e));
      }
    std::sort(keyed.begin(), keyed.end());
    for (const auto& [key, e] : keyed) {
      h.pair_key.push_back(key);
      h.pair_us.emplace_back(us_.col(static_cast<Eigen::Index>(e)));
      h.pair_ur.emplace_back(ur_.col(static_cast<Eigen::Index>(e)));
    }
  }
  h.wall_us.resize(walls_.size());
  for (std::size_t w = 0; w < walls_.size() && w < wall_cand_.size(); ++w) {
    for (std::size_t c = 0; c < wall_cand_[w].size(); ++c) {
      const auto s = static_cast<std::size_t>(wall_cand_[w][c]);
      if (s < p_.size() && wall_us_[w].col(static_cast<Eigen::Index>(c)).squaredNorm() > 0.0)
        h.wall_us[w].emplace_back(p_.id[s], wall_us_[w].col(static_cast<Eigen::Index>(c)));
    }
    std::sort(h.wall_us[w].begin(), h.wall_us[w].end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  }
  for (std::size_t c = 0; c < cyl_cand_.size(); ++c) {
    const auto s = static_cast<std::size_t>(cyl_cand_[c]);
    if (s < p_.size() && cyl_us_.col(static_cast<Eigen::Index>(c)).squaredNorm() > 0.0)
      h.cyl_us.emplace_back(p_.id[s], cyl_us_.col(static_cast<Eigen::Index>(c)));
  }
  std::sort(h.cyl_us.begin(), h.cyl_us.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  return h;
}

void DemEngine::sort_particles() {
  // Cell order (cells of 2 r_max + skin, z-major), ties by id: neighbours sit close in memory.
  const std::size_t n = p_.size();
  if (n < 2) return;
  const Eigen::Vector3d lo = p_.x.rowwise().minCoeff();
  const double cell = 2.0 * p_.radius.maxCoeff() + skin();
  const Eigen::Vector3d ext = p_.x.rowwise().maxCoeff() - lo;
  const auto nx = static_cast<std::uint64_t>(ext.x() / cell) + 1, ny = static_cast<std::uint64_t>(ext.y() / cell) + 1;
  std::vector<std::pair<std::uint64_t, std::int64_t>> key(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto ii = static_cast<Eigen::Index>(i);
    const auto a = static_cast<std::uint64_t>((p_.x(0, ii) - lo.x()) / cell);
    const auto b = static_cast<std::uint64_t>((p_.x(1, ii) - lo.y()) / cell);
    const auto c = static_cast<std::uint64_t>((p_.x(2, ii) - lo.z()) / cell);
    key[i] = {(c * ny + b) * nx + a, static_cast<std::int64_t>(i)};
  }
  std::sort(key.begin(), key.end(), [&](const auto& u, const auto& w) {
    return u.first != w.first ? u.first < w.first : p_.id[static_cast<std::size_t>(u.second)] < p_.id[static_cast<std::size_t>(w.second)];
  });
  bool identity = true;
  for (std::size_t k = 0; k < n && identity; ++k) identity = key[k].second == static_cast<std::int64_t>(k);
  if (identity) return;
  ParticleStore q;
  q.resize(n);
  std::vector<std::int32_t> new_slot(n);
  for (std::size_t k = 0; k < n; ++k) {
    const auto old = static_cast<std::size_t>(key[k].second);
    new_slot[old] = static_cast<std::int32_t>(k);
    const auto a = static_cast<Eigen::Index>(old), b = static_cast<Eigen::Index>(k);
    q.id[k] = p_.id[old];
    q.x.col(b) = p_.x.col(a);
    q.v.col(b) = p_.v.col(a);
    q.omega.col(b) = p_.omega.col(a);
    q.f.col(b) = p_.f.col(a);
    q.torque.col(b) = p_.torque.col(a);
    q.q.col(b) = p_.q.col(a);
    q.radius[b] = p_.radius[a];
    q.mass[b] = p_.mass[a];
    q.inertia[b] = p_.inertia[a];
    q.mineral[k] = p_.mineral[old];
    q.flags[k] = p_.flags[old];
    slot_of_id_[static_cast<std::size_t>(q.id[k])] = static_cast<std::int64_t>(k);
  }
  p_ = std::move(q);
  for (std::size_t k = 0; k < b_.size(); ++k) {
    b_.i[k] = new_slot[static_cast<std::size_t>(b_.i[k])];
    b_.j[k] = new_slot[static_cast<std::size_t>(b_.j[k])];
  }
  bonds_dirty_ = true;
}

void DemEngine::rebuild(const HistoryKeyed& h) {
  if (params_.sort_particles) sort_particles();
  const double sk = skin();
  build_neighbor_list(p_.x, p_.radius, p_.id, sk, params_.max_cells_per_particle, nl_);
  const auto ne = static_cast<Eigen::Index>(nl_.entries());
  us_.setZero(3, ne);
  ur_.setZero(3, ne);
  pf_.setZero(3, ne);
  ptj_.setZero(3, ne);
  touch_.assign(static_cast<std::size_t>(ne), 0);
  const std::size_t n = p_.size();
  if (!h.pair_key.empty()) {
    for (std::size_t i = 0; i < n; ++i)
      for (std::int32_t e = nl_.offset[i]; e < nl_.offset[i + 1]; ++e) {
        const std::uint64_t key =
            pair_key(p_.id[i], p_.id[static_cast<std::size_t>(nl_.partner[static_cast<std::size_t>(e)])]);
        const auto it = std::lower_bound(h.pair_key.begin(), h.pair_key.end(), key);
        if (it != h.pair_key.end() && *it == key) {
          const auto k = static_cast<std::size_t>(it - h.pair_key.begin());
          us_.col(e) = h.pair_us[k];
          ur_.col(e) = h.pair_ur[k];
        }
      }
  }
  auto carry = [&](const std::vector<std::pair<std::int64_t, Vec3>>& old, const std::vector<std::int32_t>& cand,
                   Eigen::Matrix3Xd& us) {
    us.setZero(3, static_cast<Eigen::Index>(cand.size()));
    for (std::size_t c = 0; c < cand.size(); ++c) {
      const std::int64_t id = p_.id[static_cast<std::size_t>(cand[c])];
      const auto it = std::lower_bound(old.begin(), old.end(), id, [](const auto& a, std::int64_t v) { return a.first < v; });
      if (it != old.end() && it->first == id) us.col(static_cast<Eigen::Index>(c)) = it->second;
    }
  };
  // Planar walls: candidates within skin of the plane, in slot order (ids are unique per slot).
  wall_cand_.assign(walls_.size(), {});
  wall_us_.resize(walls_.size());
  wall_f_.resize(walls_.size());
  wall_kn_.resize(walls_.size());
  wall_ref_.assign(walls_.size(), 0.0);
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    const PlanarWall& wl = walls_[w];
    for (std::size_t i = 0; i < n; ++i) {
      const double h_ = (p_.x.col(static_cast<Eigen::Index>(i)) - wl.point).dot(wl.normal);
      if (h_ - p_.radius[static_cast<Eigen::Index>(i)] < sk) wall_cand_[w].push_back(static_cast<std::int32_t>(i));
    }
    carry(w < h.wall_us.size() ? h.wall_us[w] : std::vector<std::pair<std::int64_t, Vec3>>{}, wall_cand_[w], wall_us_[w]);
    wall_f_[w].setZero(3, static_cast<Eigen::Index>(wall_cand_[w].size()));
    wall_kn_[w].assign(wall_cand_[w].size(), 0.0);
    wall_ref_[w] = wl.point.dot(wl.normal);
  }
  cyl_cand_.clear();
  if (cylinder_) {
    double rmin = *std::min_element(cylinder_->radius.begin(), cylinder_->radius.end());
    for (std::size_t i = 0; i < n; ++i) {
      const auto ii = static_cast<Eigen::Index>(i);
      const double rho = std::hypot(p_.x(0, ii) - cylinder_->cx, p_.x(1, ii) - cylinder_->cy);
      if (rho + p_.radius[ii] > rmin - sk) cyl_cand_.push_back(static_cast<std::int32_t>(i));
    }
    cyl_ref_ = cylinder_->radius;
  }
  carry(h.cyl_us, cyl_cand_, cyl_us_);
  cyl_f_.setZero(3, static_cast<Eigen::Index>(cyl_cand_.size()));
  cyl_kn_.assign(cyl_cand_.size(), 0.0);
  cyl_seg_.assign(cyl_cand_.size(), -1);
  x_ref_ = p_.x;
  need_rebuild_ = false;
  ++rebuilds_;
}

void DemEngine::rebuild_bond_index() {
  const std::size_t n = p_.size();
  pb_offset_.assign(n + 1, 0);
  for (std::size_t k = 0; k < b_.size(); ++k) {
    ++pb_offset_[static_cast<std::size_t>(b_.i[k]) + 1];
    ++pb_offset_[static_cast<std::size_t>(b_.j[k]) + 1];
  }
  for (std::size_t i = 0; i < n; ++i) pb_offset_[i + 1] += pb_offset_[i];
  pb_list_.assign(static_cast<std::size_t>(pb_offset_[n]), 0);
  std::vector<std::int32_t> fill(pb_offset_.begin(), pb_offset_.end() - 1);
  // Bonds in ascending bond index: fixed gather order.
  for (std::size_t k = 0; k < b_.size(); ++k) {
    pb_list_[static_cast<std::size_t>(fill[static_cast<std::size_t>(b_.i[k])]++)] = ~static_cast<std::int32_t>(k);
    pb_list_[static_cast<std::size_t>(fill[static_cast<std::size_t>(b_.j[k])]++)] = static_cast<std::int32_t>(k);
  }
  const auto nb = static_cast<Eigen::Index>(b_.size());
  bf_.setZero(3, nb);
  bti_.setZero(3, nb);
  btj_.setZero(3, nb);
  bbreak_.assign(b_.size(), 0);
  bonds_dirty_ = false;
}

// ----------------------------------------------------------------------------- forces

template <bool Rolling, class Law>
void DemEngine::pair_forces_impl(const Law& full_law) {
  const typename Law::Prepared law = full_law.prepare();
  const auto n = static_cast<std::int64_t>(p_.size());
  const double dt = dt_;
  const bool lim = params_.limit_damping;
  const double scale = params_.density_scaling;
  const Vec3 g = params_.gravity;
  constexpr bool rolling = Rolling;
  parallel_for(n, [&](std::int64_t i) {
    const Vec3 xi = p_.x.col(i), vi = p_.v.col(i), wi = p_.omega.col(i);
    const double Ri = p_.radius[i], mi = p_.mass[i] * scale;
    Vec3 fi = p_.mass[i] * g, ti = Vec3::Zero();
    for (std::int32_t e = nl_.offset[static_cast<std::size_t>(i)]; e < nl_.offset[static_cast<std::size_t>(i) + 1]; ++e) {
      const std::int32_t j = nl_.partner[static_cast<std::size_t>(e)];
      const Vec3 d = p_.x.col(j) - xi;
      const double Rj = p_.radius[j];
      const double sum = Ri + Rj;
      const double d2 = d.squaredNorm();
      if (d2 >= sum * sum) {
        if (touch_[static_cast<std::size_t>(e)]) {  // contact lost: history and stored force go
          touch_[static_cast<std::size_t>(e)] = 0;
          us_.col(e).setZero();
          if constexpr (rolling) ur_.col(e).setZero();
        }
        continue;
      }
      const double dist = std::sqrt(d2);
      const Vec3 nrm = d / dist;
      const double delta = sum - dist;
      // Branch vectors to the contact point: ri = li n, rj = -lj n. Both cross products of a side
      // share n, so one cross product serves each pair: w_i x r_i + ... = (li wi + lj wj) x n and
      // r_i x F = li (n x F), r_j x F = -lj (n x F).
      const double li = Ri - 0.5 * delta, lj = Rj - 0.5 * delta;
      const Vec3 wj = p_.omega.col(j);
      const Vec3 vr = (p_.v.col(j) - vi) - (li * wi + lj * wj).cross(nrm);
      const double mj = p_.mass[j] * scale;
      Vec3 us = us_.col(e), ur, F, M;
      if constexpr (rolling) ur = ur_.col(e);
      double kn;
      contact_kernel<Rolling>(law, lim, Ri, Rj, Ri * Rj / sum, mi * mj / (mi + mj), delta, nrm, vr, wj - wi, dt, us, ur, F, M, kn);
      us_.col(e) = us;
      if constexpr (rolling) ur_.col(e) = ur;
      touch_[static_cast<std::size_t>(e)] = 1;
      fi -= F;
      pf_.col(e) = F;
      const Vec3 nxf = nrm.cross(F);
      if constexpr (rolling) {
        ti -= li * nxf + M;
        ptj_.col(e) = M - lj * nxf;
      } else {
        ti -= li * nxf;
        ptj_.col(e) = -lj * nxf;
      }
    }
    p_.f.col(i) = fi;
    p_.torque.col(i) = ti;
  });
}

template <class Law>
void DemEngine::pair_forces(const Law& law) {
  if (law.mu_roll > 0.0) pair_forces_impl<true>(law);
  else pair_forces_impl<false>(law);
}

void DemEngine::bond_forces_and_breaks() {
  const auto nb = static_cast<std::int64_t>(b_.size());
  if (nb == 0) return;
  const double dt = dt_;
  const double E = params_.bond.E, kn_kt = params_.bond.kn_kt;
  parallel_for(nb, [&](std::int64_t k) {
    const std::int32_t a = b_.i[static_cast<std::size_t>(k)], b = b_.j[static_cast<std::size_t>(k)];
    const Vec3 xa = p_.x.col(a), xb = p_.x.col(b);
    const Vec3 wa = p_.omega.col(a), wb = p_.omega.col(b);
    const double Ra = p_.radius[a], Rb = p_.radius[b];
    const Vec3 d = xb - xa;
    const double dist = d.norm();
    const Vec3 nrm = d / dist;
    // Rotate the stored shear force and bending moment with the bond: tilt of the normal plus
    // the mean spin about it (P&C 2004 sec. 2.2; as in PFC and LAMMPS bpm).
    const Vec3 tilt = b_.n_prev.col(k).cross(nrm) + (0.5 * (wa + wb).dot(nrm) * dt) * nrm;
    Vec3 fs = b_.fs.col(k), mb = b_.mb.col(k);
    fs += tilt.cross(fs);
    mb += tilt.cross(mb);
    fs -= fs.dot(nrm) * nrm;
    mb -= mb.dot(nrm) * nrm;
    const double gap_half = 0.5 * (dist - Ra - Rb);
    // Branch vectors to the bond centre: ra = la n, rb = -lb n (one cross product each side, as
    // in the contact loop).
    const double la = Ra + gap_half, lb = Rb + gap_half;
    const Vec3 vr = (p_.v.col(b) - p_.v.col(a)) - (la * wa + lb * wb).cross(nrm);
    const double vn = vr.dot(nrm);
    const Vec3 vt = vr - vn * nrm;
    const double R = b_.radius[k];
    const double A = kPi * R * R, I = 0.25 * kPi * R * R * R * R, J = 2.0 * I;
    const double knb = E / (Ra + Rb), ksb = knb / kn_kt;   // (Pa/m), P&C 2004 with L = Ri + Rj
    const Vec3 dw = (wb - wa) * dt;
    const double dwn = dw.dot(nrm);
    // P&C 2004 eq. (9)-(10) (published.md): dFn = kn A dUn, dFs = -ks A dUs, dMn = -ks J dThn, dMs = -kn I dThs
    double fn = b_.fn[k] - knb * A * vn * dt;
    fs -= ksb * A * vt * dt;
    const double mt = b_.mt[k] - ksb * J * dwn;
    mb -= knb * I * (dw - dwn * nrm);
    b_.fn[k] = fn;
    b_.fs.col(k) = fs;
    b_.mt[k] = mt;
    b_.mb.col(k) = mb;
    b_.n_prev.col(k) = nrm;
    // P&C 2004 eq. (12)-(13): sigma_max = -Fn/A + |Ms| R/I, tau_max = |Fs|/A + |Mn| R/J
    const double sigma = -fn / A + mb.norm() * R / I;
    const double tau = fs.norm() / A + std::fabs(mt) * R / J;
    const double rs = sigma / b_.sigma_c[k], rt = tau / b_.tau_c[k];
    std::uint8_t brk = 0;
    if (rs >= 1.0 || rt >= 1.0) brk = rs >= rt ? 1 : 2;
    bbreak_[static_cast<std::size_t>(k)] = brk;
    if (brk) {
      bf_.col(k).setZero();
      bti_.col(k).setZero();
      btj_.col(k).setZero();
      return;
    }
    const Vec3 F = fn * nrm + fs;  // on b
    const Vec3 M = mt * nrm + mb;  // on b
    bf_.col(k) = F;
    const Vec3 nxf = nrm.cross(F);
    btj_.col(k) = M - lb * nxf;
    bti_.col(k) = -la * nxf - M;
  });
}

template <class Law>
void DemEngine::wall_forces(const Law& particle_law) {
  typename Law::Prepared law = particle_law.prepare();  // walls: same stiffness and damping,
  law.mu = params_.wall_friction;                       // their own friction, no rolling
  law.mu_roll = 0.0;
  const double dt = dt_;
  const bool lim = params_.limit_damping;
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    PlanarWall& wl = walls_[w];
    const Vec3 nrm = -wl.normal;  // from particle to wall
    const Vec3 vw = wl.current_velocity * wl.normal;
    double force = 0.0, stiff = 0.0;
    for (std::size_t c = 0; c < wall_cand_[w].size(); ++c) {
      const std::int32_t i = wall_cand_[w][c];
      const auto cc = static_cast<Eigen::Index>(c);
      const double R = p_.radius[i];
      const double delta = R - (p_.x.col(i) - wl.point).dot(wl.normal);
      if (delta <= 0.0) {
        wall_us_[w].col(cc).setZero();
        wall_f_[w].col(cc).setZero();
        wall_kn_[w][c] = 0.0;
        continue;
      }
      const Vec3 ri = (R - 0.5 * delta) * nrm;
      const Vec3 wi = p_.omega.col(i);
      const Vec3 vr = vw - (p_.v.col(i) + wi.cross(ri));
      Vec3 us = wall_us_[w].col(cc), ur = Vec3::Zero(), F, M;
      double kn;
      contact_kernel<false>(law, lim, R, R, R, dyn_mass(static_cast<std::size_t>(i)), delta, nrm, vr, -wi, dt, us, ur, F, M, kn);
      wall_us_[w].col(cc) = us;
      wall_f_[w].col(cc) = F;
      wall_kn_[w][c] = kn;
      force += F.dot(nrm);
      stiff += kn;
    }
    wl.force = force;
    wl.stiffness = stiff;
  }
  if (!cylinder_) return;
  CylinderWall& cy = *cylinder_;
  std::fill(cy.force.begin(), cy.force.end(), 0.0);
  std::fill(cy.stiffness.begin(), cy.stiffness.end(), 0.0);
  const double hz = (cy.z_hi - cy.z_lo) / cy.n_z;
  const double dth = 2.0 * kPi / cy.n_theta;
  for (std::size_t c = 0; c < cyl_cand_.size(); ++c) {
    const std::int32_t i = cyl_cand_[c];
    const auto cc = static_cast<Eigen::Index>(c);
    const double dx = p_.x(0, i) - cy.cx, dy = p_.x(1, i) - cy.cy;
    const double rho = std::hypot(dx, dy);
    double th = std::atan2(dy, dx);
    if (th < 0.0) th += 2.0 * kPi;
    const int it = std::min(cy.n_theta - 1, static_cast<int>(th / dth));
    const int iz = std::clamp(static_cast<int>((p_.x(2, i) - cy.z_lo) / hz), 0, cy.n_z - 1);
    const int s = iz * cy.n_theta + it;
    const double R = p_.radius[i];
    const double delta = rho + R - cy.radius[static_cast<std::size_t>(s)];
    cyl_seg_[c] = s;
    if (delta <= 0.0 || rho == 0.0) {
      cyl_us_.col(cc).setZero();
      cyl_f_.col(cc).setZero();
      cyl_kn_[c] = 0.0;
      continue;
    }
    const Vec3 nrm(dx / rho, dy / rho, 0.0);
    const Vec3 ri = (R - 0.5 * delta) * nrm;
    const Vec3 wi = p_.omega.col(i);
    const Vec3 vr = cy.velocity[static_cast<std::size_t>(s)] * nrm - (p_.v.col(i) + wi.cross(ri));
    Vec3 us = cyl_us_.col(cc), ur = Vec3::Zero(), F, M;
    double kn;
    contact_kernel<false>(law, lim, R, R, R, dyn_mass(static_cast<std::size_t>(i)), delta, nrm, vr, -wi, dt, us, ur, F, M, kn);
    cyl_us_.col(cc) = us;
    cyl_f_.col(cc) = F;
    cyl_kn_[c] = kn;
    cy.force[static_cast<std::size_t>(s)] += F.dot(nrm);
    cy.stiffness[static_cast<std::size_t>(s)] += kn;
  }
}

void DemEngine::compute_forces() {
  if (bonds_dirty_) rebuild_bond_index();
  std::visit([&](const auto& law) { pair_forces(law); }, params_.contact);
  bond_forces_and_breaks();
  std::visit([&](const auto& law) { wall_forces(law); }, params_.contact);
  // Gather, per particle in a fixed order: entries where it is the partner, then its bonds.
  const auto n = static_cast<std::int64_t>(p_.size());
  parallel_for(n, [&](std::int64_t i) {
    Vec3 f = p_.f.col(i), t = p_.torque.col(i);
    for (std::int32_t r = nl_.rev_offset[static_cast<std::size_t>(i)]; r < nl_.rev_offset[static_cast<std::size_t>(i) + 1]; ++r) {
      const std::int32_t e = nl_.rev_entry[static_cast<std::size_t>(r)];
      if (!touch_[static_cast<std::size_t>(e)]) continue;
      f += pf_.col(e);
      t += ptj_.col(e);
    }
    for (std::int32_t r = pb_offset_[static_cast<std::size_t>(i)]; r < pb_offset_[static_cast<std::size_t>(i) + 1]; ++r) {
      const std::int32_t code = pb_list_[static_cast<std::size_t>(r)];
      if (code < 0) {
        f -= bf_.col(~code);
        t += bti_.col(~code);
      } else {
        f += bf_.col(code);
        t += btj_.col(code);
      }
    }
    p_.f.col(i) = f;
    p_.torque.col(i) = t;
  });
  // Walls act last, serially, in wall and candidate order.
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    const Vec3 nrm = -walls_[w].normal;
    for (std::size_t c = 0; c < wall_cand_[w].size(); ++c) {
      const std::int32_t i = wall_cand_[w][c];
      const Vec3 F = wall_f_[w].col(static_cast<Eigen::Index>(c));
      if (wall_kn_[w][c] == 0.0) continue;
      const double R = p_.radius[i];
      const double delta = R - (p_.x.col(i) - walls_[w].point).dot(walls_[w].normal);
      p_.f.col(i) -= F;
      p_.torque.col(i) += ((R - 0.5 * delta) * nrm).cross(-F);
    }
  }
  if (cylinder_) {
    for (std::size_t c = 0; c < cyl_cand_.size(); ++c) {
      if (cyl_kn_[c] == 0.0) continue;
      const std::int32_t i = cyl_cand_[c];
      const Vec3 F = cyl_f_.col(static_cast<Eigen::Index>(c));
      const double dx = p_.x(0, i) - cylinder_->cx, dy = p_.x(1, i) - cylinder_->cy;
      const double rho = std::hypot(dx, dy);
      const Vec3 nrm(dx / rho, dy / rho, 0.0);
      const double delta = rho + p_.radius[i] - cylinder_->radius[static_cast<std::size_t>(cyl_seg_[c])];
      p_.f.col(i) -= F;
      p_.torque.col(i) += ((p_.radius[i] - 0.5 * delta) * nrm).cross(-F);
    }
  }
}

void DemEngine::kick_and_drift() {
  const auto n = static_cast<std::int64_t>(p_.size());
  const double dt = dt_, alpha = params_.local_damping, scale = params_.density_scaling;
  const double lim2 = 0.25 * skin() * skin();
  const bool rebuild = parallel_any(n, [&](std::int64_t i) {
    Vec3 v = p_.v.col(i), w = p_.omega.col(i);
    if (!(p_.flags[static_cast<std::size_t>(i)] & kFixed)) {  // fixed: moves with its prescribed v, omega
      const double m = p_.mass[i] * scale, I = p_.inertia[i] * scale;
      Vec3 f = p_.f.col(i), t = p_.torque.col(i);
      if (alpha > 0.0) {
        f -= alpha * f.cwiseAbs().cwiseProduct(sgn(v));
        t -= alpha * t.cwiseAbs().cwiseProduct(sgn(w));
      }
      v += dt / m * f;
      w += dt / I * t;
      p_.v.col(i) = v;
      p_.omega.col(i) = w;
    }
    p_.x.col(i) += dt * v;
    // Quaternion: q <- exp(dt w / 2) q, with cos h and sin h / h (h = |w| dt / 2) to third order
    // (the rotation per step is < 1e-3 rad in any stable run: error < 1e-13), then renormalised.
    const double wn2 = w.squaredNorm();
    if (wn2 > 0.0) {
      const double h2 = 0.25 * wn2 * dt * dt, c = 1.0 - 0.5 * h2, s = 0.5 * dt * (1.0 - h2 / 6.0);
      const Eigen::Quaterniond dq(c, s * w.x(), s * w.y(), s * w.z());
      Eigen::Quaterniond q(p_.q(0, i), p_.q(1, i), p_.q(2, i), p_.q(3, i));
      q = (dq * q).normalized();
      p_.q.col(i) << q.w(), q.x(), q.y(), q.z();
    }
    return (p_.x.col(i) - x_ref_.col(i)).squaredNorm() > lim2;
  });
  if (rebuild) need_rebuild_ = true;
}

void DemEngine::update_walls() {
  const double dt = dt_;
  const ServoSettings& sv = params_.servo;
  const double sk = skin();
  // Areas for the stress of each planar wall: the cross-section normal to its axis.
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    PlanarWall& wl = walls_[w];
    if (cylinder_) {
      const double r = cylinder_->mean_radius();
      wl.area = kPi * r * r;
    } else {
      int ax = 0;
      wl.normal.cwiseAbs().maxCoeff(&ax);
      const auto e1 = extent((ax + 1) % 3), e2 = extent((ax + 2) % 3);
      wl.area = (e1.second - e1.first) * (e2.second - e2.first);
    }
    wl.stress = wl.area > 0.0 ? wl.force / wl.area : 0.0;
    if (wl.mode == WallMode::velocity) {
      wl.current_velocity = wl.velocity;
    } else if (wl.mode == WallMode::servo) {
      // Positive velocity moves the wall into the sample; too little stress pushes it in.
      double v;
      if (wl.stiffness > 0.0) v = sv.alpha * wl.area * (wl.target_stress - wl.stress) / (wl.stiffness * dt);
      else v = sv.v_max;
      wl.current_velocity = std::clamp(v, -sv.v_max, sv.v_max);
    } else {
      wl.current_velocity = 0.0;
    }
    wl.point += wl.current_velocity * dt * wl.normal;
    if (w < wall_ref_.size() && std::fabs(wl.point.dot(wl.normal) - wall_ref_[w]) > 0.5 * sk) need_rebuild_ = true;
  }
  if (!cylinder_) return;
  CylinderWall& cy = *cylinder_;
  double k_mean = 0.0;
  for (double k : cy.stiffness) k_mean += k;
  k_mean /= static_cast<double>(std::max(1, cy.segments()));
  for (int s = 0; s < cy.segments(); ++s) {
    const auto k = static_cast<std::size_t>(s);
    const double area = cy.segment_area(k);
    cy.stress[k] = area > 0.0 ? cy.force[k] / area : 0.0;
    if (cy.rigid) {
      cy.velocity[k] = 0.0;
      continue;
    }
    // Outward motion (v > 0) when the stress exceeds the target. A segment with few or no
    // contacts (facing a shear band or a void) uses a quarter of the mean segment stiffness, so it
    // approaches at a speed set by the stress it misses instead of at v_max (no bang-bang).
    const double k_eff = std::fmax(cy.stiffness[k], 0.25 * k_mean);
    double v;
    if (k_eff > 0.0) v = sv.alpha * area * (cy.stress[k] - cy.target_stress) / (k_eff * dt);
    else v = -sv.v_max;
    // Retreat may be faster than approach: moving away cannot create contacts, so it cannot
    // overshoot into the sample (a failing sample pushes its lateral wall out quickly).
    cy.velocity[k] = std::clamp(v, -sv.v_max, 10.0 * sv.v_max);
    cy.radius[k] += cy.velocity[k] * dt;
    if (k < cyl_ref_.size() && std::fabs(cy.radius[k] - cyl_ref_[k]) > 0.5 * sk) need_rebuild_ = true;
  }
}

void DemEngine::step() {
  if (dt_ <= 0.0) dt_ = params_.time_step > 0.0 ? params_.time_step : critical_time_step();
  if (need_rebuild_) rebuild(collect_history());
  if (cylinder_) {
    // The lateral segments follow the platens (the two walls with axial normals).
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const auto& w : walls_) {
      if (std::fabs(w.normal.z()) < 0.999) continue;
      if (w.normal.z() > 0) lo = std::fmin(lo, w.point.z());
      else hi = std::fmax(hi, w.point.z());
    }
    if (std::isfinite(lo) && std::isfinite(hi)) {
      cylinder_->z_lo = lo;
      cylinder_->z_hi = hi;
    }
  }
  compute_forces();
  kick_and_drift();
  update_walls();
  // Broken bonds leave in descending index order after the parallel loop: deterministic.
  for (std::size_t k = bbreak_.size(); k-- > 0;)
    if (bbreak_[k]) remove_bond(k, bbreak_[k] == 1 ? BreakCause::tension : BreakCause::shear);
  t_ += dt_;
  ++step_;
}

void DemEngine::run(long steps) {
  for (long s = 0; s < steps; ++s) step();
}

RelaxResult DemEngine::relax(double tolerance, long max_steps) {
  RelaxResult r;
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

// ----------------------------------------------------------------------------- measurements

std::pair<double, double> DemEngine::extent(int axis) const {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  bool wlo = false, whi = false;
  for (const auto& w : walls_) {
    if (std::fabs(w.normal[axis]) < 0.999) continue;
    if (w.normal[axis] > 0) {
      lo = wlo ? std::fmin(lo, w.point[axis]) : w.point[axis];
      wlo = true;
    } else {
      hi = whi ? std::fmax(hi, w.point[axis]) : w.point[axis];
      whi = true;
    }
  }
  if (cylinder_ && axis < 2) {
    const double r = cylinder_->mean_radius(), c = axis == 0 ? cylinder_->cx : cylinder_->cy;
    return {c - r, c + r};
  }
  if ((!wlo || !whi) && p_.size()) {
    double plo = std::numeric_limits<double>::infinity(), phi = -plo;
    for (std::size_t i = 0; i < p_.size(); ++i) {
      const auto ii = static_cast<Eigen::Index>(i);
      plo = std::fmin(plo, p_.x(axis, ii) - p_.radius[ii]);
      phi = std::fmax(phi, p_.x(axis, ii) + p_.radius[ii]);
    }
    if (!wlo) lo = plo;
    if (!whi) hi = phi;
  }
  return {lo, hi};
}

double DemEngine::sample_volume() const {
  const auto ez = extent(2);
  if (cylinder_) {
    const double r = cylinder_->mean_radius();
    return kPi * r * r * (ez.second - ez.first);
  }
  const auto ex = extent(0), ey = extent(1);
  return (ex.second - ex.first) * (ey.second - ey.first) * (ez.second - ez.first);
}

double DemEngine::kinetic_energy() const {
  double e = 0.0;
  for (std::size_t i = 0; i < p_.size(); ++i) {
    const auto ii = static_cast<Eigen::Index>(i);
    e += 0.5 * dyn_mass(i) * p_.v.col(ii).squaredNorm() +
         0.5 * p_.inertia[ii] * params_.density_scaling * p_.omega.col(ii).squaredNorm();
  }
  return e;
}

double DemEngine::elastic_energy() const {
  double e = 0.0;
  const std::size_t n = nl_.offset.empty() ? 0 : nl_.offset.size() - 1;
  for (std::size_t i = 0; i < n && n == p_.size(); ++i) {
    for (std::int32_t k = nl_.offset[i]; k < nl_.offset[i + 1]; ++k) {
      const auto j = static_cast<Eigen::Index>(nl_.partner[static_cast<std::size_t>(k)]);
      const auto ii = static_cast<Eigen::Index>(i);
      const double Ri = p_.radius[ii], Rj = p_.radius[j];
      const double delta = Ri + Rj - (p_.x.col(j) - p_.x.col(ii)).norm();
      if (delta <= 0.0) continue;
      const ContactCoeffs c = std::visit(
          [&](const auto& l) { return l.coeffs(Ri, Rj, Ri * Rj / (Ri + Rj), 1.0, delta); }, params_.contact);
      // Linear: Fn = kn delta -> kn delta^2 / 2; Hertz: Fn ~ delta^1.5 -> 2/5 Fn delta.
      const bool hertz = std::holds_alternative<HertzMindlinLaw>(params_.contact);
      e += (hertz ? 0.4 : 0.5) * c.fn_elastic * delta + 0.5 * c.kt * us_.col(k).squaredNorm();
    }
  }
  const double kn_kt = params_.bond.kn_kt;
  for (std::size_t k = 0; k < b_.size(); ++k) {
    const auto kk = static_cast<Eigen::Index>(k);
    const double R = b_.radius[kk];
    const double A = kPi * R * R, I = 0.25 * kPi * R * R * R * R, J = 2.0 * I;
    const double knb = params_.bond.E / (p_.radius[b_.i[k]] + p_.radius[b_.j[k]]), ksb = knb / kn_kt;
    e += b_.fn[kk] * b_.fn[kk] / (2.0 * knb * A) + b_.fs.col(kk).squaredNorm() / (2.0 * ksb * A) +
         b_.mt[kk] * b_.mt[kk] / (2.0 * ksb * J) + b_.mb.col(kk).squaredNorm() / (2.0 * knb * I);
  }
  return e;
}

Eigen::Vector3d DemEngine::linear_momentum() const {
  Vec3 pm = Vec3::Zero();
  for (std::size_t i = 0; i < p_.size(); ++i) pm += dyn_mass(i) * p_.v.col(static_cast<Eigen::Index>(i));
  return pm;
}

Eigen::Vector3d DemEngine::angular_momentum() const {
  Vec3 L = Vec3::Zero();
  for (std::size_t i = 0; i < p_.size(); ++i) {
    const auto ii = static_cast<Eigen::Index>(i);
    L += dyn_mass(i) * p_.x.col(ii).cross(p_.v.col(ii)) + p_.inertia[ii] * params_.density_scaling * p_.omega.col(ii);
  }
  return L;
}

double DemEngine::unbalanced_ratio() const {
  // PFC's average mechanical ratio: mean |net force| over mean |contact force| (bonds included).
  double unbal = 0.0, contact = 0.0;
  long nc = 0;
  for (std::size_t i = 0; i < p_.size(); ++i) {
    if (p_.flags[i] & kFixed) continue;
    const auto ii = static_cast<Eigen::Index>(i);
    unbal += (p_.f.col(ii) - p_.mass[ii] * params_.gravity).norm();
  }
  for (Eigen::Index e = 0; e < pf_.cols(); ++e) {
    if (!touch_[static_cast<std::size_t>(e)]) continue;
    contact += pf_.col(e).norm();
    ++nc;
  }
  for (Eigen::Index k = 0; k < bf_.cols(); ++k) {
    contact += bf_.col(k).norm();
    ++nc;
  }
  for (std::size_t w = 0; w < walls_.size() && w < wall_f_.size(); ++w)
    for (Eigen::Index c = 0; c < wall_f_[w].cols(); ++c)
      if (wall_kn_[w][static_cast<std::size_t>(c)] > 0.0) {
        contact += wall_f_[w].col(c).norm();
        ++nc;
      }
  for (Eigen::Index c = 0; c < cyl_f_.cols(); ++c)
    if (cyl_kn_[static_cast<std::size_t>(c)] > 0.0) {
      contact += cyl_f_.col(c).norm();
      ++nc;
    }
  if (nc == 0 || contact == 0.0) return p_.size() ? (unbal > 0.0 ? 1.0 : 0.0) : 0.0;
  return (unbal / static_cast<double>(p_.size())) / (contact / static_cast<double>(nc));
}

std::vector<int> DemEngine::coordination_per_particle() const {
  std::vector<int> c(p_.size(), 0);
  const std::size_t n = nl_.offset.empty() ? 0 : nl_.offset.size() - 1;
  for (std::size_t i = 0; i < n && n == p_.size(); ++i)
    for (std::int32_t e = nl_.offset[i]; e < nl_.offset[i + 1]; ++e)
      if (touch_[static_cast<std::size_t>(e)]) {
        ++c[i];
        ++c[static_cast<std::size_t>(nl_.partner[static_cast<std::size_t>(e)])];
      }
  for (std::size_t k = 0; k < b_.size(); ++k) {
    ++c[static_cast<std::size_t>(b_.i[k])];
    ++c[static_cast<std::size_t>(b_.j[k])];
  }
  return c;
}

Measurements DemEngine::measure() const {
  Measurements m;
  m.time = t_;
  m.step = step_;
  m.volume = sample_volume();
  double solid = 0.0;
  for (std::size_t i = 0; i < p_.size(); ++i) {
    const double r = p_.radius[static_cast<Eigen::Index>(i)];
    solid += 4.0 / 3.0 * kPi * r * r * r;
  }
  m.porosity = m.volume > 0.0 ? 1.0 - solid / m.volume : 0.0;
  // Love-Weber: sigma = 1/V sum_c f_c (x) l_c, f on j, l = x_j - x_i: compression positive.
  Eigen::Matrix3d s = Eigen::Matrix3d::Zero();
  const std::size_t n = nl_.offset.empty() ? 0 : nl_.offset.size() - 1;
  long contacts = 0;
  std::vector<std::uint64_t> touching;
  for (std::size_t i = 0; i < n && n == p_.size(); ++i)
    for (std::int32_t e = nl_.offset[i]; e < nl_.offset[i + 1]; ++e) {
      if (!touch_[static_cast<std::size_t>(e)]) continue;
      const Vec3 F = pf_.col(e);
      const auto j = static_cast<Eigen::Index>(nl_.partner[static_cast<std::size_t>(e)]);
      s += F * (p_.x.col(j) - p_.x.col(static_cast<Eigen::Index>(i))).transpose();
      ++contacts;
      touching.push_back(pair_key(p_.id[i], p_.id[static_cast<std::size_t>(j)]));
    }
  std::sort(touching.begin(), touching.end());
  long bonded_only = 0;
  for (std::size_t k = 0; k < b_.size(); ++k) {
    const auto kk = static_cast<Eigen::Index>(k);
    if (kk < bf_.cols())
      s += bf_.col(kk) * (p_.x.col(b_.j[k]) - p_.x.col(b_.i[k])).transpose();
    if (!std::binary_search(touching.begin(), touching.end(),
                            pair_key(p_.id[static_cast<std::size_t>(b_.i[k])], p_.id[static_cast<std::size_t>(b_.j[k])])))
      ++bonded_only;
  }
  // Wall contacts: branch vector from the particle centre to the contact point (the Love-Weber sum
  // over particles; in equilibrium it equals the boundary traction average).
  for (std::size_t w = 0; w < walls_.size() && w < wall_f_.size(); ++w)
    for (std::size_t c = 0; c < wall_cand_[w].size(); ++c) {
      if (wall_kn_[w][c] == 0.0) continue;
      const std::int32_t i = wall_cand_[w][c];
      const double delta = p_.radius[i] - (p_.x.col(i) - walls_[w].point).dot(walls_[w].normal);
      s += wall_f_[w].col(static_cast<Eigen::Index>(c)) * (-(p_.radius[i] - 0.5 * delta) * walls_[w].normal).transpose();
    }
  if (cylinder_) {
    for (std::size_t c = 0; c < cyl_cand_.size(); ++c) {
      if (cyl_kn_[c] == 0.0) continue;
      const std::int32_t i = cyl_cand_[c];
      const double dx = p_.x(0, i) - cylinder_->cx, dy = p_.x(1, i) - cylinder_->cy;
      const double rho = std::hypot(dx, dy);
      const double delta = rho + p_.radius[i] - cylinder_->radius[static_cast<std::size_t>(cyl_seg_[c])];
      s += cyl_f_.col(static_cast<Eigen::Index>(c)) * ((p_.radius[i] - 0.5 * delta) * Vec3(dx / rho, dy / rho, 0.0)).transpose();
    }
  }
  m.stress_contacts = m.volume > 0.0 ? Eigen::Matrix3d(0.5 * (s + s.transpose()) / m.volume) : Eigen::Matrix3d::Zero();
  m.contacts = contacts;
  m.coordination = p_.size() ? 2.0 * static_cast<double>(contacts + bonded_only) / static_cast<double>(p_.size()) : 0.0;
  m.kinetic_energy = kinetic_energy();
  m.unbalanced_ratio = unbalanced_ratio();
  m.bonds_intact = static_cast<long>(b_.size());
  m.bonds_broken = broken_;
  return m;
}

}  // namespace rd::dem
