// reactdem chemistry: fugacity coefficients of a gas mixture by the Peng-Robinson (1976) equation
// of state, as PHREEQC applies it to GAS_PHASE with -T_c, -P_c, -Omega (Appelo, Parkhurst & Post
// 2014, GCA 125:49, section 4):
//   P = R T/(V - b) - a alpha/(V^2 + 2 b V - b^2),
//   a = 0.457235 (R T_c)^2/P_c, b = 0.077796 R T_c/P_c,
//   alpha = (1 + kappa (1 - sqrt(T/T_c)))^2, kappa = 0.37464 + 1.54226 omega - 0.26992 omega^2;
// mixing b = sum y_i b_i, (a alpha) = sum_i sum_j y_i y_j sqrt(a_i alpha_i a_j alpha_j)(1 - k_ij);
//   ln phi_i = b_i/b (Z - 1) - ln(Z - B) - A/(2 sqrt2 B) (2 sum_j y_j (a alpha)_ij/(a alpha) - b_i/b)
//              ln((Z + (1 + sqrt2) B)/(Z + (1 - sqrt2) B)),  A = (a alpha) P/(R T)^2, B = b P/(R T).
// The largest real root Z of the cubic (the gas-like one) is taken.
#pragma once
#include <vector>

namespace rd::chem {

struct PrComponent {
  double t_c = 0;    ///< K
  double p_c = 0;    ///< atm
  double omega = 0;  ///< acentric factor
};

/// ln phi of every component at mole fractions y, temperature T (K) and pressure P (atm);
/// k[i*n + j] are the binary interaction parameters. Also returns the molar volume (L/mol).
std::vector<double> peng_robinson_ln_phi(const std::vector<PrComponent>& comp, const std::vector<double>& y,
                                         const std::vector<double>& k, double T, double P_atm,
                                         double* molar_volume_l = nullptr);

}  // namespace rd::chem
