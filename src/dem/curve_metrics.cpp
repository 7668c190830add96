#include "dem/curve_metrics.hpp"

#include <algorithm>
#include <cmath>

#include "common/error.hpp"

namespace rd::dem {
namespace {

/// Least-squares slope of y(x) over indices [a, b] (inclusive).
double slope(const std::vector<double>& x, const std::vector<double>& y, std::size_t a, std::size_t b) {
  const double n = static_cast<double>(b - a + 1);
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = a; i <= b; ++i) {
    sx += x[i];
    sy += y[i];
    sxx += x[i] * x[i];
    sxy += x[i] * y[i];
  }
  const double d = n * sxx - sx * sx;
  return d != 0.0 ? (n * sxy - sx * sy) / d : 0.0;
}

}  // namespace

CurveMetrics curve_metrics(const std::vector<double>& ea, const std::vector<double>& q,
                           const std::vector<double>& el, int smooth, double band) {
  CurveMetrics m;
  const std::size_t n = q.size();
  if (n < 3 || ea.size() != n || el.size() != n) throw ModelError("curve_metrics: need >= 3 samples of equal length");
  const std::size_t ip = static_cast<std::size_t>(std::max_element(q.begin(), q.end()) - q.begin());
  m.peak_q = q[ip];
  m.strain_at_peak = ea[ip];
  // E50 window on the pre-peak branch.
  std::size_t a = n, b = 0;
  for (std::size_t i = 0; i <= ip; ++i)
    if (q[i] >= 0.4 * m.peak_q && q[i] <= 0.6 * m.peak_q) {
      a = std::min(a, i);
      b = std::max(b, i);
    }
  if (a == n || b < a + 2) {
    std::size_t k = 0;
    while (k < ip && q[k + 1] < 0.5 * m.peak_q) ++k;
    a = k;
    b = std::min(ip, k + 1);
  }
  if (b > a) {
    m.young_modulus = slope(ea, q, a, b);
    m.poisson_ratio = -slope(ea, el, a, b);
  }
  // Residual stage.
  const std::size_t tail = std::max<std::size_t>(1, n / 10);
  double q_end = 0.0;
  for (std::size_t i = n - tail; i < n; ++i) q_end += q[i];
  q_end /= static_cast<double>(tail);
  if (ip + 2 >= n || m.peak_q - q_end < 0.05 * m.peak_q) return m;
  std::vector<double> qs(n);
  const int h = std::max(0, smooth / 2);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t lo = i >= static_cast<std::size_t>(h) ? i - static_cast<std::size_t>(h) : 0;
    const std::size_t hi = std::min(n - 1, i + static_cast<std::size_t>(h));
    double s = 0;
    for (std::size_t k = lo; k <= hi; ++k) s += q[k];
    qs[i] = s / static_cast<double>(hi - lo + 1);
  }
  const double tol = band * (m.peak_q - q_end);
  std::size_t ir = n - 1;
  for (std::size_t i = n; i-- > ip + 1;) {
    if (std::fabs(qs[i] - q_end) > tol) break;
    ir = i;
  }
  m.has_residual = true;
  m.residual_start_strain = ea[ir];
  double s = 0;
  for (std::size_t i = ir; i < n; ++i) s += q[i];
  m.residual_q = s / static_cast<double>(n - ir);
  const double de = ea[ir] - m.strain_at_peak;
  m.k_ac = de > 0 ? (m.residual_q - m.peak_q) / de : 0.0;
  m.bi_p1 = (m.peak_q - m.residual_q) / m.peak_q;
  const double kmpa = std::fabs(m.k_ac) / 1e6;
  m.bi_p2 = kmpa > 1.0 ? std::clamp(std::log10(kmpa) / 10.0, 0.0, 1.0) : 0.0;
  m.bi_p = m.bi_p1 * m.bi_p2;
  return m;
}

MohrCoulomb mohr_coulomb_fit(const std::vector<double>& s3, const std::vector<double>& q) {
  if (s3.size() < 2 || s3.size() != q.size()) throw ModelError("Mohr-Coulomb fit needs two or more confining stresses");
  std::vector<double> s1(s3.size());
  for (std::size_t i = 0; i < s3.size(); ++i) s1[i] = s3[i] + q[i];
  MohrCoulomb mc;
  mc.slope = slope(s3, s1, 0, s3.size() - 1);
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < s3.size(); ++i) {
    mx += s3[i];
    my += s1[i];
  }
  mx /= static_cast<double>(s3.size());
  my /= static_cast<double>(s3.size());
  mc.ucs = my - mc.slope * mx;
  const double sphi = (mc.slope - 1.0) / (mc.slope + 1.0);
  mc.friction_angle = std::asin(std::clamp(sphi, -1.0, 1.0));
  mc.cohesion = mc.ucs * (1.0 - sphi) / (2.0 * std::cos(mc.friction_angle));
  return mc;
}

}  // namespace rd::dem
