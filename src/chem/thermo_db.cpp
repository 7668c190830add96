#include "chem/thermo_db.hpp"
#include "chem/system.hpp"
#include "common/constants.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "common/error.hpp"
#include "common/text.hpp"

namespace rd::chem {
namespace {

std::vector<std::string> tokens(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  for (std::string t; in >> t;) out.push_back(t);
  return out;
}

std::string lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool to_number(const std::string& t, double& v) {
  const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
  return r.ec == std::errc{} && r.ptr == t.data() + t.size();
}

/// The keyword blocks of PHREEQC (manual, chapter 3); a column-0 word is a keyword only if listed.
const std::set<std::string>& keywords() {
  static const std::set<std::string> k{
      "SOLUTION_MASTER_SPECIES", "SOLUTION_SPECIES", "PHASES", "EXCHANGE_MASTER_SPECIES", "EXCHANGE_SPECIES",
      "SURFACE_MASTER_SPECIES", "SURFACE_SPECIES", "RATES", "END", "LLNL_AQUEOUS_MODEL_PARAMETERS",
      "NAMED_EXPRESSIONS", "GAS_BINARY_PARAMETERS", "PITZER", "SIT", "ISOTOPES", "ISOTOPE_RATIOS", "ISOTOPE_ALPHAS",
      "CALCULATE_VALUES", "KINETICS", "SOLUTION", "EQUILIBRIUM_PHASES", "GAS_PHASE", "MEAN_GAMMAS", "KNOBS",
      "PRINT", "SELECTED_OUTPUT", "USER_PUNCH", "USER_PRINT", "TITLE", "SOLUTION_SPREAD", "REACTION",
      "REACTION_TEMPERATURE", "REACTION_PRESSURE", "INCREMENTAL_REACTIONS", "SAVE", "USE", "MIX", "EXCHANGE",
      "SURFACE", "TRANSPORT", "ADVECTION", "INVERSE_MODELING", "DATABASE"};
  return k;
}

class Parser {
 public:
  Parser(std::string name, ThermoDatabase& db) : name_(std::move(name)), db_(db) {}

  void line(const std::string& raw, int lineno) {
    line_ = lineno;
    std::string s = raw;
    if (const auto h = s.find('#'); h != std::string::npos) s = s.substr(0, h);
    if (trim(s).empty()) return;
    const bool col0 = !std::isspace(static_cast<unsigned char>(s[0]));
    const auto first = tokens(s);
    if (col0 && keywords().count(first[0])) {
      block_ = first[0];
      if (block_ == "LLNL_AQUEOUS_MODEL_PARAMETERS" && !db_.llnl) db_.llnl = LlnlParameters{};
      if (block_ == "PITZER") db_.pitzer = true;
      if (block_ == "SIT") db_.sit = true;
      pitzer_key_.clear();
      if (block_ != "SOLUTION_MASTER_SPECIES" && block_ != "SOLUTION_SPECIES" && block_ != "PHASES" &&
          block_ != "GAS_BINARY_PARAMETERS" && block_ != "LLNL_AQUEOUS_MODEL_PARAMETERS" && block_ != "END" &&
          block_ != "PITZER" &&
          !warned_.count(block_)) {
        warned_.insert(block_);
        db_.warnings.push_back(fmt::format("{}:{}: keyword {} is not used by reactdem; block skipped", name_, line_, block_));
      }
      return;
    }
    // Statements separated by ';' ("-log_k -8.45; -delta_h -3.15 kcal").
    std::size_t a = 0;
    while (a <= s.size()) {
      const std::size_t b = std::min(s.find(';', a), s.size());
      const std::string st = trim(s.substr(a, b - a));
      if (!st.empty()) statement(st, col0 && a == 0);
      a = b + 1;
    }
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(fmt::format("{}:{}: {} (block {})", name_, line_, what, block_.empty() ? "none" : block_));
  }

  double number(const std::string& t, const char* what) const {
    double v = 0.0;
    if (!to_number(t, v)) fail(fmt::format("expected a number for {}, found '{}'", what, t));
    if (!std::isfinite(v)) fail(fmt::format("{} is '{}', not a finite number", what, t));
    return v;
  }

  std::vector<ReactionTerm> reaction(const std::string& st) const {
    const auto eq = st.find('=');
    if (st.find('=', eq + 1) != std::string::npos) fail(fmt::format("reaction '{}' has more than one '='", st));
    std::vector<ReactionTerm> out;
    auto side = [&](const std::string& text, double sign) {
      const auto t = tokens(text);
      double pending = 0.0;
      bool has_pending = false;
      double term_sign = 1.0;  // "- H2O": a term subtracted on its side (pitzer.dat, Akermanite)
      for (const auto& tok : t) {
        if (tok == "+") continue;
        if (tok == "-") {
          term_sign = -term_sign;
          continue;
        }
        double v = 0.0;
        if (to_number(tok, v)) {
          pending = v;
          has_pending = true;
          continue;
        }
        // A leading coefficient glued to the name ("2H2O", "0.5O2").
        std::size_t k = 0;
        while (k < tok.size() && (std::isdigit(static_cast<unsigned char>(tok[k])) || tok[k] == '.')) ++k;
        double c = has_pending ? pending : 1.0;
        std::string sp = tok;
        if (k > 0 && k < tok.size() && !has_pending) {
          c = number(tok.substr(0, k), "a reaction coefficient");
          sp = tok.substr(k);
        }
        out.push_back({sign * term_sign * c, sp});
        has_pending = false;
        term_sign = 1.0;
      }
      if (has_pending) fail("a reaction coefficient is not followed by a species");
    };
    side(st.substr(0, eq), 1.0);
    side(st.substr(eq + 1), -1.0);
    if (out.empty()) fail("empty reaction");
    return out;
  }

  /// Options shared by species and phases; returns false if the option is not one of them.
  bool logk_option(const std::string& opt, const std::vector<std::string>& t, LogK& k) {
    if (opt == "log_k" || opt == "logk" || opt == "l") {
      if (t.size() < 2) fail("log_k needs a value");
      k.log_k25 = number(t[1], "log_k");
      return true;
    }
    if (opt == "delta_h" || opt == "deltah") {
      if (t.size() < 2) fail("delta_h needs a value");
      double v = number(t[1], "delta_h");
      const std::string unit = t.size() > 2 ? lower(t[2]) : "kj";
      if (unit == "kcal" || unit == "kcal/mol") v *= 4184.0;
      else if (unit == "cal" || unit == "cal/mol") v *= 4.184;
      else if (unit == "kj" || unit == "kj/mol") v *= 1000.0;
      else if (unit == "j" || unit == "j/mol") v *= 1.0;
      else fail(fmt::format("delta_h unit '{}' not understood (kJ, kcal, cal or J)", t[2]));
      k.delta_h = v;
      return true;
    }
    if (opt == "analytic" || opt == "analytical" || opt == "analytical_expression" || opt == "a_e") {
      k.analytic.fill(0.0);
      for (std::size_t i = 1; i < t.size() && i <= 6; ++i) k.analytic[i - 1] = number(t[i], "-analytical_expression");
      k.has_analytic = true;
      return true;
    }
    return false;
  }

  void unknown_option(const std::string& opt) {
    const std::string key = block_ + " -" + opt;
    if (warned_.count(key)) return;
    warned_.insert(key);
    db_.warnings.push_back(fmt::format("{}:{}: option -{} in {} is not used by reactdem; ignored", name_, line_, opt, block_));
  }

  void statement(const std::string& st, bool col0) {
    if (block_ == "SOLUTION_MASTER_SPECIES") {
      const auto t = tokens(st);
      if (t.size() < 3) fail("a master species row needs: element species alkalinity [gfw_formula] [element_gfw]");
      MasterSpecies m{t[0], t[1], number(t[2], "alkalinity"), t.size() > 3 ? t[3] : "", 0.0};
      if (t.size() > 4) m.element_gfw = number(t[4], "element_gfw");
      db_.master.push_back(m);
    } else if (block_ == "SOLUTION_SPECIES") {
      if (st.find('=') != std::string::npos && st[0] != '-') {
        AqueousSpecies s;
        s.reaction = reaction(st);
        s.line = line_;
        // The species defined is the first one on the right-hand side (PHREEQC manual,
        // SOLUTION_SPECIES: "H2O = OH- + H+" defines OH-).
        std::string name;
        for (const auto& r : s.reaction)
          if (r.coef < 0 && name.empty()) name = r.species;
        s.name = name.empty() ? s.reaction.back().species : name;
        const std::string& nm = s.name;
        s.charge = charge_of(nm);
        s.primary = s.reaction.size() == 2 && s.reaction[0].species == s.reaction[1].species;
        db_.species.push_back(s);
        return;
      }
      if (db_.species.empty()) fail(fmt::format("option '{}' before any species reaction", st));
      option(st, &db_.species.back(), nullptr);
    } else if (block_ == "PHASES") {
      if (st.find('=') != std::string::npos && st[0] != '-') {
        if (db_.phases.empty() || !db_.phases.back().reaction.empty()) fail(fmt::format("reaction '{}' without a phase name before it", st));
        Phase& p = db_.phases.back();
        p.reaction = reaction(st);
        p.formula = p.reaction.front().species;
        return;
      }
      const auto t = tokens(st);
      if (col0 || (t.size() == 1 && st[0] != '-' && !std::isdigit(static_cast<unsigned char>(st[0])))) {
        if (col0 || t.size() == 1) {
          Phase p;
          p.name = t[0];
          p.line = line_;
          db_.phases.push_back(p);
          return;
        }
      }
      if (db_.phases.empty()) fail(fmt::format("option '{}' before any phase", st));
      option(st, nullptr, &db_.phases.back());
    } else if (block_ == "LLNL_AQUEOUS_MODEL_PARAMETERS") {
      llnl_statement(st);
    } else if (block_ == "PITZER") {
      pitzer_statement(st);
    } else if (block_ == "GAS_BINARY_PARAMETERS") {
      const auto t = tokens(st);
      if (t.size() != 3) fail("a gas binary parameter row needs: gas1 gas2 k12");
      db_.gas_binary.push_back({t[0], t[1], number(t[2], "k12")});
    }
    // Statements of skipped blocks are ignored (the block was reported once).
  }

  // -temperatures, -dh_a, -dh_b, -bdot, -co2_coefs; the numbers may continue on the next lines.
  void llnl_statement(const std::string& st) {
    auto t = tokens(st);
    std::size_t i0 = 0;
    if (t[0][0] == '-' && !std::isdigit(static_cast<unsigned char>(t[0].size() > 1 ? t[0][1] : 'x'))) {
      llnl_key_ = lower(t[0].substr(1));
      i0 = 1;
    }
    LlnlParameters& L = *db_.llnl;
    std::vector<double>* dst = llnl_key_ == "temperatures" ? &L.temperatures_c
                               : llnl_key_ == "dh_a"       ? &L.dh_a
                               : llnl_key_ == "dh_b"       ? &L.dh_b
                               : llnl_key_ == "bdot"       ? &L.bdot
                               : llnl_key_ == "co2_coefs"  ? &L.co2_coefs
                                                           : nullptr;
    if (!dst) {
      unknown_option(llnl_key_);
      return;
    }
    for (std::size_t i = i0; i < t.size(); ++i) dst->push_back(number(t[i], llnl_key_.c_str()));
  }

  // PITZER: a "-KEY" line chooses the parameter kind; each following row names its species and gives
  // up to 6 coefficients of the temperature function (thermo_db.hpp, PitzerParameter).
  void pitzer_statement(const std::string& st) {
    const auto t = tokens(st);
    if (t[0][0] == '-' && t[0].size() > 1 && !std::isdigit(static_cast<unsigned char>(t[0][1])) && t[0][1] != '.') {
      const std::string key = lower(t[0].substr(1));
      PitzerData& pz = db_.pitzer_data;
      if (key == "use_etheta" || key == "macinnes" || key == "redox") {
        const bool on = t.size() < 2 || lower(t[1])[0] == 't';
        if (key == "use_etheta") pz.use_etheta = on;
        else if (key == "macinnes") pz.macinnes = on;
        else if (key == "redox" && on) unknown_option("redox");
        pitzer_key_.clear();
        return;
      }
      static const std::map<std::string, int> kinds{{"b0", 0},    {"b1", 1},     {"b2", 2},     {"c0", 3},
                                                    {"theta", 4}, {"lamda", 5},  {"lambda", 5}, {"zeta", 6},
                                                    {"psi", 7},   {"alphas", 8}, {"mu", 9},     {"eta", 9}};
      const auto it = kinds.find(key);
      if (it == kinds.end())
        fail(fmt::format("unknown PITZER option -{} (expected -B0, -B1, -B2, -C0, -THETA, -LAMDA, -ZETA, -PSI, "
                         "-ALPHAS, -use_etheta)", t[0].substr(1)));
      if (it->second == 9)
        fail(fmt::format("PITZER -{} (neutral-neutral-ion terms) is not implemented by reactdem, so this database's "
                         "activities would differ from PHREEQC's; remove the block or use pitzer.dat", t[0].substr(1)));
      pitzer_key_ = key == "lambda" ? "lamda" : key;
      pitzer_kind_ = it->second;
      if (t.size() > 1) fail(fmt::format("-{} takes its rows on the following lines", t[0].substr(1)));
      return;
    }
    if (pitzer_key_.empty()) fail(fmt::format("PITZER row '{}' before any -B0, -B1, ... option", st));
    if (pitzer_kind_ == 8) {  // -ALPHAS ion1 ion2 alpha1 [alpha2]
      if (t.size() < 3 || t.size() > 4) fail("an -ALPHAS row needs: cation anion alpha1 [alpha2]");
      PitzerAlpha al{t[0], t[1], number(t[2], "alpha1"), t.size() > 3 ? number(t[3], "alpha2") : 12.0};
      db_.pitzer_data.alphas.push_back(al);
      return;
    }
    const std::size_t ns = pitzer_kind_ >= 6 ? 3 : 2;
    if (t.size() < ns + 1 || t.size() > ns + 6)
      fail(fmt::format("a PITZER -{} row needs {} species and 1 to 6 coefficients, found '{}'", pitzer_key_, ns, st));
    PitzerParameter p;
    p.kind = static_cast<PitzerKind>(pitzer_kind_);
    p.species.assign(t.begin(), t.begin() + static_cast<long>(ns));
    for (std::size_t i = ns; i < t.size(); ++i) p.a[i - ns] = number(t[i], "a Pitzer coefficient");
    p.line = line_;
    db_.pitzer_data.parameters.push_back(p);
  }

  void option(const std::string& st, AqueousSpecies* s, Phase* p) {
    const auto t = tokens(st);
    std::string opt = lower(t[0]);
    while (!opt.empty() && opt[0] == '-') opt.erase(opt.begin());
    LogK& k = s ? s->log_k : p->log_k;
    if (logk_option(opt, t, k)) return;
    if (opt == "gamma" && s) {
      if (t.size() < 3) fail("-gamma needs a (Angstrom) and b (kg/mol)");
      s->gamma = std::array<double, 2>{number(t[1], "-gamma a"), number(t[2], "-gamma b")};
      return;
    }
    if (opt == "llnl_gamma" && s) {
      if (t.size() < 2) fail("-llnl_gamma needs the ion size (Angstrom)");
      s->llnl_gamma = number(t[1], "-llnl_gamma");
      return;
    }
    if (opt == "vm") {
      if (s) {
        s->vm.clear();
        for (std::size_t i = 1; i < t.size(); ++i) s->vm.push_back(number(t[i], "-Vm"));
      } else {
        if (t.size() < 2) fail("-Vm needs a molar volume");
        double v = number(t[1], "-Vm");
        const std::string unit = t.size() > 2 ? lower(t[2]) : "cm3/mol";
        if (unit != "cm3/mol" && unit != "cm3") fail(fmt::format("-Vm unit '{}' not understood (cm3/mol)", t[2]));
        p->molar_volume = v * 1e-6;
      }
      return;
    }
    if (p && (opt == "t_c" || opt == "p_c" || opt == "omega")) {
      if (t.size() < 2) fail(fmt::format("-{} needs a value", opt));
      const double v = number(t[1], opt.c_str());
      if (opt == "t_c") p->t_c = v;
      else if (opt == "p_c") p->p_c = v * kAtmosphere;  // atm in the database
      else p->omega = v;
      return;
    }
    unknown_option(opt);
  }

  std::string name_;
  ThermoDatabase& db_;
  std::string block_;
  int line_ = 0;
  std::set<std::string> warned_;
  std::string llnl_key_;
  std::string pitzer_key_;  ///< the current PITZER option ("b0", "lamda", ...), empty before the first
  int pitzer_kind_ = 0;     ///< PitzerKind, 8 for -ALPHAS
};

}  // namespace

double LogK::at(double T) const {
  if (has_analytic) {
    const auto& a = analytic;
    return a[0] + a[1] * T + a[2] / T + a[3] * std::log10(T) + a[4] / (T * T) + a[5] * T * T;
  }
  return log_k25 - delta_h / (kGasConstant * std::log(10.0)) * (1.0 / T - 1.0 / kT25);
}

double charge_of(const std::string& sp) {
  // Trailing "+", "-", "+2", "-3" (after the formula); "e-" is the electron.
  std::size_t k = sp.size();
  while (k > 0 && std::isdigit(static_cast<unsigned char>(sp[k - 1]))) --k;
  if (k == 0 || (sp[k - 1] != '+' && sp[k - 1] != '-')) return 0.0;
  const double sign = sp[k - 1] == '+' ? 1.0 : -1.0;
  // "Fe(OH)2+" -> +1; the digits after the sign are the magnitude.
  if (k == sp.size()) {
    // Repeated signs ("SO4--") count each.
    std::size_t n = 0;
    while (k > 0 && sp[k - 1] == (sign > 0 ? '+' : '-')) {
      --k;
      ++n;
    }
    return sign * static_cast<double>(n);
  }
  return sign * std::stod(sp.substr(k));
}

const Phase* ThermoDatabase::phase(const std::string& n) const {
  for (const auto& p : phases)
    if (p.name == n) return &p;
  return nullptr;
}
const AqueousSpecies* ThermoDatabase::aqueous(const std::string& n) const {
  for (const auto& s : species)
    if (s.name == n) return &s;
  return nullptr;
}
const MasterSpecies* ThermoDatabase::master_of(const std::string& e) const {
  for (const auto& m : master)
    if (m.element == e) return &m;
  return nullptr;
}

namespace {
/// Element and charge balance of every reaction read (PHREEQC checks the same when it reads a
/// database). Coefficients are printed with 3-4 decimals in the databases (llnl.dat "0.5O2",
/// "Fe(OH)2.7Cl.3"), so an imbalance below 1e-3 per element or charge is rounding, above it a
/// mistake; tests/unit/test_thermo_db.cpp reads phreeqc.dat, pitzer.dat and llnl.dat through it.
void check_balance(const std::vector<ReactionTerm>& r, const std::string& what, const std::string& file, int line) {
  constexpr double kTolerance = 1e-3;
  std::map<std::string, double> el;
  double charge = 0.0;
  for (const auto& t : r) {
    if (t.species == "H2O" || t.species == "e-") {
      if (t.species == "H2O") {
        el["H"] += 2.0 * t.coef;
        el["O"] += t.coef;
      }
      charge += t.coef * charge_of(t.species);
      continue;
    }
    for (const auto& [e, n] : parse_formula(t.species)) el[e] += t.coef * n;
    charge += t.coef * charge_of(t.species);
  }
  for (const auto& [e, n] : el)
    if (std::fabs(n) > kTolerance)
      throw InputError(fmt::format("{}:{}: the reaction of {} is not balanced in {} ({:+g} more on the left); fix "
                                   "the coefficients",
                                   file, line, what, e, n));
  if (std::fabs(charge) > kTolerance)
    throw InputError(fmt::format("{}:{}: the reaction of {} is not balanced in charge ({:+g} more on the left); fix "
                                 "the coefficients or the species' charges",
                                 file, line, what, charge));
}
}  // namespace

ThermoDatabase parse_phreeqc_database(const std::string& text, const std::string& name, bool balance) {
  ThermoDatabase db;
  db.filename = name;
  Parser p(name, db);
  std::istringstream in(text);
  int n = 0;
  for (std::string l; std::getline(in, l);) {
    if (!l.empty() && l.back() == '\r') l.pop_back();
    p.line(l, ++n);
  }
  if (balance) {
    for (const auto& s : db.species) check_balance(s.reaction, s.name, name, s.line);
    for (const auto& ph : db.phases) check_balance(ph.reaction, ph.name, name, ph.line);
  }
  return db;
}

namespace {
std::string slurp(const std::string& filename) {
  std::ifstream in(filename, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot open the thermodynamic database (check the path)", filename));
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

template <class T, class Key>
void replace_or_add(std::vector<T>& into, const std::vector<T>& from, Key key) {
  for (const auto& item : from) {
    auto it = std::find_if(into.begin(), into.end(), [&](const T& x) { return key(x) == key(item); });
    if (it != into.end()) *it = item;
    else into.push_back(item);
  }
}
}  // namespace

ThermoDatabase read_phreeqc_database(const std::string& filename) {
  ThermoDatabase db = parse_phreeqc_database(slurp(filename), filename);
  if (db.master.empty() || db.species.empty())
    throw InputError(fmt::format("{}: not a PHREEQC-format database (no {} block); give phreeqc.dat, llnl.dat or a "
                                 "database in their format",
                                 filename, db.master.empty() ? "SOLUTION_MASTER_SPECIES" : "SOLUTION_SPECIES"));
  return db;
}

void merge_phreeqc_definitions(ThermoDatabase& db, const std::string& filename) {
  const ThermoDatabase extra = parse_phreeqc_database(slurp(filename), filename);
  replace_or_add(db.master, extra.master, [](const MasterSpecies& m) { return m.element; });
  replace_or_add(db.species, extra.species, [](const AqueousSpecies& s) { return s.name; });
  replace_or_add(db.phases, extra.phases, [](const Phase& p) { return p.name; });
  for (const auto& g : extra.gas_binary) db.gas_binary.push_back(g);
  // Pitzer rows given again replace the database's (same kind and species), as PHREEQC's do.
  replace_or_add(db.pitzer_data.parameters, extra.pitzer_data.parameters, [](const PitzerParameter& p) {
    return std::make_pair(static_cast<int>(p.kind), p.species);
  });
  replace_or_add(db.pitzer_data.alphas, extra.pitzer_data.alphas,
                 [](const PitzerAlpha& a) { return std::make_pair(a.ion1, a.ion2); });
  if (extra.pitzer) {
    db.pitzer_data.use_etheta = extra.pitzer_data.use_etheta;
    db.pitzer_data.macinnes = extra.pitzer_data.macinnes;
  }
  for (const auto& w : extra.warnings) db.warnings.push_back(w);
}

}  // namespace rd::chem
