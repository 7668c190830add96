#include "app/diagnose_models.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "analysis/measured.hpp"
#include "app/transport_scenario.hpp"
#include "chem/brine.hpp"
#include "common/error.hpp"
#include "common/text.hpp"

namespace rd::app {

namespace fs = std::filesystem;

std::string baseline_text(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw InputError(fmt::format("{}: cannot open the baseline scenario", file));
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::unique_ptr<ConfigDocument> baseline_document(const std::string& text, const std::string& file,
                                                  const std::vector<std::string>& overrides,
                                                  const std::vector<std::string>& kinds, const std::string& data,
                                                  const std::string& need) {
  auto doc = ConfigDocument::from_string(text, file);
  for (const auto& o : overrides) doc->apply_override(o);
  const std::string kind = scenario_kind(*doc);
  if (std::find(kinds.begin(), kinds.end(), kind) == kinds.end())
    throw InputError(fmt::format("{}: {} data need {} baseline scenario, not '{}'", file, data, need, kind));
  return doc;
}

namespace {
std::string num(double v) { return fmt::format("{:.17g}", v); }

/// The baseline document with the conditions and the mechanism applied.
std::unique_ptr<ConfigDocument> document(const std::string& text, const std::string& file,
                                         const std::map<std::string, double>& conditions,
                                         const std::vector<std::string>& overrides) {
  auto doc = ConfigDocument::from_string(text, file);
  for (const auto& o : condition_overrides(conditions)) doc->apply_override(o);
  for (const auto& o : overrides) doc->apply_override(o);
  return doc;
}
}  // namespace

const std::vector<std::pair<std::string, std::string>>& salt_columns() {
  static const std::vector<std::pair<std::string, std::string>> s = [] {
    std::vector<std::pair<std::string, std::string>> v;
    for (const auto& c : analysis::measured_columns())
      if (c.salt) v.emplace_back(c.name, c.salt);
    return v;
  }();
  return s;
}

std::vector<std::string> condition_overrides(const std::map<std::string, double>& c) {
  const auto& salts_of = salt_columns();
  std::vector<std::string> o;
  for (const auto& [k, v] : c) {
    if (k == "temperature_K") o.push_back("brine.temperature=" + num(v) + " K");
    else if (k == "pressure_Pa") o.push_back("brine.pressure=" + num(v) + " Pa");
    else if (k == "axial_stress_Pa") o.push_back("boundary.axial_stress=" + num(v) + " Pa");
  }
  // The salt columns, summed per element (chem::salt_ions: NaCl -> Na + Cl, KCl -> K + Cl,
  // Na2SO4 -> 2 Na + S). They replace the baseline's brine salts: once a point has any salt column,
  // every element of every salt column is set, a missing column counting as 0 (a KCl point leaves
  // no Na of the baseline's NaCl). A zero molality of an element that is not among the baseline's
  // components is ignored there (chem::make_brine).
  if (std::none_of(salts_of.begin(), salts_of.end(), [&](const auto& s) { return c.count(s.first) > 0; }))
    return o;
  std::vector<std::pair<std::string, double>> salts;
  for (const auto& [column, salt] : salts_of) salts.emplace_back(salt, c.count(column) ? c.at(column) : 0.0);
  for (const auto& [el, m] : chem::salt_ions(salts)) o.push_back("brine.molalities." + el + "=" + num(m));
  return o;
}

BatchForwardModel::BatchForwardModel(std::string file, std::vector<DiagnosisRun> runs)
    : BaselineForwardModel(std::move(file), std::move(runs)), brines_(runs_.size()) {}

std::vector<double> BatchForwardModel::predict(int run, const std::vector<std::string>& overrides) {
  const DiagnosisRun& r = runs_[static_cast<std::size_t>(run)];
  auto doc = document(text_, file_, r.conditions, overrides);
  // Only the measured times are integrated to (the batch records t = 0 as well).
  std::vector<double> t;
  for (double x : r.times)
    if (x > 0) t.push_back(x);
  std::sort(t.begin(), t.end());
  t.erase(std::unique(t.begin(), t.end()), t.end());
  if (t.empty()) t.push_back(1.0);  // all points at t = 0: one step to have a grid at all
  std::string list = "output={times: [";
  for (std::size_t i = 0; i < t.size(); ++i) list += (i ? ", " : "") + num(t[i]) + " s";
  doc->apply_override(list + "], plot: false}");
  doc->apply_override(fmt::format("solver.max_steps={}", kDiagnosisMaxSteps));
  BatchScenario sc = parse_batch_scenario(*doc);
  // The brine depends on the chemistry and brine keys only.
  std::string key;
  for (const auto& o : overrides)
    if (o.rfind("chemistry.", 0) == 0 || o.rfind("brine.", 0) == 0) key += o + "\n";
  BrineCache& cache = brines_[static_cast<std::size_t>(run)];
  if (!cache.valid || cache.key != key) {
    cache.valid = false;
    cache.brine = chem::make_brine(sc.chem->sys, sc.brine);
    cache.key = key;
    cache.valid = true;
  }
  const chem::BatchResult res = solve_batch(sc, static_cast<const chem::Brine&>(cache.brine));
  const io::Table table = kinetics_table(sc, res);
  const std::vector<double>& times = table.column("t_s");
  std::vector<double> out;
  for (std::size_t k = 0; k < r.times.size(); ++k) {
    const auto it = std::find(times.begin(), times.end(), r.times[k] > 0 ? r.times[k] : 0.0);
    if (it == times.end()) throw ModelError(fmt::format("batch run: no record at t = {:g} s", r.times[k]));
    bool known = false;
    for (const auto& c : table.columns) known = known || c == r.observables[k];
    if (!known)
      throw InputError(fmt::format("observable '{}' is not a column of the batch history of {} (it has {})",
                                   r.observables[k], file_, join(table.columns, ", ")));
    out.push_back(table.column(r.observables[k])[static_cast<std::size_t>(it - times.begin())]);
  }
  return out;
}

std::vector<double> SolubilityForwardModel::predict(int run, const std::vector<std::string>& overrides) {
  const DiagnosisRun& r = runs_[static_cast<std::size_t>(run)];
  auto doc = document(text_, file_, r.conditions, overrides);
  ConfigNode root = doc->root();
  if (!cached_ || cached_overrides_ != overrides) {
    cached_ = read_chemistry_section(root.section("chemistry"), file_);
    cached_overrides_ = overrides;
  }
  chem::BrineRecipe recipe = read_brine(root.section("brine"));
  if (!recipe.co2_saturated)
    throw InputError(fmt::format("{}: brine.co2_saturated: a solubility diagnosis needs a CO2-saturated brine", file_));
  const chem::ChemicalSystem& sys = cached_->sys;
  const chem::Brine b = chem::make_brine(sys, recipe);
  const int c = sys.basis_index("C(4)") > 0 ? sys.basis_index("C(4)") : sys.basis_index("C");
  std::vector<double> out;
  for (const auto& obs : r.observables) {
    if (obs == "co2_molality") {
      if (c <= 0) throw InputError(fmt::format("{}: chemistry.components: co2_molality needs C in the components", file_));
      out.push_back(chem::component_totals(sys, b.state)[c] / b.state.water_kg);
    } else if (obs == "pH") {
      out.push_back(b.state.ph());
    } else {
      throw InputError(fmt::format("observable '{}': a solubility diagnosis predicts co2_molality and pH", obs));
    }
  }
  return out;
}

std::vector<double> ColumnForwardModel::predict(int run, const std::vector<std::string>& overrides) {
  const DiagnosisRun& r = runs_[static_cast<std::size_t>(run)];
  auto doc = ConfigDocument::from_string(text_, file_);
  if (scenario_kind(*doc) != "transport")
    throw InputError(fmt::format("{}: column data need a transport baseline scenario (a chain network), not '{}'", file_,
                                 scenario_kind(*doc)));
  // The conditions hold for the inflowing brine and the solution in the column alike.
  for (const auto& o : condition_overrides(r.conditions)) {
    doc->apply_override(o);
    doc->apply_override("initial" + o.substr(o.find('.')));
  }
  for (const auto& o : overrides) doc->apply_override(o);
  doc->apply_override(fmt::format("solver.max_steps={}", BatchForwardModel::kDiagnosisMaxSteps));
  doc->apply_override("output.plot=false");
  // A measured flow rate replaces the baseline's time per shift; the run then lasts to the last
  // measured time (a faster column reaches the same pore volumes sooner).
  const auto v = r.conditions.find("pore_velocity_m_s");
  const io::Table eff = v == r.conditions.end()
                            ? chain_effluent(*doc)
                            : chain_effluent(*doc, v->second, *std::max_element(r.times.begin(), r.times.end()));
  const std::vector<double>& t = eff.column("t_s");
  std::vector<double> out;
  for (std::size_t k = 0; k < r.times.size(); ++k) {
    const double tk = r.times[k];
    if (tk > t.back() * (1 + 1e-12))
      throw InputError(fmt::format("{}: a measured time t_s = {:g} s lies after the end of the column run ({:g} s: "
                                   "transport.shifts x time_per_shift); run the baseline longer",
                                   file_, tk, t.back()));
    bool known = false;
    for (const auto& c : eff.columns) known = known || c == r.observables[k];
    if (!known)
      throw InputError(fmt::format("observable '{}' is not a column of the effluent of {} (it has {})", r.observables[k],
                                   file_, join(eff.columns, ", ")));
    const std::vector<double>& y = eff.column(r.observables[k]);
    // Linear between the effluent rows around tk (rows are at 0 and after every shift).
    const auto hi = static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), tk) - t.begin());
    if (hi >= t.size()) {
      out.push_back(y.back());
    } else if (hi == 0 || t[hi] == tk) {
      out.push_back(y[hi]);
    } else {
      const double w = (tk - t[hi - 1]) / (t[hi] - t[hi - 1]);
      out.push_back((1 - w) * y[hi - 1] + w * y[hi]);
    }
  }
  return out;
}

analysis::ScenarioShape batch_shape(const std::string& file) {
  auto doc = ConfigDocument::from_file(file);
  BatchScenario sc;
  if (scenario_kind(*doc) == "transport") {
    ConfigNode root = doc->root();
    read_kinetic_setup(root, file, sc);
  } else {
    sc = parse_batch_scenario(*doc);
  }
  analysis::ScenarioShape s;
  s.open_system = sc.problem.open_co2;
  s.co2_saturated = sc.brine.co2_saturated;
  s.pitzer = sc.chem->sys.activity == chem::ActivityModel::kPitzer;
  // Rate key paths in the order the scenario lists minerals and reactions (chem_scenario.cpp).
  std::size_t k = 0;
  ConfigNode root = doc->root();
  auto minerals = root.section("kinetics").list("minerals");
  for (std::size_t i = 0; i < minerals.size(); ++i) {
    const std::string mp = fmt::format("kinetics.minerals[{}]", i);
    const auto& m = sc.problem.minerals[i];
    if (m.area_model != chem::AreaModel::kSpecific) s.area_paths.push_back(mp);
    std::vector<std::string> paths;
    if (minerals[i].has("reactions")) {
      const auto n = minerals[i].list("reactions").size();
      for (std::size_t j = 0; j < n; ++j) paths.push_back(fmt::format("{}.reactions[{}].rate", mp, j));
    } else {
      paths.push_back(mp + ".rate");
    }
    for (const auto& p : paths) {
      const auto* law = dynamic_cast<const chem::TransitionStateRate*>(sc.problem.reactions[k++].law.get());
      if (!law) continue;
      bool pco2 = false;
      for (const auto& mech : law->mechanisms) pco2 = pco2 || mech.pco2_exponent != 0.0;
      s.rate_paths.push_back(p);
      s.rate_has_pco2.push_back(pco2);
    }
  }
  return s;
}

std::string extended_scenario_text(const std::string& file, const std::vector<std::string>& overrides) {
  auto doc = ConfigDocument::from_file(file);
  for (const auto& o : overrides) doc->apply_override(o);
  // The file is written elsewhere (the diagnosis folder): the baseline's relative paths are made
  // absolute, so that it reads the same database and sample.
  const fs::path dir = fs::absolute(fs::path(file)).parent_path();
  const auto absolute_path = [&](const std::string& section, const std::string& key, const char* keep) {
    if (!doc->root().has(section) || !doc->root().section(section).has(key)) return;
    const std::string f = doc->root().section(section).string(key, std::nullopt);
    if (f != keep && fs::path(f).is_relative() && fs::exists(dir / f))
      doc->apply_override(section + "." + key + "=" + (dir / f).lexically_normal().string());
  };
  absolute_path("chemistry", "database", "builtin");
  absolute_path("sample", "file", "");
  return doc->to_yaml();
}

}  // namespace rd::app
