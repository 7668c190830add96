#include "dem/compression.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "common/error.hpp"
#include "dem/boundary.hpp"

namespace rd::dem {

const std::vector<std::string>& compression_columns() {
  static const std::vector<std::string> cols{
      "t_s", "step", "axial_strain", "lateral_strain", "volumetric_strain", "axial_stress_Pa",
      "lateral_stress_Pa", "deviatoric_stress_Pa", "love_zz_Pa", "love_mean_Pa", "porosity", "coordination",
      "kinetic_energy_J", "unbalanced_ratio", "inertia_number", "bonds_intact", "bonds_broken_tension",
      "bonds_broken_shear", "bonds_dissolved"};
  return cols;
}

std::vector<double> to_vector(const CompressionRow& r) {
  return {r.time, static_cast<double>(r.step), r.axial_strain, r.lateral_strain, r.volumetric_strain, r.axial_stress,
          r.lateral_stress, r.deviatoric_stress, r.love_zz, r.love_mean, r.porosity, r.coordination, r.kinetic_energy,
          r.unbalanced_ratio, r.inertia_number, static_cast<double>(r.bonds_intact), static_cast<double>(r.broken_tension),
          static_cast<double>(r.broken_shear), static_cast<double>(r.broken_dissolved)};
}

CompressionResult run_compression(DemEngine& engine, const CompressionSpec& spec, const CompressionObserver& obs,
                                  double stop_after_peak) {
  CompressionResult res;
  const double s3 = spec.confining_stress;

  // 1. Uniaxial: the lateral walls leave. Then consolidation to sigma_3 (isotropic).
  if (spec.lateral == LateralBoundary::free) {
    engine.remove_lateral_boundary();
  }
  const std::int64_t bottom = engine.wall_with_role(WallRole::bottom), top = engine.wall_with_role(WallRole::top);
  if (bottom < 0 || top < 0) throw ModelError("compression test needs the bottom and top platens (build the sample first)");
  if (s3 > 0.0) {
    set_platens(engine, WallMode::servo, s3);
    set_lateral(engine, spec.lateral == LateralBoundary::servo ? WallMode::servo : WallMode::fixed, s3);
    const long chunk = 200;
    res.consolidated = spec.max_consolidation_steps == 0;  // a cap of 0 asks for no consolidation
    while (res.consolidation_steps < spec.max_consolidation_steps) {
      engine.run(chunk);
      res.consolidation_steps += chunk;
      const double ea = std::fabs(axial_stress(engine) / s3 - 1.0);
      const double el = spec.lateral == LateralBoundary::servo ? std::fabs(lateral_stress(engine) / s3 - 1.0) : 0.0;
      if (ea < spec.consolidation_tolerance && el < spec.consolidation_tolerance &&
          engine.unbalanced_ratio() < 1e-2) {
        res.consolidated = true;
        break;
      }
    }
  }
  // 2. Axial loading at constant strain rate: each platen moves at eps_dot H / 2.
  const SampleGeometry g0 = sample_geometry(engine);
  const double vplaten = 0.5 * spec.strain_rate * g0.height;
  for (const std::int64_t w : {bottom, top}) {
    const PlanarWall& pw = engine.walls()[static_cast<std::size_t>(w)];
    engine.set_wall_control(static_cast<std::size_t>(w), {WallMode::velocity, pw.target_stress, vplaten});
  }
  if (spec.lateral == LateralBoundary::servo) set_lateral(engine, WallMode::servo, s3);
  else set_lateral(engine, WallMode::fixed, 0.0);

  double mean_d = 0.0;
  for (Eigen::Index i = 0; i < engine.particles().radius.size(); ++i) mean_d += 2.0 * engine.particles().radius[i];
  mean_d /= std::max<double>(1.0, static_cast<double>(engine.particles().size()));
  const double rho_dyn = engine.params().density * engine.params().density_scaling;

  std::vector<std::pair<double, double>> errors;  // (axial strain, servo error) per row
  double sum_axial = 0.0, sum_lateral = 0.0;
  long n_mean = 0;  // 0: the first row reads the walls once
  auto record = [&]() {
    const Measurements m = engine.measure();
    const SampleGeometry g = sample_geometry(engine);
    CompressionRow r{};
    r.time = engine.time();
    r.step = engine.steps();
    const Strains eps = strains(g0, g);
    r.axial_strain = eps.axial;
    r.lateral_strain = eps.lateral;
    r.volumetric_strain = eps.volumetric;
    r.axial_stress = n_mean ? sum_axial / static_cast<double>(n_mean) : axial_stress(engine);
    r.lateral_stress = spec.lateral == LateralBoundary::free ? 0.0
                       : n_mean                            ? sum_lateral / static_cast<double>(n_mean)
                                                           : lateral_stress(engine);
    r.deviatoric_stress = r.axial_stress - r.lateral_stress;
    r.love_zz = m.stress_contacts(2, 2);
    r.love_mean = m.stress_contacts.trace() / 3.0;
    r.porosity = m.porosity;
    r.coordination = m.coordination;
    r.kinetic_energy = m.kinetic_energy;
    r.unbalanced_ratio = m.unbalanced_ratio;
    const double p = std::fmax((r.axial_stress + 2.0 * r.lateral_stress) / 3.0, 1.0);
    r.inertia_number = spec.strain_rate * mean_d * std::sqrt(rho_dyn / p);
    r.bonds_intact = m.bonds_intact;
    r.broken_tension = m.bonds_broken[static_cast<std::size_t>(BreakCause::tension)];
    r.broken_shear = m.bonds_broken[static_cast<std::size_t>(BreakCause::shear)];
    r.broken_dissolved = m.bonds_broken[static_cast<std::size_t>(BreakCause::dissolved)];
    res.rows.push_back(r);
    if (r.deviatoric_stress > res.peak_deviatoric_stress) {
      res.peak_deviatoric_stress = r.deviatoric_stress;
      res.axial_strain_at_peak = r.axial_strain;
    }
    if (r.axial_strain > 1e-4) res.max_inertia_number = std::fmax(res.max_inertia_number, r.inertia_number);
    if (spec.lateral == LateralBoundary::servo && s3 > 0.0 && r.axial_strain > 1e-4) {
      const double err = std::fabs(r.lateral_stress / s3 - 1.0);
      res.max_confining_error = std::fmax(res.max_confining_error, err);
      errors.emplace_back(r.axial_strain, err);
    }
    if (obs) obs(engine, r);
    return r;
  };
  record();
  while (true) {
    // Wall stresses of a row are means over its interval (a transducer's reading, not one step's
    // fluctuation when bonds break in an avalanche).
    sum_axial = sum_lateral = 0.0;
    for (long k = 0; k < spec.history_interval; ++k) {
      engine.step();
      sum_axial += axial_stress(engine);
      if (spec.lateral != LateralBoundary::free) sum_lateral += lateral_stress(engine);
    }
    n_mean = spec.history_interval;
    res.loading_steps += spec.history_interval;
    const CompressionRow r = record();
    if (r.axial_strain >= spec.strain_limit) break;
    if (r.axial_strain < spec.min_strain) continue;
    if (stop_after_peak > 0.0 && r.axial_strain > stop_after_peak * res.axial_strain_at_peak &&
        r.deviatoric_stress < 0.9 * res.peak_deviatoric_stress)
      break;
    if (spec.post_peak_drop > 0.0 && r.axial_strain > res.axial_strain_at_peak &&
        r.deviatoric_stress < (1.0 - spec.post_peak_drop) * res.peak_deviatoric_stress)
      break;
  }
  for (const auto& [strain, err] : errors)
    if (strain <= res.axial_strain_at_peak) res.max_confining_error_to_peak = std::fmax(res.max_confining_error_to_peak, err);
  return res;
}

}  // namespace rd::dem
