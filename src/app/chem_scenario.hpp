// reactdem: chemistry scenarios and the `brine` command (the YAML boundary of src/chem).
//
//   scenario: batch
//   chemistry: {database: builtin | FILE, extra_definitions: [FILE...], components: [Na, Cl, C, Ca],
//               phases: [...], activity_model: database | wateq | davies | bdot | ideal}
//   brine: {temperature, pressure, water, molalities: {Na: 1, Cl: 1}, co2_saturated, co2_fugacity,
//           co2_model: phreeqc | duan_sun, ph (fixed; default charge balance), water_vapour,
//           equilibrate_with: [...]}
//   system: closed | open            (open: CO2(g) kept at the saturation fugacity)
//   kinetics: {porosity, minerals: [{phase, moles, area, area_model, specific_area, area_exponent,
//              porosity_exponent, rate | reactions}]}  (porosity: phi0 of the porosity area model)
//   solver: {rtol, atol, max_steps}
//   output: {time_grid: {from, to, per_decade} | times: [...], plot}
// Outputs: summary.json, run.h5 (config, provenance, the `kinetics` table), histories/kinetics.csv,
// kinetics.png.
#pragma once
#include <memory>
#include <optional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "app/scenario.hpp"
#include "chem/batch.hpp"
#include "chem/brine.hpp"
#include "chem/transport.hpp"
#include "io/table.hpp"

namespace rd::app {

/// The `scenario:` key of a document ("compression", "triaxial", "batch").
std::string scenario_kind(ConfigDocument& doc);

struct ChemistrySetup {
  chem::ThermoDatabase db;
  chem::ChemicalSystem sys;
  std::string database_file;
};

/// Reads a `chemistry:` section (database, components, phases, activity model, extra salting-out)
/// and builds the chemical system; errors name the key.
std::unique_ptr<ChemistrySetup> read_chemistry_section(ConfigNode node, const std::string& scenario_file);

/// Resolves a database name: "builtin" is data/reactdem_co2brine.dat; a relative path is taken
/// from the scenario's folder, then from data/.
std::string resolve_database(const std::string& name, const std::string& scenario_file);

struct BatchScenario {
  std::unique_ptr<ChemistrySetup> chem;
  chem::BrineRecipe brine;
  chem::BatchProblem problem;   ///< `initial` and `phi_co2` are filled when the brine is made
  std::vector<std::shared_ptr<chem::RateLaw>> laws;
  bool plot = true;
};

/// Reads `chemistry`, `brine`, `kinetics` and `solver` (shared by batch and transport scenarios).
/// `chemistry`: the chemistry section already opened by the caller (which read keys of its own
/// there, e.g. an alteration's `mode`); null = root.section("chemistry").
void read_kinetic_setup(ConfigNode& root, const std::string& scenario_file, BatchScenario& sc,
                        const ConfigNode* chemistry = nullptr);
/// A pore network takes each pore's mineral areas and amounts from its geometry (the cement rings
/// and grain surfaces it exposes), so a kinetic mineral's area_model other than constant would be
/// ignored there: refused, naming the mineral (`root` the scenario's root, for the location).
void refuse_area_models_on_networks(ConfigNode& root, const chem::BatchProblem& p);
/// The history column of an element valence: "Ca" -> "Ca_molal", "Fe(+3)" -> "Fe(3)_molal",
/// "C(-4)" -> "C(-4)_molal" (chem::valence_label, the one spelling).
std::string molality_column(const std::string& element);

/// The solution columns of every chemistry history (kinetics.csv, effluent.csv): one molality per
/// basis element (e- left out), Ca_molal and Fe_molal where the components lack them (the fixed
/// columns of the issues), and under redox equilibrium one molality per element valence
/// (Fe(2)_molal, Fe(3)_molal, C(4)_molal, C(-4)_molal: chem::valence_totals) and pe. Molalities in mol/kg.
struct SolutionColumns {
  explicit SolutionColumns(const chem::ChemicalSystem& sys);
  std::vector<std::string> names;
  /// Appends this state's values, in the order of `names`.
  void append(const chem::AqueousState& st, std::vector<double>& row) const;

 private:
  const chem::ChemicalSystem* sys_;
  std::vector<int> fe_basis_;  ///< basis entries summed into Fe_molal (when no basis element is Fe)
  bool ca_missing_ = false, fe_sum_ = false;
};
/// Reads a brine recipe section.
chem::BrineRecipe read_brine(ConfigNode b);
/// The key `split` of a transport section: one of chem::split_names(), `fallback` when absent.
chem::Split parse_split(ConfigNode& transport, const std::string& fallback);
/// Reads and validates every key of a batch scenario (builds the chemical system).
BatchScenario parse_batch_scenario(ConfigDocument& doc);
/// Makes the brine of a parsed batch scenario, puts it in the problem and integrates the batch.
chem::BatchResult solve_batch(BatchScenario& sc, chem::Brine& brine);
/// The same from a brine made before (by make_brine on the same chemistry and recipe).
chem::BatchResult solve_batch(BatchScenario& sc, const chem::Brine& brine);
/// The `kinetics` history of a batch result (t_s, pH, <element>_molal, SI_, dissolved_, rate_, ...).
io::Table kinetics_table(const BatchScenario& sc, const chem::BatchResult& res);
/// Runs a batch scenario; returns the summary (also in OUT/summary.json).
/// The integration counters of one cell or of many summed (summary.json `integration`):
/// cvode_steps, rhs_evaluations (with the Jacobian's), jacobian_evaluations, error_test_failures,
/// convergence_failures, speciation_solves, speciation_newton_iterations, for kinetic cells
/// cell_steps (calls of advance), cvode_steps_per_cell_step, speciations_per_cell_step, and with
/// `with_cpu` the CPU times cpu_integration_s and cpu_per_rhs_us (left out where a resumed run
/// must equal the uninterrupted one: the alteration summary).
nlohmann::json integration_json(const chem::BatchStats& stats, bool with_cpu);
nlohmann::json run_batch_scenario(const RunOptions& opt);

struct BrineCommand {
  double temperature = 323.15, pressure = 1e7, nacl = 0.0;
  bool co2_saturated = false;
  std::vector<std::string> equilibrate_with;
  std::vector<std::string> components{"Na", "Cl", "C", "Ca", "Mg", "Fe(3)"};
  /// --components was given: every one must exist. Otherwise the defaults the database lacks
  /// (pitzer.dat has no Fe(3)) are left out, and `dropped_components` in the JSON names them.
  bool components_given = false;
  std::string database = "builtin";
  std::string activity = "database";
  std::string co2_model = "phreeqc";  ///< or duan_sun
  bool redox = false;                 ///< --redox: redox equilibrium (pe a master variable)
  std::optional<double> ph;           ///< fixed pH instead of the charge balance
  /// --molality EL=VALUE: any brine (K=2.5, Cl=2.5; Ca=1, Cl=2; S(6)=0.5 ...), mol/kg water, added
  /// to --nacl's Na and Cl; an element not among `components` is added to them.
  std::vector<std::string> molalities;
  /// --salt NAME=VALUE: a salt of chem::salt_names() (NaCl, KCl, CaCl2, MgCl2, Na2SO4), mol/kg
  /// water, as its elements (chem::salt_ions), added like --molality.
  std::vector<std::string> salts;
  std::vector<std::string> extra_definitions;  ///< --extra-definitions FILE (PHREEQC data blocks)
};
/// The input warnings of a run plus its inlet and initial brines' (chem::Brine::warnings: a model used
/// outside its stated range), prefixed "inlet brine: " and "initial brine: ".
std::vector<std::string> with_brine_warnings(std::vector<std::string> warnings, const chem::Brine& inlet,
                                             const chem::Brine& initial);

/// `reactdem brine`: the equilibrium state as JSON.
nlohmann::json brine_report(const BrineCommand& cmd);

}  // namespace rd::app
