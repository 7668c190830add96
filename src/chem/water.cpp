#include "chem/water.hpp"
#include "common/constants.hpp"

#include <algorithm>
#include <cmath>

namespace rd::chem {

namespace {
}  // namespace

WaterProperties water_properties(double T, double P, double a_w) {
  WaterProperties w;
  w.temperature = T;
  w.pressure = P;
  const double tc = std::min(T - 273.15, 350.0);
  const double Tk = tc + 273.15;
  // Wagner & Pruss (2002) eq. 2.6: saturated liquid density, T_c = 647.096 K, rho_c = 322 kg/m3.
  const double th = 1.0 - Tk / 647.096;
  const double b1 = 1.99274064, b2 = 1.09965342, b3 = -0.510839303, b4 = -1.75493479, b5 = -45.5170352,
               b6 = -6.7469445e5;
  const double rho_sat = 322.0 * (1.0 + b1 * std::cbrt(th) + b2 * std::pow(th, 2.0 / 3.0) + b3 * std::pow(th, 5.0 / 3.0) +
                                  b4 * std::pow(th, 16.0 / 3.0) + b5 * std::pow(th, 43.0 / 3.0) +
                                  b6 * std::pow(th, 110.0 / 3.0));
  // Pressure polynomial (atm above p_sat) of Appelo et al. (2014) as in PHREEQC 3.
  const double p0 = 5.1880000E-02 + tc * (-4.1885519E-04 + tc * (6.6780748E-06 + tc * (-3.6648699E-08 + tc * 8.3501912E-11)));
  const double p1 = -6.0251348E-06 + tc * (3.6696407E-07 + tc * (-9.2056269E-09 + tc * (6.7024182E-11 + tc * -1.5947241E-13)));
  const double p2 = -2.2983596E-09 + tc * (-4.0133819E-10 + tc * (1.2619821E-11 + tc * (-9.8952363E-14 + tc * 2.3363281E-16)));
  const double p3 = 7.0517647E-11 + tc * (6.8566831E-12 + tc * (-2.2829750E-13 + tc * (1.8113313E-15 + tc * -4.2475324E-18)));
  const double psat_atm = std::exp(11.6702 - 3816.44 / (Tk - 46.13)) * std::min(a_w, 1.0);
  w.p_sat = psat_atm * kAtmosphere;
  double pa = std::max(P / kAtmosphere, psat_atm);
  const double pa_total = pa;
  pa -= psat_atm - 1e-6;
  const double rho = std::max(rho_sat + pa * (p0 + pa * (p1 + pa * (p2 + std::sqrt(pa) * p3))), 0.01);
  w.density = rho;
  w.compressibility = (p0 + pa * (2 * p1 + pa * (3 * p2 + std::sqrt(pa) * 3.5 * p3))) / rho;

  // Bradley & Pitzer (1979), Table I.
  const double u1 = 3.4279e2, u2 = -5.0866e-3, u3 = 9.469e-7, u4 = -2.0525, u5 = 3.1159e3, u6 = -1.8289e2,
               u7 = -8.0325e3, u8 = 4.2142e6, u9 = 2.1417;
  const double d1000 = u1 * std::exp(Tk * (u2 + Tk * u3));
  const double c = u4 + u5 / (u6 + Tk);
  const double b = u7 + u8 / Tk + u9 * Tk;
  const double pb = pa_total * 1.01325;  // bar
  double eps = d1000 + c * std::log((b + pb) / (b + 1e3));
  if (eps <= 0) eps = 10.0;
  w.eps_r = eps;
  // e^2/(eps k T) in cm: (4.803204e-10 esu)^2 / 1.38065e-16 erg/K = 1.671008e-3 cm K.
  const double e2_dkt = 1.671008e-3 / (eps * Tk);
  const double B_cm = std::sqrt(8.0 * kPi * kAvogadro * e2_dkt * (rho / 1e3) / 1e3);  // 1/cm per sqrt(mol/kg)
  w.dh_a = B_cm * e2_dkt / (2.0 * std::log(10.0));
  w.dh_av = B_cm * e2_dkt * kGasConstantLiterAtm * 1e3 * Tk * (c / (b + pb) * 1.01325 / eps - w.compressibility / 3.0);
  w.dh_b = B_cm / 1e8;
  w.q_born = c / (b + pb) / eps / eps * 41.84004;
  return w;
}

}  // namespace rd::chem
