// reactdem analysis: the mechanism library. A mechanism is a named model extension with physical
// parameters, bounds, a doc line and its source; it acts on a baseline scenario through scenario
// keys (the `--set` syntax), so the extended scenario it writes validates and runs like any other.
//
//   surface_area_evolution  A = A0 (n/n0)^p              kinetics.minerals[i].area_model: grain, area_exponent
//   affinity_order          r ~ (1 - Omega^p)^q          rate.affinity {p, q}
//   carbonate_mechanism     exponent n_c on P_CO2        rate.pco2_exponent
//   co2_supply              closed <-> open to CO2(g)    system
//   inhibition              r / (1 + a_I / K_I)          rate.inhibition {species, log10_k}
//   transport_limitation    r / (1 + |r| / r_max)        rate.transport_limit {log10_max_rate}
//   activity_model          log10 gamma_CO2 += (b + b_T (T - 298.15 K)) I   chemistry.extra_salting_out
//   temperature_dependence  Ea -> Ea + dEa               rate.activation_energy_offset
//   co2_sulfate_interaction   Pitzer lambda(CO2, SO4-2) = a0 + a_T (T - 298.15 K)   chemistry.pitzer_lambda (solubility)
//   co2_potassium_interaction Pitzer lambda(CO2, K+) = a0 + a_T (T - 298.15 K)      chemistry.pitzer_lambda (solubility)
//   friction                mu of the grain contacts     dem.contact.friction              (triaxial data)
//   rolling_resistance      mu_r, rolling resistance     dem.contact.rolling_friction      (triaxial data)
//   cement_weakening        sigma_c, tau_c times w       dem.bond.tensile_strength, shear_strength (triaxial)
//   grain_dissolution       pore-filling grains shrink   prescribed.grain_mineral, grain_radius_rate   (alteration data)
//   size_selective_dissolution  rate ~ (r_ref/r0)^s      prescribed.grain_size_exponent               (alteration)
//   subcritical_bond_failure    Potyondy 2007 stress corrosion   prescribed.stress_corrosion.rate     (alteration)
// The alteration mechanisms act on prescribed dissolution (coupler/prescribed.hpp); their rates are
// fitted as the fraction of a radius lost over the baseline's alteration.duration T, so that one
// set of bounds serves a 40-s test and a 30-day experiment alike.
#pragma once
#include <string>
#include <vector>

namespace rd::analysis {

struct MechanismParameter {
  std::string name;   ///< "p", "log10_k", ...
  std::string unit;   ///< SI unit or "-"
  double lo = 0, hi = 0;
  double start = 0;   ///< the first start of the fit (the baseline value where there is one)
  std::string doc;
};

struct MechanismInfo {
  std::string id;
  std::string domain;  ///< "chemistry" or "mechanics"
  std::string doc;     ///< one line: what the model lacks or mis-states
  std::string source;  ///< the formula's source
  std::vector<MechanismParameter> parameters;
  std::vector<std::string> kinds;  ///< data kinds it can act on
};

/// Every registered mechanism (one source of truth for ids, parameters, bounds and docs).
const std::vector<MechanismInfo>& mechanism_library();
const MechanismInfo* find_mechanism(const std::string& id);
std::vector<std::string> mechanism_ids();
/// The mechanism that `id` extends ("" none): with its extra (last) parameters at their starts it
/// is that mechanism (co2_sulfate_interaction_curved extends co2_sulfate_interaction). A nested
/// extension is named only where it beats that one by more than
/// DiagnosisOptions::confounded_delta_bic (diagnosis.cpp).
std::string mechanism_extends(const std::string& id);

/// What a mechanism needs to know of the baseline scenario and the data to act on them.
struct ScenarioShape {
  std::vector<std::string> rate_paths;  ///< key path of every transition_state rate ("kinetics.minerals[0].rate")
  std::vector<bool> rate_has_pco2;      ///< that rate has a mechanism with a P_CO2 term
  std::vector<std::string> area_paths;  ///< key path of every mineral with a constant or grain area
  bool open_system = false;
  bool co2_saturated = false;
  std::string inhibitor = "Ca+2";       ///< species of the inhibition mechanism
  std::string salting_species = "CO2";  ///< species of the activity_model mechanism
  int temperatures = 1;                 ///< distinct temperatures in the data
  bool pitzer = false;                  ///< the baseline's activity model is Pitzer (pitzer.dat)
  std::vector<std::string> salts;       ///< salt columns of the data with a value > 0 ("kcl_molal", ...)
  // Mechanics (triaxial data):
  bool bonds_installed = false;         ///< the baseline installs bonds from dem.bond (cement_weakening acts on them)
  double tensile_strength = 0;          ///< Pa, the baseline's dem.bond.tensile_strength
  double shear_strength = 0;            ///< Pa, the baseline's dem.bond.shear_strength
  // Alteration data:
  bool prescribed = false;              ///< the baseline's chemistry is prescribed dissolution
  double duration = 0;                  ///< s, the baseline's alteration.duration
  std::string pore_filling_mineral;     ///< mineral of the sample's pore-filling grains ("" = none)
  bool grains_dissolve = false;         ///< the baseline shrinks or removes grains (prescribed.grain_*)
  bool grains_shrink = false;           ///< ... by a grain_radius_rate
  bool has_pco2_rates() const;
};

/// Why a mechanism cannot act on this scenario and data kind, or "" when it can.
std::string not_applicable(const MechanismInfo& m, const ScenarioShape& s, const std::string& kind);
/// The scenario overrides ("key.path=value") that switch the mechanism on with these parameters.
std::vector<std::string> mechanism_overrides(const MechanismInfo& m, const ScenarioShape& s,
                                             const std::vector<double>& params);

}  // namespace rd::analysis
