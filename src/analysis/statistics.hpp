// reactdem analysis: residual statistics of a model against measurements.
//   Least-squares line y = a + b x with the slope's standard error and its two-sided p-value from
//   Student's t with n - 2 degrees of freedom (e.g. Draper & Smith 1998, Applied Regression
//   Analysis, ch. 1 and 3).
//   Wald-Wolfowitz runs test on the signs of ordered residuals (Wald & Wolfowitz 1940, Ann. Math.
//   Stat. 11:147): runs R against E[R] = 1 + 2 n+ n- / n, Var[R] = 2 n+ n- (2 n+ n- - n) / (n^2 (n - 1)),
//   z = (R - E[R]) / sqrt(Var), two-sided normal p-value. Too few runs: the residuals are
//   systematic (a lag, a curvature, a missing term), not noise.
//   BIC = chi2 + k ln n for Gaussian errors of known sigma (Schwarz 1978, Ann. Stat. 6:461); a
//   difference of 10 or more is "very strong" evidence (Kass & Raftery 1995, JASA 90:773, sec. 3.2).
#pragma once
#include <string>
#include <vector>

namespace rd::analysis {

struct LineFit {
  double intercept = 0, slope = 0;
  double slope_se = 0;   ///< standard error of the slope
  double p_value = 1;    ///< two-sided, H0: slope = 0 (1 when n < 3 or x does not vary)
  int n = 0;
};
LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y);

struct RunsTest {
  int runs = 0, positive = 0, negative = 0;
  double expected = 0, z = 0;
  double p_value = 1;    ///< two-sided (1 when one sign is absent)
};
/// The runs test of the signs of `residuals` in the given order (zeros are skipped).
RunsTest runs_test(const std::vector<double>& residuals);

/// BIC of a fit with chi-square `chi2`, k free parameters and n points.
double bic(double chi2, int k, int n);

/// Mean and root-mean-square of a sample.
double mean(const std::vector<double>& v);
double rms(const std::vector<double>& v);

}  // namespace rd::analysis
