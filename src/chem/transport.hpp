// reactdem chemistry: reactive transport of component totals between kinetic cells (the pores of
// a network or the cells of a 1-D column), knowing nothing of how the graph was made.
//
// Transported per cell: the totals of every basis component (entry 0, H+, follows from the charge
// balance), the H2O component and the net charge, i.e. extensive amounts u (mol), carried by the
// cell's free water W (kg; from the speciation of reacting cells, transported with the rest; the
// H2O component differs from it by the water bound in species, e.g. 1.8 % in a 1 m CO2 brine). Per coupling step dt (Lie operator split):
//   1. advection, explicit upwind on the water fluxes q (kg/s): du_i/dt = sum_in q c_up - sum_out q c_i,
//      c = u / W, in sub-steps with Courant number <= 1 (a uniform chain at Courant 1 is PHREEQC's
//      exact shift);
//   2. dispersion/diffusion, explicit on the exchange rates e (kg/s) between cells:
//      du_a/dt = e (c_b - c_a), in sub-steps with sum e dt / W <= 1/3 per cell (PHREEQC's limit on
//      the mixing factor);
//   (or both at once by backward Euler, TransportGraph::implicit, for pore networks)
//   3. reactions: every cell's kinetic minerals over dt with CVODE (KineticCell), in parallel over
//      cells (OpenMP; the cells are independent, so results do not depend on the thread count).
// Inflow brings the boundary solution's composition per kg of water; outflow takes the outlet
// cell's. Conservation is booked: inflow - outflow - reacted - accumulated, per component.
// Units: kg, mol, s.
#pragma once
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "chem/batch.hpp"

namespace rd::chem {

/// How a coupling step splits transport and reactions (ReactiveTransport::step).
enum class Split {
  lie,     ///< transport over dt, then reactions over dt (first order in dt)
  strang,  ///< reactions over dt/2, transport over dt, reactions over dt/2 (second order)
  /// The transport over dt is computed first and handed to every reacting cell as a constant
  /// source of its amounts while it reacts over dt (the sequential non-iterative approach with the
  /// transport as a source term; e.g. Yeh & Tripathi 1989 on the splitting of reactive transport):
  /// the end state holds the same transported amounts plus what reacted, as Lie's, but a cell never
  /// reacts as a closed batch of fresh inflow, so no relaxation from it is resolved every step.
  source,
};
/// The scenario names of Split ("lie", "strang", "source"), in that order.
const std::vector<std::string>& split_names();

struct TransportGraph {
  std::vector<int> a, b;          ///< connections between cells
  Eigen::VectorXd flow;           ///< kg water / s from a to b (negative: from b to a)
  Eigen::VectorXd exchange;       ///< kg water / s of dispersive-diffusive exchange (>= 0)
  std::vector<std::pair<int, double>> inflow;   ///< (cell, kg/s) of boundary solution entering
  std::vector<std::pair<int, double>> outflow;  ///< (cell, kg/s) leaving the network
  /// (cell, kg/s) dispersive exchange with the boundary solution at the inlet (PHREEQC mixes its
  /// first cell with solution 0 at flux boundaries; the solute that diffuses back leaves the column).
  std::vector<std::pair<int, double>> inlet_exchange;
  /// Backward-Euler advection and dispersion (for pore networks, whose smallest pores would
  /// force an explicit scheme into millions of sub-steps): the matrix
  /// diag(W/dt + outflow + exchange) - upstream inflow - exchange, built (with its ILUT
  /// preconditioner) once per dt and solved per component by BiCGSTAB to a true residual of 1e-13
  /// in the 1-norm (SparseLU the fallback); conservative to that (flux form), first order in dt.
  bool implicit = false;
};

/// A 1-D column of `cells` equal cells posed as PHREEQC's TRANSPORT poses it (Parkhurst & Appelo
/// 2013, USGS TM 6-A43, TRANSPORT keyword): cell length dx (m), water per cell W (kg), time per
/// shift dt (s, one cell volume advected), dispersivity alpha (m), diffusion coefficient De (m2/s).
/// Flow q = W / dt from cell to cell, boundary solution into cell 0, outflow from the last cell;
/// dispersion coefficient D_L = alpha' v + De with v = dx / dt and alpha' = alpha (1 + 1/cells)
/// when `correct_dispersion` (PHREEQC's -correct_disp for flux boundaries), exchanged between
/// neighbours as e = D_L W / dx^2 (PHREEQC's mixing factor D_L dt / dx^2 per shift); flux
/// (Danckwerts) boundaries: no dispersive exchange with the boundary solution.
TransportGraph chain_graph(int cells, double dx, double water_kg, double time_per_shift, double dispersivity,
                           double diffusion, bool correct_dispersion);

struct TransportProblem {
  const ChemicalSystem* sys = nullptr;
  TransportGraph graph;
  SpeciationInput boundary;       ///< the inflowing solution (its totals for its own water)
  double boundary_water_kg = 1;   ///< kg of free water in `boundary` (AqueousState::water_kg)
  std::vector<BatchProblem> cells;  ///< initial solution, kinetic minerals, tolerances per cell
};

struct TransportTotals {
  Eigen::VectorXd in, out, reacted, stored;  ///< mol per basis component (entry 0, H+, is not booked)
  Eigen::VectorXd stored0;                   ///< mol per basis component at t = 0
  /// mol added by the trace floor (chem::floor_totals: a cell's total is kept >= kTraceTotal) after
  /// transport and after reactions: a source the scheme itself adds, at most cells x 1e-30 mol per
  /// component and step, booked so that a component absent from the brines (all its totals at the
  /// floor) balances too (unbooked it showed a relative error of 1.2).
  Eigen::VectorXd floored;
  /// worst |stored - stored0 - in + out - reacted - floored| / scale over the components
  double relative_error() const;
};

class ReactiveTransport {
 public:
  explicit ReactiveTransport(const TransportProblem& problem);
  ~ReactiveTransport();
  /// One coupling step of dt seconds. Lie: transport (advection, dispersion) then reactions over
  /// dt. Strang: reactions over dt/2, transport, reactions over dt/2 (second order in dt; as
  /// PHREEQC's TRANSPORT, whose shift falls in the middle of each time step's reactions). Source:
  /// the transport's change of every reacting cell spread over the reactions' dt (Split::source).
  void step(double dt, Split split = Split::lie);
  double time() const { return t_; }
  std::size_t cells() const { return cells_.size(); }
  KineticCell& cell(std::size_t i) { return *cells_[i]; }
  const KineticCell& cell(std::size_t i) const { return *cells_[i]; }
  /// Moles reacted per cell and reaction since the start (dissolution > 0).
  const std::vector<Eigen::VectorXd>& reacted() const { return reacted_; }
  /// The outflow's mean composition over the last step (totals per kg water), and its water (kg/s).
  const Eigen::VectorXd& effluent_per_kg() const { return effluent_; }
  double outflow_water_rate() const;
  double water_in_kg() const { return water_in_; }  ///< cumulative inflow (kg)
  double water_stored_kg() const;
  double cell_water_kg(std::size_t i) const { return water_[i]; }  ///< cell i's free water (kg)
  const TransportTotals& balance() const { return bal_; }
  /// The integration counters of every cell, summed in cell order.
  BatchStats stats() const;
  int last_advection_substeps() const { return nadv_; }
  int last_dispersion_substeps() const { return ndisp_; }
  /// New rates on the same connections (the flow changed: cement dissolved): `g`'s flow, exchange,
  /// inflow, outflow and inlet exchange replace the problem's; the cells keep their water. Throws
  /// ModelError when `g` has other connections.
  void set_rates(const TransportGraph& g);
  const TransportGraph& graph() const { return p_.graph; }
  /// The whole mutable state (every cell, the booked balance, the clock, the effluent, the graph's
  /// rates, and the backward-Euler matrix's step and carrier water, rebuilt on load) into or
  /// out of a checkpoint: a transport made from the same problem and loaded continues bit for bit.
  void save(ArchiveWriter& a) const;
  void load(ArchiveReader& a);

 private:
  void transport(double dt);
  void transport_implicit(double dt);
  void factorise(double dt, const std::vector<double>& water);
  template <class A, class Self> static void io_state(A& a, Self& self);  // save / load (transport.cpp)
  // Reactions over dt; with `sources` (per cell, per second: Split::source) each cell gains its
  // source while it reacts.
  void react(double dt, const std::vector<Eigen::VectorXd>* sources = nullptr);
  Eigen::VectorXd amounts(std::size_t i) const;  // (totals[0..nb), H2O component, charge, free water kg)
  TransportProblem p_;
  std::vector<std::unique_ptr<KineticCell>> cells_;
  std::vector<Eigen::VectorXd> reacted_;
  std::vector<double> water_;  // kg of free water per cell
  Eigen::VectorXd boundary_per_kg_, effluent_;
  double t_ = 0, water_in_ = 0;
  int nadv_ = 0, ndisp_ = 0;
  TransportTotals bal_;
  struct Implicit;  // the backward-Euler matrix and its solvers (per dt)
  std::unique_ptr<Implicit> implicit_;
};

}  // namespace rd::chem
