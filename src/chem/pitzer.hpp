// reactdem chemistry: the Pitzer activity model as PHREEQC's pitzer.dat states it (the PITZER data
// block, thermo_db.hpp). One excess Gibbs energy per kg of water, g = G_ex/(w R T) (Pitzer 1991,
// "Activity coefficients in electrolyte solutions", ch. 3, eq. 59 and 63; Harvie, Moller & Weare 1984,
// GCA 48:723, eq. 1-8, whose ln gamma and osmotic coefficient are its derivatives):
//   g = f(I) + sum_c sum_a m_c m_a (2 B_ca + Z C_ca)
//       + sum_{i<j like sign} m_i m_j 2 Phi_ij + sum_{i<j like sign} sum_k m_i m_j m_k psi_ijk
//       + sum_n sum_{i != n} 2 lambda_ni m_n m_i + sum_n lambda_nn m_n^2 + sum m_n m_c m_a zeta_nca
//   f(I) = -A_phi (4 I / b) ln(1 + b sqrt(I)),  b = 1.2 kg^1/2 mol^-1/2,  Z = sum |z_i| m_i,
//   B_ca = beta0 + beta1 g(alpha1 sqrt I) + beta2 g(alpha2 sqrt I),  g(x) = 2 (1 - (1 + x) e^-x)/x^2,
//   C_ca = C-phi / (2 sqrt|z_c z_a|),  Phi_ij = theta_ij + E-theta_ij(I)  (Pitzer 1975, J. Solution
//   Chem. 4:249: E-theta_ij = z_i z_j/(4 I) (J(x_ij) - J(x_ii)/2 - J(x_jj)/2), x_ij = 6 z_i z_j A_phi sqrt I,
//   J(x) = x/4 - 1 + (1/x) int_0^inf (1 - exp(-(x/y) e^-y)) y^2 dy).
// Then ln gamma_i = dg/dm_i (all other molalities held), and the water activity follows from the
// Gibbs-Duhem relation: ln a_w = -M_w (sum_i m_i - g + sum_i m_i ln gamma_i), M_w in kg/mol.
// A_phi = A ln(10)/3 with A the Debye-Hueckel constant of water at (T, P) (water.hpp).
// Individual-ion activity coefficients are put on the MacInnes scale, as PHREEQC does by default
// (Plummer et al. 1988, USGS WRI 88-4153, PHRQPITZ, "MacInnes convention"): gamma(Cl-) equals the mean
// activity coefficient of KCl in a pure KCl solution of the same ionic strength, and every ion moves
// by its charge, ln gamma_i += z_i (ln gamma_Cl - ln gamma+-KCl(I)), which leaves every neutral
// combination (and so every molality, saturation index and a_w) unchanged and sets the pH scale.
//   ln gamma+-KCl(I) = f'(I)/2 + 2 m B + m^2 B' + 1.5 m^2 C-phi,  m = I  (the model above for KCl).
// The parameters' temperature function and the alpha defaults are in thermo_db.hpp. Above 1 atm
// PHREEQC adds an empirical pressure term to the ions' ln gamma alone (pitzer_pressure_terms).
// Molalities in mol/kg, T in K.
#pragma once
#include <array>
#include <string>
#include <vector>

#include "chem/thermo_db.hpp"

namespace rd::chem {

/// The Pitzer parameters that concern one chemical system, by species index (structure of arrays
/// per kind). Built once with the system; read-only afterwards.
struct PitzerModel {
  bool etheta = true;
  /// MacInnes scaling: the index of Cl- (-1: no scaling) and the K+ Cl- parameters (B0, B1, B2, C-phi).
  int macinnes_cl = -1;
  std::array<std::array<double, 6>, 4> kcl{};
  std::vector<double> z;  ///< charge per species
  // Cation-anion pairs (B0, B1, B2, C-phi joined per pair).
  std::vector<int> ca_c, ca_a;
  std::vector<std::array<double, 6>> b0, b1, b2, cphi;
  std::vector<double> alpha1, alpha2;
  // Like-sign pairs (theta; also every pair of unequal charges of like sign, for E-theta).
  std::vector<int> th_i, th_j;
  std::vector<std::array<double, 6>> theta;
  // Neutral-species pairs (lambda; i may equal n) and the triples (zeta: n, c, a; psi: i, j like sign, k).
  std::vector<int> la_n, la_i;
  std::vector<std::array<double, 6>> lambda;
  std::vector<int> ze_n, ze_c, ze_a;
  std::vector<std::array<double, 6>> zeta;
  std::vector<int> ps_i, ps_j, ps_k;
  std::vector<std::array<double, 6>> psi;
};

/// Pitzer's b of the Debye-Hueckel term (kg^1/2 mol^-1/2; Harvie, Moller & Weare 1984).
inline constexpr double kPitzerB = 1.2;

/// The parameters at one temperature (same order as the model's lists).
struct PitzerCoefficients {
  double temperature = -1;  ///< K
  std::vector<double> b0, b1, b2, cphi, theta, lambda, zeta, psi;
  std::array<double, 4> kcl{};  ///< K+ Cl- B0, B1, B2, C-phi at T (MacInnes scaling)
  /// The b of the Debye-Hueckel term in ln gamma of the ions of charge +-1 and +-2 (kg^1/2
  /// mol^-1/2): kPitzerB, or PHREEQC's pressure-reduced values (pitzer_pressure_terms).
  double b_charge1 = kPitzerB, b_charge2 = kPitzerB;
};

/// Builds the model for the given species (names and charges as in ChemicalSystem). Rows naming a
/// species that is not in the system are left out; a row whose species do not fit its kind (an
/// anion-anion B0, a charged species in LAMBDA's first place) is an InputError with the file's line.
PitzerModel build_pitzer_model(const PitzerData& data, const std::vector<std::string>& species,
                               const std::vector<double>& charge, const std::string& filename);

/// The parameters at temperature T (K).
void pitzer_coefficients(const PitzerModel& model, double temperature, PitzerCoefficients& out);

/// PHREEQC's empirical pressure term of its Pitzer model (PHREEQC 3, Parkhurst & Appelo 2013; the
/// program's pitzer.cpp, which pitzer.dat's parameters were fitted with, Appelo 2015, Appl.
/// Geochem. 55:62): above 1 atm the Debye-Hueckel b of ln gamma is lowered for the ions of charge
/// +-1 and +-2, with P in atm and T in K,
///   b1 = 1.2 - min(0.2, (7e-5 + 1.93e-9 (T - 250)^2) P),
///   b2 = 1.2 - min(0.2, 9.65e-10 (T - 263)^2.773 P^0.623)   (T > 263 K; else b2 = b1),
/// ions of charge 3 or more keep 1.2, and so do the osmotic coefficient (a_w) and the KCl mean
/// activity of the MacInnes scale. Above 1 atm ln gamma is then not the gradient of the one Gibbs
/// energy of the header; below or at 1 atm (and without this call) it is.
void pitzer_pressure_terms(double temperature, double pressure, PitzerCoefficients& c);

/// ln gamma of every species (written to ln_gamma, size = number of species) and ln a_w, from the
/// molalities m (mol/kg) at Debye-Hueckel A_phi (kg^1/2 mol^-1/2). Returns ln a_w.
double pitzer_activity(const PitzerModel& model, const PitzerCoefficients& c, double a_phi, const double* m,
                       double* ln_gamma);

/// J(x) of the E-theta terms and its derivative J'(x) (Pitzer 1975, eq. 47), from a table of the
/// integral (computed once by quadrature, interpolated by cubic Hermite in ln x; relative error
/// below 1e-9 in J and 1e-7 in x J'(x)).
void etheta_j(double x, double& j, double& jp);
/// The same by direct quadrature (what the table is built from; for tests).
void etheta_j_quadrature(double x, double& j, double& jp);

}  // namespace rd::chem
