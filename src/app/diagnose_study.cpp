#include "app/diagnose_study.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <exception>
#include <map>
#include <iterator>
#include <random>
#include <set>

#include <omp.h>

#include "analysis/measured.hpp"
#include "app/diagnose_models.hpp"
#include "app/alteration_scenario.hpp"
#include "app/diagnose_alteration.hpp"
#include "app/diagnose_triaxial.hpp"
#include "app/plotting.hpp"
#include "app/progress.hpp"
#include "app/transport_scenario.hpp"
#include "app/provenance.hpp"
#include "common/config.hpp"
#include "common/error.hpp"
#include "common/text.hpp"
#include "io/atomic_file.hpp"

namespace rd::app {

namespace fs = std::filesystem;
using analysis::DataPoint;

namespace {
const std::vector<std::string> kDriven = {"batch", "column", "solubility", "triaxial", "alteration"};  // kinds the diagnosis drives
const std::vector<std::string> kSplits = {"auto", "leave_one_condition_out", "alternate", "none"};

struct StudyData {
  analysis::MeasuredData data;
  std::vector<std::string> observables;
  double systematic = 0;  ///< measured[].systematic (DataPoint::systematic)
};

struct Study {
  std::string file, baseline, kind;
  std::unique_ptr<ConfigDocument> doc;
  std::vector<StudyData> sets;
  std::string split = "auto";
  std::vector<std::string> split_by;
  bool plot = true;
  analysis::DiagnosisOptions opt;
};

std::string relative_to(const std::string& base_file, const std::string& name) {
  fs::path p(name);
  if (p.is_relative()) p = fs::path(base_file).parent_path() / p;
  return p.lexically_normal().string();
}

Study read_study(const std::string& file) {
  Study s;
  s.file = file;
  s.doc = ConfigDocument::from_file(file);
  ConfigNode root = s.doc->root();
  root.choice("study", {"diagnose"}, std::nullopt);
  s.baseline = relative_to(file, root.string("baseline", std::nullopt));
  if (!fs::exists(s.baseline)) root.fail("baseline", fmt::format("scenario file '{}' not found", s.baseline));
  auto list = root.list("measured");
  if (list.empty()) root.fail("measured", "give at least one measured data file: - {file: measured.csv, kind: batch, observables: [Ca_molal]}");
  for (auto& m : list) {
    StudyData d;
    const std::string f = relative_to(file, m.string("file", std::nullopt));
    if (!fs::exists(f)) m.fail("file", fmt::format("measured data file '{}' not found", f));
    const std::string kind = m.has("kind") ? m.choice("kind", analysis::measured_kinds(), std::nullopt) : "";
    d.data = analysis::read_measured(f, kind);
    bool driven = false;
    for (const auto& k : kDriven) driven = driven || k == d.data.kind;
    if (!driven)
      m.fail(m.has("kind") ? "kind" : "file",
             fmt::format("kind '{}': the diagnosis drives {} data", d.data.kind, join(kDriven, ", ")));
    if (!s.kind.empty() && s.kind != d.data.kind)
      m.fail("file", fmt::format("kind '{}' after '{}': one study diagnoses one data kind", d.data.kind, s.kind));
    s.kind = d.data.kind;
    d.observables = m.strings("observables", std::nullopt);
    // A laboratory's systematic uncertainty, common to the file's points: a fraction (relative
    // observables) or SI (pH); below 1 (100 %, or a pH unit).
    d.systematic = m.number("systematic", 0.0, Range::between(0.0, 1.0));
    if (d.observables.empty()) m.fail("observables", "name at least one observable column of the file");
    for (const auto& o : d.observables) {
      const analysis::ColumnSpec* c = analysis::find_column(o);
      if (!c || c->role != analysis::ColumnRole::kObservable)
        m.fail("observables", fmt::format("'{}' is not an observable column reactdem knows", o));
      if (d.data.column(o) < 0)
        m.fail("observables", fmt::format("'{}' is not a column of {} (it has {})", o, f, join(d.data.columns, ", ")));
    }
    if (s.kind == "triaxial")
      for (const auto& o : d.observables)
        if (std::find(triaxial_observables().begin(), triaxial_observables().end(), o) == triaxial_observables().end())
          m.fail("observables", fmt::format("'{}': triaxial data are diagnosed by their peaks ({}); curves are not "
                                            "compared yet",
                                            o, join(triaxial_observables(), ", ")));
    if (s.kind == "alteration")
      for (const auto& o : d.observables)
        if (std::find(alteration_observables().begin(), alteration_observables().end(), o) == alteration_observables().end())
          m.fail("observables", fmt::format("'{}' is not an observable of alteration data (one of {})", o,
                                            join(alteration_observables(), ", ")));
    if ((s.kind == "batch" || s.kind == "column" || s.kind == "alteration") && d.data.column("t_s") < 0)
      m.fail("file", fmt::format("{}: a {} data set needs a t_s column (the time of every row)", f, s.kind));
    m.finish();
    s.sets.push_back(std::move(d));
  }
  const auto ids = analysis::mechanism_ids();
  for (const auto& id : root.strings("mechanisms", std::vector<std::string>{})) {
    if (analysis::find_mechanism(id)) {
      s.opt.mechanisms.push_back(id);
      continue;
    }
    root.fail("mechanisms", fmt::format("no mechanism '{}'{} (registered: {})", id, did_you_mean(id, ids), join(ids, ", ")));
  }
  {
    ConfigNode sp = root.section("split");
    s.split = sp.choice("method", kSplits, "auto");
    s.split_by = sp.strings("by", std::vector<std::string>{});
    const auto& conditions = analysis::condition_names();
    for (const auto& b : s.split_by)
      if (b != "file" && std::find(conditions.begin(), conditions.end(), b) == conditions.end())
        sp.fail("by", fmt::format("'{}' is not a condition (one of file, {})", b, join(conditions, ", ")));
    if (!s.split_by.empty() && s.split == "none")
      sp.fail("by", "`by` goes with method leave_one_condition_out or alternate");
    sp.finish();
  }
  {
    // Defaults per data kind: DEM peaks are rough in the micro-parameters (a change of failure mode
    // moves a peak by a few per cent between close parameter values), so triaxial fits scan first
    // and take the Jacobian as a secant over 5 % of the range; so do alteration fits (a compaction
    // history steps where a bond breaks). A triaxial evaluation costs a test per confining stress
    // (minutes): 6 evaluations after the scan; an alteration one about 2 s on the test boxes:
    // 14 after an 11-point scan, which the alteration tests needed to come within the noise of the
    // hidden parameter (with 6 after 7 a stress-corrosion fit stopped 5 of its sigmas off).
    // Chemistry models are smooth.
    const bool rough = s.kind == "triaxial" || s.kind == "alteration";
    const int rough_evaluations = s.kind == "alteration" ? 14 : 6;
    const int rough_scan = s.kind == "alteration" ? 11 : 5;
    ConfigNode f = root.section("fit");
    s.opt.starts = static_cast<int>(f.integer("starts", rough ? 1 : s.opt.starts, 1, 50));
    s.opt.max_evaluations =
        static_cast<int>(f.integer("max_evaluations", rough ? rough_evaluations : s.opt.max_evaluations, 5, 10000));
    s.opt.seed = static_cast<unsigned long>(f.integer("seed", static_cast<long>(s.opt.seed), 0));
    s.opt.scan = static_cast<int>(f.integer("scan", rough ? rough_scan : s.opt.scan, 0, 50));
    s.opt.jacobian_step = f.number("jacobian_step", rough ? 0.05 : s.opt.jacobian_step, Range::between(1e-6, 0.5));
    // Rough models are fitted on a response surface through the scan (the model then runs at
    // the design points and at the fits' optima only): on the triaxial test sample a quadratic
    // through 5 points recovered hidden parameters within 4 of its sigmas in 98-100 % of 300
    // simulated draws per mechanism; the 11-point alteration scan carries a cubic, which followed
    // the compaction histories' bend near the bounds better (docs/diagnosis.md, "Response surface").
    const int rough_surface = s.kind == "alteration" ? 3 : 2;
    s.opt.response_surface =
        static_cast<int>(f.integer("response_surface", rough ? rough_surface : s.opt.response_surface, 0, 3));
    // A degree-d surface in one parameter has d + 1 terms; one point more measures its misfit
    // (in k parameters the scan's scan^k cells outgrow the terms faster).
    if (s.opt.response_surface > 0 && s.opt.scan < s.opt.response_surface + 2)
      f.fail("response_surface", fmt::format("a degree-{} response surface is fitted through the scan, which needs at "
                                             "least {} points per parameter (scan is {}): raise scan or set "
                                             "response_surface: 0 (fit on the model itself)",
                                             s.opt.response_surface, s.opt.response_surface + 2, s.opt.scan));
    f.finish();
  }
  {
    ConfigNode g = root.section("significance");
    s.opt.significance_delta_bic = g.number("delta_bic", s.opt.significance_delta_bic, Range::between(-1e6, 0));
    s.opt.confounded_delta_bic = g.number("confounded_delta_bic", s.opt.confounded_delta_bic, Range::non_negative());
    s.opt.trend_p_value = g.number("trend_p_value", s.opt.trend_p_value, Range::between(1e-12, 0.5));
    g.finish();
  }
  s.opt.shape.inhibitor = root.string("inhibitor", s.opt.shape.inhibitor);
  s.plot = root.boolean("plot", true);
  root.finish();
  s.opt.kind = s.kind;
  return s;
}

/// The key value of a condition a point does not have. Not NaN: under C++20's three-way comparison
/// a NaN element makes two keys equivalent whatever follows it, which put every point of a file
/// without temperature_K into one run.
constexpr double kAbsent = -std::numeric_limits<double>::infinity();

/// The values of the split's `by` conditions (or the data set, for `file`) of a point.
std::vector<double> split_key(const DataPoint& p, const std::vector<std::string>& by) {
  std::vector<double> key;
  for (const auto& b : by) key.push_back(b == "file" ? p.dataset : p.conditions.count(b) ? p.conditions.at(b) : kAbsent);
  return key;
}

struct Assembled {
  std::vector<DataPoint> points;
  std::vector<DiagnosisRun> runs;
  std::string split;  ///< in words
};

Assembled assemble(const Study& s) {
  Assembled a;
  std::map<std::pair<int, std::vector<double>>, int> run_of;  // (data set, condition values) -> run
  for (std::size_t d = 0; d < s.sets.size(); ++d) {
    const auto& md = s.sets[d].data;
    for (std::size_t row = 0; row < md.rows(); ++row) {
      std::map<std::string, double> cond;
      std::vector<double> key;
      for (const auto& c : analysis::condition_names())
        if (auto v = md.condition(c, row)) {
          cond[c] = *v;
          key.push_back(*v);
        } else {
          key.push_back(kAbsent);
        }
      if (s.kind == "solubility" && (!cond.count("temperature_K") || !cond.count("pressure_Pa")))
        throw InputError(fmt::format("{}:{}: a solubility point needs temperature_K and pressure_Pa (a column or a "
                                     "'# name: value' line)",
                                     md.file, md.lines[row]));
      int run = 0;
      if (s.kind == "triaxial" && !cond.count("confining_stress_Pa"))
        throw InputError(fmt::format("{}:{}: a triaxial point needs confining_stress_Pa (a column or a '# name: value' "
                                     "line)",
                                     md.file, md.lines[row]));
      if (s.kind != "column" && cond.count("pore_velocity_m_s"))
        throw InputError(fmt::format("{}:{}: pore_velocity_m_s is the flow rate of a column experiment; a {} data set "
                                     "has none (remove the column, or name kind: column)",
                                     md.file, md.lines[row], s.kind));
      const bool series = s.kind == "batch" || s.kind == "column" || s.kind == "alteration";  // time series: t_s per row
      if (series || s.kind == "triaxial") {
        // A batch or column run per data set and conditions; a triaxial test per confining stress,
        // whatever file its points come from (one baseline sample).
        const auto k = std::make_pair(series ? static_cast<int>(d) : 0, key);
        auto it = run_of.find(k);
        if (it == run_of.end()) {
          it = run_of.emplace(k, static_cast<int>(a.runs.size())).first;
          a.runs.push_back({cond, {}, {}});
        }
        run = it->second;
      } else {
        run = static_cast<int>(a.runs.size());
        a.runs.push_back({cond, {}, {}});
      }
      for (const auto& obs : s.sets[d].observables) {
        DataPoint p;
        p.dataset = static_cast<int>(d);
        p.row = static_cast<int>(row);
        p.line = md.lines[row];
        p.observable = obs;
        p.measured = md.values[static_cast<std::size_t>(md.column(obs))][row];
        const int sc = md.column("sigma_" + obs);
        p.sigma_given = sc >= 0;
        if (p.sigma_given) p.sigma = md.values[static_cast<std::size_t>(sc)][row];
        p.relative = analysis::find_column(obs)->relative;
        p.systematic = s.sets[d].systematic;
        p.run = run;
        p.conditions = cond;
        if (series) {
          const double t = md.values[static_cast<std::size_t>(md.column("t_s"))][row];
          p.conditions["t_s"] = t;
          a.runs[static_cast<std::size_t>(run)].times.push_back(t);
        }
        a.runs[static_cast<std::size_t>(run)].observables.push_back(obs);
        a.points.push_back(p);
      }
    }
  }
  // The split into held-out folds.
  std::string method = s.split;
  std::vector<std::string> by = s.split_by;
  if (method == "auto" && s.kind == "triaxial" && s.sets.size() == 1) {
    // One triaxial data set: every other confining stress held out (leaving each one out in turn
    // would cost a fit per confining stress, each of hundreds of tests).
    method = "alternate";
    by = {"confining_stress_Pa"};
  } else if (method == "auto" || (method == "leave_one_condition_out" && by.empty())) {
    if (s.sets.size() > 1) {
      by = {"file"};
    } else {
      std::string pick;
      std::size_t fewest = 0;
      for (const auto& c : analysis::condition_names()) {
        std::set<double> vals;
        for (const auto& p : a.points)
          if (p.conditions.count(c)) vals.insert(p.conditions.at(c));
        if (vals.size() >= 2 && (pick.empty() || vals.size() < fewest)) {
          pick = c;
          fewest = vals.size();
        }
      }
      if (!pick.empty()) by = {pick};
    }
    method = by.empty() ? "alternate" : "leave_one_condition_out";
  }
  if (method == "leave_one_condition_out") {
    std::map<std::vector<double>, int> fold_of;
    for (auto& p : a.points) {
      auto it = fold_of.emplace(split_key(p, by), static_cast<int>(fold_of.size())).first;
      p.fold = it->second;
    }
    if (fold_of.size() < 2)
      throw InputError(fmt::format("{}: split.by: {} takes one value in the data; nothing can be held out (use method "
                                   "alternate or none)",
                                   s.file, join(by, ", ")));
    a.split = fmt::format("leave one {} out ({} folds)", join(by, "+"), fold_of.size());
  } else if (method == "alternate" && !by.empty()) {
    // Alternate over the sorted distinct values of the conditions: every other value trains the
    // fit that predicts the others (triaxial data: every other confining stress).
    std::set<std::vector<double>> values;
    for (const auto& p : a.points) values.insert(split_key(p, by));
    if (values.size() < 2)
      throw InputError(fmt::format("{}: split.by: {} takes one value in the data; nothing can be held out (use method "
                                   "none)",
                                   s.file, join(by, ", ")));
    for (auto& p : a.points) p.fold = static_cast<int>(std::distance(values.begin(), values.find(split_key(p, by))) % 2);
    a.split = fmt::format("alternate values of {} (every other value, in ascending order, trains the fit that predicts "
                          "the others, and back; 2 folds)",
                          join(by, "+"));
  } else if (method == "alternate") {
    for (auto& p : a.points) p.fold = p.row % 2;
    a.split = "alternate rows (even rows train the fit that predicts the odd ones, and back; 2 folds)";
  } else {
    for (auto& p : a.points) p.fold = 0;
    a.split = "none (no held-out data: significance by delta BIC alone)";
  }
  return a;
}

std::unique_ptr<analysis::ForwardModel> make_model(const Study& s, const Assembled& a) {
  if (s.kind == "batch") return std::make_unique<BatchForwardModel>(s.baseline, a.runs);
  if (s.kind == "column") return std::make_unique<ColumnForwardModel>(s.baseline, a.runs);
  if (s.kind == "triaxial") return std::make_unique<TriaxialForwardModel>(s.baseline, a.runs);
  if (s.kind == "alteration") return std::make_unique<AlterationForwardModel>(s.baseline, a.runs);
  return std::make_unique<SolubilityForwardModel>(s.baseline, a.runs);
}

analysis::ScenarioShape shape_of(const Study& s, const Assembled& a) {
  // A solubility baseline is a batch (or transport) scenario too; its shape says whether it is Pitzer.
  analysis::ScenarioShape sh = s.kind == "batch" || s.kind == "column" || s.kind == "solubility" ? batch_shape(s.baseline)
                               : s.kind == "triaxial"   ? triaxial_shape(s.baseline)
                               : s.kind == "alteration" ? alteration_shape(s.baseline)
                                                      : analysis::ScenarioShape{};
  sh.inhibitor = s.opt.shape.inhibitor;
  std::set<double> temps;
  for (const auto& r : a.runs)
    if (r.conditions.count("temperature_K")) temps.insert(r.conditions.at("temperature_K"));
  sh.temperatures = std::max<int>(1, static_cast<int>(temps.size()));
  for (const auto& sc : salt_columns()) {
    const std::string& column = sc.first;
    if (std::any_of(a.runs.begin(), a.runs.end(),
                    [&](const auto& r) { return r.conditions.count(column) && r.conditions.at(column) > 0; }))
      sh.salts.push_back(column);
  }
  return sh;
}

/// Checks that an extended scenario file validates (the chemistry and brine for solubility studies).
void validate_extended(const std::string& kind, const std::string& file) {
  auto doc = ConfigDocument::from_file(file);
  if (kind == "batch") {
    parse_batch_scenario(*doc);
  } else if (kind == "triaxial") {
    parse_compression_scenario(*doc);
  } else if (kind == "alteration") {
    check_alteration_scenario(*doc);
  } else if (kind == "column") {
    check_transport_scenario(*doc);
  } else {
    ConfigNode root = doc->root();
    read_chemistry_section(root.section("chemistry"), file);
    read_brine(root.section("brine"));
  }
}

std::string fmt_num(double v) { return std::isfinite(v) ? fmt::format("{:.4g}", v) : "-"; }

/// The held-out predictions of a candidate against the baseline, in one pass over the points:
/// - by_observable: the RMS of the relative (molalities) or absolute (pH) residual, baseline and candidate;
/// - by_dataset: per data set and observable, the mean absolute deviation and the mean deviation
///   (bias), relative in per cent ((model - measured)/measured) or absolute: what tells one
///   laboratory's disagreement from a term the model lacks.
struct HeldOutTables {
  nlohmann::json by_observable = nlohmann::json::object(), by_dataset = nlohmann::json::array();
};
HeldOutTables held_out_tables(const Study& s, const Assembled& a, const std::vector<double>& baseline,
                              const std::vector<double>& held_out) {
  struct Sum {
    double b_abs = 0, b = 0, c_abs = 0, c = 0, b2 = 0, c2 = 0;
    int n = 0;
  };
  std::map<std::pair<int, std::string>, Sum> per_set;
  std::map<std::string, Sum> per_observable;
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    const DataPoint& p = a.points[i];
    const double v = i < held_out.size() ? held_out[i] : std::nan("");
    if (!std::isfinite(v)) continue;
    const double scale = p.relative ? std::abs(p.measured) : 1.0;
    const double db = (baseline[i] - p.measured) / scale, dc = (v - p.measured) / scale;
    Sum& o = per_observable[p.observable];
    o.b2 += db * db;
    o.c2 += dc * dc;
    ++o.n;
    const double pct = p.relative ? 100.0 : 1.0;  // per cent of measured
    const double pb = db * pct, pc = dc * pct;
    Sum& x = per_set[{p.dataset, p.observable}];
    x.b_abs += std::abs(pb);
    x.b += pb;
    x.c_abs += std::abs(pc);
    x.c += pc;
    ++x.n;
  }
  HeldOutTables t;
  for (const auto& [ob, x] : per_observable)
    t.by_observable[ob] = {{"baseline", std::sqrt(x.b2 / x.n)},
                           {"candidate", std::sqrt(x.c2 / x.n)},
                           {"measure", analysis::find_column(ob)->relative ? "relative RMS (model - measured)/measured"
                                                                           : "RMS model - measured"}};
  for (const auto& [key, x] : per_set) {
    const bool rel = analysis::find_column(key.second)->relative;
    t.by_dataset.push_back({{"file", s.sets[static_cast<std::size_t>(key.first)].data.file},
                            {"observable", key.second},
                            {"points", x.n},
                            {"measure", rel ? "per cent of measured: (model - measured)/measured" : "model - measured"},
                            {"baseline", {{"mean_abs", x.b_abs / x.n}, {"bias", x.b / x.n}}},
                            {"held_out", {{"mean_abs", x.c_abs / x.n}, {"bias", x.c / x.n}}}});
  }
  return t;
}

std::string report_md(const Study& s, const Assembled& a, const analysis::DiagnosisResult& r, const nlohmann::json& j) {
  std::string md = fmt::format("# Diagnosis: {}\n\nBaseline scenario `{}`; {} points of {} data ({}); split: {}.\n\n",
                               s.file, s.baseline, a.points.size(), s.kind, s.sets.size() == 1 ? "1 file" : fmt::format("{} files", s.sets.size()), a.split);
  md += "## Data\n\n";
  for (const auto& d : s.sets)
    md += fmt::format("- `{}` ({} rows; observables {}): {}\n", d.data.file, d.data.rows(), join(d.observables, ", "),
                      d.data.source().empty() ? "no source given" : d.data.source());
  md += "\n## What the baseline gets wrong\n\n";
  for (const auto& f : r.baseline["findings"]) md += "- " + f.get<std::string>() + "\n";
  md += fmt::format("\nNormalised over every point: RMSE {:.3g} sigma, bias {:.3g} sigma, chi2/dof {:.3g}.\n\n",
                    r.baseline["rmse"].get<double>(), r.baseline["bias"].get<double>(), r.baseline["chi2_per_dof"].get<double>());
  md += "## Candidates\n\nRMSE in units of sigma; delta BIC on all points (negative favours the mechanism); held-out "
        "RMSE from fits that did not see the points.\n\n";
  md += fmt::format("| mechanism | parameters | RMSE train | RMSE held-out (baseline {:.3g}) | delta BIC | significant |\n|---|---|---|---|---|---|\n",
                    r.rmse_test_baseline);
  for (const auto& c : r.candidates) {
    const analysis::MechanismInfo* m = analysis::find_mechanism(c.mechanism);
    if (!c.skipped.empty()) {
      md += fmt::format("| {} | not tried: {} | | | | |\n", c.mechanism, c.skipped);
      continue;
    }
    std::vector<std::string> ps;
    for (std::size_t k = 0; k < c.parameters.size(); ++k)
      ps.push_back(fmt::format("{} = {} ± {} {}", m->parameters[k].name, fmt_num(c.parameters[k]),
                               fmt_num(c.parameter_sigma[k]), m->parameters[k].unit == "-" ? "" : m->parameters[k].unit));
    md += fmt::format("| {} | {} | {} | {} | {:.1f} | {} |\n", c.mechanism, ps.empty() ? "(none)" : join(ps, "; "),
                      fmt_num(c.rmse_train), fmt_num(c.rmse_test), c.delta_bic, c.significant ? "yes" : "no");
  }
  // How the rough models were fitted: on a response surface through the scan, and how far the
  // model strays from it (its roughness, in units of the data's sigma).
  std::vector<std::string> surfaces, surface_notes;
  for (const auto& c : r.candidates) {
    if (c.surface_degree > 0)
      surfaces.push_back(fmt::format("{} {:.2f} ({} points)", c.mechanism, c.surface_misfit_rms, c.surface_design_points));
    if (!c.surface_note.empty()) surface_notes.push_back(fmt::format("{}: {}", c.mechanism, c.surface_note));
  }
  if (!surfaces.empty())
    md += fmt::format("\nFitted on a degree-{} response surface through the scan (the model runs at the design points "
                      "and at each fit's optimum; the scores above are the model's). RMS of the model about the surface, "
                      "in sigma: {}.\n",
                      s.opt.response_surface, join(surfaces, ", "));
  for (const auto& n : surface_notes) md += "\n" + n + ".\n";
  md += fmt::format("\nCriterion: delta BIC <= {} (very strong evidence, Kass & Raftery 1995) and a lower held-out RMSE "
                    "than the baseline's; candidates within {} of the best BIC are confounded.\n\n",
                    s.opt.significance_delta_bic, s.opt.confounded_delta_bic);
  // Per data set: the baseline and every tried candidate's held-out predictions.
  std::vector<std::pair<std::string, const nlohmann::json*>> tried;
  for (const auto& cj : j["candidates"])
    if (cj.contains("held_out_by_dataset") && !cj["held_out_by_dataset"].empty())
      tried.emplace_back(cj["mechanism"].get<std::string>(), &cj["held_out_by_dataset"]);
  if (!tried.empty() && s.sets.size() > 1) {
    md += "## Per data set\n\nMean absolute deviation (bias in brackets) of the baseline and of each candidate "
          "fitted without the point's fold; per cent of the measured value for molalities, model - measured "
          "otherwise. One set far from the others, with the rest unmoved by every candidate, is a "
          "laboratory's disagreement rather than a term the model lacks.\n\n| data set | observable | points | "
          "baseline |";
    std::string rule = "|---|---|---|---|";
    for (const auto& t : tried) {
      md += " " + t.first + " (held out) |";
      rule += "---|";
    }
    md += "\n" + rule + "\n";
    const auto& first = *tried.front().second;
    for (std::size_t k = 0; k < first.size(); ++k) {
      const auto& row = first[k];
      auto cell = [](const nlohmann::json& v) {
        return fmt::format("{:.3g} ({:+.3g})", v["mean_abs"].get<double>(), v["bias"].get<double>());
      };
      md += fmt::format("| `{}` | {} | {} | {} |", row["file"].get<std::string>(), row["observable"].get<std::string>(),
                        row["points"].get<int>(), cell(row["baseline"]));
      for (const auto& t : tried) {
        const nlohmann::json* hit = nullptr;
        for (const auto& x : *t.second)
          if (x["file"] == row["file"] && x["observable"] == row["observable"]) hit = &x;
        md += hit ? " " + cell((*hit)["held_out"]) + " |" : " - |";
      }
      md += "\n";
    }
    md += "\n";
  }
  md += "## Verdict\n\n" + r.verdict + "\n";
  if (!r.named_cause.empty()) {
    const analysis::MechanismInfo* m = analysis::find_mechanism(r.named_cause);
    md += fmt::format("\n{}: {} ({}).\n\nRecovered: {}. Extended scenario: `extended_scenario.yaml`.\n", m->id, m->doc,
                      m->source, j["recovered"].dump());
  }
  return md;
}
}  // namespace

nlohmann::json run_diagnosis(const DiagnoseOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  Study s = read_study(o.study_file);
  Assembled a = assemble(s);
  auto model = make_model(s, a);
  s.opt.shape = shape_of(s, a);
  Progress progress(o.quiet, o.out / "run.log");
  s.opt.progress = [&progress](const std::string& line) { progress.note("diagnose: " + line); };
  analysis::DiagnosisResult r = analysis::diagnose(a.points, *model, s.opt);

  nlohmann::json cands = nlohmann::json::array();
  for (const auto& c : r.candidates) {
    nlohmann::json cj{{"mechanism", c.mechanism}};
    if (!c.skipped.empty()) {
      cj["skipped"] = c.skipped;
      cands.push_back(cj);
      continue;
    }
    const analysis::MechanismInfo* m = analysis::find_mechanism(c.mechanism);
    nlohmann::json pj = nlohmann::json::object(), sj = nlohmann::json::object();
    for (std::size_t k = 0; k < c.parameters.size(); ++k) {
      pj[m->parameters[k].name] = c.parameters[k];
      sj[m->parameters[k].name] = c.parameter_sigma[k];
    }
    const HeldOutTables ho = held_out_tables(s, a, r.baseline_values, c.held_out_values);
    cj.update({{"held_out_by_observable", ho.by_observable},
               {"held_out_by_dataset", ho.by_dataset},
               {"rmse_test_by_fold", c.rmse_test_by_fold}, {"parameters", pj}, {"parameter_sigma", sj}, {"rmse_train", c.rmse_train},
               {"rmse_test", std::isfinite(c.rmse_test) ? nlohmann::json(c.rmse_test) : nlohmann::json(nullptr)},
               {"delta_bic", c.delta_bic}, {"significant", c.significant}, {"chi2_train", c.chi2_train},
               {"evaluations", c.evaluations}, {"failed_evaluations", c.failed_evaluations},
               {"model_runs", c.model_runs}, {"wall_time_s", c.wall_time_s},
               {"scenario_keys", c.overrides}});
    if (c.surface_degree > 0)
      cj["response_surface"] = {{"degree", c.surface_degree},
                                {"design_points", c.surface_design_points},
                                {"misfit_rms", c.surface_misfit_rms}};
    if (!c.surface_note.empty()) cj["response_surface_note"] = c.surface_note;
    cands.push_back(cj);
  }
  nlohmann::json recovered = nlohmann::json::object(), recovered_sigma = nlohmann::json::object();
  nlohmann::json extended = nullptr;
  if (!r.named_cause.empty()) {
    const analysis::MechanismInfo* m = analysis::find_mechanism(r.named_cause);
    for (const auto& c : r.candidates)
      if (c.mechanism == r.named_cause) {
        for (std::size_t k = 0; k < c.parameters.size(); ++k) {
          recovered[m->parameters[k].name] = c.parameters[k];
          recovered_sigma[m->parameters[k].name] = c.parameter_sigma[k];
        }
        const fs::path ext = o.out / "extended_scenario.yaml";
        io::write_text_atomic(ext, fmt::format("# reactdem diagnose {}: the baseline {} extended by {} ({})\n", s.file,
                                               s.baseline, m->id, m->source) +
                                       extended_scenario_text(s.baseline, c.overrides));
        validate_extended(s.kind, ext.string());
        extended = "extended_scenario.yaml";
      }
  }
  nlohmann::json data = nlohmann::json::array();
  for (const auto& d : s.sets)
    data.push_back({{"file", d.data.file}, {"kind", d.data.kind}, {"rows", d.data.rows()}, {"observables", d.observables},
                    {"source", d.data.source()}});
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  nlohmann::json j{{"study", s.file},
                   {"baseline_scenario", s.baseline},
                   {"kind", s.kind},
                   {"data", data},
                   {"points", a.points.size()},
                   {"split", {{"description", a.split}, {"folds", r.folds}}},
                   {"baseline", r.baseline},
                   {"rmse_test_baseline", r.rmse_test_baseline},
                   {"candidates", cands},
                   {"named_cause", r.named_cause.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.named_cause)},
                   {"confounded", r.confounded},
                   {"recovered", recovered},
                   {"recovered_sigma", recovered_sigma},
                   {"extended_scenario", extended},
                   {"verdict", r.verdict},
                   {"criterion",
                    {{"delta_bic", s.opt.significance_delta_bic},
                     {"confounded_delta_bic", s.opt.confounded_delta_bic},
                     {"trend_p_value", s.opt.trend_p_value},
                     {"held_out", "held-out RMSE below the baseline's"}}},
                   {"effective_study", s.doc->effective()},
                   {"provenance", provenance(1)},
                   {"wall_time_s", wall}};

  // residuals.csv: one row per point.
  // `extended`: the model with the named cause (or the best candidate) fitted on all points;
  // `held_out`: the same mechanism fitted without the point's fold.
  const analysis::Candidate* shown = r.shown >= 0 ? &r.candidates[static_cast<std::size_t>(r.shown)] : nullptr;
  auto opt_num = [](const std::vector<double>& v, std::size_t i) {
    return i < v.size() && std::isfinite(v[i]) ? fmt::format("{:.10g}", v[i]) : std::string();
  };
  // Every condition column (analysis::condition_names(), in its order), then the time.
  std::string csv = "dataset,line,observable,fold," + join(analysis::condition_names(), ",") +
                    ",t_s,measured,sigma,sigma_given,baseline,extended,held_out\n";
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    const DataPoint& p = a.points[i];
    auto c = [&](const std::string& n) {
      return p.conditions.count(n) ? fmt::format("{:.10g}", p.conditions.at(n)) : std::string();
    };
    csv += fmt::format("{},{},{},{},", p.dataset, p.line, p.observable, p.fold);
    for (const auto& name : analysis::condition_names()) csv += c(name) + ",";
    csv += fmt::format("{},{:.10g},{:.6g},{},{:.10g},{},{}\n", c("t_s"), p.measured, p.sigma, p.sigma_given ? 1 : 0,
                       r.baseline_values[i], opt_num(r.extended_values, i),
                       shown ? opt_num(shown->held_out_values, i) : std::string());
  }
  io::write_text_atomic(o.out / "residuals.csv", csv);
  io::write_text_atomic(o.out / "report.md", report_md(s, a, r, j));
  io::write_text_atomic(o.out / "diagnosis.json", j.dump(2) + "\n");
  if (s.plot && o.plot) run_plot_script("plot_diagnosis.py", o.out, o.quiet);
  progress.done();
  return j;
}

nlohmann::json synthesize(const SynthesizeOptions& o) {
  Study s = read_study(o.study_file);
  Assembled a = assemble(s);
  auto model = make_model(s, a);
  const analysis::ScenarioShape shape = shape_of(s, a);
  const analysis::MechanismInfo* m = nullptr;
  if (o.mechanism != "none") {
    m = analysis::find_mechanism(o.mechanism);
    const auto ids = analysis::mechanism_ids();
    if (!m) throw InputError(fmt::format("--mechanism {}: no such mechanism{} (registered: {}, or none)", o.mechanism,
                                         did_you_mean(o.mechanism, ids), join(ids, ", ")));
    const std::string why = analysis::not_applicable(*m, shape, s.kind);
    if (!why.empty()) throw InputError(fmt::format("--mechanism {}: cannot act on this study: {}", o.mechanism, why));
  }
  if (!(o.noise > 0.0) || o.noise > 0.5) throw InputError(fmt::format("--noise {:g}: give a noise level in (0, 0.5]", o.noise));
  // The model's values at every point: its runs on OpenMP threads when it allows (each writes
  // only its own points; the first failure in run order is rethrown).
  auto values = [&](const std::vector<std::string>& ov) {
    std::vector<double> v(a.points.size());
    std::vector<std::vector<std::size_t>> of_run(a.runs.size());
    for (std::size_t i = 0; i < a.points.size(); ++i) of_run[static_cast<std::size_t>(a.points[i].run)].push_back(i);
    const long nr = static_cast<long>(a.runs.size());
    std::vector<std::exception_ptr> error(a.runs.size());
#pragma omp parallel for schedule(dynamic) if (model->thread_safe() && nr > 1)
    for (long r = 0; r < nr; ++r) {
      const auto ur = static_cast<std::size_t>(r);
      try {
        const auto x = model->predict(static_cast<int>(r), ov);
        analysis::check_run_values(ur, x.size(), of_run[ur].size());
        for (std::size_t k = 0; k < x.size(); ++k) v[of_run[ur][k]] = x[k];
      } catch (...) {
        error[ur] = std::current_exception();
      }
    }
    for (const auto& e : error)
      if (e) std::rethrow_exception(e);
    return v;
  };
  const std::vector<double> base = values({});
  // The noise of a point: relative to the true value for relative observables, absolute otherwise.
  std::vector<double> sigma(a.points.size());
  auto set_sigma = [&](const std::vector<double>& truth) {
    for (std::size_t i = 0; i < a.points.size(); ++i)
      sigma[i] = a.points[i].relative ? o.noise * std::abs(truth[i]) : o.noise;
  };
  set_sigma(base);
  std::mt19937_64 gen(o.seed);
  auto u01 = [&] { return static_cast<double>(gen() >> 11) * 0x1.0p-53; };
  std::vector<double> truth = base, params;
  double effect = 0.0, largest = 0.0;  // the draw taken's effect, and the largest of all drawn
  int draws = 0, max_draws = 0;
  if (m) {
    // At least one draw; a mechanism without parameters has only the one. Draws are made in
    // batches on OpenMP threads when the model may run several parameter sets at once; the first
    // draw in order that reaches the effect is taken, and the generator is left where drawing one
    // by one leaves it (k numbers per draw), so the data do not depend on the thread count.
    max_draws = m->parameters.empty() ? 1 : 200;
    const std::size_t k = m->parameters.size();
    const int batch = model->reentrant() ? std::max(1, omp_get_max_threads()) : 1;
    bool found = false;
    while (!found && draws < max_draws) {
      const int nb = std::min(batch, max_draws - draws);
      const std::mt19937_64 before = gen;
      std::vector<std::vector<double>> drawn(static_cast<std::size_t>(nb)), made(drawn.size());
      for (auto& x : drawn)
        for (const auto& p : m->parameters) x.push_back(p.lo + u01() * (p.hi - p.lo));
      std::vector<char> ok(drawn.size(), 0);
      std::vector<std::exception_ptr> error(drawn.size());
#pragma omp parallel for schedule(dynamic) if (nb > 1)
      for (int b = 0; b < nb; ++b) {
        const auto ub = static_cast<std::size_t>(b);
        try {
          made[ub] = values(analysis::mechanism_overrides(*m, shape, drawn[ub]));
          ok[ub] = 1;
        } catch (const ModelError&) {
        } catch (...) {
          error[ub] = std::current_exception();
        }
      }
      for (std::size_t b = 0; b < drawn.size() && !found; ++b) {
        if (error[b]) std::rethrow_exception(error[b]);
        ++draws;
        params = drawn[b];
        if (!ok[b]) continue;  // a draw the model cannot run is skipped
        truth = made[b];
        set_sigma(truth);
        double s2 = 0.0;
        for (std::size_t i = 0; i < truth.size(); ++i) s2 += std::pow((truth[i] - base[i]) / sigma[i], 2);
        effect = std::sqrt(s2 / static_cast<double>(truth.size()));
        largest = std::max(largest, effect);
        if (effect >= o.min_effect) {
          found = true;
          gen = before;
          gen.discard(static_cast<unsigned long long>((b + 1) * k));
        }
      }
    }
    if (effect < o.min_effect)
      throw ModelError(fmt::format("synthesize: no draw of {} in {} reached an effect of {:g} sigma RMS at noise {:g} "
                                   "(largest {:.3g}); lower --noise or --min-effect",
                                   m->id, max_draws, o.min_effect, o.noise, largest));
  }
  // Gaussian noise by Box-Muller on the same generator (portable, seeded).
  std::vector<double> meas(truth.size());
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const double u1 = std::max(u01(), 1e-300), u2 = u01();
    meas[i] = truth[i] + sigma[i] * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
  }
  fs::create_directories(o.out);
  nlohmann::json measured = nlohmann::json::array();
  const std::string tag = fmt::format("synthetic: reactdem synthesize --mechanism {} --seed {} --noise {:g} on {}",
                                      o.mechanism, o.seed, o.noise, s.file);
  for (std::size_t d = 0; d < s.sets.size(); ++d) {
    const auto& md = s.sets[d].data;
    std::string text = fmt::format("# kind: {}\n# source: {}\n", md.kind, tag);
    for (const auto& [k, v] : md.constants) text += fmt::format("# {}: {:.17g}\n", k, v);
    std::vector<std::string> cols;
    for (const auto& c : md.columns)
      if (c.rfind("sigma_", 0) != 0 && (analysis::find_column(c)->role != analysis::ColumnRole::kObservable ||
                                        std::find(s.sets[d].observables.begin(), s.sets[d].observables.end(), c) !=
                                            s.sets[d].observables.end()))
        cols.push_back(c);
    for (const auto& ob : s.sets[d].observables) cols.push_back("sigma_" + ob);
    text += join(cols, ",") + "\n";
    for (std::size_t row = 0; row < md.rows(); ++row) {
      std::vector<std::string> cells;
      for (const auto& c : cols) {
        const bool sig = c.rfind("sigma_", 0) == 0;
        const std::string obs = sig ? c.substr(6) : c;
        std::size_t idx = a.points.size();
        for (std::size_t i = 0; i < a.points.size(); ++i)
          if (a.points[i].dataset == static_cast<int>(d) && a.points[i].row == static_cast<int>(row) &&
              a.points[i].observable == obs)
            idx = i;
        if (idx < a.points.size()) cells.push_back(fmt::format("{:.10g}", sig ? sigma[idx] : meas[idx]));
        else cells.push_back(fmt::format("{:.17g}", md.values[static_cast<std::size_t>(md.column(c))][row]));
      }
      text += join(cells, ",") + "\n";
    }
    const std::string name = fmt::format("measured_{}.csv", d);
    io::write_text_atomic(o.out / name, text);
    measured.push_back(fmt::format("{{file: {}, kind: {}, observables: [{}]}}", name, md.kind, join(s.sets[d].observables, ", ")));
  }
  auto doc = ConfigDocument::from_file(s.file);
  doc->apply_override("baseline=" + fs::absolute(s.baseline).string());
  doc->apply_override("measured=[" + join(measured.get<std::vector<std::string>>(), ", ") + "]");
  io::write_text_atomic(o.out / "study.yaml", fmt::format("# {}\n", tag) + doc->to_yaml());
  nlohmann::json pj = nlohmann::json::object();
  if (m)
    for (std::size_t k = 0; k < params.size(); ++k) pj[m->parameters[k].name] = params[k];
  nlohmann::json truth_j{{"mechanism", m ? nlohmann::json(m->id) : nlohmann::json(nullptr)},
                         {"parameters", pj},
                         {"effect_sigma_rms", effect},
                         {"draws", draws},
                         {"noise", o.noise},
                         {"seed", o.seed},
                         {"study", (o.out / "study.yaml").string()}};
  io::write_text_atomic(o.out / "truth.json", truth_j.dump(2) + "\n");
  return truth_j;
}

}  // namespace rd::app
