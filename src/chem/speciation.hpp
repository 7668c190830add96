// reactdem chemistry: aqueous speciation by Newton's method (one cell at a time; the workspace is
// per cell, so cells run in parallel without shared state).
//
// Unknowns: ln m of the basis species, the ionic strength I, ln a_w, the mass of water W (kg) and the
// moles xi transferred from every phase held at a given saturation (mineral equilibrium, or a gas at
// a given fugacity). Equations:
//   mass balance of every component j >= 1:  W sum_i nu_ij m_i = T_j + sum_c nu_cj xi_c
//   charge balance (replaces the H+ balance): W sum_i z_i m_i = Q   (or a fixed pH: ln a_H+ given)
//   water:                                    W (1/M_w + sum_i nu_iw m_i) = T_w + sum_c nu_cw xi_c
//   ionic strength:                           I = 1/2 sum_i z_i^2 m_i
//   water activity (PHREEQC's form, Parkhurst & Appelo 2013 eq. 2-19): a_w = 1 - 0.017 sum_i m_i
//     (Pitzer model: ln a_w from the osmotic coefficient, pitzer.hpp)
//   phase c:                                  log IAP_c - log K_c = target_c (0, or log10 fugacity/atm)
// with the mass action law for every secondary species
//   ln m_i = ln K_i + sum_j nu_ij (ln m_j + ln gamma_j) + nu_iw ln a_w - ln gamma_i.
// The Jacobian is analytic (including d ln gamma/dI); steps are limited to 4 in ln m and damped by a
// backtracking line search on the scaled residual. log K depends on I through the molar volumes;
// that dependence (and its derivative) is part of every iteration (system.hpp, update_log_k).
// Under the Pitzer model gamma depends on every molality: ln gamma and ln a_w are held fixed in each
// Newton solve and updated from its solution (a fixed-point outer iteration, as PHREEQC recomputes
// its Pitzer gammas between Newton iterations); the rest is unchanged.
#pragma once
#include <Eigen/Dense>
#include <optional>
#include <vector>
#include <string>
#include <vector>

#include "chem/system.hpp"
#include "common/constants.hpp"

namespace rd::chem {

/// A phase held at a fixed saturation during speciation.
struct PhaseConstraint {
  int phase = -1;           ///< index into ChemicalSystem::phase
  double log10_target = 0;  ///< SI for minerals (0 = equilibrium); log10 fugacity (atm) for gases
};

struct SpeciationInput {
  double temperature = 298.15;  ///< K
  double pressure = kAtmosphere;  ///< Pa
  Eigen::VectorXd totals;       ///< mol of every basis component (entry 0, H+, is not used: charge balance)
  double water_moles = kWaterMolesPerKg;  ///< mol of the H2O component (1 kg of water = 55.508 mol)
  double charge = 0.0;          ///< net charge of the solution (mol of elementary charge)
  /// Charge-balance option: by default H+ follows from the charge balance (Q = `charge`); with a
  /// fixed pH the H+ activity is given instead and the solution's charge is whatever results.
  std::optional<double> fixed_ph;
  std::vector<PhaseConstraint> constraints;
};

/// Buffers of the Newton iteration, kept with the state so that repeated solves (one per
/// right-hand side) do not allocate.
/// What the next solve's warm start reads from the last one, kept in the state (and in its
/// checkpoint, chem/state_io.hpp): the Newton Jacobian at the solution, the molalities and balance
/// sums of the last species evaluation (the predictor's total_change), and the Pitzer model's ln
/// gamma per species and ln a_w held fixed during one Newton solve (they depend on every molality;
/// the outer iteration recomputes them until they change by less than 1e-12, speciation.cpp).
/// The solve's scratch (the species derivatives, A M, A M D, residuals, LU) is per thread, reused
/// from solve to solve (speciation.cpp, ScratchLease), and the balance matrix per system
/// (ChemicalSystem::balance), so a state is small (issue 8: a network holds one per pore).
struct SpeciationWorkspace {
  Eigen::MatrixXd J;
  Eigen::VectorXd m, sums;
  Eigen::VectorXd pz_lng;
  double pz_ln_aw = 0.0;
};

/// The converged state of one solution.
struct AqueousState {
  Eigen::VectorXd ln_m;      ///< per species, ln molality (mol/kg)
  Eigen::VectorXd log_gamma; ///< per species, log10 activity coefficient
  double ionic_strength = 0; ///< mol/kg
  double ln_aw = 0;          ///< ln activity of water
  double water_kg = 1;       ///< kg
  Eigen::VectorXd xi;        ///< mol dissolved from each constrained phase (negative: precipitated/exsolved)
  Conditions cond;           ///< log K at the state's (T, P, I)
  SpeciationWorkspace work;
  Eigen::VectorXd solved_totals;  ///< the input this state solves (for the warm start's predictor)
  double solved_water = 0, solved_charge = 0;
  int iterations = 0;
  bool valid = false;        ///< a converged state (usable as a warm start)

  double ph() const;                                          ///< -log10 a(H+)
  double pe(const ChemicalSystem& s) const;                   ///< -log10 a(e-) (redox; NaN otherwise)
  double molality(const ChemicalSystem& s, const std::string& species) const;
  double activity_log10(int species) const;
};

/// Every component total is at least this (mol): a component absent from the recipe is numerically
/// zero but keeps the Newton iteration finite.
inline constexpr double kTraceTotal = 1e-30;
/// A total (mol) at most 100 x the trace floor is absent: what outputs report as 0, and why its
/// phases get no saturation index (an SI near -35 is the floor, not a finding). 100 x leaves room
/// for the floor carried with the water through a transport step and a change of water mass.
inline bool at_trace_floor(double total_mol) { return total_mol <= 100.0 * kTraceTotal; }
/// Raises every component total to kTraceTotal, except entry 0 (H+, set by the charge balance) and
/// the e- total of a redox system, which is signed (an oxidised solution holds fewer electrons than
/// its basis species: Fe+3 counts -1 against Fe+2).
void floor_totals(const ChemicalSystem& sys, Eigen::VectorXd& totals);

/// Solves the speciation. Warm-starts from `state` if it is valid, else from crude guesses.
/// Throws ModelError naming the components if it does not converge.
void speciate(const ChemicalSystem& sys, const SpeciationInput& in, AqueousState& state);

/// First-order change of a converged state when the component totals move by eps * (dT, dTw)
/// (dT per basis component, entry 0 unused; dTw for the H2O component): x + eps J^-1 (dF/dT) (dT, dTw),
/// with J the Newton Jacobian at the state (implicit-function theorem). No new Newton solve, hence
/// no solver noise: what a finite-difference Jacobian of rates with respect to totals needs.
void perturbed_state(const ChemicalSystem& sys, const SpeciationInput& in, const AqueousState& state,
                     const Eigen::VectorXd& dT, double dTw, double eps, AqueousState& out);

/// Speciates many cells, one input and one state per cell, in parallel over cells (OpenMP). The cells
/// are independent, so the results do not depend on the number of threads. The first failing cell
/// (lowest index) is reported as a ModelError naming it.
void speciate_cells(const ChemicalSystem& sys, const std::vector<SpeciationInput>& in, std::vector<AqueousState>& states);

/// The same solution in `factor` times the amount of water: the extensive parts of a converged
/// state (water, phase transfers, the totals it solves) scaled, the molalities kept; the stored
/// Jacobian is dropped (its water column no longer fits), so the next warm start has no predictor.
void scale_state(AqueousState& state, double factor);

/// Saturation index log10(IAP/K) of every phase.
Eigen::VectorXd saturation_indices(const ChemicalSystem& sys, const AqueousState& st);
/// The same into `si`, with `la` (log10 activities of the basis species) as work space: no
/// allocation once their sizes are set (the kinetics' right-hand side calls it for every rate).
void saturation_indices(const ChemicalSystem& sys, const AqueousState& st, Eigen::VectorXd& la, Eigen::VectorXd& si);
/// Total moles of every basis component in solution (entry 0: total H+ component).
Eigen::VectorXd component_totals(const ChemicalSystem& sys, const AqueousState& st);
/// Moles of the H2O component in solution (free water plus H2O bound in the formation reactions).
double water_component(const ChemicalSystem& sys, const AqueousState& st);
/// Redox: moles of every element valence of ChemicalSystem::valences in solution (empty otherwise).
Eigen::VectorXd valence_totals(const ChemicalSystem& sys, const AqueousState& st);
/// Net charge of the solution (mol).
double solution_charge(const ChemicalSystem& sys, const AqueousState& st);

/// log10 gamma and its derivative d(log10 gamma)/dI of species i at ionic strength I.
void activity_coefficient(const ChemicalSystem& sys, const Conditions& c, int i, double I, double& lg, double& dlg);

}  // namespace rd::chem
