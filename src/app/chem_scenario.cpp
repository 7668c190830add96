#include "app/chem_scenario.hpp"
#include "common/constants.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>

#include "app/plotting.hpp"
#include "app/progress.hpp"
#include "app/provenance.hpp"
#include "app/run_output.hpp"
#include "common/error.hpp"
#include "common/text.hpp"


namespace rd::app {

namespace fs = std::filesystem;
using namespace rd::chem;

namespace {

// The database with the extra definitions merged in; the system is built by the caller.
std::unique_ptr<ChemistrySetup> load_database(const std::string& database, const std::vector<std::string>& extra) {
  auto c = std::make_unique<ChemistrySetup>();
  c->database_file = database;
  c->db = read_phreeqc_database(database);
  for (const auto& e : extra) merge_phreeqc_definitions(c->db, e);
  return c;
}

/// chemistry.extra_salting_out: {SPECIES: {b: kg/mol, b_T: kg/(mol K)}} -> ChemicalSystem::extra_b(_t).
void read_extra_salting_out(ConfigNode node, ChemicalSystem& sys) {
  const auto names = node.keys();
  if (names.empty()) return;
  const auto ns = sys.species.size();
  sys.extra_b.assign(ns, 0.0);
  sys.extra_b_t.assign(ns, 0.0);
  for (const auto& sp : names) {
    const int i = sys.species_index(sp);
    if (i < 0) node.fail(sp, fmt::format("species '{}' is not in the chemical system{}", sp, did_you_mean(sp, sys.species)));
    ConfigNode e = node.section(sp);
    // |b| <= 1 kg/mol: measured Setschenow coefficients of gases in salt solutions are 0.05-0.2.
    sys.extra_b[i] = e.number("b", 0.0, Range::between(-1.0, 1.0));
    sys.extra_b_t[i] = e.number("b_T", 0.0, Range::between(-0.01, 0.01));
    e.finish();
  }
}

/// One Pitzer row read from a scenario entry {a0, a_T, a1}: P(T) = a0 + a1 (1/T - 1/298.15 K) +
/// a_T (T - 298.15 K), PHREEQC's temperature function with a3 = a_T and a2, a4, a5 = 0
/// (thermo_db.hpp). It replaces (or adds) the database's row of the same kind and species, in any
/// order. `bound` is |a0|'s (kg/mol for lambda, kg^2/mol^2 for zeta).
void replace_pitzer_row(ConfigNode e, PitzerKind kind, const std::vector<std::string>& species, double bound, ThermoDatabase& db) {
  PitzerParameter p;
  p.kind = kind;
  p.species = species;
  p.a[0] = e.number("a0", 0.0, Range::between(-bound, bound));
  // The slope and the 1/T term may move the row by at most `bound` again between 25 and 150 C.
  p.a[3] = e.number("a_T", 0.0, Range::between(-bound / 100.0, bound / 100.0));
  p.a[1] = e.number("a1", 0.0, Range::between(-1000.0 * bound, 1000.0 * bound));
  e.finish();
  auto& rows = db.pitzer_data.parameters;
  const auto same = [&](const PitzerParameter& r) {
    return r.kind == kind && std::is_permutation(r.species.begin(), r.species.end(), species.begin(), species.end());
  };
  rows.erase(std::remove_if(rows.begin(), rows.end(), same), rows.end());
  rows.push_back(p);
}

/// chemistry.pitzer_lambda: {NEUTRAL: {ION: {a0: kg/mol, a_T: kg/(mol K), a1: kg K/mol}}} replaces
/// the -LAMDA row of the pair (|a0| <= 1 kg/mol: pitzer.dat's neutral-ion rows are at most 0.24,
/// Ca+2 H4SiO4), and chemistry.pitzer_zeta: {NEUTRAL: {CATION: {ANION: {a0: kg^2/mol^2, a_T, a1}}}}
/// the -ZETA row of the triple (|a0| <= 0.5: pitzer.dat's are at most 0.167, (H2Sg)2 Na+ SO4-2);
/// the diagnosis' co2_*_interaction mechanisms. Returns the species of every row read, which
/// read_chemistry checks against the built system, by the key that named them.
std::vector<std::pair<std::string, std::vector<std::string>>> read_pitzer_rows(ConfigNode& chemistry, ThermoDatabase& db) {
  std::vector<std::pair<std::string, std::vector<std::string>>> rows;
  ConfigNode lambda = chemistry.section("pitzer_lambda");
  for (const auto& neutral : lambda.keys()) {
    ConfigNode n = lambda.section(neutral);
    for (const auto& ion : n.keys()) {
      replace_pitzer_row(n.section(ion), PitzerKind::kLambda, {neutral, ion}, 1.0, db);
      rows.push_back({"pitzer_lambda", {neutral, ion}});
    }
  }
  ConfigNode zeta = chemistry.section("pitzer_zeta");
  for (const auto& neutral : zeta.keys()) {
    ConfigNode n = zeta.section(neutral);
    for (const auto& cation : n.keys()) {
      ConfigNode c = n.section(cation);
      for (const auto& anion : c.keys()) {
        replace_pitzer_row(c.section(anion), PitzerKind::kZeta, {neutral, cation, anion}, 0.5, db);
        rows.push_back({"pitzer_zeta", {neutral, cation, anion}});
      }
    }
  }
  return rows;
}

std::unique_ptr<ChemistrySetup> read_chemistry(ConfigNode node, const std::string& scenario_file) {
  const std::string dbname = node.string("database", "builtin");
  const std::string db = resolve_database(dbname, scenario_file);
  if (!fs::exists(db))
    node.fail("database", fmt::format("database '{}' not found (looked for {}); give a PHREEQC-format file or 'builtin'",
                                      dbname, db));
  std::vector<std::string> extra;
  SystemOptions opts;
  opts.components = node.strings("components", std::vector<std::string>{"Na", "Cl", "C", "Ca"});
  opts.phases = node.strings("phases", std::vector<std::string>{});
  for (const auto& e : node.strings("extra_definitions", std::vector<std::string>{})) {
    extra.push_back(resolve_database(e, scenario_file));
    if (!fs::exists(extra.back()))
      node.fail("extra_definitions", fmt::format("file '{}' not found (looked for {})", e, extra.back()));
  }
  std::vector<std::string> models{"database"};
  for (const auto& m : activity_model_names()) models.push_back(m);
  const std::string act = node.choice("activity_model", models, "database");
  opts.activity_from_database = act == "database";
  if (act != "database") opts.activity = parse_activity_model(act);
  opts.redox = node.boolean("redox", false);
  // Errors of the database files name their own file:line; those of the system's make-up are put
  // on the scenario key that chose it.
  auto chem = load_database(db, extra);
  const auto pitzer_rows = read_pitzer_rows(node, chem->db);
  try {
    chem->sys = build_system(chem->db, opts);
  } catch (const InputError& e) {
    const std::string what = e.what();
    if (what.find("phase") != std::string::npos && !opts.phases.empty()) node.fail("phases", what);
    if (what.find("SIT model") != std::string::npos) node.fail("database", what);
    if (what.find("PITZER block") != std::string::npos) node.fail("activity_model", what);
    node.fail("components", what);
  }
  for (const auto& [key, species] : pitzer_rows) {
    if (chem->sys.activity != ActivityModel::kPitzer)
      node.fail(key, fmt::format("needs the Pitzer activity model ({} has no PITZER block, or "
                                 "chemistry.activity_model is not database); use chemistry.extra_salting_out "
                                 "for the other models", db));
    for (const auto& sp : species)
      if (chem->sys.species_index(sp) < 0)
        node.section(key).fail(species[0], fmt::format("species '{}' is not in the chemical system{}", sp,
                                                       did_you_mean(sp, chem->sys.species)));
  }
  read_extra_salting_out(node.section("extra_salting_out"), chem->sys);
  node.finish();
  return chem;
}

double molar_mass(const ThermoDatabase& db, const std::string& formula) {
  std::map<std::string, double> gfw;
  for (const auto& m : db.master)
    if (m.element.find('(') == std::string::npos && m.element_gfw > 0) gfw[m.element] = m.element_gfw;
  double mm = 0.0;
  for (const auto& [e, c] : parse_formula(formula)) {
    const auto it = gfw.find(e);
    if (it == gfw.end()) throw InputError(fmt::format("no gram formula weight for element {} of {}", e, formula));
    mm += c * it->second;
  }
  return mm * 1e-3;  // kg/mol
}

std::vector<double> read_times(ConfigNode& out) {
  std::vector<double> t;
  if (out.has("times")) {
    if (out.has("time_grid")) out.fail("times", "give times or time_grid, not both");
    t = out.quantities("times", Dim::time, std::nullopt, Range::positive());
  } else {
    ConfigNode g = out.section("time_grid");
    const double from = g.quantity("from", Dim::time, 1e-3, Range::positive());
    const double to = g.quantity("to", Dim::time, 1e6, Range::positive());
    const long per = g.integer("per_decade", 10, 1, 1000);
    g.finish();
    if (to <= from) out.fail("time_grid", "time_grid.to must be later than time_grid.from");
    const long n = static_cast<long>(std::ceil(std::log10(to / from) * static_cast<double>(per) - 1e-9));
    for (long i = 0; i <= n; ++i) t.push_back(std::min(to, from * std::pow(10.0, static_cast<double>(i) / per)));
  }
  for (std::size_t i = 1; i < t.size(); ++i)
    if (t[i] <= t[i - 1]) out.fail("times", "output times must increase");
  return t;
}

// Time at which f(t) first reaches `level` (log-linear interpolation), NaN if never.
double crossing_time(const std::vector<double>& t, const std::vector<double>& f, double level) {
  for (std::size_t i = 1; i < t.size(); ++i) {
    if (f[i] >= level && f[i - 1] < level) {
      if (t[i - 1] <= 0.0) return t[i];
      const double w = (level - f[i - 1]) / (f[i] - f[i - 1]);
      return std::exp(std::log(t[i - 1]) + w * (std::log(t[i]) - std::log(t[i - 1])));
    }
  }
  return std::nan("");
}

nlohmann::json solution_json(const ChemicalSystem& sys, const AqueousState& st) {
  nlohmann::json j;
  j["pH"] = st.ph();
  j["ionic_strength_molal"] = st.ionic_strength;
  j["water_activity"] = std::exp(st.ln_aw);
  j["water_kg"] = st.water_kg;
  const Eigen::VectorXd T = component_totals(sys, st);
  // An element held only at the solver's trace floor (chem::kTraceTotal) is absent: its molality
  // is 0, and a phase made of it has no saturation index (an SI of -35 is the floor, not a finding).
  std::vector<bool> absent(static_cast<std::size_t>(sys.n_basis()), false);
  nlohmann::json el, gone = nlohmann::json::array();
  for (int b = 1; b < sys.n_basis(); ++b) {
    if (b == sys.electron) continue;  // the signed electron total is no element
    absent[static_cast<std::size_t>(b)] = at_trace_floor(T[b]);
    const std::string name = valence_label(sys.basis_element[b]);
    el[name] = absent[static_cast<std::size_t>(b)] ? 0.0 : T[b] / st.water_kg;
    if (absent[static_cast<std::size_t>(b)]) gone.push_back(name);
  }
  j["molalities"] = el;
  j["absent_elements"] = gone;
  if (sys.electron >= 0) {  // redox: pe and the molality of every element valence
    j["pe"] = st.pe(sys);
    nlohmann::json val;
    const Eigen::VectorXd v = valence_totals(sys, st);
    for (std::size_t r = 0; r < sys.valences.size(); ++r) val[valence_label(sys.valences[r])] = v[static_cast<Eigen::Index>(r)] / st.water_kg;
    j["valence_molalities"] = val;
  }
  const double co2 = st.molality(sys, "CO2") + 2.0 * st.molality(sys, "(CO2)2");
  j["CO2_molal"] = co2;
  nlohmann::json si;
  const Eigen::VectorXd s = saturation_indices(sys, st);
  for (int p = 0; p < static_cast<int>(sys.phase.size()); ++p) {
    bool made_of_absent = false;
    for (int b = 1; b < sys.n_basis(); ++b)
      made_of_absent = made_of_absent || (sys.phase_nu(p, b) != 0.0 && absent[static_cast<std::size_t>(b)]);
    if (!made_of_absent) si[sys.phase[p]] = s[p];
  }
  j["saturation_indices"] = si;
  nlohmann::json sp;
  for (int i = 0; i < static_cast<int>(sys.species.size()); ++i)
    if (i != sys.electron) sp[sys.species[i]] = std::exp(st.ln_m[i]);
  j["species_molal"] = sp;
  // PHREEQC's "Distribution of species": every species above the trace floor, most abundant first.
  std::vector<int> order;
  for (int i = 0; i < static_cast<int>(sys.species.size()); ++i)
    if (i != sys.electron && std::exp(st.ln_m[i]) > 1e3 * kTraceTotal) order.push_back(i);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return st.ln_m[a] > st.ln_m[b]; });
  nlohmann::json dist = nlohmann::json::array();
  for (int i : order)
    dist.push_back({{"species", sys.species[i]},
                    {"molality", std::exp(st.ln_m[i])},
                    {"activity", std::pow(10.0, st.activity_log10(i))},
                    {"log_gamma", st.log_gamma[i]}});
  j["species_distribution"] = dist;
  return j;
}

}  // namespace

BrineRecipe read_brine(ConfigNode b) {
  BrineRecipe r;
  r.temperature = b.quantity("temperature", Dim::temperature, 323.15, Range::between(273.15, 573.15));
  r.pressure = b.quantity("pressure", Dim::pressure, 1e7, Range::between(1e3, 1e8));
  r.water_kg = b.quantity("water", Dim::mass, 1.0, Range::positive());
  ConfigNode m = b.section("molalities");
  // At most 10 mol/kg: above the solubility of every common salt (NaCl 6.1, CaCl2 7.3 mol/kg at 25 C);
  // a larger number is a typing error, not a brine.
  for (const auto& k : m.keys()) r.molalities.emplace_back(k, m.number(k, std::nullopt, Range::between(0.0, 10.0)));
  m.finish();
  r.co2_saturated = b.boolean("co2_saturated", false);
  r.water_vapour = b.boolean("water_vapour", true);
  r.co2_model = b.choice("co2_model", {"phreeqc", "duan_sun"}, "phreeqc");
  if (b.has("ph")) r.ph = b.number("ph", std::nullopt, Range::between(-2, 16));
  if (b.has("co2_fugacity")) r.co2_fugacity_atm = b.quantity("co2_fugacity", Dim::pressure, std::nullopt, Range::positive()) / kAtmosphere;
  r.equilibrate_with = b.strings("equilibrate_with", std::vector<std::string>{});
  b.finish();
  return r;
}

void refuse_area_models_on_networks(ConfigNode& root, const BatchProblem& p) {
  static const char* names[] = {"constant", "grain", "specific", "porosity"};
  for (std::size_t i = 0; i < p.minerals.size(); ++i)
    if (p.minerals[i].area_model != AreaModel::kConstant)
      root.section("kinetics").fail(
          "minerals", fmt::format("item {} ({}): area_model {} does not apply on a pore network, which takes each pore's "
                                  "areas and amounts from its geometry (the cement rings and grains it exposes); remove "
                                  "area_model, or use a chain network",
                                  i, p.minerals[i].name, names[static_cast<int>(p.minerals[i].area_model)]));
}

std::string molality_column(const std::string& element) { return valence_label(element) + "_molal"; }

SolutionColumns::SolutionColumns(const ChemicalSystem& sys) : sys_(&sys) {
  bool fe_element = false;
  for (int b = 1; b < sys.n_basis(); ++b) {
    if (b == sys.electron) continue;
    names.push_back(molality_column(sys.basis_element[b]));
    fe_element = fe_element || sys.basis_element[b] == "Fe";
    if (sys.basis_element[b].rfind("Fe", 0) == 0) fe_basis_.push_back(b);
  }
  ca_missing_ = sys.basis_index("Ca") <= 0;
  fe_sum_ = !fe_element;
  if (ca_missing_) names.push_back("Ca_molal");
  if (fe_sum_) names.push_back("Fe_molal");
  for (const auto& v : sys.valences) names.push_back(molality_column(v));
  if (sys.electron >= 0) names.push_back("pe");
}

void SolutionColumns::append(const AqueousState& st, std::vector<double>& row) const {
  const ChemicalSystem& sys = *sys_;
  // An element at the trace floor is absent: 0, as in the JSON states (chem::at_trace_floor).
  const auto molal = [&](double total) { return at_trace_floor(total) ? 0.0 : total / st.water_kg; };
  const Eigen::VectorXd T = component_totals(sys, st);
  for (int b = 1; b < sys.n_basis(); ++b)
    if (b != sys.electron) row.push_back(molal(T[b]));
  if (ca_missing_) row.push_back(0.0);
  if (fe_sum_) {
    double fe = 0.0;
    for (int b : fe_basis_) fe += T[b];
    row.push_back(molal(fe));
  }
  const Eigen::VectorXd v = valence_totals(sys, st);
  for (Eigen::Index r = 0; r < v.size(); ++r) row.push_back(molal(v[r]));
  if (sys.electron >= 0) row.push_back(st.pe(sys));
}

std::vector<std::string> with_brine_warnings(std::vector<std::string> warnings, const Brine& inlet, const Brine& initial) {
  for (const auto& w : inlet.warnings) warnings.push_back("inlet brine: " + w);
  for (const auto& w : initial.warnings) warnings.push_back("initial brine: " + w);
  return warnings;
}

std::string scenario_kind(ConfigDocument& doc) {
  return doc.root().choice("scenario", kScenarioKinds, "compression");
}

std::string resolve_database(const std::string& name, const std::string& scenario_file) {
  // The program's data folder (installed share/reactdem/data or the source tree, plotting.hpp).
  const fs::path builtin = find_resource("data/reactdem_co2brine.dat");
  const fs::path data = builtin.empty() ? fs::path("data") : builtin.parent_path();
  if (name == "builtin") return (data / "reactdem_co2brine.dat").string();
  const fs::path p(name);
  if (p.is_absolute()) return name;
  if (!scenario_file.empty() && fs::exists(scenario_file)) {
    const fs::path local = fs::path(scenario_file).parent_path() / p;
    if (fs::exists(local)) return local.string();
  }
  if (fs::exists(p)) return p.string();
  return (data / p).string();
}

void read_kinetic_setup(ConfigNode& root, const std::string& scenario_file, BatchScenario& sc, const ConfigNode* chemistry) {
  sc.chem = read_chemistry(chemistry ? *chemistry : root.section("chemistry"), scenario_file);
  const ChemicalSystem& sys = sc.chem->sys;
  sc.brine = read_brine(root.section("brine"));
  for (const auto& [c, m] : sc.brine.molalities)
    if (sys.basis_index(c) <= 0 && m != 0.0)  // 0 of an element the system lacks is nothing (make_brine)
      root.section("brine").section("molalities").fail(c, fmt::format("component '{}' is not in chemistry.components ({})",
                                                                       c, join(std::vector<std::string>(sys.basis_element.begin() + 1, sys.basis_element.end()))));
  BatchProblem& p = sc.problem;
  p.sys = &sc.chem->sys;
  {
    ConfigNode k = root.section("kinetics");
    auto minerals = k.list("minerals");
    if (minerals.empty()) k.fail("minerals", "a batch scenario needs at least one kinetic mineral");
    for (auto& mn : minerals) {
      KineticMineral m;
      m.name = mn.string("phase", std::nullopt);
      m.phase = sys.phase_index(m.name);
      if (m.phase < 0) mn.fail("phase", fmt::format("phase '{}' is not in the chemical system{}", m.name, did_you_mean(m.name, sys.phase)));
      m.moles0 = mn.quantity("moles", Dim::amount, 1.0, Range::non_negative());
      const std::string formula = sc.chem->db.phase(m.name)->formula;
      m.molar_mass = molar_mass(sc.chem->db, formula);
      const std::string am = mn.choice("area_model", {"constant", "grain", "specific", "porosity"}, "constant");
      m.area_model = am == "constant" ? AreaModel::kConstant
                     : am == "grain"  ? AreaModel::kGrain
                     : am == "specific" ? AreaModel::kSpecific
                                        : AreaModel::kPorosity;
      if (m.area_model == AreaModel::kSpecific) m.specific_area = mn.quantity("specific_area", Dim::specific_area, std::nullopt, Range::positive());
      else m.area0 = mn.quantity("area", Dim::area, std::nullopt, Range::positive());
      if (m.area_model == AreaModel::kGrain || m.area_model == AreaModel::kPorosity)
        m.area_exponent = mn.number("area_exponent", m.area_exponent, Range::between(0.0, 5.0));
      if (m.area_model == AreaModel::kPorosity) {
        m.porosity_exponent = mn.number("porosity_exponent", m.porosity_exponent, Range::between(0.0, 10.0));
        // The porosity change of every kinetic mineral counts: their molar volumes come from the
        // database's -Vm (checked below, once the cell's minerals are known).
      }
      const int mi = static_cast<int>(p.minerals.size());
      p.minerals.push_back(m);
      auto add_reaction = [&](ConfigNode& r, const std::string& name, bool custom_allowed) {
        KineticReaction kr;
        kr.name = name;
        kr.mineral = mi;
        if (custom_allowed && r.has("reaction")) {
          const std::string text = r.string("reaction", std::nullopt);
          try {
            parse_kinetic_reaction(sys, formula, text, kr.nu, kr.nu_w);
          } catch (const InputError& e) {
            r.fail("reaction", e.what());
          }
        } else {
          phase_reaction(sys, m.phase, kr.nu, kr.nu_w);
        }
        auto law = std::shared_ptr<RateLaw>(make_rate_law(r.section("rate"), sys));
        sc.laws.push_back(law);
        kr.law = law;
        p.reactions.push_back(kr);
      };
      if (mn.has("reactions")) {
        if (mn.has("rate")) mn.fail("rate", "give rate (one reaction) or reactions (a list), not both");
        for (auto& r : mn.list("reactions")) {
          const std::string nm = r.string("name", "dissolution");
          add_reaction(r, m.name + ":" + nm, true);
          r.finish();
        }
      } else {
        add_reaction(mn, m.name, false);
      }
      mn.finish();
    }
    bool porosity_law = false;
    for (const auto& m : p.minerals) porosity_law = porosity_law || m.area_model == AreaModel::kPorosity;
    if (porosity_law) {
      // phi0 of the rock the cell's water fills; the bulk volume is that water's over phi0.
      p.porosity0 = k.number("porosity", std::nullopt, Range{0.0, 1.0, true});
      for (auto& m : p.minerals) {
        const Phase* ph = sc.chem->db.phase(m.name);
        m.molar_volume = ph ? ph->molar_volume : 0.0;
        if (!(m.molar_volume > 0.0))
          k.fail("minerals", fmt::format("{}: the porosity area model needs the molar volume of every kinetic mineral of the "
                                         "cell, and the database gives '{}' no -Vm; add it (chemistry.extra_definitions: a "
                                         "PHASES block with -Vm in cm3/mol)",
                                         m.name, m.name));
      }
    }
    k.finish();
  }
  {
    ConfigNode s = root.section("solver");
    p.rtol = s.number("rtol", 1e-9, Range::between(1e-14, 1e-2));
    p.atol = s.quantity("atol", Dim::amount, 1e-15, Range::positive());
    p.max_steps = s.integer("max_steps", 200000, 10);
    s.finish();
  }
}

std::unique_ptr<ChemistrySetup> read_chemistry_section(ConfigNode node, const std::string& scenario_file) {
  return read_chemistry(node, scenario_file);
}

BatchScenario parse_batch_scenario(ConfigDocument& doc) {
  BatchScenario sc;
  ConfigNode root = doc.root();
  root.choice("scenario", kScenarioKinds, "compression");
  root.string("title", "");
  read_kinetic_setup(root, doc.filename(), sc);
  BatchProblem& p = sc.problem;
  const std::string system = root.choice("system", {"closed", "open"}, "closed");
  p.open_co2 = system == "open";
  if (p.open_co2 && !sc.brine.co2_saturated)
    root.fail("system", "an open system keeps CO2(g) at the saturation fugacity: set brine.co2_saturated: true");
  {
    ConfigNode o = root.section("output");
    p.times = read_times(o);
    sc.plot = o.boolean("plot", true);
    o.finish();
  }
  root.finish();
  return sc;
}

BatchResult solve_batch(BatchScenario& sc, const Brine& brine) {
  BatchProblem& p = sc.problem;
  p.initial = brine.input;
  p.phi_co2 = brine.phi_co2;
  p.co2_fugacity_atm = brine.fugacity_co2_atm;
  return run_batch(p);
}

BatchResult solve_batch(BatchScenario& sc, Brine& brine) {
  brine = make_brine(sc.chem->sys, sc.brine);
  return solve_batch(sc, static_cast<const Brine&>(brine));
}

io::Table kinetics_table(const BatchScenario& sc, const BatchResult& res) {
  const ChemicalSystem& sys = sc.chem->sys;
  const BatchProblem& p = sc.problem;
  std::vector<std::string> cols{"t_s", "pH"};
  const SolutionColumns solution(sys);
  cols.insert(cols.end(), solution.names.begin(), solution.names.end());
  for (const auto& m : p.minerals) cols.push_back("SI_" + m.name);
  for (const auto& m : p.minerals) cols.push_back("dissolved_" + m.name + "_mol");
  // No colons in column names: "Hematite:reductive" -> rate_Hematite_reductive_mol_s.
  for (const auto& r : p.reactions) {
    std::string n = r.name;
    std::replace(n.begin(), n.end(), ':', '_');
    cols.push_back("rate_" + n + "_mol_s");
  }
  for (const auto& c : {"ionic_strength_molal", "water_kg", "fCO2_atm", "a_H2O"}) cols.push_back(c);
  io::Table table(cols);
  for (const auto& rec : res.records) {
    std::vector<double> row{rec.t, rec.state.ph()};
    solution.append(rec.state, row);
    for (const auto& m : p.minerals) row.push_back(rec.si[m.phase]);
    std::vector<double> d(p.minerals.size(), 0.0);
    for (std::size_t k = 0; k < p.reactions.size(); ++k) d[p.reactions[k].mineral] += rec.extents[static_cast<Eigen::Index>(k)];
    for (double x : d) row.push_back(x);
    for (std::size_t k = 0; k < p.reactions.size(); ++k) row.push_back(rec.rates[static_cast<Eigen::Index>(k)]);
    row.push_back(rec.state.ionic_strength);
    row.push_back(rec.state.water_kg);
    row.push_back(rec.f_co2_atm);
    row.push_back(std::exp(rec.state.ln_aw));
    table.append(row);
  }
  return table;
}

chem::Split parse_split(ConfigNode& transport, const std::string& fallback) {
  const std::vector<std::string>& names = chem::split_names();
  const std::string name = transport.choice("split", names, fallback);
  return static_cast<chem::Split>(std::find(names.begin(), names.end(), name) - names.begin());
}

nlohmann::json integration_json(const chem::BatchStats& st, bool with_cpu) {
  nlohmann::json j{{"cvode_steps", st.steps},
                   {"rhs_evaluations", st.rhs_evals + st.rhs_evals_jacobian},
                   {"jacobian_evaluations", st.jacobian_evals},
                   {"error_test_failures", st.error_test_failures},
                   {"convergence_failures", st.convergence_failures},
                   {"speciation_solves", st.speciations},
                   {"speciation_newton_iterations", st.speciation_iterations}};
  if (with_cpu) {
    j["cpu_integration_s"] = st.cpu_integration_s;
    j["cpu_per_rhs_us"] = 1e6 * st.cpu_integration_s / static_cast<double>(std::max<long>(st.speciations, 1));
  }
  if (st.advances > 0) {
    j["cell_steps"] = st.advances;
    j["cvode_steps_per_cell_step"] = static_cast<double>(st.steps) / static_cast<double>(st.advances);
    j["speciations_per_cell_step"] = static_cast<double>(st.speciations) / static_cast<double>(st.advances);
  }
  return j;
}

nlohmann::json run_batch_scenario(const RunOptions& opt) {
  auto doc = load_scenario(opt);
  BatchScenario sc = parse_batch_scenario(*doc);
  Progress progress(true, opt.out / "run.log");  // a log line at the start and the end; too short for more
  const ChemicalSystem& sys = sc.chem->sys;
  const auto wall0 = std::chrono::steady_clock::now();
  Brine brine;
  const BatchResult res = solve_batch(sc, brine);
  const BatchProblem& p = sc.problem;
  const int nb = sys.n_basis();
  const io::Table table = kinetics_table(sc, res);
  const std::vector<std::string> cols = table.columns;
  std::vector<double> times;
  for (const auto& rec : res.records) times.push_back(rec.t);
  std::vector<std::vector<double>> dissolved;
  for (const auto& m : p.minerals) dissolved.push_back(table.column("dissolved_" + m.name + "_mol"));

  // Conservation: element totals of solution + reacted minerals against t = 0.
  const Eigen::VectorXd e0 = element_totals(sys, res.records.front().state);
  double cons = 0.0;
  double charge = 0.0;
  for (const auto& rec : res.records) {
    Eigen::VectorXd moved = Eigen::VectorXd::Zero(nb + 1);
    for (std::size_t k = 0; k < p.reactions.size(); ++k) {
      moved.head(nb) += p.reactions[k].nu * rec.extents[static_cast<Eigen::Index>(k)];
      moved[nb] += p.reactions[k].nu_w * rec.extents[static_cast<Eigen::Index>(k)];
    }
    if (p.open_co2 && rec.state.xi.size() > 0) {
      const int g = sys.phase_index("CO2(g)");
      moved.head(nb) += sys.phase_nu.row(g).transpose() * rec.state.xi[0];
      moved[nb] += sys.phase_nu_w[g] * rec.state.xi[0];
    }
    const Eigen::VectorXd now = element_totals(sys, rec.state);
    const Eigen::VectorXd diff = now - e0 - sys.basis_composition * moved;
    for (int e = 0; e < diff.size(); ++e)
      cons = std::max(cons, std::abs(diff[e]) / std::max({std::abs(e0[e]), std::abs(now[e]), 1e-300}));
    double scale = 0.0;
    for (int i = 0; i < static_cast<int>(sys.species.size()); ++i) scale += std::abs(sys.z[i]) * std::exp(rec.state.ln_m[i]);
    charge = std::max(charge, std::abs(solution_charge(sys, rec.state)) / (scale * rec.state.water_kg));
  }

  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  nlohmann::json minerals = nlohmann::json::array();
  for (std::size_t m = 0; m < p.minerals.size(); ++m) {
    const double fin = dissolved[m].back();
    nlohmann::json mj{{"phase", p.minerals[m].name},
                      {"dissolved_final_mol", fin},
                      {"t50_s", fin > 0 ? crossing_time(times, dissolved[m], 0.5 * fin) : std::nan("")},
                      {"t99_s", fin > 0 ? crossing_time(times, dissolved[m], 0.99 * fin) : std::nan("")},
                      {"saturation_index_final", res.records.back().si[p.minerals[m].phase]}};
    minerals.push_back(mj);
  }
  nlohmann::json summary{
      {"scenario", "batch"},
      {"initial_solution", solution_json(sys, res.records.front().state)},
      {"brine",
       {{"CO2_fugacity_atm", brine.fugacity_co2_atm},
        {"CO2_fugacity_coefficient", brine.phi_co2},
        {"y_H2O_gas", brine.y_h2o},
        {"CO2_dissolved_mol", brine.co2_dissolved},
        {"warnings", brine.warnings}}},
      {"final_solution", solution_json(sys, res.records.back().state)},
      {"minerals", minerals},
      {"conservation", {{"max_relative_element_error", cons}, {"max_relative_charge_imbalance", charge}}},
      {"integration", integration_json(res.stats, true)},
      {"activity_model", to_string(sys.activity)},
      {"redox", sys.electron >= 0},
      {"database", sc.chem->database_file},
      {"database_warnings", sc.chem->db.warnings},
      {"run", {{"wall_time_s", wall}}}};
  RunOutput out(opt.out, doc->effective(), provenance(1, opt.command_line, doc->text()));
  out.set_input_warnings(doc->warnings(), opt.quiet);
  io::Table& h = out.history("kinetics", cols);
  h = table;
  out.write(true);
  out.write_summary(summary);
  progress.done();
  if (sc.plot) run_plot_script("plot_kinetics.py", opt.out, opt.quiet);
  return summary;
}

nlohmann::json brine_report(const BrineCommand& c) {
  // The ranges of the water-property fits (water.hpp) and of Peng-Robinson's use here.
  if (c.temperature < 273.15 || c.temperature > 573.15)
    throw InputError(fmt::format("--temperature: {:g} K is outside 0-300 C (a bare number is kelvin; write e.g. 50degC)",
                                 c.temperature));
  if (c.pressure < 1e3 || c.pressure > 1e8)
    throw InputError(fmt::format("--pressure: {:g} Pa is outside 1 kPa - 100 MPa (a bare number is pascal; write e.g. "
                                 "10MPa)", c.pressure));
  if (!(c.nacl >= 0 && c.nacl <= 6)) throw InputError(fmt::format("--nacl: {:g} mol/kg is outside 0-6", c.nacl));
  if (c.ph && !(*c.ph >= -2 && *c.ph <= 16)) throw InputError(fmt::format("--ph: {:g} is outside -2 to 16", *c.ph));
  // The recipe: --nacl, then every --molality EL=VALUE (the same bounds as brine.molalities).
  // --nacl 0 (its default) adds nothing, so that a brine without Na needs no Na among --components.
  std::vector<std::pair<std::string, double>> recipe;
  if (c.nacl > 0) recipe = {{"Na", c.nacl}, {"Cl", c.nacl}};
  std::vector<std::string> components = c.components;
  // NAME=VALUE of --molality (an element) and --salt (a salt), 0-10 mol/kg water.
  auto name_value = [](const std::string& m, const char* option, const char* what, const char* example) {
    const auto eq = m.find('=');
    double v = 0.0;
    const std::string name = eq == std::string::npos ? m : m.substr(0, eq);
    const std::string num = eq == std::string::npos ? "" : m.substr(eq + 1);
    const auto [end, ec] = std::from_chars(num.data(), num.data() + num.size(), v);
    if (name.empty() || ec != std::errc{} || end != num.data() + num.size())
      throw InputError(fmt::format("{} '{}': expected {}=MOLALITY in mol/kg water, e.g. {} {}", option, m, what, option, example));
    if (!(v >= 0.0 && v <= 10.0))
      throw InputError(fmt::format("{} {}: {:g} mol/kg is outside 0-10 (above every common salt's solubility)", option, name, v));
    return std::pair{name, v};
  };
  std::vector<std::pair<std::string, double>> elements;
  for (const auto& m : c.molalities) elements.push_back(name_value(m, "--molality", "ELEMENT", "K=2.5"));
  std::vector<std::pair<std::string, double>> salts;
  for (const auto& m : c.salts) salts.push_back(name_value(m, "--salt", "SALT", "KCl=2.5"));
  try {
    for (const auto& e : salt_ions(salts)) elements.push_back(e);
  } catch (const InputError& e) {
    throw InputError(fmt::format("--salt: {}", e.what()));
  }
  for (const auto& [el, v] : elements) {
    auto it = std::find_if(recipe.begin(), recipe.end(), [&](const auto& r) { return r.first == el; });
    if (it == recipe.end()) recipe.emplace_back(el, v);
    else it->second += v;
    if (std::find(components.begin(), components.end(), el) == components.end()) components.push_back(el);
  }
  SystemOptions opts;
  opts.components = components;
  opts.activity_from_database = c.activity == "database";
  if (!opts.activity_from_database) opts.activity = parse_activity_model(c.activity);
  opts.redox = c.redox;
  const std::string db = resolve_database(c.database, "");
  if (!fs::exists(db)) throw InputError(fmt::format("--database: '{}' not found (a PHREEQC-format file, or builtin)", c.database));
  for (const auto& x : c.extra_definitions)
    if (!fs::exists(x)) throw InputError(fmt::format("--extra-definitions: '{}' not found", x));
  const auto chem = load_database(db, c.extra_definitions);
  std::vector<std::string> dropped;
  if (!c.components_given) {
    std::vector<std::string> kept;
    for (const auto& comp : opts.components) {
      const bool in_recipe = std::any_of(recipe.begin(), recipe.end(), [&](const auto& x) { return x.first == comp; });
      (find_master(chem->db, comp, opts.redox) || in_recipe ? kept : dropped).push_back(comp);
    }
    opts.components = kept;
  }
  chem->sys = build_system(chem->db, opts);
  BrineRecipe r;
  r.temperature = c.temperature;
  r.pressure = c.pressure;
  r.molalities = recipe;
  r.co2_saturated = c.co2_saturated;
  r.equilibrate_with = c.equilibrate_with;
  for (const auto& ph : c.equilibrate_with)
    if (chem->sys.phase_index(ph) < 0)
      throw InputError(fmt::format("--equilibrate-with {}: no such phase among the {} of {} with --components '{}'{}; "
                                   "phase names are case-sensitive as in the database",
                                   ph, chem->sys.phase.size(), db, join(c.components, " "), did_you_mean(ph, chem->sys.phase)));
  r.co2_model = c.co2_model;
  if (c.ph) r.ph = *c.ph;
  const Brine b = make_brine(chem->sys, r);
  nlohmann::json j = solution_json(chem->sys, b.state);
  j["temperature_K"] = c.temperature;
  j["pressure_Pa"] = c.pressure;
  j["database"] = db;
  j["charge_eq_per_kgw"] = b.input.charge / b.state.water_kg;
  j["database_warnings"] = chem->db.warnings;
  j["activity_model"] = to_string(chem->sys.activity);
  j["redox"] = chem->sys.electron >= 0;
  j["dropped_components"] = dropped;
  j["warnings"] = b.warnings;
  if (c.co2_saturated)
    j["gas"] = {{"CO2_fugacity_atm", b.fugacity_co2_atm}, {"CO2_fugacity_coefficient", b.phi_co2},
                {"y_H2O", b.y_h2o}, {"CO2_partial_pressure_atm", b.p_co2_atm}, {"co2_model", c.co2_model},
                {"equation_of_state", b.ideal_gas ? "ideal (no -T_c/-P_c in the database)" : "Peng-Robinson"}};
  nlohmann::json md;
  for (const auto& [m, x] : b.mineral_dissolved) md[m] = x;
  if (!md.empty()) j["mineral_dissolved_mol"] = md;
  return j;
}

}  // namespace rd::app
