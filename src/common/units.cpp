#include "common/units.hpp"
#include "common/constants.hpp"

#include <fmt/format.h>

#include <array>
#include <charconv>
#include <cmath>
#include <vector>

#include "common/text.hpp"

namespace rd {
namespace {

struct UnitDef {
  std::string_view name;
  Dim dim;
  double scale;   // SI = scale * value + offset
  double offset;
};

// Conversion factors: exact SI definitions (BIPM SI brochure, 9th ed.); psi = 6894.757293168 Pa,
// atm = 101325 Pa, bar = 1e5 Pa (exact by definition).
constexpr UnitDef kUnits[] = {
    {"m", Dim::length, 1.0, 0.0},          {"cm", Dim::length, 1e-2, 0.0},
    {"mm", Dim::length, 1e-3, 0.0},        {"um", Dim::length, 1e-6, 0.0},
    {"µm", Dim::length, 1e-6, 0.0},        {"nm", Dim::length, 1e-9, 0.0},
    {"s", Dim::time, 1.0, 0.0},            {"ms", Dim::time, 1e-3, 0.0},
    {"us", Dim::time, 1e-6, 0.0},          {"ns", Dim::time, 1e-9, 0.0},
    {"min", Dim::time, 60.0, 0.0},         {"h", Dim::time, 3600.0, 0.0},
    {"d", Dim::time, 86400.0, 0.0},        {"Pa", Dim::pressure, 1.0, 0.0},
    {"kPa", Dim::pressure, 1e3, 0.0},      {"MPa", Dim::pressure, 1e6, 0.0},
    {"GPa", Dim::pressure, 1e9, 0.0},      {"bar", Dim::pressure, 1e5, 0.0},
    {"atm", Dim::pressure, 101325.0, 0.0}, {"psi", Dim::pressure, 6894.757293168, 0.0},
    {"K", Dim::temperature, 1.0, 0.0},     {"degC", Dim::temperature, 1.0, 273.15},
    {"C", Dim::temperature, 1.0, 273.15},  {"kg/m3", Dim::density, 1.0, 0.0},
    {"kg/m^3", Dim::density, 1.0, 0.0},    {"g/cm3", Dim::density, 1e3, 0.0},
    {"m/s", Dim::velocity, 1.0, 0.0},      {"mm/s", Dim::velocity, 1e-3, 0.0},
    {"um/s", Dim::velocity, 1e-6, 0.0},    {"1/s", Dim::rate, 1.0, 0.0},
    {"/s", Dim::rate, 1.0, 0.0},           {"kg", Dim::mass, 1.0, 0.0},
    {"g", Dim::mass, 1e-3, 0.0},           {"m2", Dim::area, 1.0, 0.0},
    {"m^2", Dim::area, 1.0, 0.0},          {"cm2", Dim::area, 1e-4, 0.0},
    {"rad", Dim::angle, 1.0, 0.0},         {"deg", Dim::angle, kPi / 180.0, 0.0},
    {"%", Dim::dimensionless, 1e-2, 0.0},  {"-", Dim::dimensionless, 1.0, 0.0},
    {"J/mol", Dim::molar_energy, 1.0, 0.0}, {"kJ/mol", Dim::molar_energy, 1e3, 0.0},
    {"kcal/mol", Dim::molar_energy, 4184.0, 0.0}, {"mol", Dim::amount, 1.0, 0.0},
    {"mmol", Dim::amount, 1e-3, 0.0},      {"umol", Dim::amount, 1e-6, 0.0},
    {"m2/g", Dim::specific_area, 1e3, 0.0}, {"m2/kg", Dim::specific_area, 1.0, 0.0},
    {"cm2/g", Dim::specific_area, 0.1, 0.0},
};

}  // namespace

std::string_view si_unit(Dim d) {
  switch (d) {
    case Dim::dimensionless: return "-";
    case Dim::length: return "m";
    case Dim::time: return "s";
    case Dim::pressure: return "Pa";
    case Dim::temperature: return "K";
    case Dim::density: return "kg/m3";
    case Dim::velocity: return "m/s";
    case Dim::rate: return "1/s";
    case Dim::mass: return "kg";
    case Dim::area: return "m2";
    case Dim::angle: return "rad";
    case Dim::molar_energy: return "J/mol";
    case Dim::amount: return "mol";
    case Dim::specific_area: return "m2/kg";
  }
  return "?";
}

std::optional<double> parse_quantity(std::string_view text, Dim d, std::string* why) {
  const std::string trimmed = trim(text);
  const std::string_view s = trimmed;
  double value = 0.0;
  const auto res = std::from_chars(s.data(), s.data() + s.size(), value);
  std::vector<std::string> accepted;
  for (const auto& u : kUnits)
    if (u.dim == d) accepted.emplace_back(u.name);
  if (res.ec != std::errc{} || !std::isfinite(value)) {
    if (why) *why = "a number, optionally followed by a unit (" + join(accepted) + ")";
    return std::nullopt;
  }
  const std::string unit = trim(std::string_view(res.ptr, static_cast<std::size_t>(s.data() + s.size() - res.ptr)));
  if (unit.empty()) return value;
  for (const auto& u : kUnits) {
    if (u.name == unit) {
      if (u.dim != d) break;
      // The finite check again after scaling: 1e308 GPa is finite as written and inf in Pa.
      const double si = value * u.scale + u.offset;
      if (!std::isfinite(si)) {
        if (why) *why = fmt::format("a value that is finite in SI units ({} overflows)", trimmed);
        return std::nullopt;
      }
      return si;
    }
  }
  if (why) {
    *why = accepted.empty() ? std::string("a plain number (this value has no unit)")
                            : "a unit of " + std::string(si_unit(d)) + ": one of " + join(accepted) +
                                  did_you_mean(unit, accepted);
  }
  return std::nullopt;
}

}  // namespace rd
