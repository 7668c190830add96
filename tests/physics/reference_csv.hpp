// The reference tables of tests/data/reference (PHREEQC results, measured data): comma-separated,
// '#' lines are comments, the first other line names the columns. One reader for the tests.
#pragma once
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace rd::test {

struct Csv {
  std::vector<std::string> cols;
  std::vector<std::vector<std::string>> rows;
  int col(const std::string& n) const {
    for (std::size_t i = 0; i < cols.size(); ++i)
      if (cols[i] == n) return static_cast<int>(i);
    return -1;
  }
  /// The number in row r, column n (a test failure and NaN when the column is missing).
  double num(std::size_t r, const std::string& n) const {
    const int c = col(n);
    if (c < 0) {
      ADD_FAILURE() << "no column " << n;
      return NAN;
    }
    return std::stod(rows[r][static_cast<std::size_t>(c)]);
  }
};

inline Csv read_csv(const std::string& f) {
  Csv c;
  std::ifstream in(f);
  EXPECT_TRUE(in.good()) << f;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> v;
    std::stringstream ss(line);
    for (std::string t; std::getline(ss, t, ',');) v.push_back(t);
    if (c.cols.empty()) c.cols = v;
    else c.rows.push_back(v);
  }
  return c;
}

}  // namespace rd::test
