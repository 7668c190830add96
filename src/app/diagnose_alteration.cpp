#include "app/diagnose_alteration.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>

#include "app/alteration_scenario.hpp"
#include "app/sample_file.hpp"
#include "common/config.hpp"
#include "common/error.hpp"

namespace rd::app {

namespace {
/// The baseline read as an alteration scenario, with overrides.
AlterationScenario alteration_scenario(const std::string& text, const std::string& file,
                                       const std::vector<std::string>& overrides) {
  auto doc = baseline_document(text, file, overrides, {"alteration"}, "alteration", "an alteration");
  return parse_alteration_scenario(*doc);
}

/// Linear interpolation of column `c` of the rows at time t (s); rows are in ascending t.
double at_time(const std::vector<coupler::AlterationRow>& rows, const std::vector<std::vector<double>>& cols, std::size_t c,
               double t) {
  auto it = std::lower_bound(rows.begin(), rows.end(), t, [](const coupler::AlterationRow& r, double x) { return r.t < x; });
  if (it == rows.begin()) return cols[0][c];
  if (it == rows.end()) return cols.back()[c];
  const auto k = static_cast<std::size_t>(it - rows.begin());
  const double t0 = rows[k - 1].t, t1 = rows[k].t;
  const double w = t1 > t0 ? (t - t0) / (t1 - t0) : 1.0;
  return cols[k - 1][c] + w * (cols[k][c] - cols[k - 1][c]);
}
}  // namespace

const std::vector<std::string>& alteration_observables() {
  static const std::vector<std::string> names{"axial_strain", "lateral_strain", "volumetric_strain", "k0",
                                              "porosity",     "permeability_m2", "bonds_intact",     "grains_removed"};
  return names;
}

AlterationForwardModel::AlterationForwardModel(std::string file, std::vector<DiagnosisRun> runs)
    : BaselineForwardModel(std::move(file), std::move(runs)) {
  const AlterationScenario sc = alteration_scenario(text_, file_, {});
  for (const auto& r : runs_)
    for (double t : r.times)
      if (t > sc.spec.duration * (1.0 + 1e-12))
        throw InputError(fmt::format("diagnose: a measured time t_s = {:g} s lies beyond the baseline's alteration.duration "
                                     "({:g} s); give the baseline a duration that covers the data",
                                     t, sc.spec.duration));
  sample_ = std::make_unique<BaselineSample>(sc.base);
}

std::vector<double> AlterationForwardModel::predict(int run, const std::vector<std::string>& overrides) {
  const DiagnosisRun& r = runs_[static_cast<std::size_t>(run)];
  std::vector<std::string> ov = condition_overrides(r.conditions);
  ov.insert(ov.end(), overrides.begin(), overrides.end());
  const AlterationScenario sc = alteration_scenario(text_, file_, ov);
  dem::DemEngine e = sample_->engine(sc.base);
  const coupler::ChemistryFactory make = [&](const dem::DemEngine& at) { return make_alteration_chemistry(sc, at); };
  const coupler::AlterationResult res = coupler::run_alteration(e, make, sc.spec);
  if (res.rows.empty()) throw ModelError("alteration: the run recorded no row");
  // A run that ended before the last measured time (the cement gone, stop_when: cement_gone)
  // holds its last row: nothing changes once nothing dissolves.
  const std::vector<std::string> columns = coupler::alteration_columns(sc.phase_names);
  std::vector<std::vector<double>> cols;
  for (const auto& row : res.rows) cols.push_back(coupler::to_vector(row, sc.phase_names));
  std::vector<double> v;
  v.reserve(r.times.size());
  for (std::size_t k = 0; k < r.observables.size(); ++k) {
    const std::string& ob = r.observables[k];
    const auto& names = alteration_observables();
    const auto c = std::find(columns.begin(), columns.end(), ob);
    if (std::find(names.begin(), names.end(), ob) == names.end() || c == columns.end())
      throw InputError(fmt::format("diagnose: '{}' is not an observable of alteration data ({})", ob, fmt::join(names, ", ")));
    const double x = at_time(res.rows, cols, static_cast<std::size_t>(c - columns.begin()), r.times[k]);
    if (!std::isfinite(x))
      throw ModelError(fmt::format("alteration: the baseline records no {} (permeability_m2 needs "
                                   "alteration.permeability_every)",
                                   ob));
    v.push_back(x);
  }
  return v;
}

analysis::ScenarioShape alteration_shape(const std::string& baseline_file) {
  const AlterationScenario sc = alteration_scenario(baseline_text(baseline_file), baseline_file, {});
  analysis::ScenarioShape s;
  s.bonds_installed = sc.base.dem.bond.lambda > 0.0 && (sc.base.sample_file.empty() || !sc.base.sample_file_bonds);
  s.tensile_strength = sc.base.dem.bond.sigma_c;
  s.shear_strength = sc.base.dem.bond.tau_c;
  s.prescribed = !sc.computed;
  s.duration = sc.spec.duration;
  const coupler::PrescribedSpec& p = sc.prescribed;
  s.grains_dissolve = p.grain_mineral >= 0 && (p.grain_radius_rate > 0.0 || p.remove_grains);
  s.grains_shrink = p.grain_mineral >= 0 && p.grain_radius_rate > 0.0 && !p.remove_grains;
  if (sc.base.sample_file.empty()) {
    if (sc.base.sample.calcite_grain_fraction > 0.0)
      s.pore_filling_mineral = sc.base.dem.minerals[sc.base.sample.pore_filling_mineral];
  } else {
    // A saved sample: its pore-filling grains are those of a mineral other than the framework's
    // (the first such grain's, in slot order; a sample holds one pore-filling mineral). Its grains
    // alone are read, without bonds.
    dem::DemEngine e(sc.base.dem);
    load_sample(e, sc.base.sample_file, false);
    const std::vector<dem::MineralId>& mineral = e.particles().mineral;
    const auto it = std::find_if(mineral.begin(), mineral.end(), [](dem::MineralId m) { return m != dem::kDefaultGrainMineral; });
    if (it != mineral.end()) s.pore_filling_mineral = sc.base.dem.minerals[*it];
  }
  return s;
}

}  // namespace rd::app
