// reactdem chemistry: mineral rate laws, each a named, registered model.
//
// "transition_state" (Lasaga 1984; Palandri & Kharaka 2004, USGS OFR 2004-1068, eq. 8-10):
//   r = sum_mech k_mech(T) prod_s a_s^n_s [P_CO2^n_c] * sign(1 - Omega^p) |1 - Omega^p|^q   (mol m-2 s-1)
//   k(T) = k25 exp(-Ea/R (1/T - 1/298.15)); Omega = IAP/K of the mineral's phase; affinity "none"
//   drops the last factor (irreversible mechanisms, e.g. reductive dissolution far from its
//   equilibrium). P_CO2 in the carbonate mechanism is an explicit option:
//     fugacity_atm:          f_CO2 = a(CO2)/K(CO2(g)) in atm (what PHREEQC's SR("CO2(g)") gives)
//     partial_pressure_bar:  f_CO2/phi_CO2 in bar, phi_CO2 from Peng-Robinson at saturation.
//   Presets with the Palandri & Kharaka parameters (../shared/reference/published.md, their Tables 31
//   and 33): palandri_kharaka_calcite, _dolomite_disordered, _dolomite_ordered, _hematite, _goethite.
// "pwp" (Plummer, Wigley & Parkhurst 1978, Am. J. Sci. 278:179, eq. 5 with their k1..k3; in the form
//   of PHREEQC's RATES "Calcite", Parkhurst & Appelo 2013):
//   r = (k1 a_H+ + k2 a_CO2 + k3 a_H2O)(1 - Omega^(2/3))   with k in mmol cm-2 s-1 (x 10 -> mol m-2 s-1)
//   log k1 = 0.198 - 444/T, log k2 = 2.84 - 2177/T,
//   log k3 = -5.86 - 317/T (T <= 298.15 K) or -1.10 - 1737/T (T > 298.15 K).
#pragma once
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "chem/speciation.hpp"
#include "common/config.hpp"

namespace rd::chem {

/// What a rate law may read of the solution.
struct RateInput {
  const ChemicalSystem* sys = nullptr;
  const AqueousState* state = nullptr;
  double temperature = 298.15;  ///< K
  double log10_omega = 0;       ///< SI of the mineral's phase
  double f_co2_atm = 0;         ///< CO2 fugacity (atm) = a(CO2)/K(CO2(g))
  double phi_co2 = 1;           ///< fugacity coefficient for the partial-pressure convention
};

class RateLaw {
 public:
  virtual ~RateLaw() = default;
  virtual std::string model() const = 0;
  /// Specific rate (mol m-2 s-1), > 0 for dissolution.
  virtual double specific_rate(const RateInput& in) const = 0;
};

enum class PCO2Convention { kFugacityAtm, kPartialPressureBar };

struct Mechanism {
  std::string name;
  double log10_k25 = 0;          ///< log10 of k at 25 C (mol m-2 s-1)
  double activation_energy = 0;  ///< J/mol
  std::vector<std::pair<int, double>> activities;  ///< (species index, exponent)
  double pco2_exponent = 0;      ///< exponent on P_CO2 (0: not in this mechanism)
  bool water_activity = false;
  double k(double T) const;      ///< mol m-2 s-1 at T (K)
};

/// Optional factors on a transition-state rate, each the scenario key of one model extension of the
/// diagnosis (src/analysis/mechanisms):
///   activation_energy_offset dEa: every k_mech(T) uses Ea + dEa (J/mol);
///   pco2_exponent: replaces n_c of every mechanism with a P_CO2 term (NaN: keep the preset's);
///   inhibition (Langmuir adsorption inhibition, Lasaga 1998 "Kinetic theory in the Earth
///     sciences" sec. 7.8): r / (1 + (a_s / K_I)^n) with a_s the activity of `species`;
///   transport_limit (mixed kinetics, surface reaction in series with a boundary-layer flux
///     capacity r_max; Rickard & Sjoeberg 1983, Am. J. Sci. 283:815): r / (1 + |r| / r_max).
struct RateModifiers {
  double activation_energy_offset = 0.0;                      ///< J/mol
  double pco2_exponent = std::numeric_limits<double>::quiet_NaN();  ///< dimensionless
  int inhibitor = -1;                                         ///< species index (-1: no inhibition)
  double log10_inhibition_k = 0.0;                            ///< log10 K_I (activity)
  double inhibition_order = 1.0;                              ///< n
  double max_rate = 0.0;                                      ///< r_max, mol m-2 s-1 (0: no limit)
};

class TransitionStateRate final : public RateLaw {
 public:
  std::vector<Mechanism> mechanisms;
  double p = 1.0, q = 1.0;
  bool affinity = true;
  PCO2Convention pco2 = PCO2Convention::kFugacityAtm;
  RateModifiers mod;
  std::string model() const override { return "transition_state"; }
  double specific_rate(const RateInput& in) const override;
  double mechanism_rate(const Mechanism& m, const RateInput& in) const;  ///< without the affinity factor
};

class PwpRate final : public RateLaw {
 public:
  int co2 = -1;  ///< species index of CO2 (H2CO3*)
  std::string model() const override { return "pwp"; }
  double specific_rate(const RateInput& in) const override;
  static double k1(double T), k2(double T), k3(double T);  ///< mmol cm-2 s-1
};

/// The registered rate-law models.
std::vector<std::string> rate_models();
/// Reads `rate:` of a kinetic reaction: model, preset, mechanisms, affinity, pco2. Errors name the key.
std::unique_ptr<RateLaw> make_rate_law(ConfigNode node, const ChemicalSystem& sys);
/// The Palandri & Kharaka (2004) preset of a mineral ("calcite", "hematite", ...), for tests and CLI.
std::unique_ptr<TransitionStateRate> palandri_kharaka(const std::string& mineral);
std::vector<std::string> palandri_kharaka_minerals();

}  // namespace rd::chem
