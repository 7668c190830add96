// reactdem chemistry: a brine from a recipe (molalities of the components), optionally saturated
// with a CO2 + H2O gas phase at a fixed total pressure and equilibrated with minerals.
//
// Gas saturation (as PHREEQC's GAS_PHASE -fixed_pressure with Peng-Robinson gases): the gas holds
// CO2(g) and H2O(g) at total pressure P; each gas i satisfies  log10(phi_i y_i P/atm) = SI_i  with
// the pressure-corrected log K of its dissolution reaction; y_H2O = f_H2O/(phi_H2O P) from the
// water activity; phi from Peng-Robinson (peng_robinson.hpp) at the mixture composition; iterated
// until y_H2O changes by less than 1e-12. The gas is a reservoir (its amount does not limit the
// solution); the solution's water mass follows from the H2O balance.
#pragma once
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "chem/speciation.hpp"

namespace rd::chem {

struct BrineRecipe {
  double temperature = 323.15;  ///< K
  double pressure = 1e7;        ///< Pa
  double water_kg = 1.0;        ///< kg of solvent water before equilibration
  std::vector<std::pair<std::string, double>> molalities;  ///< component -> mol/kg water ("Na", 1.0)
  bool co2_saturated = false;
  std::string co2_gas = "CO2(g)";
  std::string h2o_gas = "H2O(g)";
  bool water_vapour = true;     ///< include H2O(g) in the gas (Peng-Robinson mixture)
  double co2_fugacity_atm = -1; ///< if > 0: CO2 at this fugacity instead of the gas-phase equilibrium
  std::vector<std::string> equilibrate_with;  ///< minerals brought to SI = 0
  std::optional<double> ph;     ///< fixed pH instead of the charge balance (the charge is reported)
  /// CO2 solubility model: "phreeqc" (Peng-Robinson gas + pressure-corrected log K of CO2(g), as
  /// phreeqc.dat) or "duan_sun" (Duan & Sun 2003, duan_sun.hpp: the CO2 molality CO2 + 2 (CO2)2 is
  /// set to theirs by adjusting the CO2 fugacity; the rest of the speciation as in the database).
  std::string co2_model = "phreeqc";
};

struct Brine {
  SpeciationInput input;  ///< closed-system totals of the equilibrated brine (no constraints left)
  AqueousState state;
  double fugacity_co2_atm = 0, phi_co2 = 1, phi_h2o = 1, y_h2o = 0, p_co2_atm = 0;
  std::vector<std::pair<std::string, double>> mineral_dissolved;  ///< mol dissolved to reach SI = 0
  double co2_dissolved = 0;  ///< mol CO2 taken up from the gas
  double duan_sun_m_co2 = 0; ///< Duan & Sun's molality (co2_model duan_sun)
  bool ideal_gas = false;    ///< the database has no critical constants for the gases: phi = 1
  std::vector<std::string> warnings;  ///< a model used outside its stated validity (said in every output)
};


Brine make_brine(const ChemicalSystem& sys, const BrineRecipe& recipe);

/// The salts salt_ions() knows, with their ions: NaCl (Na + Cl), KCl (K + Cl), CaCl2 (Ca + 2 Cl),
/// MgCl2 (Mg + 2 Cl), Na2SO4 (2 Na + S, sulfate as the element S).
const std::vector<std::string>& salt_names();
/// The element molalities (mol/kg water) of a brine made of salts (formula -> mol/kg water),
/// summed per element in first-appearance order. An unknown salt throws InputError naming the known ones.
std::vector<std::pair<std::string, double>> salt_ions(const std::vector<std::pair<std::string, double>>& salts);

/// Warnings for an activity model used outside its stated range at this solution (each names the
/// model, the value, the range and its source); empty inside it. The ion-association models
/// (wateq, davies, bdot) are stated up to about seawater's ionic strength (0.7 mol/kg: Parkhurst &
/// Appelo 2013, "Aqueous Models"; Wolery 1992 for B-dot): warned above 1 mol/kg (1.01, so that a
/// 1 mol/kg NaCl brine with its CO2, I = 1.001, passes). Pitzer on
/// pitzer.dat: 0-200 C and 1-1000 atm (Appelo 2015, Appl. Geochem. 55:62, its title).
std::vector<std::string> activity_model_warnings(const ChemicalSystem& sys, const AqueousState& st);

}  // namespace rd::chem
