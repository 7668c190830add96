// reactdem analysis: measured data files. A measured file is CSV with `# key: value` metadata lines
// (kind, source, and conditions that hold for the whole file, e.g. `# temperature_K: 323.15`), a
// header whose names are reactdem's own output columns (SI units in the name), and optional
// `sigma_<column>` standard uncertainties. Every error names the file, the line and the column.
#pragma once
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace rd::analysis {

/// What a measured column is: a condition of the experiment, an observable reactdem predicts, or
/// the time axis.
enum class ColumnRole { kCondition, kObservable, kTime };

/// One column name reactdem knows (the single list of them: measured_columns()).
struct ColumnSpec {
  const char* name;      ///< e.g. "co2_molality"
  const char* unit;      ///< SI unit, e.g. "mol/kg"
  ColumnRole role;
  double lo, hi;         ///< physically valid range of the values (SI)
  bool relative;         ///< residuals compared as relative deviations (positive, spans decades)
  const char* doc;       ///< one line for the docs and the report
  const char* salt = nullptr;  ///< a condition that is a salt's molality: the salt (chem::salt_names), e.g. "KCl"
};

/// The known columns (conditions, observables, time). `sigma_<name>` is accepted for every observable.
const std::vector<ColumnSpec>& measured_columns();
/// The names of the condition columns, in measured_columns()' order.
const std::vector<std::string>& condition_names();
/// The spec of a column name, or null.
const ColumnSpec* find_column(const std::string& name);
/// Every data kind a study may name (whether or not the diagnosis drives it yet).
const std::vector<std::string>& measured_kinds();

struct MeasuredData {
  std::string file;
  std::string kind;                                           ///< "batch", "solubility", ...
  std::vector<std::pair<std::string, std::string>> metadata;  ///< every `# key: value`, file order
  std::map<std::string, double> constants;  ///< metadata keys that are known condition columns (SI)
  std::vector<std::string> columns;         ///< header names (sigma columns included)
  std::vector<std::vector<double>> values;  ///< values[column][row]
  std::vector<int> lines;                   ///< file line of every row (1-based)

  std::size_t rows() const { return lines.size(); }
  int column(const std::string& name) const;  ///< -1 if absent
  bool has(const std::string& name) const { return column(name) >= 0 || constants.count(name) > 0; }
  /// The value of a condition at a row: the column if present, else the file's constant.
  std::optional<double> condition(const std::string& name, std::size_t row) const;
  std::string source() const;  ///< the `source:` metadata, or ""
};

/// Reads and validates a measured file. `kind` (from the study) must agree with `# kind:` when
/// both are given. InputError "<file>:<line>: column '<name>': ..." for unknown or duplicate
/// columns (with a "did you mean"), a column without its unit, an empty or non-numeric value, NaN,
/// a value outside the column's range, a sigma <= 0, a sigma column without its observable, rows
/// of another length, a file without rows.
MeasuredData read_measured(const std::string& file, const std::string& kind = "");

}  // namespace rd::analysis
