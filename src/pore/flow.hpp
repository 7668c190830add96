// reactdem pore network: steady Stokes flow on the throat conductances and the permeability.
//
// Mass balance in every pore, sum_t g_t (p_j - p_i) = 0 (Chareyre et al. 2012, eq. 8), with the
// pressure imposed in the pores that touch the inlet wall (p = dp) and the outlet wall (p = 0) of
// the chosen axis; no flow through the other walls. Solved with Eigen's conjugate gradient
// preconditioned by smoothed-aggregation AMG (pore/amg.hpp; the default: 43 iterations, 0.2 s for the
// 46,000 pores of 8000 grains) or by its diagonal (2,306 iterations, 0.6 s), both warm-started from
// a previous field, or with Eigen's sparse Cholesky (SimplicialLDLT, 3.5 s for the factorisation).
// Darcy: k = Q mu L / (A dp), A = the sample's cross-section, Q = the flow out of the inlet pores.
// Length conventions (both reported): "walls" (the default, YADE FlowEngine's): L = the distance
// between the two walls; the boundary pores straddle the walls (mirror images), their power centres
// lie on the walls and the throat lengths are measured between power centres, so this is the length
// the network's own resistances span (exact for a simple-cubic array). "layers": L = the distance
// between the wall-area-weighted mean centroids of the inlet and of the outlet pores.
// Units: Pa, m, m^3/s, m^2.
#pragma once
#include <Eigen/Core>
#include <string>

#include "pore/network.hpp"

namespace rd::pore {

struct FlowOptions {
  int axis = 2;                 ///< 0 x, 1 y, 2 z
  double pressure_drop = 1e3;   ///< Pa
  std::string solver = "amg";   ///< "amg" (CG preconditioned by smoothed-aggregation AMG), "cg" (Jacobi-preconditioned CG), both warm-started from `initial`, or "ldlt"
  double cg_tolerance = 1e-12;  ///< relative residual
  const Eigen::VectorXd* initial = nullptr;  ///< warm start for "cg"
};

struct FlowResult {
  Eigen::VectorXd pressure;      ///< Pa per pore (unconnected pores: 0)
  Eigen::VectorXd throat_flux;   ///< m^3/s per throat, from throat_a to throat_b
  std::vector<std::uint8_t> boundary;  ///< per pore: 0 interior, 1 inlet, 2 outlet
  double flow_rate = 0;          ///< m^3/s out of the inlet pores
  double outflow_rate = 0;       ///< m^3/s into the outlet pores (equals flow_rate)
  double length_layers = 0, length_walls = 0, area = 0;  ///< m, m, m^2
  double permeability = 0;        ///< m^2 (walls convention)
  double permeability_layers = 0; ///< m^2 (layers convention)
  std::size_t inlet_pores = 0, outlet_pores = 0, unconnected_pores = 0;
  int iterations = 0;            ///< CG iterations (0 for the direct solver)
};

FlowResult solve_flow(const PoreNetwork& net, const FlowOptions& options = {});

}  // namespace rd::pore
