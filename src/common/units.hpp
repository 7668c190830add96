// reactdem: physical quantities at the input boundary. Inside the code everything is SI
// (m, kg, s, Pa, K, mol); a YAML value is either a plain number (taken as SI) or a string
// "<number> <unit>" converted here, once.
#pragma once
#include <optional>
#include <string>
#include <string_view>

namespace rd {

/// The physical dimension a configuration value must have.
enum class Dim {
  dimensionless,
  length,        // m
  time,          // s
  pressure,      // Pa (also stress, modulus)
  temperature,   // K
  density,       // kg/m^3
  velocity,      // m/s
  rate,          // 1/s (strain rate)
  mass,          // kg
  area,          // m^2
  angle,         // rad
  molar_energy,  // J/mol (activation energies)
  amount,        // mol
  specific_area, // m^2/kg
};

/// SI unit name of a dimension ("Pa", "m", ...).
std::string_view si_unit(Dim d);

/// Parses "6.9 MPa", "50 um", "50 degC", "2650 kg/m3" into SI. Returns nullopt and fills `why`
/// (listing the accepted units) when the text is not a number with a unit of dimension `d`.
std::optional<double> parse_quantity(std::string_view text, Dim d, std::string* why);

}  // namespace rd
