#include "chem/system.hpp"
#include "common/constants.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <functional>
#include <map>
#include <optional>

#include "common/error.hpp"
#include "common/text.hpp"

namespace rd::chem {

namespace {

struct Formation {
  Eigen::VectorXd nu;
  double nu_w = 0.0;
  std::vector<ReactionRef> refs;
};

void add_refs(std::vector<ReactionRef>& into, const std::vector<ReactionRef>& from, double c) {
  for (const auto& r : from) into.push_back({r.reaction, r.coef * c});
}

std::string normalise_valence(const std::string& e) {
  // "Fe(3)" -> "Fe(+3)" as phreeqc.dat writes it; other spellings pass unchanged.
  const auto a = e.find('(');
  if (a == std::string::npos || e.back() != ')') return e;
  const std::string v = e.substr(a + 1, e.size() - a - 2);
  if (!v.empty() && std::isdigit(static_cast<unsigned char>(v[0]))) return e.substr(0, a) + "(+" + v + ")";
  return e;
}
}  // namespace

std::string element_of(const std::string& e) {
  const auto a = e.find('(');
  return a == std::string::npos ? e : e.substr(0, a);
}

bool valence_of(const std::string& e, double& v) {
  const auto a = e.find('(');
  if (a == std::string::npos || e.back() != ')') return false;
  try {
    std::size_t used = 0;
    const std::string t = e.substr(a + 1, e.size() - a - 2);
    v = std::stod(t, &used);
    return used == t.size();
  } catch (const std::exception&) {
    return false;
  }
}

std::string valence_label(const std::string& e) {
  const auto a = e.find('(');
  if (a == std::string::npos || a + 1 >= e.size() || e[a + 1] != '+') return e;
  return e.substr(0, a + 1) + e.substr(a + 2);
}

const std::vector<std::string>& activity_model_names() {
  static const std::vector<std::string> names{"wateq", "davies", "bdot", "ideal", "pitzer"};
  return names;
}

ActivityModel parse_activity_model(const std::string& n) {
  if (n == "debye-hueckel" || n == "phreeqc") return ActivityModel::kWateq;
  if (n == "b-dot" || n == "llnl") return ActivityModel::kBDot;
  const auto& names = activity_model_names();
  for (std::size_t i = 0; i < names.size(); ++i)
    if (n == names[i]) return static_cast<ActivityModel>(i);
  throw InputError(fmt::format("activity model '{}' is not known ({})", n, join(names, ", ")));
}

std::string to_string(ActivityModel m) {
  const auto& names = activity_model_names();
  const auto i = static_cast<std::size_t>(m);
  return i < names.size() ? names[i] : "?";
}

std::vector<std::pair<std::string, double>> parse_formula(const std::string& formula) {
  std::map<std::string, double> counts;
  std::string f = formula;
  // Strip the charge suffix ("+2", "-", "+++").
  std::size_t end = f.size();
  while (end > 0 && std::isdigit(static_cast<unsigned char>(f[end - 1]))) --end;
  if (end > 0 && (f[end - 1] == '+' || f[end - 1] == '-')) {
    while (end > 0 && (f[end - 1] == '+' || f[end - 1] == '-')) --end;
    f = f.substr(0, end);
  }
  std::function<void(const std::string&, double)> parse = [&](const std::string& s, double mult) {
    std::size_t i = 0;
    auto read_count = [&](double dflt) {
      std::size_t j = i;
      while (j < s.size() && (std::isdigit(static_cast<unsigned char>(s[j])) || s[j] == '.')) ++j;
      const double c = j > i ? std::stod(s.substr(i, j - i)) : dflt;
      i = j;
      return c;
    };
    while (i < s.size()) {
      const char c = s[i];
      if (c == ':') {
        ++i;
        const double m = read_count(1.0);
        parse(s.substr(i), mult * m);
        return;
      }
      if (c == '(') {
        int depth = 1;
        std::size_t j = i + 1;
        while (j < s.size() && depth > 0) {
          if (s[j] == '(') ++depth;
          if (s[j] == ')') --depth;
          ++j;
        }
        const std::string inner = s.substr(i + 1, j - i - 2);
        i = j;
        parse(inner, mult * read_count(1.0));
      } else if (std::isupper(static_cast<unsigned char>(c))) {
        std::size_t j = i + 1;
        while (j < s.size() && std::islower(static_cast<unsigned char>(s[j]))) ++j;
        const std::string el = s.substr(i, j - i);
        i = j;
        counts[el] += mult * read_count(1.0);
      } else {
        ++i;  // 'e' of e-, stray characters
      }
    }
  };
  parse(f, 1.0);
  return {counts.begin(), counts.end()};
}

int ChemicalSystem::species_index(const std::string& n) const {
  const auto it = std::find(species.begin(), species.end(), n);
  return it == species.end() ? -1 : static_cast<int>(it - species.begin());
}
int ChemicalSystem::phase_index(const std::string& n) const {
  const auto it = std::find(phase.begin(), phase.end(), n);
  return it == phase.end() ? -1 : static_cast<int>(it - phase.begin());
}
int ChemicalSystem::basis_index(const std::string& n) const {
  for (int j = 0; j < n_basis(); ++j)
    if (basis[j] == n || basis_element[j] == n || basis_element[j] == normalise_valence(n)) return j;
  return -1;
}

namespace {
// The valence of every redox-active element in every species (system.hpp, valences). An element is
// redox-active when the database gives it master species of two or more valences; its basis species
// has the valence of its master row (Fe+2: "Fe(+2)"), and a species formed with nu_e electrons per
// n atoms of it has valence v_basis - nu_e/n (Fe+3: 2 + 1; CH4 from CO3-2 + 8 e-: 4 - 8).
void redox_valences(const ThermoDatabase& db, ChemicalSystem& sys) {
  const int nb = sys.n_basis(), ns = static_cast<int>(sys.species.size()), e = sys.electron;
  std::vector<double> v_basis(static_cast<std::size_t>(nb), 0.0);
  std::vector<char> active(static_cast<std::size_t>(nb), 0);
  for (int j = 1; j < nb; ++j) {
    if (j == e) continue;
    const std::string el = element_of(sys.basis_element[j]);
    int n_valences = 0;
    for (const auto& m : db.master) {
      double v;
      if (element_of(m.element) != el || !valence_of(m.element, v)) continue;
      ++n_valences;
      if (m.species == sys.basis[j]) v_basis[static_cast<std::size_t>(j)] = v;
    }
    active[static_cast<std::size_t>(j)] = n_valences >= 2;
  }
  sys.basis_valence.assign(static_cast<std::size_t>(nb), std::nan(""));
  for (int j = 1; j < nb; ++j)
    if (active[static_cast<std::size_t>(j)]) sys.basis_valence[static_cast<std::size_t>(j)] = v_basis[static_cast<std::size_t>(j)];
  // (element, valence) -> row, named as the database's master rows name it where one exists.
  std::map<std::pair<int, double>, int> row;
  std::vector<std::vector<std::pair<int, double>>> entries;  // per row: (species, atoms)
  auto name_of = [&](int j, double v) {
    const std::string el = element_of(sys.basis_element[j]);
    for (const auto& m : db.master) {
      double w;
      if (element_of(m.element) == el && valence_of(m.element, w) && w == v) return m.element;
    }
    return fmt::format("{}({:+g})", el, v);
  };
  for (int i = 0; i < ns; ++i) {
    if (i == e) continue;
    int redox_j = -1, n_active = 0;
    for (int j = 1; j < nb; ++j)
      if (j != e && active[static_cast<std::size_t>(j)] && sys.nu(i, j) != 0.0) {
        redox_j = j;
        ++n_active;
      }
    const double nu_e = sys.nu(i, e);
    for (int j = 1; j < nb; ++j) {
      if (j == e || !active[static_cast<std::size_t>(j)] || sys.nu(i, j) == 0.0) continue;
      double v = v_basis[static_cast<std::size_t>(j)];
      if (nu_e != 0.0) {
        if (n_active != 1 || j != redox_j) continue;  // electrons shared by two redox elements: no split
        v -= nu_e / sys.nu(i, j);
      }
      const auto key = std::make_pair(j, v);
      auto it = row.find(key);
      if (it == row.end()) {
        it = row.emplace(key, static_cast<int>(sys.valences.size())).first;
        sys.valences.push_back(name_of(j, v));
        entries.emplace_back();
      }
      entries[static_cast<std::size_t>(it->second)].emplace_back(i, sys.nu(i, j));
    }
  }
  sys.valence_nu = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(sys.valences.size()), ns);
  for (std::size_t r = 0; r < entries.size(); ++r)
    for (const auto& [i, n] : entries[r]) sys.valence_nu(static_cast<Eigen::Index>(r), i) = n;
}
}  // namespace

const MasterSpecies* find_master(const ThermoDatabase& db, const std::string& component, bool redox) {
  // Under redox equilibrium a component is an element: "Fe(3)" selects Fe (its master Fe+2).
  const std::string c = redox ? element_of(component) : component;
  const MasterSpecies* m = db.master_of(c);
  return m ? m : db.master_of(normalise_valence(c));
}

ChemicalSystem build_system(const ThermoDatabase& db, const SystemOptions& opt) {
  ChemicalSystem sys;
  sys.activity = opt.activity;
  if (opt.activity_from_database && db.sit)
    throw InputError(fmt::format("{}: this database is made for the SIT model, which reactdem does not implement; "
                                 "use phreeqc.dat, llnl.dat or pitzer.dat, or set chemistry.activity_model "
                                 "(davies, wateq) to accept that approximation knowingly", db.filename));
  if (opt.activity_from_database && db.pitzer) sys.activity = ActivityModel::kPitzer;
  if (sys.activity == ActivityModel::kPitzer && !db.pitzer)
    throw InputError(fmt::format("{}: activity model pitzer needs a database with a PITZER block (pitzer.dat)",
                                 db.filename));
  if (opt.activity_from_database && db.llnl) sys.activity = ActivityModel::kBDot;
  sys.pressure_log_k = !db.llnl;
  if (sys.activity == ActivityModel::kBDot) {
    if (!db.llnl || db.llnl->temperatures_c.empty() || db.llnl->dh_a.size() != db.llnl->temperatures_c.size() ||
        db.llnl->dh_b.size() != db.llnl->temperatures_c.size() || db.llnl->bdot.size() != db.llnl->temperatures_c.size())
      throw InputError(fmt::format("{}: the B-dot model needs LLNL_AQUEOUS_MODEL_PARAMETERS with -temperatures, "
                                   "-dh_a, -dh_b and -bdot of equal length (as in llnl.dat)", db.filename));
    for (double t : db.llnl->temperatures_c) sys.llnl_t.push_back(t + 273.15);
    sys.llnl_a = db.llnl->dh_a;
    sys.llnl_b = db.llnl->dh_b;
    sys.llnl_bdot = db.llnl->bdot;
    for (std::size_t i = 0; i < 5 && i < db.llnl->co2_coefs.size(); ++i) sys.co2_coefs[i] = db.llnl->co2_coefs[i];
  }

  // Last definition of each species wins (as in PHREEQC).
  std::map<std::string, int> by_name;
  for (int i = 0; i < static_cast<int>(db.species.size()); ++i) by_name[db.species[i].name] = i;

  sys.basis.push_back("H+");
  sys.basis_element.push_back("H(1)");
  for (const auto& c0 : opt.components) {
    const std::string c = opt.redox ? element_of(c0) : c0;
    const MasterSpecies* m = find_master(db, c0, opt.redox);
    if (!m) {
      std::vector<std::string> names;
      for (const auto& x : db.master) names.push_back(x.element);
      throw InputError(fmt::format("{}: component '{}' has no SOLUTION_MASTER_SPECIES entry{}", db.filename, c,
                                   did_you_mean(c, names)));
    }
    if (m->species == "H+" || m->species == "H2O" || m->species == "e-")
      throw InputError(fmt::format("component '{}': H and O are always in the system; list the other elements", c));
    if (std::find(sys.basis.begin(), sys.basis.end(), m->species) != sys.basis.end()) {
      if (opt.redox) continue;  // Fe(2) and Fe(3) both listed: one element
      throw InputError(fmt::format("component '{}' is listed twice (its master species is {})", c, m->species));
    }
    if (!by_name.count(m->species))
      throw InputError(fmt::format("{}: master species {} of '{}' has no SOLUTION_SPECIES reaction", db.filename,
                                   m->species, c));
    sys.basis.push_back(m->species);
    sys.basis_element.push_back(m->element);
  }
  if (opt.redox) {
    sys.electron = sys.n_basis();
    sys.basis.push_back("e-");
    sys.basis_element.push_back("E");
  }
  const int nb = sys.n_basis();

  // Formation reactions by recursive rewriting into the basis.
  std::map<std::string, std::optional<Formation>> memo;
  std::map<std::string, int> reaction_of;  // species name -> index into sys.reactions
  std::vector<std::vector<std::pair<std::string, double>>> volume_names;  // parallel to sys.reactions
  std::function<const Formation*(const std::string&)> form = [&](const std::string& name) -> const Formation* {
    if (auto it = memo.find(name); it != memo.end()) return it->second ? &*it->second : nullptr;
    memo[name] = std::nullopt;  // guards against cycles
    Formation f;
    f.nu = Eigen::VectorXd::Zero(nb);
    const auto bi = std::find(sys.basis.begin(), sys.basis.end(), name);
    if (bi != sys.basis.end()) {
      f.nu[bi - sys.basis.begin()] = 1.0;
      memo[name] = f;
      return &*memo[name];
    }
    if (name == "e-" || name == "H2O") return nullptr;
    const auto di = by_name.find(name);
    if (di == by_name.end()) return nullptr;
    const AqueousSpecies& s = db.species[di->second];
    if (s.primary) return nullptr;  // a master species of an element not selected
    bool defined = false;
    DbReaction r;
    r.log_k = s.log_k;
    std::vector<std::pair<std::string, double>> vol;
    const int ridx = static_cast<int>(sys.reactions.size());
    sys.reactions.push_back(r);
    volume_names.emplace_back();
    f.refs.push_back({ridx, 1.0});
    for (const auto& t : s.reaction) {
      if (t.coef < 0 && !defined && t.species == name) {
        defined = true;
        vol.emplace_back(name, 1.0);
        continue;
      }
      // Reactants (coef > 0) enter the formation with +coef, other products with -|coef|.
      const double c = t.coef;
      vol.emplace_back(t.species, -c);
      if (t.species == "H2O") {
        f.nu_w += c;
        continue;
      }
      const Formation* sub = form(t.species);
      if (!sub) return nullptr;
      f.nu += c * sub->nu;
      f.nu_w += c * sub->nu_w;
      add_refs(f.refs, sub->refs, c);
    }
    volume_names[ridx] = vol;
    reaction_of[name] = ridx;
    memo[name] = f;
    return &*memo[name];
  };

  // Species: basis first, then every expressible database species (in database order, last definition).
  std::vector<std::string> names = sys.basis;
  std::vector<Formation> forms;
  for (const auto& b : sys.basis) forms.push_back(*form(b));
  std::vector<int> order;
  for (const auto& [name, idx] : by_name) order.push_back(idx);
  std::sort(order.begin(), order.end());
  for (int idx : order) {
    const auto& s = db.species[idx];
    if (s.name == "H2O" || s.name == "e-" || std::find(names.begin(), names.end(), s.name) != names.end()) continue;
    if (const Formation* f = form(s.name)) {
      names.push_back(s.name);
      forms.push_back(*f);
    }
  }
  const int ns = static_cast<int>(names.size());
  sys.species = names;
  sys.z.resize(ns);
  sys.nu = Eigen::MatrixXd::Zero(ns, nb);
  sys.nu_w = Eigen::VectorXd::Zero(ns);
  sys.gamma_kind.resize(ns);
  sys.gamma_a.assign(ns, 0.0);
  sys.gamma_b.assign(ns, 0.0);
  sys.vm.assign(ns, {});
  sys.vm_n.assign(ns, 0);
  sys.formation.resize(ns);
  for (int i = 0; i < ns; ++i) {
    const AqueousSpecies& s = db.species[by_name.at(names[i])];
    sys.z[i] = s.charge;
    sys.nu.row(i) = forms[i].nu.transpose();
    sys.nu_w[i] = forms[i].nu_w;
    sys.formation[i] = forms[i].refs;
    for (std::size_t k = 0; k < s.vm.size() && k < 10; ++k) sys.vm[i][k] = s.vm[k];
    sys.vm_n[i] = static_cast<int>(std::min<std::size_t>(s.vm.size(), 10));
    int kind = 0;
    switch (sys.activity) {
      case ActivityModel::kWateq:
        if (s.gamma) {
          kind = 0;
          sys.gamma_a[i] = (*s.gamma)[0];
          sys.gamma_b[i] = (*s.gamma)[1];
        } else {
          kind = s.charge != 0.0 ? 1 : 2;
          sys.gamma_b[i] = 0.1;
        }
        break;
      case ActivityModel::kDavies:
        kind = s.charge != 0.0 ? 1 : 2;
        sys.gamma_b[i] = 0.1;
        break;
      case ActivityModel::kBDot:
        if (s.charge != 0.0) {
          kind = 5;
          sys.gamma_a[i] = s.llnl_gamma.value_or(s.gamma ? (*s.gamma)[0] : 4.0);
        } else {
          kind = names[i] == "CO2" ? 4 : 3;
        }
        break;
      case ActivityModel::kIdeal: kind = 3; break;
      case ActivityModel::kPitzer: kind = 6; break;
    }
    sys.gamma_kind[i] = kind;
  }
  if (sys.electron >= 0) {
    // e- is a master variable only: no charge, no molality, no mass of its own, activity a(e-).
    const int e = sys.electron;
    sys.z[e] = 0.0;
    sys.gamma_kind[e] = 3;
    sys.nu(e, e) = 0.0;
    sys.vm_n[e] = 0;
    // The e- balance needs species on both sides (reduced and oxidised: H2 and O2 from water in
    // phreeqc.dat and llnl.dat); a database without them (pitzer.dat keeps its gases uncoupled) has
    // nothing to couple.
    bool reduced = false, oxidised = false;
    for (int i = 0; i < static_cast<int>(sys.species.size()); ++i) {
      reduced = reduced || sys.nu(i, e) > 0.0;
      oxidised = oxidised || sys.nu(i, e) < 0.0;
    }
    if (!reduced || !oxidised)
      throw InputError(fmt::format("{}: redox equilibrium needs species that take up and give off electrons (such as "
                                   "H2 and O2 from water); with components {} this database has {}; use the "
                                   "decoupled valences (redox: false)",
                                   db.filename, join(opt.components, ", "),
                                   reduced || oxidised ? "only one side" : "none"));
    redox_valences(db, sys);
  }
  if (sys.activity == ActivityModel::kPitzer)
    sys.pitzer = build_pitzer_model(db.pitzer_data, sys.species, sys.z, db.filename);

  // Phases.
  std::vector<std::string> wanted = opt.phases;
  for (const auto& w : wanted)
    if (!db.phase(w)) {
      std::vector<std::string> pn;
      for (const auto& p : db.phases) pn.push_back(p.name);
      throw InputError(fmt::format("{}: phase '{}' is not in the database{}", db.filename, w, did_you_mean(w, pn)));
    }
  std::map<std::string, int> phase_by_name;
  for (int i = 0; i < static_cast<int>(db.phases.size()); ++i) phase_by_name[db.phases[i].name] = i;
  std::vector<int> porder;
  for (const auto& [n, i] : phase_by_name)
    if (wanted.empty() || std::find(wanted.begin(), wanted.end(), n) != wanted.end()) porder.push_back(i);
  std::sort(porder.begin(), porder.end());
  std::vector<Eigen::VectorXd> pnu;
  std::vector<double> pnuw;
  for (int pi : porder) {
    const Phase& p = db.phases[pi];
    if (p.reaction.size() < 2) continue;
    Formation f;
    f.nu = Eigen::VectorXd::Zero(nb);
    DbReaction r;
    r.log_k = p.log_k;
    r.solid_volume = p.molar_volume * 1e6;
    const int ridx = static_cast<int>(sys.reactions.size());
    std::vector<std::pair<std::string, double>> vol;
    bool ok = true;
    std::vector<ReactionRef> refs{{ridx, 1.0}};
    for (std::size_t k = 1; k < p.reaction.size() && ok; ++k) {
      const auto& t = p.reaction[k];
      const double c = -t.coef;  // dissolution products positive
      vol.emplace_back(t.species, c);
      if (t.species == "H2O") {
        f.nu_w += c;
        continue;
      }
      const Formation* sub = form(t.species);
      if (!sub) {
        ok = false;
        break;
      }
      f.nu += c * sub->nu;
      f.nu_w += c * sub->nu_w;
      add_refs(refs, sub->refs, -c);
    }
    if (!ok) {
      if (!wanted.empty())
        throw InputError(fmt::format("{}:{}: phase {} cannot be written with the components {} (add the missing "
                                     "element to chemistry.components)", db.filename, p.line, p.name,
                                     join(opt.components, ", ")));
      continue;
    }
    sys.reactions.push_back(r);
    volume_names.push_back(vol);
    sys.phase.push_back(p.name);
    pnu.push_back(f.nu);
    pnuw.push_back(f.nu_w);
    sys.phase_formation.push_back(refs);
    sys.phase_vm.push_back(p.molar_volume * 1e6);
    sys.t_c.push_back(p.t_c);
    sys.p_c_atm.push_back(p.p_c / kAtmosphere);
    sys.omega.push_back(p.omega);
    // Peng-Robinson k_ij with H2O: Soreide & Whitson (1992, Fluid Phase Equilib. 77:217) for CO2,
    // H2S (0.19), CH4 and N2 (0.49), which PHREEQC uses unless GAS_BINARY_PARAMETERS says otherwise
    // (pitzer.dat's closing notes); llnl.dat gives none.
    double k12 = 0.0;
    if (p.formula == "CO2" || p.formula == "H2S") k12 = 0.19;
    if (p.formula == "CH4" || p.formula == "N2") k12 = 0.49;
    for (const auto& g : db.gas_binary)
      if ((g.gas1 == "H2O(g)" && g.gas2 == p.name) || (g.gas2 == "H2O(g)" && g.gas1 == p.name)) k12 = g.k12;
    sys.gas_k12_h2o.push_back(k12);
  }
  const int np = static_cast<int>(sys.phase.size());
  sys.phase_nu = Eigen::MatrixXd::Zero(np, nb);
  sys.phase_nu_w = Eigen::VectorXd::Zero(np);
  for (int p = 0; p < np; ++p) {
    sys.phase_nu.row(p) = pnu[p].transpose();
    sys.phase_nu_w[p] = pnuw[p];
  }

  // Resolve the volume terms to species indices (-1 = H2O; H+ and e- carry no volume).
  for (std::size_t r = 0; r < sys.reactions.size(); ++r) {
    for (const auto& [n, c] : volume_names[r]) {
      if (n == "H2O") {
        sys.reactions[r].volume_terms.emplace_back(-1, c);
        continue;
      }
      const int si = sys.species_index(n);
      if (si >= 0 && n != "H+" && n != "e-") sys.reactions[r].volume_terms.emplace_back(si, c);
    }
  }

  // Volume of each species in the formation reactions (for the ionic-strength terms of log K).
  Eigen::MatrixXd vol_w = Eigen::MatrixXd::Zero(ns, ns);
  for (int i = 0; i < ns; ++i)
    for (const auto& ref : sys.formation[i])
      for (const auto& [si, coef] : sys.reactions[ref.reaction].volume_terms)
        if (si >= 0) vol_w(i, si) += ref.coef * coef;
  Eigen::MatrixXd phase_vol_w = Eigen::MatrixXd::Zero(np, ns);
  for (int p = 0; p < np; ++p)
    for (const auto& ref : sys.phase_formation[p])
      for (const auto& [si, coef] : sys.reactions[ref.reaction].volume_terms)
        if (si >= 0) phase_vol_w(p, si) += ref.coef * coef;
  // Sparse forms over the species whose volume depends on I (charged, with -Vm).
  for (int k = 0; k < ns; ++k)
    if (sys.z[k] != 0.0 && sys.vm_n[k] > 0) sys.vol_ionic.push_back(k);
  for (int k : sys.vol_ionic) {
    for (int i = 0; i < ns; ++i)
      if (vol_w(i, k) != 0.0) sys.vol_w_nz.push_back({i, k, vol_w(i, k)});
    for (int p = 0; p < np; ++p)
      if (phase_vol_w(p, k) != 0.0) sys.phase_vol_w_nz.push_back({p, k, phase_vol_w(p, k)});
  }

  // Element composition of the basis (and of H2O, last column).
  std::map<std::string, int> el;
  std::vector<std::vector<std::pair<std::string, double>>> comp;
  for (int j = 0; j <= nb; ++j) {
    comp.push_back(j == sys.electron ? std::vector<std::pair<std::string, double>>{}
                                     : parse_formula(j < nb ? sys.basis[j] : "H2O"));
    for (const auto& [e, c] : comp.back()) el.emplace(e, 0);
  }
  int k = 0;
  for (auto& [e, i] : el) {
    i = k++;
    sys.elements.push_back(e);
  }
  sys.basis_composition = Eigen::MatrixXd::Zero(static_cast<int>(el.size()), nb + 1);
  for (int j = 0; j <= nb; ++j)
    for (const auto& [e, c] : comp[j]) sys.basis_composition(el[e], j) = c;
  build_balance(sys);
  return sys;
}

void build_balance(ChemicalSystem& sys) {
  const int nb = sys.n_basis(), ns = static_cast<int>(sys.species.size());
  Eigen::MatrixXd& A = sys.balance;
  A.resize(nb + 3, ns);
  for (int i = 0; i < ns; ++i) {
    A(0, i) = sys.z[i];
    for (int j = 1; j < nb; ++j) A(j, i) = sys.nu(i, j);
    A(nb, i) = sys.nu_w[i];
    A(nb + 1, i) = 0.5 * sys.z[i] * sys.z[i];
    A(nb + 2, i) = 1.0;
  }
  sys.log_form_rows.assign(static_cast<std::size_t>(nb), 1);
  for (int j = 0; j < nb; ++j)
    for (int q = 0; q < ns; ++q)
      if (sys.nu(q, j) < 0.0) sys.log_form_rows[static_cast<std::size_t>(j)] = 0;
  sys.balance_nz_start.assign(1, 0);
  sys.balance_nz_row.clear();
  sys.nu_nz_start.assign(1, 0);
  sys.nu_nz_col.clear();
  for (int i = 0; i < ns; ++i) {
    for (int r = 0; r < nb + 3; ++r)
      if (A(r, i) != 0.0) sys.balance_nz_row.push_back(r);
    sys.balance_nz_start.push_back(static_cast<int>(sys.balance_nz_row.size()));
    for (int j = 0; j < nb; ++j)
      if (sys.nu(i, j) != 0.0) sys.nu_nz_col.push_back(j);
    sys.nu_nz_start.push_back(static_cast<int>(sys.nu_nz_col.size()));
  }
  // The terms of A diag(m) D in the order the species' rows of D are visited (a species' own
  // column for a basis species; nu's nonzero columns, then I and ln a_w for the others): each entry
  // of the product then sums its terms in species order, whatever list a term sits in.
  sys.jacobian_terms.clear();
  sys.jacobian_terms_i.clear();
  const int ld = nb + 3;
  for (int i = 0; i < ns; ++i) {
    auto add = [&](int c, double d, bool dynamic) {
      if (!dynamic && d == 0.0) return;
      for (int q = sys.balance_nz_start[static_cast<std::size_t>(i)]; q < sys.balance_nz_start[static_cast<std::size_t>(i) + 1]; ++q) {
        const int r = sys.balance_nz_row[static_cast<std::size_t>(q)];
        (dynamic ? sys.jacobian_terms_i : sys.jacobian_terms).push_back({r + c * ld, i, A(r, i), d});
      }
    };
    if (i < nb) {
      add(i, 1.0, false);
      continue;
    }
    for (int k = sys.nu_nz_start[static_cast<std::size_t>(i)]; k < sys.nu_nz_start[static_cast<std::size_t>(i) + 1]; ++k) {
      const int j = sys.nu_nz_col[static_cast<std::size_t>(k)];
      add(j, sys.nu(i, j), false);
    }
    add(nb, 0.0, true);
    add(nb + 1, sys.nu_w[i], false);
  }
}

namespace {
double interpolate(const std::vector<double>& x, const std::vector<double>& y, double v) {
  if (v <= x.front()) return y.front();
  if (v >= x.back()) return y.back();
  std::size_t i = 1;
  while (x[i] < v) ++i;
  const double w = (v - x[i - 1]) / (x[i] - x[i - 1]);
  return y[i - 1] + w * (y[i] - y[i - 1]);
}
}  // namespace

void evaluate_conditions(const ChemicalSystem& sys, double T, double P, Conditions& c) {
  c.temperature = T;
  c.pressure = P;
  c.ionic_strength = -1.0;
  c.water = water_properties(T, P);
  const WaterProperties& w = c.water;
  if (sys.activity == ActivityModel::kBDot) {
    c.dh_a = interpolate(sys.llnl_t, sys.llnl_a, T);
    c.dh_b = interpolate(sys.llnl_t, sys.llnl_b, T);
    c.bdot = interpolate(sys.llnl_t, sys.llnl_bdot, T);
  } else {
    c.dh_a = w.dh_a;
    c.dh_b = w.dh_b;
    c.bdot = 0.0;
  }
  if (sys.activity == ActivityModel::kPitzer) {
    pitzer_coefficients(sys.pitzer, T, c.pitzer);
    pitzer_pressure_terms(T, P, c.pitzer);
    c.a_phi = c.dh_a * kLn10 / 3.0;
  }
  // Molar volumes (cm3/mol) of the species at (T, P) and I = 0; the I terms' coefficients.
  const int ns = static_cast<int>(sys.species.size());
  const double pb_s = 2600.0 + std::max(P, w.p_sat) / 1e5;  // bar
  const double tk_s = T - 228.0;
  std::vector<double> V(ns, 0.0);
  c.vm_b = Eigen::VectorXd::Zero(ns);
  c.vm_i4 = Eigen::VectorXd::Ones(ns);
  for (int i = 0; i < ns; ++i) {
    if (sys.vm_n[i] == 0) continue;
    const auto& a = sys.vm[i];
    V[i] = 41.84 * (0.1 * a[0] + 100.0 * a[1] / pb_s + (a[2] + 1e4 * a[3] / pb_s) / tk_s) - 1e5 * a[4] * w.q_born;
    if (sys.z[i] != 0.0 && (a[6] != 0.0 || a[7] != 0.0 || a[8] != 0.0)) {
      c.vm_b[i] = a[6] + a[7] / tk_s + a[8] * tk_s;
      c.vm_i4[i] = (sys.vm_n[i] < 10 || a[9] == 0.0) ? 1.0 : a[9];
    }
  }
  const double v_h2o = 18.016 / (w.density / 1e3);
  const double dp = P - kAtmosphere;
  // No pressure term for a database with LLNL_AQUEOUS_MODEL_PARAMETERS (llnl.dat): PHREEQC computes
  // no molar volumes there (its species have no -Vm), not even water's, so log K does not depend on
  // P; matching that is what equilibrium_llnl_50C.csv shows (tests/physics/test_chem_phreeqc.cpp).
  c.kappa = dp > 0 && sys.pressure_log_k ? 1e-6 * dp / (std::log(10.0) * kGasConstant * T) : 0.0;
  std::vector<double> lk(sys.reactions.size());
  for (std::size_t r = 0; r < sys.reactions.size(); ++r) {
    const DbReaction& R = sys.reactions[r];
    double l = R.log_k.at(T);
    if (dp > 0) {
      double dv = -R.solid_volume;
      for (const auto& [si, coef] : R.volume_terms) dv += coef * (si < 0 ? v_h2o : V[si]);
      l -= c.kappa * dv;
    }
    lk[r] = l;
  }
  c.log_k0.resize(ns);
  for (int i = 0; i < ns; ++i) {
    double s = 0.0;
    for (const auto& ref : sys.formation[i]) s += ref.coef * lk[ref.reaction];
    c.log_k0[i] = s;
  }
  const int np = static_cast<int>(sys.phase.size());
  c.phase_log_k0.resize(np);
  for (int p = 0; p < np; ++p) {
    double s = 0.0;
    for (const auto& ref : sys.phase_formation[p]) s += ref.coef * lk[ref.reaction];
    c.phase_log_k0[p] = s;
  }
}

void update_log_k(const ChemicalSystem& sys, double I, Conditions& c, bool phases) {
  const int ns = static_cast<int>(sys.species.size());
  c.ionic_strength = I;
  if (c.kappa == 0.0) {
    c.log_k = c.log_k0;
    c.phase_log_k = c.phase_log_k0;
    c.dlog_k = Eigen::VectorXd::Zero(ns);
    c.phase_dlog_k = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(sys.phase.size()));
    return;
  }
  Eigen::VectorXd& u = c.u;
  Eigen::VectorXd& du = c.du;
  u.setZero(ns);
  du.setZero(ns);
  const double s = std::sqrt(std::max(I, 1e-30));
  const double ln_i = std::log(std::max(I, 1e-30));
  const double av = c.water.dh_av, B = c.water.dh_b;
  for (int i : sys.vol_ionic) {
    const double z = sys.z[i];
    const double a0 = sys.vm[i][5];
    const double h = 0.5 * z * z * av;
    if (a0 < 1e-5) {
      u[i] = h * s;
      du[i] = h / (2.0 * s);
    } else {
      const double d = 1.0 + a0 * B * s;
      u[i] = h * s / d;
      du[i] = h / (2.0 * s * d * d);
    }
    if (c.vm_b[i] != 0.0) {
      const double i4 = c.vm_i4[i];
      if (i4 == 1.0) {
        u[i] += c.vm_b[i] * I;
        du[i] += c.vm_b[i];
      } else {
        const double p = std::exp(i4 * ln_i);  // I^i4
        u[i] += c.vm_b[i] * p;
        du[i] += c.vm_b[i] * i4 * p / std::max(I, 1e-30);
      }
    }
  }
  // log K = log K0 - kappa W u (W sparse: the species with ionic volume terms).
  c.log_k = c.log_k0;
  c.dlog_k.setZero(ns);
  for (const auto& [i, k, wik] : sys.vol_w_nz) {
    c.log_k[i] -= c.kappa * wik * u[k];
    c.dlog_k[i] -= c.kappa * wik * du[k];
  }
  if (!phases) return;
  c.phase_log_k = c.phase_log_k0;
  c.phase_dlog_k.setZero(static_cast<Eigen::Index>(sys.phase.size()));
  for (const auto& [p, k, wpk] : sys.phase_vol_w_nz) {
    c.phase_log_k[p] -= c.kappa * wpk * u[k];
    c.phase_dlog_k[p] -= c.kappa * wpk * du[k];
  }
}

void evaluate_conditions(const ChemicalSystem& sys, double T, double P, double I, Conditions& c) {
  evaluate_conditions(sys, T, P, c);
  update_log_k(sys, I, c, true);
}

}  // namespace rd::chem
