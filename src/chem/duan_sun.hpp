// reactdem chemistry: CO2 solubility in water and NaCl brines by Duan & Sun (2003, Chem. Geol.
// 193:257-271), an independent alternative to the Peng-Robinson + log K route of phreeqc.dat.
//   ln m_CO2 = ln(y_CO2 phi_CO2 P) - mu_l0/RT - 2 lambda (m_Na + m_K + 2 m_Ca + 2 m_Mg)
//              - zeta m_Cl (m_Na + m_K + m_Mg + m_Ca) + 0.07 m_SO4                       (their eq. 9)
//   Par(T, P) = c1 + c2 T + c3/T + c4 T^2 + c5/(630 - T) + c6 P + c7 P ln T + c8 P/T
//               + c9 P/(630 - T) + c10 P^2/(630 - T)^2 + c11 T ln P   (eq. 7; T in K, P in bar)
//   with mu_l0/RT, lambda_CO2-Na and zeta_CO2-Na-Cl from their Table 2.
//   y_CO2 = (P - P_H2O)/P with P_H2O the saturation pressure of pure water (their eq. B, T_c =
//   647.29 K, P_c = 220.85 bar).
// The fugacity coefficient phi_CO2 is the explicit fit of Duan, Sun, Zhu & Chou (2006, Mar. Chem.
// 98:131, eq. 2 and Table 2, six T-P regions) instead of the iterative equation of state of Duan,
// Moller & Weare (1992) that Duan & Sun (2003) used; Duan et al. (2006) state the two agree within
// the data's scatter. Valid 273-533 K, 0-2000 bar, I up to 4.3 mol/kg; about 7 % against data.
#pragma once

namespace rd::chem {

struct DuanSunResult {
  double m_co2 = 0;    ///< mol/kg water
  double phi_co2 = 1;  ///< fugacity coefficient of CO2 in the gas
  double y_co2 = 1;    ///< mole fraction of CO2 in the gas
  double p_h2o_bar = 0;
};

/// CO2 solubility (mol/kg water) at T (K), P (Pa) and molalities of the salt ions (mol/kg).
DuanSunResult duan_sun_solubility(double temperature, double pressure, double m_na, double m_cl, double m_k = 0,
                                  double m_ca = 0, double m_mg = 0, double m_so4 = 0);
/// Duan et al. (2006) fugacity coefficient of pure CO2 at T (K), P (bar).
double duan_2006_phi_co2(double temperature, double p_bar);

}  // namespace rd::chem
