#include "dem/sample_builder.hpp"
#include "common/constants.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "common/error.hpp"

namespace rd::dem {
namespace {

void set_wall_modes(DemEngine& e, WallMode mode, double stress) {
  for (std::size_t w = 0; w < e.walls().size(); ++w) e.set_wall_control(w, {mode, stress, 0.0, true});
  e.set_cylinder_control(mode != WallMode::servo, stress, true);
}
/// Mean normal stress on the container: planar walls and the lateral cylinder, area-weighted by
/// wall count (each planar wall and the cylinder count once).
double mean_wall_stress(const DemEngine& e) {
  double s = 0.0;
  int n = 0;
  for (const auto& w : e.walls()) {
    s += w.stress;
    ++n;
  }
  if (e.cylinder()) {
    s += 2.0 * e.cylinder()->mean_stress();  // the lateral wall stands for two principal directions
    n += 2;
  }
  return n ? s / n : 0.0;
}

}  // namespace

BuildReport build_sample(DemEngine& engine, const SampleSpec& spec, std::mt19937_64& rng,
                         const std::function<void(const std::string&, double)>& progress) {
  if (engine.particles().size() != 0) throw ModelError("build_sample needs an empty engine");
  const bool cyl = spec.shape == SampleShape::cylinder;
  const double R = 0.5 * spec.diameter;
  const double volume = cyl ? kPi * R * R * spec.height : spec.box.prod();
  const double H = cyl ? spec.height : spec.box.z();

  // Draw grain sizes until their volume fills (1 - porosity) of the container.
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::lognormal_distribution<double> lnd(std::log(spec.d_median), spec.sigma_ln);
  std::vector<double> radii;
  double solid = 0.0;
  const double target_solid = (1.0 - spec.porosity) * volume;
  while (solid < target_solid) {
    double d = spec.distribution == SizeDistribution::uniform_diameter ? spec.d_min + (spec.d_max - spec.d_min) * u01(rng)
                                                                       : lnd(rng);
    d = std::clamp(d, 0.2 * spec.d_min, 5.0 * spec.d_max);
    const double r = 0.5 * d;
    radii.push_back(r);
    solid += 4.0 / 3.0 * kPi * r * r * r;
    if (radii.size() > 50'000'000)
      throw ModelError("sample.*: more than 5e7 grains requested; reduce the sample size or raise the grain size");
  }
  // Remove the last grain if that brings the porosity closer to the target.
  if (radii.size() > 1) {
    const double r = radii.back(), v = 4.0 / 3.0 * kPi * r * r * r;
    if (std::fabs(solid - v - target_solid) < std::fabs(solid - target_solid)) {
      radii.pop_back();
      solid -= v;
    }
  }
  // Random centres at a third of the final size, inside the container by a full radius.
  constexpr double kStart = 0.35;
  for (double r : radii) {
    Eigen::Vector3d x;
    if (cyl) {
      const double rr = (R - r) * std::sqrt(u01(rng)), th = 2.0 * kPi * u01(rng);
      x = Eigen::Vector3d(rr * std::cos(th), rr * std::sin(th), r + (H - 2.0 * r) * u01(rng));
    } else {
      x = Eigen::Vector3d(r + (spec.box.x() - 2 * r) * u01(rng), r + (spec.box.y() - 2 * r) * u01(rng),
                          r + (spec.box.z() - 2 * r) * u01(rng));
    }
    const bool calcite = !spec.calcite_in_largest_pores && u01(rng) < spec.calcite_grain_fraction;
    engine.add_particle(x, kStart * r, calcite ? Mineral::calcite : Mineral::quartz);
  }
  // Container.
  auto wall = [&](const char* name, Eigen::Vector3d p, Eigen::Vector3d n) {
    PlanarWall w;
    w.name = name;
    w.role = role_named(name);
    w.point = p;
    w.normal = n;
    engine.add_wall(w);
  };
  wall("bottom", {0, 0, 0}, {0, 0, 1});
  wall("top", {0, 0, H}, {0, 0, -1});
  if (cyl) {
    CylinderWall c;
    c.init(R, spec.n_z, spec.n_theta);
    c.rigid = true;
    c.z_lo = 0.0;
    c.z_hi = H;
    engine.set_cylinder(c);
  } else {
    wall("x_lo", {0, 0, 0}, {1, 0, 0});
    wall("x_hi", {spec.box.x(), 0, 0}, {-1, 0, 0});
    wall("y_lo", {0, 0, 0}, {0, 1, 0});
    wall("y_hi", {0, spec.box.y(), 0}, {0, -1, 0});
  }

  BuildReport rep;
  // Frictionless expansion in stages; the final time step is fixed by the full-size grains.
  const ContactLaw law = engine.params().contact;
  ContactLaw frictionless = law;
  std::visit([](auto& l) { l.mu = 0.0; l.mu_roll = 0.0; }, frictionless);
  engine.set_contact_law(frictionless);
  const std::vector<double> stages{0.55, 0.75, 0.9, 1.0};
  for (std::size_t s = 0; s < stages.size(); ++s) {
    for (std::size_t i = 0; i < radii.size(); ++i) engine.set_particle_radius(i, stages[s] * radii[i]);
    engine.set_time_step(engine.critical_time_step());
    const RelaxStats r = engine.relax(spec.relax_tolerance, spec.max_steps_per_stage);
    rep.steps += r.steps;
    if (progress) progress("radius expansion", static_cast<double>(s + 1) / static_cast<double>(stages.size() + 1));
  }
  rep.porosity_packed = engine.measure().porosity;
  if (spec.seat_by_radius) {
    // Seating by a common radius multiplier with the container fixed (PFC's isotropic-stress
    // installation): the sample keeps the dimensions asked for. The mean wall stress grows
    // monotonically with the multiplier m; bracket the seating stress, then bisect to 2 %.
    auto stress_at = [&](double m) {
      for (std::size_t i = 0; i < radii.size(); ++i) engine.set_particle_radius(i, m * radii[i]);
      rep.steps += engine.relax(spec.relax_tolerance, spec.max_steps_per_stage / 4).steps;
      return mean_wall_stress(engine);
    };
    const double target = spec.seating_stress;
    double lo = 1.0, hi = 1.0;
    double s_lo = stress_at(1.0), s_hi = s_lo;
    for (int k = 0; k < 60 && s_lo > target; ++k) s_lo = stress_at(lo *= 0.995);
    if (s_hi <= target) hi = lo;
    for (int k = 0; k < 60 && s_hi <= target; ++k) s_hi = stress_at(hi *= 1.005);
    for (int k = 0; k < 20; ++k) {
      const double m = 0.5 * (lo + hi), sm = stress_at(m);
      if (std::fabs(sm / target - 1.0) < 0.02) break;
      (sm > target ? hi : lo) = m;
    }
    engine.set_contact_law(law);
    rep.steps += engine.relax(spec.relax_tolerance, spec.max_steps_per_stage).steps;
    if (progress) progress("seating", 1.0);
  } else {
    engine.set_contact_law(law);
    // Consolidation to the seating stress, all walls servo.
    set_wall_modes(engine, WallMode::servo, spec.seating_stress);
    const long chunk = 500;
    long used = 0;
    while (used < 10 * spec.max_steps_per_stage) {
      engine.run(chunk);
      used += chunk;
      double worst = 0.0;
      for (const auto& w : engine.walls()) worst = std::fmax(worst, std::fabs(w.stress / spec.seating_stress - 1.0));
      if (engine.cylinder()) worst = std::fmax(worst, std::fabs(engine.cylinder()->mean_stress() / spec.seating_stress - 1.0));
      if (worst < 0.01 && engine.unbalanced_ratio() < spec.relax_tolerance) break;
    }
    rep.steps += used;
    if (progress) progress("consolidation", 1.0);
    set_wall_modes(engine, WallMode::fixed, 0.0);
  }
  rep.porosity_consolidated = engine.measure().porosity;
  if (spec.calcite_in_largest_pores && spec.calcite_grain_fraction > 0.0) {
    const std::vector<int> coord = engine.coordination_per_particle();
    std::vector<std::size_t> order(coord.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    const auto& ids = engine.particles().id;
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return coord[a] != coord[b] ? coord[a] < coord[b] : ids[a] < ids[b];
    });
    const auto count = static_cast<std::size_t>(std::llround(spec.calcite_grain_fraction * static_cast<double>(order.size())));
    for (std::size_t k = 0; k < count; ++k) engine.set_mineral(order[k], Mineral::calcite);
  }
  rep.particles = engine.particles().size();
  return rep;
}

}  // namespace rd::dem
