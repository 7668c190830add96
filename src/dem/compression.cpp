#include "dem/compression.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "common/archive.hpp"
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

bool CompressionTest::advance(DemEngine& engine, const CompressionObserver& obs) {
  const double s3 = spec_.confining_stress;
  switch (stage_) {
    case Stage::start: {
      // 1. Uniaxial: the lateral walls leave. Then consolidation to sigma_3 (isotropic).
      if (spec_.lateral == LateralBoundary::free) engine.remove_lateral_boundary();
      if (engine.wall_with_role(WallRole::bottom) < 0 || engine.wall_with_role(WallRole::top) < 0)
        throw ModelError("compression test needs the bottom and top platens (build the sample first)");
      if (s3 > 0.0) {
        set_platens(engine, WallMode::servo, s3);
        set_lateral(engine, spec_.lateral == LateralBoundary::servo ? WallMode::servo : WallMode::fixed, s3);
        res_.consolidated = spec_.max_consolidation_steps == 0;  // a cap of 0 asks for no consolidation
        stage_ = Stage::consolidating;
        if (spec_.max_consolidation_steps > 0) return true;
      }
      begin_loading(engine, obs);
      return true;
    }
    case Stage::consolidating: {
      const long chunk = 200;
      engine.run(chunk);
      res_.consolidation_steps += chunk;
      const double ea = std::fabs(axial_stress(engine) / s3 - 1.0);
      const double el = spec_.lateral == LateralBoundary::servo ? std::fabs(lateral_stress(engine) / s3 - 1.0) : 0.0;
      if (ea < spec_.consolidation_tolerance && el < spec_.consolidation_tolerance && engine.unbalanced_ratio() < 1e-2)
        res_.consolidated = true;
      if (res_.consolidated || res_.consolidation_steps >= spec_.max_consolidation_steps) begin_loading(engine, obs);
      return true;
    }
    case Stage::loading: {
      // Wall stresses of a row are means over its interval (a transducer's reading, not one step's
      // fluctuation when bonds break in an avalanche).
      double sum_axial = 0.0, sum_lateral = 0.0;
      for (long k = 0; k < spec_.history_interval; ++k) {
        engine.step();
        sum_axial += axial_stress(engine);
        if (spec_.lateral != LateralBoundary::free) sum_lateral += lateral_stress(engine);
      }
      res_.loading_steps += spec_.history_interval;
      const CompressionRow r = record(engine, obs, sum_axial, sum_lateral, spec_.history_interval);
      bool stop = r.axial_strain >= spec_.strain_limit;
      if (!stop && r.axial_strain >= spec_.min_strain) {
        stop = (stop_after_peak_ > 0.0 && r.axial_strain > stop_after_peak_ * res_.axial_strain_at_peak &&
                r.deviatoric_stress < 0.9 * res_.peak_deviatoric_stress) ||
               (spec_.post_peak_drop > 0.0 && r.axial_strain > res_.axial_strain_at_peak &&
                r.deviatoric_stress < (1.0 - spec_.post_peak_drop) * res_.peak_deviatoric_stress);
      }
      if (!stop) return true;
      for (std::size_t k = 0; k < error_strain_.size(); ++k)
        if (error_strain_[k] <= res_.axial_strain_at_peak)
          res_.max_confining_error_to_peak = std::fmax(res_.max_confining_error_to_peak, error_value_[k]);
      stage_ = Stage::done;
      return false;
    }
    case Stage::done:
      return false;
  }
  return false;
}

void CompressionTest::begin_loading(DemEngine& engine, const CompressionObserver& obs) {
  // 2. Axial loading at constant strain rate: each platen moves at eps_dot H / 2.
  g0_ = sample_geometry(engine);
  const double vplaten = 0.5 * spec_.strain_rate * g0_.height;
  for (const WallRole role : {WallRole::bottom, WallRole::top}) {
    const auto w = static_cast<std::size_t>(engine.wall_with_role(role));
    engine.set_wall_control(w, {WallMode::velocity, engine.walls()[w].target_stress, vplaten});
  }
  if (spec_.lateral == LateralBoundary::servo) set_lateral(engine, WallMode::servo, spec_.confining_stress);
  else set_lateral(engine, WallMode::fixed, 0.0);
  mean_d_ = 0.0;
  for (Eigen::Index i = 0; i < engine.particles().radius.size(); ++i) mean_d_ += 2.0 * engine.particles().radius[i];
  mean_d_ /= std::max<double>(1.0, static_cast<double>(engine.particles().size()));
  rho_dyn_ = engine.params().density * engine.params().density_scaling;
  stage_ = Stage::loading;
  record(engine, obs, 0.0, 0.0, 0);  // n_mean 0: the first row reads the walls once
}

CompressionRow CompressionTest::record(DemEngine& engine, const CompressionObserver& obs, double sum_axial,
                                       double sum_lateral, long n_mean) {
  const Measurements m = engine.measure();
  const SampleGeometry g = sample_geometry(engine);
  CompressionRow r{};
  r.time = engine.time();
  r.step = engine.steps();
  const Strains eps = strains(g0_, g);
  r.axial_strain = eps.axial;
  r.lateral_strain = eps.lateral;
  r.volumetric_strain = eps.volumetric;
  r.axial_stress = n_mean ? sum_axial / static_cast<double>(n_mean) : axial_stress(engine);
  r.lateral_stress = spec_.lateral == LateralBoundary::free ? 0.0
                     : n_mean                             ? sum_lateral / static_cast<double>(n_mean)
                                                          : lateral_stress(engine);
  r.deviatoric_stress = r.axial_stress - r.lateral_stress;
  r.love_zz = m.stress_contacts(2, 2);
  r.love_mean = m.stress_contacts.trace() / 3.0;
  r.porosity = m.porosity;
  r.coordination = m.coordination;
  r.kinetic_energy = m.kinetic_energy;
  r.unbalanced_ratio = m.unbalanced_ratio;
  const double p = std::fmax((r.axial_stress + 2.0 * r.lateral_stress) / 3.0, 1.0);
  r.inertia_number = spec_.strain_rate * mean_d_ * std::sqrt(rho_dyn_ / p);
  r.bonds_intact = m.bonds_intact;
  r.broken_tension = m.bonds_broken[static_cast<std::size_t>(BreakCause::tension)];
  r.broken_shear = m.bonds_broken[static_cast<std::size_t>(BreakCause::shear)];
  r.broken_dissolved = m.bonds_broken[static_cast<std::size_t>(BreakCause::dissolved)];
  res_.rows.push_back(r);
  if (r.deviatoric_stress > res_.peak_deviatoric_stress) {
    res_.peak_deviatoric_stress = r.deviatoric_stress;
    res_.axial_strain_at_peak = r.axial_strain;
  }
  if (r.axial_strain > 1e-4) res_.max_inertia_number = std::fmax(res_.max_inertia_number, r.inertia_number);
  const double s3 = spec_.confining_stress;
  if (spec_.lateral == LateralBoundary::servo && s3 > 0.0 && r.axial_strain > 1e-4) {
    const double err = std::fabs(r.lateral_stress / s3 - 1.0);
    res_.max_confining_error = std::fmax(res_.max_confining_error, err);
    error_strain_.push_back(r.axial_strain);
    error_value_.push_back(err);
  }
  if (obs) obs(engine, r);
  return r;
}

template <class A, class T> void io_test(A& a, T& t) {
  // The spec first: a checkpoint of another test is refused rather than continued.
  auto& c = t.spec_;
  a.io("spec.confining_stress", c.confining_stress);
  a.io("spec.lateral", c.lateral);
  a.io("spec.strain_rate", c.strain_rate);
  a.io("spec.strain_limit", c.strain_limit);
  a.io("spec.post_peak_drop", c.post_peak_drop);
  a.io("spec.history_interval", c.history_interval);
  a.io("spec.min_strain", c.min_strain);
  a.io("spec.consolidation_tolerance", c.consolidation_tolerance);
  a.io("spec.max_consolidation_steps", c.max_consolidation_steps);
  a.io("stop_after_peak", t.stop_after_peak_);
  a.io("stage", t.stage_);
  auto& r = t.res_;
  auto& rows = r.rows;  // CompressionRow: a plain struct of doubles and longs, no padding
  static_assert(sizeof(CompressionRow) == 14 * sizeof(double) + 5 * sizeof(long));
  a.io("rows", rows);
  a.io("consolidation_steps", r.consolidation_steps);
  a.io("loading_steps", r.loading_steps);
  a.io("consolidated", r.consolidated);
  a.io("peak_deviatoric_stress", r.peak_deviatoric_stress);
  a.io("axial_strain_at_peak", r.axial_strain_at_peak);
  a.io("max_inertia_number", r.max_inertia_number);
  a.io("max_confining_error", r.max_confining_error);
  a.io("max_confining_error_to_peak", r.max_confining_error_to_peak);
  io_geometry(a, t.g0_);
  a.io("mean_d", t.mean_d_);
  a.io("rho_dyn", t.rho_dyn_);
  a.io("error_strain", t.error_strain_);
  a.io("error_value", t.error_value_);
}

std::vector<char> CompressionTest::save() const {
  return archive_bytes("RDCOMPRESSION1", [&](ArchiveWriter& w) { io_test(w, *this); });
}

void CompressionTest::load(const std::vector<char>& bytes) {
  CompressionTest t(spec_, stop_after_peak_);
  read_archive(bytes, "RDCOMPRESSION1", "reactdem compression-test checkpoint of format 1",
               "start the run again with --overwrite", [&](ArchiveReader& r) { io_test(r, t); });
  const bool same = t.spec_ == spec_ && t.stop_after_peak_ == stop_after_peak_;
  if (!same)
    throw InputError("the checkpoint holds a compression test of another specification than the scenario's; start the "
                     "run again with --overwrite");
  if (t.stage_ > Stage::done)
    throw InputError("the compression-test checkpoint holds an unknown stage; start the run again with --overwrite");
  *this = std::move(t);
}

CompressionResult run_compression(DemEngine& engine, const CompressionSpec& spec, const CompressionObserver& obs,
                                  double stop_after_peak) {
  CompressionTest test(spec, stop_after_peak);
  while (test.advance(engine, obs)) {
  }
  return test.result();
}

}  // namespace rd::dem
