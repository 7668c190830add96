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

/// CSV text with a header row, values at full double precision (17 significant digits).
std::string to_csv(const Table& t);

}  // namespace rd::io
