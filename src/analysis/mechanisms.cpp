#include "analysis/mechanisms.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "common/error.hpp"

namespace rd::analysis {

namespace {
const std::vector<std::string> kChemKinds = {"batch", "column"};
const std::vector<std::string> kMechKinds = {"triaxial"};
const std::vector<std::string> kAltKinds = {"alteration"};
const std::vector<MechanismInfo> kBaseLibrary = {
    {"surface_area_evolution", "chemistry",
     "the reactive surface shrinks (or not) with the amount dissolved other than the baseline's area model says",
     "A = A0 (n/n0)^p; p = 2/3 for shrinking spheres (Lasaga 1998, Kinetic Theory in the Earth Sciences, ch. 7)",
     {{"p", "-", 0.0, 3.0, 2.0 / 3.0, "exponent of the remaining-amount fraction"}},
     kChemKinds},
    {"affinity_order", "chemistry",
     "the rate slows towards equilibrium other than linearly in (1 - Omega)",
     "r ~ sign(1 - Omega^p) |1 - Omega^p|^q (Lasaga 1984; Palandri & Kharaka 2004, USGS OFR 2004-1068, eq. 8)",
     {{"p", "-", 0.05, 3.0, 1.0, "exponent on Omega"}, {"q", "-", 1.0, 5.0, 1.0, "exponent on the affinity term (>= 1: below 1 the rate is not Lipschitz at equilibrium and stiff beyond what a fit can afford)"}},
     kChemKinds},
    {"carbonate_mechanism", "chemistry",
     "the P_CO2-dependent (carbonate) term of the rate has another order in P_CO2",
     "k_c P_CO2^n_c (Palandri & Kharaka 2004, eq. 9, their Table 33 gives n_c = 1 for calcite)",
     {{"pco2_exponent", "-", 0.0, 2.0, 1.0, "order n_c of the carbonate mechanism in P_CO2 (fugacity, atm)"}},
     kChemKinds},
    {"co2_supply", "chemistry",
     "the experiment was open to (or closed from) a CO2 gas phase, unlike the baseline",
     "closed system (dissolved CO2 only) vs. open (CO2(g) at the saturation fugacity; PHREEQC GAS_PHASE)",
     {},
     kChemKinds},
    {"inhibition", "chemistry",
     "a dissolved product ion inhibits the dissolution (adsorption on the reacting sites)",
     "r / (1 + a_I / K_I), Langmuir adsorption inhibition (Lasaga 1998, Kinetic Theory in the Earth Sciences, "
     "sec. 7.8)",
     {{"log10_k", "-", -6.0, 0.0, -2.0, "log10 of the inhibition constant K_I (activity of the inhibitor)"}},
     kChemKinds},
    {"transport_limitation", "chemistry",
     "the flux away from the surface (a boundary layer) caps the dissolution rate",
     "r / (1 + |r| / r_max), surface reaction in series with transport (Rickard & Sjoeberg 1983, Am. J. Sci. "
     "283:815)",
     {{"log10_max_rate", "-", -12.0, 1.0, 1.0, "log10 of the transport flux capacity r_max (mol m-2 s-1)"}},
     kChemKinds},
    {"activity_model", "chemistry",
     "the activity of CO2(aq) at high ionic strength (salting-out) is mis-stated by the baseline's activity model",
     "extra Setschenow term log10 gamma = (b + b_T (T - 298.15 K)) I (Setschenow 1889; the T-dependent salting-out "
     "of Duan & Sun 2003, Chem. Geol. 193:257, in its simplest form)",
     {{"b", "kg/mol", -0.1, 0.3, 0.0, "salting-out coefficient at 25 C"},
      {"b_T", "kg/(mol K)", -2e-3, 2e-3, 0.0, "its temperature slope"}},
     {"batch", "column", "solubility"}},
    {"activity_model_pitzer", "chemistry",
     "the baseline's activity model itself is the wrong one for concentrated brines: the Pitzer model fits them",
     "the Pitzer model of PHREEQC's pitzer.dat in place of the baseline's (Harvie, Moller & Weare 1984, GCA "
     "48:723; Appelo 2015, Appl. Geochem. 55:62; src/chem/pitzer.hpp), no parameter fitted",
     {},
     {"solubility"}},
    {"temperature_dependence", "chemistry",
     "the rate constants' activation energies are mis-stated",
     "k(T) = k25 exp(-(Ea + dEa)/R (1/T - 1/298.15)) (Arrhenius; Palandri & Kharaka 2004, eq. 7)",
     {{"dEa", "J/mol", -4e4, 4e4, 0.0, "offset of every mechanism's activation energy"}},
     kChemKinds},
    // Mechanics (triaxial data). Appended after the chemistry ids so that their multi-start
    // seeds (seed * 1000003 + index) stay what they were.
    {"friction", "mechanics",
     "the grains' contact friction is mis-stated: sphere bonded-particle models give too low a friction angle and "
     "too linear an envelope at high confinement",
     "Coulomb limit |Ft| <= mu Fn of the contact law (Cundall & Strack 1979, Geotechnique 29:47); the weakness of "
     "sphere BPMs: Potyondy & Cundall 2004, IJRMMS 41:1329, sec. 5",
     // Bounds: the sliding friction of mineral grains lies in 0.1-1.0 (e.g. quartz 0.1-0.5 measured grain
     // on grain, Senetakis, Coop & Todisco 2013, Soils Found. 53:746; BPMs use up to 1); a larger
     // fitted value would stand for interlocking, which rolling_resistance states explicitly, so the
     // two stay distinct mechanisms.
     {{"mu", "-", 0.1, 1.0, 0.5, "grain-grain friction coefficient (dem.contact.friction)"}},
     kMechKinds},
    {"rolling_resistance", "mechanics",
     "the grains resist rolling (angular grains, interlocking) where the baseline's spheres roll freely",
     "elastic-plastic rolling resistance, |Mr| <= mu_r R* Fn (Ai, Chen, Rotter & Ooi 2011, Powder Technol. 206:269, "
     "model A), the usual remedy for the low friction angle of sphere packings",
     {{"mu_roll", "-", 0.0, 0.5, 0.05, "rolling-resistance coefficient (dem.contact.rolling_friction)"}},
     kMechKinds},
    {"cement_weakening", "mechanics",
     "the cement bonds are weaker than their geometry and the baseline's strengths say (flawed or altered cement)",
     "parallel-bond strengths sigma_c, tau_c -> w sigma_c, w tau_c (Potyondy & Cundall 2004, IJRMMS 41:1329, "
     "eq. 13-14: failure when the bond's peak stresses reach them)",
     {{"factor", "-", 0.2, 1.0, 0.8, "factor w on the bond tensile and shear strengths"}},
     kMechKinds},
    // Alteration data (appended: the earlier ids keep their multi-start seeds).
    {"grain_dissolution", "mechanics",
     "the pore-filling grains dissolve too (the baseline dissolves the cement only): the load they carried passes to "
     "the frame, which compacts further",
     "grains shrink at a uniform fraction of their initial radius per unit time, dr/dt = -f r0 / T (the seed paper's "
     "pore-filling calcite dissolution, Sun, Espinoza & Balhoff, sec. 3; coupler/prescribed.hpp)",
     // Bounds: up to 0.7 of the radius over the record; below 0.3 r0 a grain leaves the model
     // (alteration.grain_min_radius_fraction), beyond which the loss no longer changes anything.
     {{"radius_loss", "-", 0.0, 0.7, 0.2, "fraction f of its initial radius a grain loses over the record T"}},
     kAltKinds},
    {"size_selective_dissolution", "mechanics",
     "the small grains dissolve first (the baseline shrinks every grain by the same fraction)",
     "rate of a grain of initial radius r0 ~ (r_ref / r0)^s: s = 1 surface-reaction control (dr/dt = -k Vm, Lasaga "
     "1998, ch. 7), s = 2 diffusion control (dr/dt ~ 1/r, Levenspiel 1999, ch. 25)",
     {{"size_exponent", "-", 0.0, 3.0, 1.0, "exponent s on r_ref / r0 (0: the baseline's uniform fraction)"}},
     kAltKinds},
    {"subcritical_bond_failure", "mechanics",
     "loaded cement bonds fail in time under constant stress (stress corrosion), not only when the dissolution has "
     "thinned them to their strength",
     "parallel-bond stress corrosion dR/dt = -beta1 exp(beta2 sigma / sigma_c) for sigma >= sigma_a (Potyondy 2007, "
     "IJRMMS 44:677, eq. 2), beta1 = (10^x / T) R0 exp(-beta2), beta2 and sigma_a the baseline's "
     "(prescribed.stress_corrosion sensitivity, activation; default 5 and 0)",
     // Bounds: from a bond at its strength losing 1e-3 of its radius over the record (no visible
     // effect on the test box) to all of it (its load kept, it breaks long before; on the test
     // box 0 already breaks a third of the bonds and beyond it the sample collapses).
     {{"log10_loss", "-", -3.0, 0.0, -1.0, "log10 of the fraction of R0 a bond at its strength loses over the record T"}},
     kAltKinds},
};

/// The Pitzer neutral-ion mechanisms: lambda(CO2, ion) of pitzer.dat refitted with a temperature
/// slope, on solubility data in a brine of the ion's salt (one row per ion; the salt column is the
/// measured-data name, analysis/measured.cpp). `curved` adds PHREEQC's a1 (1/T - 1/Tr) term, so
/// that lambda can fall steeply above 25 C and flatten towards 150 C (or the reverse); `ternary`
/// refits the ternary zeta(CO2, cation, ion) with a slope beside it, which scales with
/// m(cation) m(ion) and so sets brines of one sulfate molality but different sodium apart.
enum class IonForm { linear, curved, ternary };
struct IonInteraction {
  const char* id;
  const char* ion;          ///< species, as in pitzer.dat
  const char* ion_name;     ///< for the doc line
  const char* salt_column;  ///< measured-data condition that holds the salt
  const char* salt;         ///< the salt, for the not-applicable reason
  double database_value;    ///< pitzer.dat's lambda(CO2, ion), kg/mol, at every T
  IonForm form = IonForm::linear;
  const char* cation = "";  ///< ternary: the cation of the zeta row
  double zeta_value = 0.0;  ///< ternary: pitzer.dat's zeta(CO2, cation, ion), kg^2/mol^2, at every T
};
const std::vector<IonInteraction> kIonInteractions = {
    {"co2_sulfate_interaction", "SO4-2", "sulfate", "na2so4_molal", "Na2SO4", 0.075},
    {"co2_potassium_interaction", "K+", "potassium", "kcl_molal", "KCl", 0.051},
    {"co2_sulfate_interaction_curved", "SO4-2", "sulfate", "na2so4_molal", "Na2SO4", 0.075, IonForm::curved},
    {"co2_sulfate_interaction_ternary", "SO4-2", "sulfate", "na2so4_molal", "Na2SO4", 0.075, IonForm::ternary, "Na+", -0.015},
};

const IonInteraction* ion_interaction(const std::string& id) {
  for (const auto& x : kIonInteractions)
    if (id == x.id) return &x;
  return nullptr;
}

// Appended after every other id, so that those keep their multi-start seeds. Bounds: the
// neutral-ion lambdas of pitzer.dat lie in -0.14-0.24 (B(OH)3 K+, Ca+2 H4SiO4), so -0.2-0.4 is
// generous; a slope of 3e-3 /K moves lambda by 0.375 over 25-150 C, more than any row of the file
// does (beyond it a 2 m sulfate brine would salt CO2 in or out by a factor of 4); a1 = 500 kg K/mol
// moves it by 0.50 over the same range (1/T falls by 9.9e-4 /K from 298 to 423 K), the same order;
// zeta within -0.1-0.1 kg^2/mol^2 (pitzer.dat's are at most 0.167) and a slope of 5e-4 move ln gamma_CO2
// by at most 0.5 and 0.31 in the data's brines (m(Na+) m(SO4-2) <= 5 mol^2/kg^2).
const std::vector<MechanismInfo> kLibrary = [] {
  std::vector<MechanismInfo> v = kBaseLibrary;
  for (const auto& x : kIonInteractions) {
    const bool curved = x.form == IonForm::curved, ternary = x.form == IonForm::ternary;
    MechanismInfo m{x.id, "chemistry",
                    fmt::format("the interaction of CO2(aq) with {} (its salting-out by {}) is mis-stated by the Pitzer "
                                "model, or lacks its temperature dependence{} (pitzer.dat's lambda(CO2, {}) = {} at every T{})",
                                x.ion_name, x.ion, curved ? ", curved in T" : (ternary ? ", with that of the ternary term" : ""),
                                x.ion, x.database_value,
                                ternary ? fmt::format(", zeta(CO2, {}, {}) = {}", x.cation, x.ion, x.zeta_value) : ""),
                    fmt::format("Pitzer neutral-ion term ln gamma_CO2 += 2 lambda m({}), lambda(T) = a0 + a_T (T - 298.15 K){}{} "
                                "(Harvie, Moller & Weare 1984, GCA 48:723, eq. 7; PHREEQC's -LAMDA and -ZETA temperature "
                                "function, thermo_db.hpp)",
                                x.ion, curved ? " + a1 (1/T - 1/298.15 K)" : "",
                                ternary ? fmt::format("; + zeta m({}) m({}), zeta(T) = z0 + z_T (T - 298.15 K)", x.cation, x.ion)
                                        : ""),
                    {{"a0", "kg/mol", -0.2, 0.4, x.database_value, fmt::format("lambda(CO2, {}) at 25 C", x.ion)},
                     {"a_T", "kg/(mol K)", -3e-3, 3e-3, 0.0, "its temperature slope"}},
                    {"solubility"}};
    if (curved) m.parameters.push_back({"a1", "kg K/mol", -500.0, 500.0, 0.0, "its 1/T term (PHREEQC's A1)"});
    if (ternary) {
      m.parameters.push_back({"z0", "kg^2/mol^2", -0.1, 0.1, x.zeta_value, fmt::format("zeta(CO2, {}, {}) at 25 C", x.cation, x.ion)});
      m.parameters.push_back({"z_T", "kg^2/(mol^2 K)", -5e-4, 5e-4, 0.0, "its temperature slope"});
    }
    v.push_back(std::move(m));
  }
  return v;
}();

/// A YAML flow value written at full precision.
std::string num(double v) { return fmt::format("{:.17g}", v); }
}  // namespace

const std::vector<MechanismInfo>& mechanism_library() { return kLibrary; }

const MechanismInfo* find_mechanism(const std::string& id) {
  for (const auto& m : kLibrary)
    if (m.id == id) return &m;
  return nullptr;
}

std::string mechanism_extends(const std::string& id) {
  const IonInteraction* x = ion_interaction(id);
  if (!x || x->form == IonForm::linear) return "";
  for (const auto& y : kIonInteractions)
    if (y.form == IonForm::linear && std::string(y.ion) == x->ion) return y.id;
  return "";
}

std::vector<std::string> mechanism_ids() {
  std::vector<std::string> v;
  for (const auto& m : kLibrary) v.push_back(m.id);
  return v;
}

bool ScenarioShape::has_pco2_rates() const {
  for (bool b : rate_has_pco2)
    if (b) return true;
  return false;
}

std::string not_applicable(const MechanismInfo& m, const ScenarioShape& s, const std::string& kind) {
  bool kind_ok = false;
  for (const auto& k : m.kinds) kind_ok = kind_ok || k == kind;
  if (!kind_ok) return fmt::format("acts on {} data, not {}", fmt::join(m.kinds, "/"), kind);
  const std::string& id = m.id;
  if (kind == "alteration") {
    if (!s.prescribed)
      return "the alteration mechanisms act on prescribed dissolution (chemistry.mode: prescribed); the baseline "
             "computes its chemistry";
    if (id == "grain_dissolution" && s.grains_dissolve)
      return "the baseline dissolves its grains already (size_selective_dissolution changes how)";
    if (id == "grain_dissolution" && s.pore_filling_mineral.empty())
      return "the baseline's sample has no pore-filling grains (sample.calcite_grain_fraction)";
    if (id == "size_selective_dissolution" && !s.grains_shrink)
      return "the baseline shrinks no grains (prescribed.grain_radius_rate with grain_mineral)";
    if (id == "subcritical_bond_failure" && !s.bonds_installed)
      return "the baseline's sample has no bonds installed from dem.bond";
    return "";
  }
  if (m.domain == "mechanics") {
    if (id == "cement_weakening" && !s.bonds_installed)
      return "the baseline installs no bonds from dem.bond (no dem.bond.lambda, or bonds read from the sample file: "
             "give sample.bonds: install)";
    return "";
  }
  if (const IonInteraction* x = ion_interaction(id)) {
    if (!s.pitzer) return "the baseline's activity model is not Pitzer (chemistry.database: pitzer.dat)";
    if (std::find(s.salts.begin(), s.salts.end(), x->salt_column) == s.salts.end())
      return fmt::format("the data hold no {} brine (column {})", x->salt, x->salt_column);
    return "";
  }
  if (kind != "solubility" && id != "co2_supply" && id != "activity_model" && s.rate_paths.empty())
    return "the baseline has no transition_state rate to change";
  if (id == "surface_area_evolution" && s.area_paths.empty())
    return "no kinetic mineral has a constant or grain area model";
  if (id == "carbonate_mechanism" && !s.has_pco2_rates()) return "no rate of the baseline has a P_CO2 term";
  if (id == "co2_supply" && kind == "column")
    return "a column's cells hold no gas phase: its CO2 comes with the inlet brine";
  if (id == "co2_supply" && !s.co2_saturated) return "the baseline brine is not CO2-saturated (no gas to open to)";
  if (id == "temperature_dependence" && s.temperatures < 2)
    return "the data hold one temperature: an activation energy cannot be told from a rate constant";
  return "";
}

std::vector<std::string> mechanism_overrides(const MechanismInfo& m, const ScenarioShape& s,
                                             const std::vector<double>& x) {
  if (x.size() != m.parameters.size())
    throw ModelError(fmt::format("mechanism {}: {} parameters given, {} expected", m.id, x.size(), m.parameters.size()));
  std::vector<std::string> o;
  const std::string& id = m.id;
  if (id == "surface_area_evolution") {
    for (const auto& p : s.area_paths) {
      o.push_back(p + ".area_model=grain");
      o.push_back(p + ".area_exponent=" + num(x[0]));
    }
  } else if (id == "affinity_order") {
    for (const auto& p : s.rate_paths) o.push_back(fmt::format("{}.affinity={{p: {}, q: {}}}", p, num(x[0]), num(x[1])));
  } else if (id == "carbonate_mechanism") {
    for (std::size_t i = 0; i < s.rate_paths.size(); ++i)
      if (s.rate_has_pco2[i]) o.push_back(s.rate_paths[i] + ".pco2_exponent=" + num(x[0]));
  } else if (id == "co2_supply") {
    o.push_back(std::string("system=") + (s.open_system ? "closed" : "open"));
  } else if (id == "inhibition") {
    for (const auto& p : s.rate_paths)
      o.push_back(fmt::format("{}.inhibition={{species: {}, log10_k: {}}}", p, s.inhibitor, num(x[0])));
  } else if (id == "transport_limitation") {
    for (const auto& p : s.rate_paths) o.push_back(fmt::format("{}.transport_limit={{log10_max_rate: {}}}", p, num(x[0])));
  } else if (id == "activity_model") {
    o.push_back(fmt::format("chemistry.extra_salting_out={{{}: {{b: {}, b_T: {}}}}}", s.salting_species, num(x[0]),
                            num(x[1])));
  } else if (id == "activity_model_pitzer") {
    o.push_back("chemistry.database=pitzer.dat");  // data/pitzer.dat, shipped with the program
    o.push_back("chemistry.activity_model=database");
  } else if (const IonInteraction* ion = ion_interaction(id)) {
    const std::string a1 = ion->form == IonForm::curved ? ", a1: " + num(x[2]) : "";
    o.push_back(fmt::format("chemistry.pitzer_lambda={{CO2: {{{}: {{a0: {}, a_T: {}{}}}}}}}", ion->ion, num(x[0]),
                            num(x[1]), a1));
    if (ion->form == IonForm::ternary)
      o.push_back(fmt::format("chemistry.pitzer_zeta={{CO2: {{{}: {{{}: {{a0: {}, a_T: {}}}}}}}}}", ion->cation, ion->ion,
                              num(x[2]), num(x[3])));
  } else if (id == "temperature_dependence") {
    for (const auto& p : s.rate_paths) o.push_back(fmt::format("{}.activation_energy_offset={} J/mol", p, num(x[0])));
  } else if (id == "friction") {
    o.push_back("dem.contact.friction=" + num(x[0]));
  } else if (id == "rolling_resistance") {
    o.push_back("dem.contact.rolling_friction=" + num(x[0]));
  } else if (id == "cement_weakening") {
    o.push_back("dem.bond.tensile_strength=" + num(x[0] * s.tensile_strength) + " Pa");
    o.push_back("dem.bond.shear_strength=" + num(x[0] * s.shear_strength) + " Pa");
  } else if (id == "grain_dissolution") {
    o.push_back("prescribed.grain_mineral=" + s.pore_filling_mineral);
    o.push_back("prescribed.grain_radius_rate=" + num(x[0] / s.duration) + " /s");
  } else if (id == "size_selective_dissolution") {
    o.push_back("prescribed.grain_size_exponent=" + num(x[0]));
  } else if (id == "subcritical_bond_failure") {
    o.push_back("prescribed.stress_corrosion.rate=" + num(std::pow(10.0, x[0]) / s.duration) + " /s");
  } else {
    throw ModelError("mechanism " + id + ": no scenario keys registered");
  }
  return o;
}

}  // namespace rd::analysis
