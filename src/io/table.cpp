#include "io/table.hpp"

#include <fmt/format.h>

#include "common/error.hpp"
#include "common/text.hpp"

namespace rd::io {

void Table::append(const std::vector<double>& row) {
  if (row.size() != columns.size())
    throw IoError(fmt::format("table row has {} values for {} columns", row.size(), columns.size()));
  for (std::size_t c = 0; c < row.size(); ++c) data[c].push_back(row[c]);
}

const std::vector<double>& Table::column(const std::string& name) const {
  for (std::size_t c = 0; c < columns.size(); ++c)
    if (columns[c] == name) return data[c];
  throw IoError(fmt::format("no column '{}'{}; columns: {}", name, did_you_mean(name, columns), join(columns)));
}

std::string unit_of_column(const std::string& name) {
  static const std::vector<std::pair<std::string, std::string>> suffixes = {
      {"_mol_s", "mol/s"}, {"_m_s", "m/s"}, {"_molal", "mol/kg"}, {"_Pa", "Pa"}, {"_s", "s"}, {"_J", "J"},
      {"_m2", "m2"}, {"_m3", "m3"}, {"_mol", "mol"}, {"_atm", "atm"}, {"_kg", "kg"}, {"_K", "K"}, {"_m", "m"}};
  for (const auto& [suffix, unit] : suffixes)
    if (name.size() > suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0) return unit;
  return "-";
}

bool is_count_column(const std::string& name) {
  return name == "step" || name == "steps" || name == "relax_steps" || name == "grains_removed" ||
         name.rfind("bonds_", 0) == 0;
}

std::string to_csv(const Table& t) {
  for (const auto& c : t.data)
    if (c.size() != t.rows()) throw IoError("a table whose columns differ in length cannot be written as CSV");
  std::string out = join(t.columns, ",") + "\n";
  for (std::size_t r = 0; r < t.rows(); ++r) {
    for (std::size_t c = 0; c < t.columns.size(); ++c) {
      if (c) out += ',';
      out += fmt::format("{:.17g}", t.data[c][r]);
    }
    out += '\n';
  }
  return out;
}

}  // namespace rd::io
