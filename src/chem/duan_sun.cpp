#include "chem/duan_sun.hpp"

#include <array>
#include <cmath>

namespace rd::chem {

namespace {
using Coef = std::array<double, 11>;
// Duan & Sun (2003) Table 2.
constexpr Coef kMu{28.9447706, -0.0354581768, -4770.67077, 1.02782768e-5, 33.8126098, 9.04037140e-3,
                   -1.14934031e-3, -0.307405726, -0.0907301486, 9.32713393e-4, 0.0};
constexpr Coef kLambda{-0.411370585, 6.07632013e-4, 97.5347708, 0, 0, 0, 0, -0.0237622469, 0.0170656236, 0,
                       1.41335834e-5};
constexpr Coef kZeta{3.36389723e-4, -1.98298980e-5, 0, 0, 0, 0, 0, 2.12220830e-3, -5.24873303e-3, 0, 0};

double par(const Coef& c, double T, double P) {
  return c[0] + c[1] * T + c[2] / T + c[3] * T * T + c[4] / (630.0 - T) + c[5] * P + c[6] * P * std::log(T) +
         c[7] * P / T + c[8] * P / (630.0 - T) + c[9] * P * P / ((630.0 - T) * (630.0 - T)) + c[10] * T * std::log(P);
}

// Saturation pressure of water (bar), Duan & Sun (2003) appendix.
double p_sat_h2o_bar(double T) {
  const double Tc = 647.29, Pc = 220.85, t = (T - Tc) / Tc;
  return Pc * T / Tc * (1.0 - 38.640844 * std::pow(-t, 1.9) + 5.894842 * t + 59.876516 * t * t + 26.654627 * t * t * t +
                        10.637097 * t * t * t * t);
}

// Saturation pressure of CO2 (bar) below its critical point, Span & Wagner (1996) eq. 3.13.
double p_sat_co2_bar(double T) {
  const double Tc = 304.1282, Pc = 73.773, t = 1.0 - T / Tc;
  const double s = (-7.0602087 * t + 1.9391218 * std::pow(t, 1.5) - 1.6463597 * t * t - 3.2995634 * std::pow(t, 4)) * Tc / T;
  return Pc * std::exp(s);
}
}  // namespace

double duan_2006_phi_co2(double T, double P) {
  // Duan et al. (2006) Table 2: c1..c15 per region.
  using C15 = std::array<double, 15>;
  static constexpr C15 r1{1.0, 4.7586835e-3, -3.3569963e-6, 0, -1.3179396, -3.8389101e-6, 0, 2.2815104e-3, 0, 0, 0, 0, 0, 0, 0};
  static constexpr C15 r2{-7.1734882e-1, 1.5985379e-4, -4.9286471e-7, 0, 0, -2.7855285e-7, 1.1877015e-9, 0, 0, 0, 0,
                          -96.539512, 4.4774938e-1, 101.81078, 5.3783879e-6};
  static constexpr C15 r3{-6.5129019e-2, -2.1429977e-4, -1.1444930e-6, 0, 0, -1.1558081e-7, 1.1952370e-9, 0, 0, 0, 0,
                          -221.34306, 0, 71.820393, 6.6089246e-6};
  static constexpr C15 r4{5.0383896, -4.4257744e-3, 0, 1.9572733, 0, 2.4223436e-6, 0, -9.3796135e-4, -1.5026030,
                          3.0272240e-3, -31.377342, -12.847063, 0, 0, -1.5056648e-5};
  static constexpr C15 r5{-16.063152, -2.7057990e-3, 0, 1.4119239e-1, 0, 8.1132965e-7, 0, -1.1453082e-4, 2.3895671,
                          5.0527457e-4, -17.763460, 985.92232, 0, 0, -5.4965256e-7};
  static constexpr C15 r6{-1.5693490e-1, 4.4621407e-4, -9.1080591e-7, 0, 0, 1.0647399e-7, 2.4273357e-10, 0, 3.5874255e-1,
                          6.3319710e-5, -249.89661, 0, 0, 888.76800, -6.6348003e-7};
  // Region boundary P1 (Duan et al. 2006, below their Table 2): the CO2 saturation pressure below
  // 305 K. Between the critical temperature (304.1282 K) and 305 K there is no saturation pressure
  // (the power (1 - T/Tc)^1.5 is NaN there, which sent these states into the liquid-like region:
  // phi 1.68 instead of 0.88 at 25 atm); the boundary is taken linearly from Pc to P1(305 K) = 75 bar.
  constexpr double kTc = 304.1282, kPc = 73.773;
  const double P1 = T < kTc     ? p_sat_co2_bar(T)
                    : T < 305.0 ? kPc + (T - kTc) / (305.0 - kTc) * (75.0 - kPc)
                    : T < 405.0 ? 75.0 + (T - 305.0) * 1.25
                                : 200.0;
  const C15* c = nullptr;
  if (P < P1) c = &r1;
  else if (T > 435.0) c = &r6;
  else if (P < 1000.0) c = T < 340.0 ? &r2 : &r4;
  else c = T < 340.0 ? &r3 : &r5;
  const C15& k = *c;
  return k[0] + (k[1] + k[2] * T + k[3] / T + k[4] / (T - 150.0)) * P + (k[5] + k[6] * T + k[7] / T) * P * P +
         (k[8] + k[9] * T + k[10] / T) * std::log(P) + (k[11] + k[12] * T) / P + k[13] / T + k[14] * T * T;
}

DuanSunResult duan_sun_solubility(double T, double pressure, double m_na, double m_cl, double m_k, double m_ca,
                                  double m_mg, double m_so4) {
  DuanSunResult r;
  const double P = pressure / 1e5;  // bar
  r.p_h2o_bar = p_sat_h2o_bar(T);
  r.y_co2 = std::max((P - r.p_h2o_bar) / P, 0.0);
  r.phi_co2 = duan_2006_phi_co2(T, P);
  const double mu = par(kMu, T, P), lambda = par(kLambda, T, P), zeta = par(kZeta, T, P);
  const double ln_m = std::log(r.y_co2 * r.phi_co2 * P) - mu - 2.0 * lambda * (m_na + m_k + 2.0 * m_ca + 2.0 * m_mg) -
                      zeta * m_cl * (m_na + m_k + m_mg + m_ca) + 0.07 * m_so4;
  r.m_co2 = std::exp(ln_m);
  return r;
}

}  // namespace rd::chem
