// reactdem DEM engine facade (engine.hpp): set-up, the step sequence, the coupler API. The
// physics lives in the rooms (rooms.hpp).
#include "dem/engine.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

#include "common/constants.hpp"
#include "common/error.hpp"
#include "dem/pair_key.hpp"
#include "dem/parallel_bond.hpp"
#include "dem/rooms.hpp"
#include "dem/time_step.hpp"

namespace rd::dem {

using Vec3 = Eigen::Vector3d;

DemEngine::DemEngine(DemParams params) {
  if (params.minerals.empty() || params.minerals.size() > kMaxMinerals)
    throw ModelError(fmt::format("the mineral table has {} names; 1 to {} are allowed", params.minerals.size(), kMaxMinerals));
  s_.params = std::move(params);
}

void DemEngine::set_params(const DemParams& p) {
  if (p.minerals.empty() || p.minerals.size() > kMaxMinerals)
    throw ModelError(fmt::format("the mineral table has {} names; 1 to {} are allowed", p.minerals.size(), kMaxMinerals));
  if (p.minerals != s_.params.minerals) {
    const auto& from = s_.params.minerals;
    std::array<MineralId, kMaxMinerals> to{};
    for (std::size_t m = 0; m < from.size(); ++m) {
      const auto it = std::find(p.minerals.begin(), p.minerals.end(), from[m]);
      to[m] = static_cast<MineralId>(it - p.minerals.begin());
    }
    // Checked first, mapped after: a refused table leaves the state as it was.
    auto check = [&](MineralId id, const char* what) {
      if (to[id] >= p.minerals.size())
        throw ModelError(fmt::format("the sample holds {} of '{}', which the mineral table [{}] lacks: add it to dem.minerals",
                                     what, from[id], fmt::join(p.minerals, ", ")));
    };
    for (MineralId m : s_.p.mineral) check(m, "grains");
    for (MineralId c : s_.b.cement) check(c, "cement");
    for (auto& m : s_.p.mineral) m = to[m];
    for (auto& c : s_.b.cement) c = to[c];
  }
  s_.params = p;
}

void DemEngine::check_slot(std::size_t slot) const {
  if (slot >= s_.p.size()) throw ModelError(fmt::format("particle slot {} out of range ({} particles)", slot, s_.p.size()));
}

// ----------------------------------------------------------------------------- set-up

std::int64_t DemEngine::add_particle(const Vec3& x, double radius, MineralId mineral) {
  if (!(radius > 0.0)) throw ModelError(fmt::format("particle radius must be > 0 m, got {:g}", radius));
  if (mineral >= s_.params.minerals.size())
    throw ModelError(fmt::format("add_particle: mineral id {} is outside the mineral table ({} names)", mineral,
                                 s_.params.minerals.size()));
  const std::size_t k = s_.p.size();
  s_.p.resize(k + 1);
  s_.bres.groups_current = false;  // the block count follows N
  const std::int64_t id = s_.ids.next_pid++;
  s_.p.id[k] = id;
  s_.p.x.col(static_cast<Eigen::Index>(k)) = x;
  s_.p.mineral[k] = mineral;
  s_.ids.slot_of_pid.push_back(static_cast<std::int64_t>(k));
  set_particle_radius(k, radius);
  s_.clock.need_rebuild = true;
  return id;
}

std::size_t DemEngine::add_wall(const PlanarWall& wall) {
  PlanarWall w = wall;
  w.normal.normalize();
  s_.bnd.walls.push_back(w);
  s_.clock.need_rebuild = true;
  return s_.bnd.walls.size() - 1;
}

void DemEngine::set_cylinder(const CylinderWall& cyl) {
  s_.bnd.cylinder = cyl;
  s_.clock.need_rebuild = true;
}

std::int64_t DemEngine::add_bond(std::size_t a, std::size_t b, MineralId cement, double sigma_c, double tau_c,
                                 double radius, double radius0) {
  check_slot(a);
  check_slot(b);
  if (cement >= s_.params.minerals.size())
    throw ModelError(fmt::format("add_bond: cement mineral id {} is outside the mineral table ({} names)", cement,
                                 s_.params.minerals.size()));
  ParticleStore& p = s_.p;
  BondStore& B = s_.b;
  if (p.id[a] > p.id[b]) std::swap(a, b);
  const auto ia = static_cast<Eigen::Index>(a), ib = static_cast<Eigen::Index>(b);
  const std::size_t k = B.size();
  B.resize(k + 1);
  const auto kk = static_cast<Eigen::Index>(k);
  const std::int64_t id = s_.ids.next_bid++;
  B.id[k] = id;
  s_.ids.slot_of_bid.push_back(static_cast<std::int64_t>(k));
  B.i[k] = static_cast<std::int32_t>(a);
  B.j[k] = static_cast<std::int32_t>(b);
  const Vec3 d = p.x.col(ib) - p.x.col(ia);
  B.length0[kk] = d.norm();
  B.n_prev.col(kk) = d / d.norm();
  B.radius0[kk] = radius0 > 0.0 ? radius0 : ParallelBondLaw::radius_for(s_.params.bond, p.radius[ia], p.radius[ib]);
  B.radius[kk] = radius > 0.0 ? radius : B.radius0[kk];
  B.sigma_c[kk] = sigma_c;
  B.tau_c[kk] = tau_c;
  B.cement[k] = cement;
  s_.bres.dirty = true;
  s_.bres.groups_current = false;
  return id;
}

std::size_t DemEngine::install_bonds(std::mt19937_64& rng) {
  if (s_.clock.need_rebuild) rebuild_contacts(s_, collect_history(s_));
  const BondParams& bp = s_.params.bond;
  const ParticleStore& p = s_.p;
  const NeighborList& nl = s_.pairs.nl;
  std::normal_distribution<double> unit(0.0, 1.0);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  double total_fraction = 0.0;
  for (double f : bp.cement_fraction) total_fraction += f;
  std::size_t count = 0;
  // Existing bonds are not duplicated.
  std::vector<std::uint64_t> have;
  for (std::size_t k = 0; k < s_.b.size(); ++k)
    have.push_back(pair_key(p.id[static_cast<std::size_t>(s_.b.i[k])], p.id[static_cast<std::size_t>(s_.b.j[k])]));
  std::sort(have.begin(), have.end());
  for (std::size_t i = 0; i + 1 < nl.offset.size(); ++i) {
    for (std::int32_t e = nl.offset[i]; e < nl.offset[i + 1]; ++e) {
      const auto j = static_cast<std::size_t>(nl.partner[static_cast<std::size_t>(e)]);
      const auto ii = static_cast<Eigen::Index>(i), jj = static_cast<Eigen::Index>(j);
      const double gap = (p.x.col(jj) - p.x.col(ii)).norm() - p.radius[ii] - p.radius[jj];
      if (gap >= bp.gap_tolerance * std::fmin(p.radius[ii], p.radius[jj]) && gap > 0.0) continue;
      if (std::binary_search(have.begin(), have.end(), pair_key(p.id[i], p.id[j]))) continue;
      // Draws only for the options that are on, so the default streams stay as they were.
      if (bp.bonded_fraction < 1.0 && u01(rng) >= bp.bonded_fraction) continue;
      // Strengths: normal distribution truncated at 10 % of the mean (P&C 2004 use mean +- std).
      const double s = std::fmax(0.1, 1.0 + bp.strength_cv * unit(rng));
      const double t = std::fmax(0.1, 1.0 + bp.strength_cv * unit(rng));
      MineralId cement = bp.cement;
      if (total_fraction > 0.0) {
        double u = u01(rng) * total_fraction;
        const std::size_t nm = s_.params.minerals.size();
        for (std::size_t m = 0; m < nm; ++m) {
          if (u < bp.cement_fraction[m] || m + 1 == nm) {
            cement = static_cast<MineralId>(m);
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
        rb = std::fmin(ParallelBondLaw::radius_for(bp, p.radius[ii], p.radius[jj]) * std::sqrt(factor), std::fmin(p.radius[ii], p.radius[jj]));
      }
      add_bond(i, j, cement, bp.sigma_c * s, bp.tau_c * t, rb, rb);
      ++count;
    }
  }
  return count;
}

void DemEngine::set_velocity(std::size_t slot, const Vec3& v) {
  check_slot(slot);
  s_.p.v.col(static_cast<Eigen::Index>(slot)) = v;
}

void DemEngine::set_spin(std::size_t slot, const Vec3& omega) {
  check_slot(slot);
  s_.p.omega.col(static_cast<Eigen::Index>(slot)) = omega;
}

void DemEngine::set_position(std::size_t slot, const Vec3& x) {
  check_slot(slot);
  s_.p.x.col(static_cast<Eigen::Index>(slot)) = x;
  s_.clock.need_rebuild = true;
}

void DemEngine::set_fixed(std::size_t slot, bool fixed) {
  check_slot(slot);
  std::uint8_t& f = s_.p.flags[slot];
  f = fixed ? static_cast<std::uint8_t>(f | kFixed) : static_cast<std::uint8_t>(f & ~kFixed);
}

void DemEngine::set_mineral(std::size_t slot, MineralId m) {
  check_slot(slot);
  if (m >= s_.params.minerals.size())
    throw ModelError(fmt::format("set_mineral: mineral id {} is outside the mineral table ({} names)", m, s_.params.minerals.size()));
  s_.p.mineral[slot] = m;
}

// ----------------------------------------------------------------------------- boundaries

void DemEngine::set_wall_control(std::size_t wall, const WallControl& c) {
  if (wall >= s_.bnd.walls.size()) throw ModelError(fmt::format("wall {} out of range ({} walls)", wall, s_.bnd.walls.size()));
  PlanarWall& w = s_.bnd.walls[wall];
  w.mode = c.mode;
  w.target_stress = c.target_stress;
  w.velocity = c.velocity;
  if (c.stop) w.current_velocity = 0.0;
}

void DemEngine::set_cylinder_control(bool rigid, double target_stress, bool stop) {
  if (!s_.bnd.cylinder) return;
  CylinderWall& c = *s_.bnd.cylinder;
  c.rigid = rigid;
  c.target_stress = target_stress;
  if (rigid || stop) std::fill(c.velocity.begin(), c.velocity.end(), 0.0);
}

void DemEngine::remove_lateral_boundary() {
  auto& ws = s_.bnd.walls;
  ws.erase(std::remove_if(ws.begin(), ws.end(), [](const PlanarWall& w) { const int a = axis_of(w.role); return a == 0 || a == 1; }),
           ws.end());
  s_.bnd.cylinder.reset();
  s_.clock.need_rebuild = true;
}

std::int64_t DemEngine::wall_with_role(WallRole role) const {
  for (std::size_t w = 0; w < s_.bnd.walls.size(); ++w)
    if (s_.bnd.walls[w].role == role) return static_cast<std::int64_t>(w);
  return -1;
}

// ----------------------------------------------------------------------------- running

void DemEngine::set_time_step(double dt) {
  if (!(dt > 0.0)) throw ModelError(fmt::format("time step must be > 0 s, got {:g}", dt));
  s_.clock.dt = dt;
}

double DemEngine::critical_time_step() const { return dem::critical_time_step(s_); }

void DemEngine::step() {
  Clock& c = s_.clock;
  if (c.dt <= 0.0) c.dt = s_.params.time_step > 0.0 ? s_.params.time_step : critical_time_step();
  if (c.need_rebuild) rebuild_contacts(s_, collect_history(s_));
  follow_platens(s_);
  advance_motion(s_);
  update_servos(s_);
  // Broken bonds leave in descending index order after the parallel loop: deterministic.
  for (std::size_t k = s_.bres.brk.size(); k-- > 0;)
    if (s_.bres.brk[k]) dem::remove_bond(s_, k, s_.bres.brk[k] == 1 ? BreakCause::tension : BreakCause::shear);
  c.t += c.dt;
  ++c.step;
}

void DemEngine::run(long steps) {
  for (long k = 0; k < steps; ++k) step();
}

// ----------------------------------------------------------------------------- coupler API

void DemEngine::remove_bond(std::size_t b, BreakCause cause) { dem::remove_bond(s_, b, cause); }

bool DemEngine::set_bond_radius(std::size_t bond, double radius, double load_radius) {
  if (bond >= s_.b.size()) throw ModelError(fmt::format("bond index {} out of range ({} bonds)", bond, s_.b.size()));
  const auto k = static_cast<Eigen::Index>(bond);
  if (radius < s_.params.bond.removal_fraction * s_.b.radius0[k] || !(radius > 0.0)) {
    remove_bond(bond, BreakCause::dissolved);
    return false;
  }
  if (load_radius > radius && load_radius <= s_.b.radius[k]) {
    ParallelBondLaw::rescale(s_.b, k, load_radius);
    s_.b.radius[k] = radius;
  } else {
    ParallelBondLaw::rescale(s_.b, k, radius);
  }
  return true;
}

std::size_t DemEngine::set_bond_radii(const std::vector<std::int64_t>& bond_ids, const std::vector<double>& radii) {
  if (bond_ids.size() != radii.size())
    throw ModelError(fmt::format("set_bond_radii: {} ids and {} radii", bond_ids.size(), radii.size()));
  // Slots first (a removal moves the last slot), then the removals in descending slot order.
  std::vector<std::pair<std::int64_t, double>> by_slot;
  by_slot.reserve(bond_ids.size());
  for (std::size_t k = 0; k < bond_ids.size(); ++k) {
    const std::int64_t slot = bond_slot_of(bond_ids[k]);
    if (slot < 0) throw ModelError(fmt::format("set_bond_radii: bond id {} is not in the model (broken or dissolved)", bond_ids[k]));
    by_slot.emplace_back(slot, radii[k]);
  }
  std::sort(by_slot.begin(), by_slot.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  for (std::size_t k = 1; k < by_slot.size(); ++k)
    if (by_slot[k].first == by_slot[k - 1].first)
      throw ModelError(fmt::format("set_bond_radii: bond id {} is listed twice", s_.b.id[static_cast<std::size_t>(by_slot[k].first)]));
  std::size_t gone = 0;
  for (const auto& [slot, r] : by_slot)
    if (!set_bond_radius(static_cast<std::size_t>(slot), r)) ++gone;
  return gone;
}

void DemEngine::set_particle_radius(std::size_t slot, double radius) {
  if (!(radius > 0.0)) throw ModelError(fmt::format("particle radius must be > 0 m, got {:g}; remove the particle instead", radius));
  check_slot(slot);
  const auto k = static_cast<Eigen::Index>(slot);
  ParticleStore& p = s_.p;
  p.radius[k] = radius;
  p.mass[k] = s_.params.density * 4.0 / 3.0 * kPi * radius * radius * radius;
  p.inertia[k] = 0.4 * p.mass[k] * radius * radius;
  s_.clock.need_rebuild = true;
}

void DemEngine::set_particle_radii(const std::vector<std::int64_t>& ids, const std::vector<double>& radii) {
  if (ids.size() != radii.size()) throw ModelError(fmt::format("set_particle_radii: {} ids and {} radii", ids.size(), radii.size()));
  for (std::size_t k = 0; k < ids.size(); ++k) {  // all checked before any changes
    if (slot_of(ids[k]) < 0) throw ModelError(fmt::format("set_particle_radii: particle id {} is not in the model", ids[k]));
    if (!(radii[k] > 0.0))
      throw ModelError(fmt::format("set_particle_radii: radius {:g} m for particle id {}; remove the particle instead", radii[k], ids[k]));
  }
  for (std::size_t k = 0; k < ids.size(); ++k) set_particle_radius(static_cast<std::size_t>(slot_of(ids[k])), radii[k]);
}

void DemEngine::remove_particle(std::size_t slot) {
  check_slot(slot);
  remove_particles({s_.p.id[slot]});
}

void DemEngine::remove_particles(const std::vector<std::int64_t>& ids) {
  if (ids.empty()) return;
  std::vector<std::int64_t> sorted = ids;  // all checked before any changes
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t k = 0; k < sorted.size(); ++k) {
    if (slot_of(sorted[k]) < 0) throw ModelError(fmt::format("remove_particles: particle id {} is not in the model", sorted[k]));
    if (k > 0 && sorted[k] == sorted[k - 1]) throw ModelError(fmt::format("remove_particles: particle id {} is listed twice", sorted[k]));
  }
  const HistoryKeyed h = collect_history(s_);
  ParticleStore& p = s_.p;
  BondStore& B = s_.b;
  for (const std::int64_t id : ids) {
    const auto slot = static_cast<std::size_t>(slot_of(id));
    // Its bonds leave first (descending order keeps the indices of the others valid).
    for (std::size_t k = B.size(); k-- > 0;)
      if (static_cast<std::size_t>(B.i[k]) == slot || static_cast<std::size_t>(B.j[k]) == slot) remove_bond(k, BreakCause::removed);
    const std::size_t last = p.size() - 1;
    s_.ids.slot_of_pid[static_cast<std::size_t>(id)] = -1;
    if (slot != last) {
      p.move_slot(last, slot);
      s_.ids.slot_of_pid[static_cast<std::size_t>(p.id[slot])] = static_cast<std::int64_t>(slot);
      for (std::size_t k = 0; k < B.size(); ++k) {
        if (static_cast<std::size_t>(B.i[k]) == last) B.i[k] = static_cast<std::int32_t>(slot);
        if (static_cast<std::size_t>(B.j[k]) == last) B.j[k] = static_cast<std::int32_t>(slot);
      }
    }
    p.resize(last);
    s_.bres.groups_current = false;  // the slots moved: remove_bond reads the groups off the store again
  }
  s_.bres.dirty = true;
  rebuild_contacts(s_, h);
}

std::int64_t DemEngine::slot_of(std::int64_t id) const {
  if (id < 0 || id >= static_cast<std::int64_t>(s_.ids.slot_of_pid.size())) return -1;
  return s_.ids.slot_of_pid[static_cast<std::size_t>(id)];
}

std::int64_t DemEngine::bond_slot_of(std::int64_t id) const {
  if (id < 0 || id >= static_cast<std::int64_t>(s_.ids.slot_of_bid.size())) return -1;
  return s_.ids.slot_of_bid[static_cast<std::size_t>(id)];
}

Snapshot DemEngine::snapshot() const {
  const ParticleStore& p = s_.p;
  const BondStore& B = s_.b;
  Snapshot out;
  out.time = s_.clock.t;
  std::vector<std::size_t> order(p.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return p.id[a] < p.id[b]; });
  out.id.resize(p.size());
  out.x.resize(3, static_cast<Eigen::Index>(p.size()));
  out.radius.resize(static_cast<Eigen::Index>(p.size()));
  out.mineral.resize(p.size());
  for (std::size_t k = 0; k < order.size(); ++k) {
    const auto o = static_cast<Eigen::Index>(order[k]), kk = static_cast<Eigen::Index>(k);
    out.id[k] = p.id[order[k]];
    out.x.col(kk) = p.x.col(o);
    out.radius[kk] = p.radius[o];
    out.mineral[k] = p.mineral[order[k]];
  }
  std::vector<std::size_t> border(B.size());
  std::iota(border.begin(), border.end(), std::size_t{0});
  std::sort(border.begin(), border.end(), [&](std::size_t a, std::size_t b) { return B.id[a] < B.id[b]; });
  out.bond_id.resize(B.size());
  out.bond_i.resize(B.size());
  out.bond_j.resize(B.size());
  out.bond_radius.resize(static_cast<Eigen::Index>(B.size()));
  for (std::size_t k = 0; k < border.size(); ++k) {
    const std::size_t b = border[k];
    out.bond_id[k] = B.id[b];
    out.bond_i[k] = p.id[static_cast<std::size_t>(B.i[b])];
    out.bond_j[k] = p.id[static_cast<std::size_t>(B.j[b])];
    out.bond_radius[static_cast<Eigen::Index>(k)] = B.radius[static_cast<Eigen::Index>(b)];
  }
  out.walls = s_.bnd.walls;
  out.cylinder = s_.bnd.cylinder;
  return out;
}

}  // namespace rd::dem
