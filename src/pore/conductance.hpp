// reactdem pore network: throat hydraulic conductance models (a registry: name -> law).
//
// "chareyre2012" (default; Chareyre, Scholtes, Sari & Marzougui 2012, Transp. Porous Media 94:595,
//   eqs. 11-12, the form of YADE FlowEngine): g = alpha A_f R_h^2 / (mu L) with A_f the facet's
//   fluid area, R_h = phi_f / gamma_s the hydraulic radius of the throat region (the two
//   tetrahedra between the facet and the two power centres: fluid volume over wetted solid surface)
//   and alpha = 1/2 (Poiseuille flow in a circular tube: g = pi r^4 / (8 mu L) with A = pi r^2 and
//   R_h = r / 2).
// "series_conduit" (the conduit form of OpenPNM, Gostick et al. 2016, Comput. Sci. Eng. 18:60):
//   pore half, throat, pore half in series, each a Poiseuille tube,
//   1/g = sum_k 8 mu l_k / (pi r_k^4), with the pore halves of radius (3 V_fluid / (4 pi))^(1/3)
//   and length = distance from the power centre to the facet, and the throat of radius
//   sqrt(A_f / pi) over the length that remains of L (at least 1 % of L).
// Units: m, m^2, m^3, Pa s; g in m^3 / (Pa s).
#pragma once
#include <string>
#include <vector>

namespace rd::pore {

struct ThroatGeometry {
  double area = 0;        ///< m^2 fluid area of the facet
  double perimeter = 0;   ///< m wetted perimeter
  double hydraulic_radius = 0;  ///< m, fluid volume / wetted surface of the throat region
  double length = 0;      ///< m between the power centres
  double half_a = 0, half_b = 0;  ///< m from each power centre to the facet plane
  double pore_volume_a = 0, pore_volume_b = 0;  ///< m^3 fluid volumes of the two cells
};

enum class ConductanceModel { kChareyre2012, kSeriesConduit };

/// The registered models' names (one source for the YAML reader, the CLI and the docs).
std::vector<std::string> conductance_models();
/// Throws InputError listing the models when `name` is not one of them.
ConductanceModel conductance_model(const std::string& name);
double conductance(ConductanceModel model, const ThroatGeometry& g, double viscosity);

}  // namespace rd::pore
