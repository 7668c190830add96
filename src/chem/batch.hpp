// reactdem chemistry: batch reactor with kinetic minerals, integrated by SUNDIALS CVODE (BDF,
// Newton iteration, dense direct linear solver, a finite-difference Jacobian along the speciation's
// sensitivity, see batch_jacobian).
//
// Formulation ("reaction extents"): the state is the extent y_k (mol) of every kinetic reaction k;
// the solution's component totals are T = T0 + sum_k nu_k y_k (and the water component likewise), so
// every element and the charge are conserved by construction; the speciation is solved inside the
// right-hand side,  dy_k/dt = A_m(n_m) r_k(speciate(T(y))),  n_m = n_m0 - sum_{k of m} y_k.
// Open systems keep CO2(g) at a fixed fugacity as an equilibrium constraint of the speciation (the
// gas is then a source of C, H and O; its transfer is reported).
// Reactive surface area (m^2): constant A0; "grain": A0 (n/n0)^p, p = 2/3 for shrinking spheres
// (Lasaga 1998), any p >= 0 by the scenario key area_exponent; "specific": s M n (m^2/kg x kg/mol x
// mol); "porosity": A0 (phi/phi0)^q (n/n0)^p, the porosity-based law of continuum reactive
// transport codes (PFLOTRAN's SURFACE_AREA_POROSITY_POWER and SURFACE_AREA_VOL_FRAC_POWER; Lichtner
// 1988's 2/3 powers as defaults), with phi = phi0 + sum_m Vm_m (n0_m - n_m) / V_b over the cell's
// kinetic minerals (Vm the database's -Vm, V_b the bulk volume the water fills at phi0). n0 is the
// amount at which A0 was given (`area_moles`), not the amount at the start of a step: a stepped
// cell integrates the same law as one batch run. The coupler sets areas per cell.
#pragma once
#include <Eigen/Dense>
#include <memory>
#include <string>
#include <vector>

#include "chem/rates.hpp"

namespace rd {
class ArchiveWriter;
class ArchiveReader;
}  // namespace rd

namespace rd::chem {

enum class AreaModel { kConstant, kGrain, kSpecific, kPorosity };

struct KineticMineral {
  std::string name;
  int phase = -1;             ///< phase index (for Omega)
  double moles0 = 1.0;        ///< mol at t = 0
  double molar_mass = 0.1;    ///< kg/mol
  AreaModel area_model = AreaModel::kConstant;
  double area0 = 1.0;         ///< m^2 at t = 0 (constant, grain)
  double specific_area = 0;   ///< m^2/kg (specific)
  double area_exponent = 2.0 / 3.0;  ///< p of the grain and porosity models, A ~ (n/n0)^p (2/3: shrinking spheres)
  double porosity_exponent = 2.0 / 3.0;  ///< q of the porosity model, A ~ (phi/phi0)^q (-)
  double molar_volume = 0;    ///< m^3/mol (the database's -Vm): its share of the porosity change
  /// mol at which area0 holds, the n0 of the grain and porosity laws (< 0: moles0 when the cell or
  /// batch run starts). advance() leaves it; set_mineral() re-bases it.
  double area_moles = -1;
  /// m^2 at the current amount; `porosity_ratio` phi/phi0 for the porosity model (porosity_ratio()).
  double area(double moles, double porosity_ratio = 1.0) const;
};

struct KineticReaction {
  std::string name;           ///< "Calcite", "Hematite:reductive"
  int mineral = 0;            ///< index into BatchProblem::minerals
  Eigen::VectorXd nu;         ///< basis coefficients released per mol of mineral (dissolution)
  double nu_w = 0.0;          ///< H2O released per mol
  std::shared_ptr<const RateLaw> law;
};

struct BatchProblem {
  const ChemicalSystem* sys = nullptr;
  SpeciationInput initial;    ///< the solution at t = 0 (closed-system totals)
  double phi_co2 = 1.0;       ///< for the partial-pressure P_CO2 convention
  std::vector<KineticMineral> minerals;
  std::vector<KineticReaction> reactions;
  bool open_co2 = false;      ///< keep CO2(g) at `co2_fugacity_atm`
  double co2_fugacity_atm = 0;
  double rtol = 1e-9;         ///< CVODE relative tolerance
  double atol = 1e-15;        ///< CVODE absolute tolerance (mol)
  long max_steps = 200000;
  std::vector<double> times;  ///< output times (s), increasing, > 0
  /// A converged state near `initial` to start the speciation from (e.g. the brine's own state);
  /// without it the first speciation starts cold. Not owned.
  const AqueousState* warm_start = nullptr;
  double warm_start_scale = 1.0;  ///< `initial` holds this many times the warm start's water
  /// The porosity area model: the cell's porosity phi0 when its minerals hold area_moles (-), and
  /// its bulk volume (m^3; <= 0: the initial water's volume at 1000 kg/m^3 over phi0, set when the
  /// cell or run starts).
  double porosity0 = 0;
  double bulk_volume = 0;
};

/// phi / phi0 of a cell whose kinetic minerals hold `moles` (mol per mineral): 1 when no mineral
/// follows the porosity model; phi = phi0 + sum_m Vm_m (area_moles_m - n_m) / V_b, at least 0.
double porosity_ratio(const BatchProblem& p, const std::vector<double>& moles);
/// Fills what a run takes as given when a problem starts: every mineral's area_moles (its moles0
/// when unset) and the bulk volume of the porosity model. InputError when a mineral follows the
/// porosity model without phi0 or a molar volume.
void resolve_area_references(BatchProblem& p);

/// Reaction written as "Fe2O3 + 0.25 CH4 + 3.5 H+ = 2 Fe+2 + 0.25 CO3-2 + 2.25 H2O": the first term
/// is the mineral; the others must be species of the system. Checks the element and charge balance.
void parse_kinetic_reaction(const ChemicalSystem& sys, const std::string& mineral_formula, const std::string& text,
                            Eigen::VectorXd& nu, double& nu_w);
/// The dissolution reaction of a phase in the basis.
void phase_reaction(const ChemicalSystem& sys, int phase, Eigen::VectorXd& nu, double& nu_w);

struct BatchRecord {
  double t = 0;
  AqueousState state;
  Eigen::VectorXd extents;    ///< mol per reaction
  Eigen::VectorXd rates;      ///< mol/s per reaction
  Eigen::VectorXd si;         ///< per phase
  double f_co2_atm = 0;
};

struct BatchStats {
  long steps = 0, rhs_evals = 0, rhs_evals_jacobian = 0, jacobian_evals = 0, newton_iters = 0, speciations = 0,
       speciation_iterations = 0;
  double cpu_integration_s = 0;  ///< CPU seconds inside CVode()
  long continuations = 0;        ///< kinetic cells: times CVODE reached max_steps and was called again
  long advances = 0;             ///< kinetic cells: calls of advance() with reactions (one per step)
  long error_test_failures = 0, convergence_failures = 0;  ///< CVODE's rejected steps, by cause
  BatchStats& operator+=(const BatchStats& o);
};

struct BatchResult {
  std::vector<BatchRecord> records;  ///< t = 0 and every requested time
  BatchStats stats;
};

BatchResult run_batch(const BatchProblem& problem);

/// One kinetic cell (a batch reactor, a pore, a column cell): the solution, its kinetic minerals
/// with amounts and areas that the owner may set between steps (the pore network's exposure maps),
/// and CVODE (BDF, dense Newton, the batch reactor's Jacobian), taken from the advancing thread's
/// pool for each advance (batch.cpp, CvodeLease) and re-initialised there.
/// advance(dt) integrates the extents over dt and folds them into the solution's totals and the
/// minerals' amounts, so that the next step (after the owner has changed the totals, e.g. by
/// transport) starts from there. Not copyable; one per cell.
class KineticCell {
 public:
  explicit KineticCell(const BatchProblem& problem);  ///< problem.times is not used
  ~KineticCell();
  KineticCell(const KineticCell&) = delete;
  KineticCell& operator=(const KineticCell&) = delete;

  /// Integrates over dt (s); returns the moles reacted per reaction in this step (dissolution > 0).
  /// Throws ModelError naming the time when CVODE fails.
  /// With `source` (per second: the totals of every component, the H2O component, the charge;
  /// n_basis + 2 entries), the solution gains source x t during the step while it reacts (the
  /// transport of a step spread over it: ReactiveTransport's Split::source) and source x dt in all.
  const Eigen::VectorXd& advance(double dt, const Eigen::VectorXd* source = nullptr);
  /// The solution the next step starts from (totals per component, water, charge).
  const SpeciationInput& solution() const;
  void set_solution(const Eigen::VectorXd& totals, double water_moles, double charge);
  /// Amount (mol) and, for the constant-area model, area (m^2) of mineral m.
  void set_mineral(std::size_t m, double moles, double area);
  double moles(std::size_t m) const;
  /// The speciated solution at the end of the last step (speciates on demand).
  const AqueousState& state();
  const BatchProblem& problem() const;
  const BatchStats& stats() const;
  /// The cell's whole mutable state (solution, mineral amounts and areas, the speciation's warm
  /// start, the counters) into or out of a checkpoint: a cell made from the same problem and
  /// loaded continues bit for bit as the saved one would have. CVODE keeps nothing between steps
  /// (advance() re-initialises it), so it is not part of the state.
  void save(ArchiveWriter& a) const;
  void load(ArchiveReader& a);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The common case: one kinetic mineral dissolving by its phase's reaction at constant area `area`
/// (m^2) from `moles` (mol), in the closed solution `initial`; the output times are left empty.
BatchProblem single_mineral_problem(const ChemicalSystem& sys, const SpeciationInput& initial, double phi_co2,
                                    const std::string& phase, double moles, double area,
                                    std::shared_ptr<const RateLaw> law);

/// dy/dt at extents y (mol/s per reaction), and the Jacobian CVODE is given: forward differences,
/// h_k = 1e-5 max(|y_k|, 1e-8 n_m0, 1e3 atol), with the solution at y + h from the speciation's
/// first-order response to the totals (perturbed_state, no solver noise) where that response is
/// small, else from a new speciation.
Eigen::VectorXd batch_rates(const BatchProblem& problem, const Eigen::VectorXd& y);
Eigen::MatrixXd batch_jacobian(const BatchProblem& problem, const Eigen::VectorXd& y);

/// Element totals (mol) of a solution state, in the order of ChemicalSystem::elements.
Eigen::VectorXd element_totals(const ChemicalSystem& sys, const AqueousState& st);

}  // namespace rd::chem
