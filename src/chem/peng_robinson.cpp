#include "chem/peng_robinson.hpp"
#include "common/constants.hpp"

#include <algorithm>
#include <cmath>

namespace rd::chem {

namespace {

// Largest real root of Z^3 + c2 Z^2 + c1 Z + c0 = 0 (Cardano / trigonometric form), polished by Newton.
double largest_root(double c2, double c1, double c0) {
  const double p = c1 - c2 * c2 / 3.0;
  const double q = 2.0 * c2 * c2 * c2 / 27.0 - c2 * c1 / 3.0 + c0;
  const double disc = q * q / 4.0 + p * p * p / 27.0;
  double t;
  if (disc >= 0) {
    const double s = std::sqrt(disc);
    t = std::cbrt(-q / 2.0 + s) + std::cbrt(-q / 2.0 - s);
  } else {
    const double r = std::sqrt(-p / 3.0);
    const double phi = std::acos(std::clamp(-q / (2.0 * r * r * r), -1.0, 1.0));
    t = 2.0 * r * std::cos(phi / 3.0);  // the largest of the three
  }
  double z = t - c2 / 3.0;
  for (int i = 0; i < 3; ++i) {
    const double f = ((z + c2) * z + c1) * z + c0, d = (3.0 * z + 2.0 * c2) * z + c1;
    if (d != 0.0) z -= f / d;
  }
  return z;
}
}  // namespace

std::vector<double> peng_robinson_ln_phi(const std::vector<PrComponent>& comp, const std::vector<double>& y,
                                         const std::vector<double>& k, double T, double P, double* vm) {
  const std::size_t n = comp.size();
  std::vector<double> aa(n), b(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& c = comp[i];
    const double a = 0.457235 * kGasConstantLiterAtm * kGasConstantLiterAtm * c.t_c * c.t_c / c.p_c;
    b[i] = 0.077796 * kGasConstantLiterAtm * c.t_c / c.p_c;
    const double kap = 0.37464 + c.omega * (1.54226 - 0.26992 * c.omega);
    const double al = std::pow(1.0 + kap * (1.0 - std::sqrt(T / c.t_c)), 2);
    aa[i] = a * al;
  }
  double bm = 0.0, am = 0.0;
  std::vector<double> sum_j(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    bm += y[i] * b[i];
    for (std::size_t j = 0; j < n; ++j) {
      const double aij = std::sqrt(aa[i] * aa[j]) * (1.0 - k[i * n + j]);
      am += y[i] * y[j] * aij;
      sum_j[i] += y[j] * aij;
    }
  }
  const double RT = kGasConstantLiterAtm * T;
  const double A = am * P / (RT * RT), B = bm * P / RT;
  const double Z = largest_root(-(1.0 - B), A - 3.0 * B * B - 2.0 * B, -(A * B - B * B - B * B * B));
  if (vm) *vm = Z * RT / P;
  std::vector<double> lnphi(n);
  const double s2 = std::sqrt(2.0);
  for (std::size_t i = 0; i < n; ++i) {
    const double br = b[i] / bm;
    lnphi[i] = br * (Z - 1.0) - std::log(Z - B) -
               A / (2.0 * s2 * B) * (2.0 * sum_j[i] / am - br) * std::log((Z + (1.0 + s2) * B) / (Z + (1.0 - s2) * B));
  }
  return lnphi;
}

}  // namespace rd::chem
