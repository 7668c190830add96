#include "analysis/statistics.hpp"

#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/students_t.hpp>
#include <cmath>

namespace rd::analysis {

double mean(const std::vector<double>& v) {
  if (v.empty()) return 0.0;
  double s = 0.0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

double rms(const std::vector<double>& v) {
  if (v.empty()) return 0.0;
  double s = 0.0;
  for (double x : v) s += x * x;
  return std::sqrt(s / static_cast<double>(v.size()));
}

LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y) {
  LineFit f;
  f.n = static_cast<int>(x.size());
  const double mx = mean(x), my = mean(y);
  double sxx = 0.0, sxy = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxx += (x[i] - mx) * (x[i] - mx);
    sxy += (x[i] - mx) * (y[i] - my);
  }
  // x that does not vary (to round-off of its magnitude) has no slope.
  if (f.n < 3 || !(sxx > 1e-24 * (mx * mx + 1e-300) * f.n)) {
    f.intercept = my;
    return f;
  }
  f.slope = sxy / sxx;
  f.intercept = my - f.slope * mx;
  double sse = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double e = y[i] - f.intercept - f.slope * x[i];
    sse += e * e;
  }
  const double dof = f.n - 2;
  f.slope_se = std::sqrt(sse / dof / sxx);
  if (f.slope_se == 0.0) {
    f.p_value = f.slope == 0.0 ? 1.0 : 0.0;
    return f;
  }
  const boost::math::students_t t(dof);
  f.p_value = 2.0 * boost::math::cdf(boost::math::complement(t, std::abs(f.slope / f.slope_se)));
  return f;
}

RunsTest runs_test(const std::vector<double>& r) {
  RunsTest t;
  int last = 0;
  for (double x : r) {
    const int s = x > 0 ? 1 : x < 0 ? -1 : 0;
    if (s == 0) continue;
    (s > 0 ? t.positive : t.negative)++;
    if (s != last) ++t.runs;
    last = s;
  }
  const double np = t.positive, nn = t.negative, n = np + nn;
  if (t.positive == 0 || t.negative == 0 || n < 3) return t;
  t.expected = 1.0 + 2.0 * np * nn / n;
  const double var = 2.0 * np * nn * (2.0 * np * nn - n) / (n * n * (n - 1.0));
  if (!(var > 0.0)) return t;
  t.z = (t.runs - t.expected) / std::sqrt(var);
  const boost::math::normal z01;
  t.p_value = 2.0 * boost::math::cdf(boost::math::complement(z01, std::abs(t.z)));
  return t;
}

double bic(double chi2, int k, int n) { return chi2 + k * std::log(static_cast<double>(std::max(n, 1))); }

}  // namespace rd::analysis
