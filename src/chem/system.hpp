// reactdem chemistry: the chemical system of one problem, built once from a PHREEQC-format database
// and shared read-only by every cell. Structure of arrays over species and phases; no strings in
// the per-cell work (names are kept for output only).
//
// Basis ("components"): H+, H2O, and one master species per element valence the user selects
// ("Na", "Cl", "C" or "C(4)", "Ca", "Fe(3)", "Fe(2)", "C(-4)", ...). Redox states are decoupled:
// every selected valence is its own component and no reaction with e- is included (as PHREEQC's
// hematite reference case does with its redox-free Fe(III); Fe(II) produced by a reductive mechanism
// stays Fe(II)). Every database species whose reaction can be rewritten into the basis (directly or
// through other included species, e.g. (CO2)2 through CO2) is included.
//
// log K(T, P, I) of a formation reaction is the sum of the database reactions it is built from, each
//   log K(T) (analytical expression or van't Hoff, see thermo_db.hpp)
//   - dV (P - P0) / (R T ln 10),  P0 = 1 atm, only for P > P0   (phreeqc.dat, closing notes;
//     not for databases with LLNL_AQUEOUS_MODEL_PARAMETERS, as in PHREEQC: pressure_log_k),
// with dV from the molar volumes of the species (Redlich-type equation of Appelo, Parkhurst & Post
// 2014, GCA 125:49, eq. 7-9, as stated at the end of phreeqc.dat):
//   Vm = 41.84 (0.1 a1 + 100 a2/(2600 + p) + a3/(T - 228) + 1e4 a4/((2600 + p)(T - 228)))
//        - 1e5 W QBrn + z^2/2 Av sqrt(I)/(1 + a0 B sqrt(I)) + (i1 + i2/(T - 228) + i3 (T - 228)) I^i4
// (p in bar, Vm in cm3/mol), H2O: 18.016/rho; mineral volumes from -Vm of the phase.
#pragma once
#include <Eigen/Dense>
#include <array>
#include <string>
#include <vector>

#include "chem/pitzer.hpp"
#include "chem/thermo_db.hpp"
#include "chem/water.hpp"

namespace rd::chem {

/// Activity-coefficient models (log10 gamma; I = ionic strength, mol/kg).
enum class ActivityModel {
  kWateq,   ///< phreeqc.dat: -gamma a b -> -A z^2 sqrt(I)/(1 + B a sqrt(I)) + b I (Truesdell & Jones
            ///< 1974); no -gamma: Davies (1962) -A z^2 (sqrt(I)/(1+sqrt(I)) - 0.3 I) for ions and the
            ///< Setschenow form 0.1 I for neutral species (Parkhurst & Appelo 2013, eq. 2-3..2-5)
  kDavies,  ///< Davies for every ion, 0.1 I for neutral species
  kBDot,    ///< llnl.dat (Helgeson 1969): -A z^2 sqrt(I)/(1 + B a sqrt(I)) + Bdot I; neutral species 0,
            ///< CO2 by Drummond (1981) with the database's -co2_coefs
  kIdeal,   ///< gamma = 1
  kPitzer   ///< pitzer.dat: the Pitzer model of the database's PITZER block (pitzer.hpp)
};

/// The activity models' names, in the order of ActivityModel (the one list the scenario key
/// chemistry.activity_model, the --activity-model option and the error messages use).
const std::vector<std::string>& activity_model_names();
ActivityModel parse_activity_model(const std::string& name);  ///< one of activity_model_names()
std::string to_string(ActivityModel m);

struct SystemOptions {
  std::vector<std::string> components;  ///< element valences besides H and O: "Na", "Cl", "C", "Ca", ...
  /// Redox equilibrium (PHREEQC's default; Parkhurst & Appelo 2013, eq. 2-25..2-27): e- joins the basis
  /// (pe = -log10 a(e-) is a master variable), every species whose reaction has e- is included
  /// (Fe+3 from Fe+2, O2 and H2 from water, CH4 from carbonate), components name elements (a valence
  /// such as "Fe(3)" selects its element), and the operational electrons (the e- component, PHREEQC's
  /// "E") are conserved like any other component. false: every valence is its own component.
  bool redox = false;
  std::vector<std::string> phases;      ///< phases wanted for saturation indices and equilibria (all
                                        ///< phases that can be written in the basis when empty)
  ActivityModel activity = ActivityModel::kWateq;
  bool activity_from_database = true;   ///< B-dot when the database has LLNL_AQUEOUS_MODEL_PARAMETERS
};

/// An own-reaction of the database that a formation reaction is built from.
struct ReactionRef {
  int reaction = 0;   ///< index into ChemicalSystem::reactions
  double coef = 0.0;
};

/// One database reaction (species association or phase dissolution) for log K(T, P, I).
struct DbReaction {
  LogK log_k;
  std::vector<std::pair<int, double>> volume_terms;  ///< (species index in the system or -1 = H2O, coef of
                                                     ///< the species on the product side)
  double solid_volume = 0.0;  ///< cm3/mol of the phase (dissolution reactions)
};

struct ChemicalSystem {
  // Basis: 0 = H+, 1.. = selected master species. H2O is separate.
  std::vector<std::string> basis;             ///< master species names ("H+", "Na+", "CO3-2", ...)
  std::vector<std::string> basis_element;     ///< "H(1)", "Na", "C(4)", ..., "E" for e- (redox)
  int n_basis() const { return static_cast<int>(basis.size()); }
  /// Redox: the index of e- in the basis (and the species), -1 when redox is decoupled. e- carries
  /// no mass, no charge and no molality: it enters only through the formation coefficients.
  int electron = -1;
  /// Redox: the element valences that species carry ("Fe(+2)", "Fe(+3)", "C(+4)", "C(-4)", ...) and
  /// valence_nu (n_valences x n_species): atoms of the element at that valence per species, for
  /// totals per valence (W valence_nu m). A species with two elements of several valences and e- in its
  /// reaction has no unambiguous split and is left out of these totals.
  std::vector<std::string> valences;
  Eigen::MatrixXd valence_nu;
  /// The speciation's balance matrix (n_basis + 3 x n_species; rows: 0 charge, 1..nb-1 components,
  /// nb water, nb+1 ionic strength z^2/2, nb+2 sum of molalities) and, per component, whether every
  /// species carries it with nu >= 0 (its balance row is solved in log form). System-only: built once
  /// by build_system (build_balance), shared by every solution of the system.
  Eigen::MatrixXd balance;
  std::vector<char> log_form_rows;
  /// The sparsity of `balance` and `nu`, per species (CSR, built with them by build_balance): the
  /// rows of its column of `balance` that are nonzero, and the basis columns j < n_basis with
  /// nu(i, j) != 0, ascending. The speciation's Jacobian runs over these only.
  std::vector<int> balance_nz_start, balance_nz_row, nu_nz_start, nu_nz_col;
  /// The terms of A diag(m) D (the speciation's Jacobian of the balance sums; D = d ln m /
  /// d(ln m_b, I, ln a_w)) as a flat list in species order, built by build_balance: each adds
  /// balance(r, i) m_i d to entry `at` = r + c (n_basis + 3) of the column-major product. `d` is
  /// D(i, c) where that is a constant of the system (1 for a basis species' own column, nu(i, j),
  /// nu_w(i)); the terms of the I column (D(i, n_basis) = d ln m_i / dI, which depends on I) are
  /// listed apart with d unused.
  struct JacobianTerm {
    int at, species;
    double a, d;
  };
  std::vector<JacobianTerm> jacobian_terms, jacobian_terms_i;
  /// Redox: the valence of each basis species' element (Fe+2: 2, CO3-2: 4), NaN where the element
  /// has one valence only (Na+, Cl-) and for H+ and e-.
  std::vector<double> basis_valence;

  // Species (the first n_basis are the basis species themselves), SoA.
  std::vector<std::string> species;
  std::vector<double> z;                 ///< charge
  Eigen::MatrixXd nu;                    ///< n_species x n_basis formation coefficients
  Eigen::VectorXd nu_w;                  ///< H2O coefficient of the formation reaction
  std::vector<int> gamma_kind;           ///< 0 extended DH (a, b), 1 Davies, 2 neutral b I, 3 ideal, 4 CO2 Drummond,
                                         ///< 5 B-dot, 6 Pitzer (from all molalities: pitzer.hpp)
  std::vector<double> gamma_a, gamma_b;  ///< Angstrom, kg/mol
  /// Extra salting-out per species on top of the activity model (Setschenow 1889 form):
  /// log10 gamma += (extra_b + extra_b_t (T - 298.15 K)) I, in kg/mol and kg/(mol K). Empty: none
  /// (the scenario key chemistry.extra_salting_out fills them; the diagnosis' activity_model).
  std::vector<double> extra_b, extra_b_t;
  std::vector<std::array<double, 10>> vm;  ///< -Vm parameters (raw database values)
  std::vector<int> vm_n;                 ///< how many -Vm parameters were given (0 = no volume)
  std::vector<std::vector<ReactionRef>> formation;  ///< log K of formation = sum coef log K(reaction)

  // Phases, SoA.
  std::vector<std::string> phase;
  Eigen::MatrixXd phase_nu;              ///< n_phases x n_basis dissolution coefficients (products)
  Eigen::VectorXd phase_nu_w;
  std::vector<std::vector<ReactionRef>> phase_formation;
  std::vector<double> phase_vm;          ///< cm3/mol (0 if not given)
  std::vector<double> t_c, p_c_atm, omega;  ///< gases: critical T (K), P (atm), acentric factor
  std::vector<double> gas_k12_h2o;       ///< binary parameter with H2O(g) (GAS_BINARY_PARAMETERS)

  std::vector<DbReaction> reactions;
  struct Entry {
    int row, col;
    double value;
  };
  std::vector<int> vol_ionic;                        ///< species with ionic-strength volume terms
  /// Volume coefficient of species `col` in the formation of species (phase) `row`, for the columns in
  /// vol_ionic: log K(I) = log K0 - kappa sum value u_col(I).
  std::vector<Entry> vol_w_nz, phase_vol_w_nz;
  ActivityModel activity = ActivityModel::kWateq;
  // B-dot tables (llnl.dat).
  std::vector<double> llnl_t, llnl_a, llnl_b, llnl_bdot;
  std::array<double, 5> co2_coefs{};
  PitzerModel pitzer;  ///< the Pitzer parameters of the system's species (activity kPitzer)
  /// log K depends on P through the molar volumes; false for a database with
  /// LLNL_AQUEOUS_MODEL_PARAMETERS (llnl.dat), where PHREEQC computes no volumes.
  bool pressure_log_k = true;

  // Element composition of the basis species, for conservation checks.
  std::vector<std::string> elements;     ///< "C", "Ca", "Cl", "H", "Na", "O", ...
  Eigen::MatrixXd basis_composition;     ///< n_elements x (n_basis + 1) (last column: H2O)

  int species_index(const std::string& name) const;  ///< -1 if absent
  int phase_index(const std::string& name) const;
  int basis_index(const std::string& name_or_element) const;
};

/// Builds the system. InputError (naming the database) for unknown components or phases, with the
/// closest names the database has.
ChemicalSystem build_system(const ThermoDatabase& db, const SystemOptions& options);

/// Per-cell thermodynamic conditions: log10 K of every species and phase at (T, P), split into the
/// part at I = 0 and the ionic-strength terms of the molar volumes, so that log K(I) is cheap inside
/// the Newton iteration:  log K(I) = log K0 - kappa sum_s W_is u_s(I),  kappa = (P - P0)/(R T ln 10),
///   u_s(I) = z_s^2/2 Av sqrt(I)/(1 + a0_s B sqrt(I)) + b_s(T) I^i4_s   (cm3/mol).
struct Conditions {
  double temperature = -1;      ///< K
  double pressure = -1;         ///< Pa
  WaterProperties water;
  Eigen::VectorXd log_k0;       ///< per species (formation) at I = 0, log10
  Eigen::VectorXd phase_log_k0; ///< per phase at I = 0
  double kappa = 0;             ///< 1e-6 (P - P0)/(R T ln 10), 1/(cm3/mol); 0 for P <= P0
  Eigen::VectorXd vm_b, vm_i4;  ///< per species: b_s(T) and i4_s of the ionic-strength volume term
  double dh_a = 0.5, dh_b = 0.33, bdot = 0.04;  ///< activity-model parameters at T
  PitzerCoefficients pitzer;    ///< the Pitzer parameters at T (activity kPitzer)
  double a_phi = 0.39;          ///< Debye-Hueckel A_phi = A ln(10)/3 (kg^1/2 mol^-1/2), Pitzer model
  // At the ionic strength of the last update_log_k():
  double ionic_strength = -1;
  Eigen::VectorXd log_k, phase_log_k;    ///< log10 K at I
  Eigen::VectorXd dlog_k, phase_dlog_k;  ///< d log10 K / dI
  Eigen::VectorXd u, du;                 ///< work: ionic-strength volume terms (cm3/mol)
};

/// The (T, P) part of log K of everything (and the activity-model parameters at T).
void evaluate_conditions(const ChemicalSystem& sys, double temperature, double pressure, Conditions& out);
/// log K and d log K/dI at ionic strength I (after evaluate_conditions); the phases' only if `phases`.
void update_log_k(const ChemicalSystem& sys, double ionic_strength, Conditions& c, bool phases = true);
/// Both, for callers that want log K at (T, P, I) at once.
void evaluate_conditions(const ChemicalSystem& sys, double temperature, double pressure, double ionic_strength,
                         Conditions& out);

/// Fills sys.balance and sys.log_form_rows from the species (build_system calls it; a system
/// whose species are changed afterwards must call it again).
void build_balance(ChemicalSystem& sys);

/// The master species a component names (as build_system reads it: "Fe(3)" is "Fe(+3)"; under redox
/// the element's), or nullptr when the database has none.
const MasterSpecies* find_master(const ThermoDatabase& db, const std::string& component, bool redox);

/// The element of an element valence: "Fe(+3)" -> "Fe", "C(4)" -> "C", "Na" -> "Na".
std::string element_of(const std::string& element_valence);
/// The valence of an element valence: "Fe(+3)" -> 3, "C(-4)" -> -4, "Fe(3)" -> 3; false without one.
bool valence_of(const std::string& element_valence, double& valence);
/// The one spelling of an element valence in everything a user reads or writes (inputs, JSON keys,
/// table columns, HDF5 and XDMF names), PHREEQC's input spelling (its SOLUTION and SELECTED_OUTPUT
/// -totals): "Fe(+3)" -> "Fe(3)", "C(+4)" -> "C(4)", "C(-4)" -> "C(-4)", "Na" -> "Na". Databases
/// keep their own ("Fe(+3)" in phreeqc.dat); this maps them at the output boundary.
std::string valence_label(const std::string& element_valence);

/// Element counts of a formula ("CaHCO3+", "(CO2)2", "Fe2(OH)2+4"); the charge suffix is ignored.
std::vector<std::pair<std::string, double>> parse_formula(const std::string& formula);

}  // namespace rd::chem
