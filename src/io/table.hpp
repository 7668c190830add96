// reactdem: a time-history table (named double columns, appended row by row), and its CSV form.
#pragma once
#include <string>
#include <vector>

namespace rd::io {

/// Column-major table of doubles; every column has a name with its unit ("time_s").
struct Table {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> data;  // data[c][row]

  explicit Table(std::vector<std::string> cols = {}) : columns(std::move(cols)), data(columns.size()) {}
  std::size_t rows() const { return data.empty() ? 0 : data[0].size(); }
  /// Appends one row; `row.size()` must equal the number of columns.
  void append(const std::vector<double>& row);
  /// Column by name; throws IoError listing the columns when absent.
  const std::vector<double>& column(const std::string& name) const;
};

/// The unit of a column from its name's suffix, the project's naming rule ("t_s" s,
/// "axial_stress_Pa" Pa, "Ca_molal" mol/kg, "rate_Calcite_mol_s" mol/s, "permeability_m2" m2,
/// "kinetic_energy_J" J, "fCO2_atm" atm, "water_kg" kg); "-" for a dimensionless column.
std::string unit_of_column(const std::string& name);
/// A column of counts ("step", "relax_steps", "bonds_*", "grains_removed"), stored as integers.
bool is_count_column(const std::string& name);

/// CSV text with a header row, values at full double precision (17 significant digits).
std::string to_csv(const Table& t);

}  // namespace rd::io
