// reactdem chemistry: properties of pure water that the aqueous model needs at (T, P).
//
// Density: Wagner & Pruss (2002, J. Phys. Chem. Ref. Data 31:387) eq. 2.6 on the saturation line,
//   rho_sat = rho_c (1 + b1 th^(1/3) + b2 th^(2/3) + b3 th^(5/3) + b4 th^(16/3) + b5 th^(43/3)
//                    + b6 th^(110/3)),  th = 1 - T/T_c,
//   plus the pressure polynomial above the saturation pressure that PHREEQC uses with phreeqc.dat
//   (Appelo, Parkhurst & Post 2014, GCA 125:49, section 2; coefficients as published in PHREEQC 3's
//   utilities), rho = rho_sat + p (p0 + p (p1 + p (p2 + sqrt(p) p3))), p in atm above p_sat.
// Relative permittivity: Bradley & Pitzer (1979, J. Phys. Chem. 83:1599) eq. 6 with their Table I,
//   eps = D1000 + C ln((B + P) / (B + 1000)), P in bar.
// Debye-Hueckel parameters (Appelo et al. 2014 eqs. 2-4):
//   B = sqrt(8 pi N_A e^2 rho / (eps k T)) (1/Angstrom per sqrt(mol/kg)), A = B e^2/(eps k T)/(2 ln 10);
//   Av, the Debye-Hueckel limiting slope of the apparent molar volume (Redlich & Meyer 1964),
//   Av = B e^2/(eps k T) R T (d ln eps/dP - kappa/3) in cm3/mol per sqrt(mol/kg);
//   QBrn = (1/eps^2) d eps/dP (the pressure derivative of the Born function, scaled by 41.84 to
//   give cm3/mol per unit of the -Vm parameter W).
// Saturation pressure: Antoine-type fit ln p_sat(atm) = 11.6702 - 3816.44 / (T - 46.13) (as PHREEQC).
// Valid 0-300 C, p_sat to 1000 atm (the range of the fits).
#pragma once
#include "common/constants.hpp"

namespace rd::chem {

struct WaterProperties {
  double temperature = 298.15;  ///< K
  double pressure = kAtmosphere;  ///< Pa
  double density = 997.0;       ///< kg/m^3
  double compressibility = 0.0; ///< d ln rho / dP (1/atm, as used in Av)
  double eps_r = 78.4;          ///< relative permittivity (-)
  double dh_a = 0.509;          ///< Debye-Hueckel A (sqrt(kg/mol), log10 basis)
  double dh_b = 0.328;          ///< Debye-Hueckel B (1/(Angstrom sqrt(mol/kg)))
  double dh_av = 1.8;           ///< Debye-Hueckel volume slope (cm^3/mol per sqrt(mol/kg))
  double q_born = 0.0;          ///< Born pressure function x 41.84 (cm^3/mol per 1e5 cal/mol of W)
  double p_sat = 3169.0;        ///< saturation pressure (Pa)
};

/// Water properties at temperature T (K) and pressure P (Pa). `a_w` is the water activity used to
/// lower the saturation pressure (PHREEQC's convention); pass 1 for pure water.
WaterProperties water_properties(double temperature, double pressure, double a_w = 1.0);

}  // namespace rd::chem
