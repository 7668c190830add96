// reactdem DEM: contact laws, a closed set (std::variant) dispatched once per step; the force
// loop is a template on the law, so no virtual call is made per contact.
//
// The law table. Each law is one struct that carries every trait the engine reads, so a new law
// cannot be registered with one of them missing (it would not compile):
//   - `Prepared::coeffs(ri, rj, R*, m*, delta)`: elastic normal force, tangent normal stiffness kn
//     (also the time-step stiffness), tangential spring stiffness kt (also the rotational
//     time-step stiffness, kt R^2), dashpot coefficients;
//   - `Prepared::normal_energy(fn_elastic, delta)`: the energy stored in the normal spring;
//   - `mu`, `mu_roll`: the shared tangential (Coulomb spring) and rolling (Ai et al. 2011 type A)
//     sub-models of contact_kernel.hpp;
//   - `kName`: the name of the law in scenarios (`dem.contact.law`), listed in kContactLawNames.
// Adding a law: a struct with these members, one more alternative in ContactLaw, its name in
// kContactLawNames, and the law-matrix test (tests/physics/test_law_matrix.cpp) checks it.
//
// Both laws share the tangential and rolling parts: an incremental tangential spring with
// Coulomb limit |Ft| <= mu Fn (Cundall & Strack 1979), and optional elastic-plastic rolling
// resistance (Ai, Chen, Rotter & Ooi 2011, Powder Technol. 206:269, "type A", their eqs. 9-12)
// with kr = 2.25 kn mu_r^2 R*^2 (Iwashita & Oda 1998, as used by Ai et al.) and |Mr| <= mu_r R* Fn.
#pragma once
#include <cmath>
#include <iterator>
#include <numbers>
#include <type_traits>
#include <variant>

#include "dem/simd.hpp"

namespace rd::dem {

/// How a contact is evaluated at given overlap: elastic normal force and the stiffnesses and
/// damping coefficients used for the tangential spring and the dashpots.
/// T: double for one contact, Pack for kLanes contacts side by side (simd.hpp).
template <class T>
struct ContactCoeffsT {
  T fn_elastic;  ///< elastic normal force (N), >= 0
  T kn;          ///< tangent normal stiffness dF/d(delta) (N/m), for time-step estimates and rolling
  T kt;          ///< tangential spring stiffness (N/m)
  T gn;          ///< normal dashpot coefficient (N s/m)
  T gt;          ///< tangential dashpot coefficient (N s/m)
};
using ContactCoeffs = ContactCoeffsT<double>;

/// Dashpot ratio beta for a target coefficient of restitution e of a linear spring-dashpot:
/// e = exp(-pi beta / sqrt(1 - beta^2))  <=>  beta = -ln e / sqrt(pi^2 + ln^2 e)
/// (e.g. Poeschel & Schwager 2005, Computational Granular Dynamics, eq. 3.21).
inline double damping_ratio_from_restitution(double e) {
  if (e >= 1.0) return 0.0;
  const double l = std::log(e);
  return -l / std::sqrt(std::numbers::pi * std::numbers::pi + l * l);
}

/// Linear contact with stiffness from the particle modulus (PFC's "deformability" form):
/// kn = E pi rc^2 / L with L = Ri + Rj and rc = min(Ri, Rj) ("min" convention, PFC 5 linear
/// deformability) or rc = (Ri + Rj)/2 ("mean"); kt = kn / kn_kt. Wall contacts use the mirror
/// image of the particle (Rj = Ri). Viscous dashpots with ratio beta: g = 2 beta sqrt(m* k).
struct LinearLaw {
  static constexpr const char* kName = "linear";
  double E = 1e9;          ///< particle modulus (Pa)
  double kn_kt = 2.5;      ///< stiffness ratio kN/kT (-)
  double mu = 0.5;         ///< Coulomb friction coefficient (-)
  double beta = 0.0;       ///< normal and tangential dashpot ratio (-), from the restitution
  bool rc_mean = false;    ///< false: rc = min(Ri, Rj); true: rc = (Ri + Rj)/2
  double mu_roll = 0.0;    ///< rolling-resistance coefficient (-), 0 = none

  /// The law with its constants evaluated once (the force loop calls coeffs per contact).
  struct Prepared {
    double e_pi, inv_ratio, two_beta, sqrt_inv_ratio, mu, mu_roll;
    bool rc_mean;
    template <class T>
    ContactCoeffsT<T> coeffs(T ri, T rj, T /*reff*/, T meff, T delta) const {
      const T rc = rc_mean ? T(0.5 * (ri + rj)) : T(ri < rj ? ri : rj);
      const T kn = e_pi * rc * rc / (ri + rj);
      const T gn = two_beta * root(meff * kn);
      return {kn * delta, kn, kn * inv_ratio, gn, gn * sqrt_inv_ratio};
    }
    /// Fn = kn delta: E = kn delta^2 / 2 = Fn delta / 2 (J).
    static double normal_energy(double fn_elastic, double delta) { return 0.5 * fn_elastic * delta; }
  };
  Prepared prepare() const {
    return {E * std::numbers::pi, 1.0 / kn_kt, 2.0 * beta, std::sqrt(1.0 / kn_kt), mu, mu_roll, rc_mean};
  }
  ContactCoeffs coeffs(double ri, double rj, double reff, double meff, double delta) const {
    return prepare().coeffs(ri, rj, reff, meff, delta);
  }
};

/// Hertz normal force with Mindlin (no-slip) tangential stiffness, both from E and nu:
/// Fn = 4/3 E* sqrt(R*) delta^1.5 (Hertz 1882; Johnson 1985, Contact Mechanics, eq. 4.22),
/// kt = 8 G* sqrt(R* delta) (Mindlin 1949), E* = E / (2 (1 - nu^2)), G* = E / (4 (2 - nu)(1 + nu))
/// for identical materials. Damping as in the Tsuji et al. (1992) form used by LIGGGHTS and LAMMPS
/// hertz/material: g = 2 sqrt(5/6) beta' sqrt(S m*), S = 2 E* sqrt(R* delta) (normal) or kt.
struct HertzMindlinLaw {
  static constexpr const char* kName = "hertz_mindlin";
  double E = 1e9;          ///< Young's modulus (Pa)
  double nu = 0.3;         ///< Poisson ratio (-)
  double mu = 0.5;         ///< Coulomb friction coefficient (-)
  double beta = 0.0;       ///< -ln e / sqrt(pi^2 + ln^2 e) (-)
  double mu_roll = 0.0;    ///< rolling-resistance coefficient (-), 0 = none

  double e_star() const { return E / (2.0 * (1.0 - nu * nu)); }
  double g_star() const { return E / (4.0 * (2.0 - nu) * (1.0 + nu)); }

  /// The law with its material constants evaluated once (the force loop calls coeffs per contact).
  struct Prepared {
    double es, gs8, c_beta, gt_over_gn, mu, mu_roll;
    template <class T>
    ContactCoeffsT<T> coeffs(T /*ri*/, T /*rj*/, T reff, T meff, T delta) const {
      const T a = root(reff * delta);
      const T sn = 2.0 * es * a;
      // gt / gn = sqrt(St / Sn) = sqrt(4 G* / E*): one square root serves both dashpots.
      const T gn = c_beta * root(sn * meff);
      return {4.0 / 3.0 * es * a * delta, sn, gs8 * a, gn, gn * gt_over_gn};
    }
    /// Fn = c delta^1.5: E = integral Fn = c delta^2.5 / 2.5 = 2/5 Fn delta (J).
    static double normal_energy(double fn_elastic, double delta) { return 0.4 * fn_elastic * delta; }
  };
  Prepared prepare() const {
    constexpr double c = 1.8257418583505538;  // 2 sqrt(5/6)
    return {e_star(), 8.0 * g_star(), c * beta, std::sqrt(4.0 * g_star() / e_star()), mu, mu_roll};
  }
  ContactCoeffs coeffs(double ri, double rj, double reff, double meff, double delta) const {
    return prepare().coeffs(ri, rj, reff, meff, delta);
  }
};

using ContactLaw = std::variant<LinearLaw, HertzMindlinLaw>;
/// Scenario names of the laws, in the order of the ContactLaw alternatives.
inline constexpr const char* kContactLawNames[] = {LinearLaw::kName, HertzMindlinLaw::kName};
static_assert(std::size(kContactLawNames) == std::variant_size_v<ContactLaw>, "every law has its name");

inline const char* name_of(const ContactLaw& law) {
  return std::visit([](const auto& l) { return std::decay_t<decltype(l)>::kName; }, law);
}

inline double friction_of(const ContactLaw& law) {
  return std::visit([](const auto& l) { return l.mu; }, law);
}
inline double rolling_of(const ContactLaw& law) {
  return std::visit([](const auto& l) { return l.mu_roll; }, law);
}

}  // namespace rd::dem
