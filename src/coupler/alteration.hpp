// reactdem coupler: coupled alteration under constant boundary stress (DESIGN.md section 3,
// "Coupling"). One coupled step (Lie operator split):
//   1. the chemistry gives the moles dissolved per bond and grain over dt from the current geometry;
//   2. moles x molar volume -> new cement ring volume -> new Rb (coupler/cement.hpp), new grain
//      radii; a bond whose Rb falls below removal_fraction Rb0 leaves ("dissolved"), a grain below
//      grain_min_radius_fraction of its initial radius leaves ("removed");
//   3. conservation, at run time: for every mineral, the solid volume the engine lost equals the
//      moles dissolved x molar volume (plus the cement or grain left when an item leaves, booked
//      as "detached") to `conservation_tolerance` relative, or ModelError names the bond or grain;
//   4. the DEM relaxes under the path's boundary stresses (boundary_path.hpp);
//   5. the chemistry follows the geometry; a row is recorded.
// dt adapts: no radius may change by more than `max_radius_change` of its initial value in one
// step (items that leave are exempt); a step that would is rejected and retried with a smaller
// dt; after an accepted step dt grows by at most 1.5x, up to dt_max and the chemistry's own step.
// Volumes of a step are evaluated at the geometry of its start (what the chemistry saw).
#pragma once
#include <array>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "coupler/boundary_path.hpp"
#include "coupler/chemistry.hpp"
#include "dem/boundary.hpp"

namespace rd::coupler {

struct AlterationSpec {
  BoundaryPath path;
  RelaxCriterion relax;
  double duration = 1.0;             ///< simulated time (s)
  bool stop_when_cement_gone = false;  ///< also stop when the chemistry is exhausted (no dissolving cement left where it acts)
  std::vector<dem::MineralId> stop_cements;  ///< the cements that must be gone for that (empty: every dissolving cement)
  double dt_initial = 0.01;          ///< (s)
  double dt_max = std::numeric_limits<double>::infinity();  ///< (s)
  double dt_min = 0.0;               ///< below this a rejected step is taken anyway (s); 0 = duration * 1e-9
  double max_radius_change = 0.02;   ///< largest |dR| / R0 of any bond or grain per step (-)
  double grain_min_radius_fraction = 0.3;  ///< grains below this fraction of their initial radius leave (-)
  double conservation_tolerance = 1e-9;    ///< relative, per mineral and step (-)
  long max_steps = 100000;           ///< coupled steps
  std::array<double, dem::kMaxMinerals> molar_volume{};    ///< m^3/mol by mineral id (0: that mineral does not dissolve)
  long permeability_every = 0;       ///< rows between permeability readings (0: never)
};

/// One row of histories/alteration (SI, compression positive; strains from the start of the
/// alteration). Column names in alteration_columns().
struct AlterationRow {
  double t = 0, dt = 0;
  double axial_strain = 0, lateral_strain = 0, volumetric_strain = 0;
  double sigma_axial = 0, sigma_lateral = 0, k0 = 0;
  double porosity = 0;
  double permeability = std::numeric_limits<double>::quiet_NaN();
  long bonds_intact = 0, broken_tension = 0, broken_shear = 0, bonds_dissolved = 0, grains_removed = 0;
  std::array<double, dem::kMaxMinerals> dissolved_mol{};  ///< cumulative, by mineral id (mol)
  Effluent effluent;
  double cement_volume = 0;     ///< intact bonds' cement (m^3)
  long relax_steps = 0;
  double unbalanced_ratio = 0, stress_error = 0;
  double conservation_error = 0;  ///< largest relative error of the step over the minerals, denominator at least the rounding floor / tolerance (-)
  long step = 0;                  ///< coupled step
};

/// Column names of an alteration row, with `minerals` (by mineral id; empty name = no column)
/// giving the dissolved_<Mineral>_mol columns. Same order as to_vector().
std::vector<std::string> alteration_columns(const std::array<std::string, dem::kMaxMinerals>& minerals);
std::vector<double> to_vector(const AlterationRow& r, const std::array<std::string, dem::kMaxMinerals>& minerals);

struct AlterationResult {
  std::vector<AlterationRow> rows;
  RelaxStats consolidation;
  long coupled_steps = 0, rejected_steps = 0;
  long relax_steps_total = 0, relax_steps_max = 0, relax_unconverged = 0;
  double max_conservation_error = 0;
  double max_stress_error = 0;     ///< largest servo error at the end of a relax (-)
  std::array<double, dem::kMaxMinerals> detached_m3{};  ///< volume that left with removed bonds and grains, by mineral
  std::string stop_reason;
  double chemistry_s = 0, relax_s = 0, sync_s = 0;  ///< wall time in dissolve(), relax and sync() (s)
};

using AlterationObserver = std::function<void(const dem::DemEngine&, const AlterationRow&)>;
using PermeabilityProbe = std::function<double(const dem::DemEngine&)>;

/// The coupled steps as a sequence, so that a run can stop between two of them, checkpoint
/// (save, with the engine's and the chemistry's own) and continue bit for bit (load).
class AlterationRun {
 public:
  explicit AlterationRun(const AlterationSpec& spec);
  /// The sample is on the path (consolidated with `consolidation`) and the chemistry made: the
  /// reference geometry and radii are taken and the first row recorded.
  void begin(dem::DemEngine& engine, ChemistryModel& chem, const RelaxStats& consolidation,
             const AlterationObserver& obs = {}, const PermeabilityProbe& probe = {});
  /// One coupled step (with its rejected tries); false once the run has ended (result() final).
  bool advance(dem::DemEngine& engine, ChemistryModel& chem, const AlterationObserver& obs = {},
               const PermeabilityProbe& probe = {});
  bool done() const { return done_; }
  const AlterationResult& result() const { return res_; }
  /// The state between two steps (rows and statistics included) as archive bytes, and back.
  std::vector<char> save() const;
  void load(const std::vector<char>& bytes);

 private:
  void record(const dem::DemEngine& engine, ChemistryModel& chem, double dt, const RelaxStats& rs, double cons_err,
              const AlterationObserver& obs, const PermeabilityProbe& probe);
  template <class A, class R> friend void io_alteration(A& a, R& run);

  AlterationSpec spec_;
  AlterationResult res_;
  dem::SampleGeometry g0_;
  std::unordered_map<std::int64_t, double> grain_r0_;  ///< initial radius by particle id (m)
  std::size_t n_grains0_ = 0;
  std::array<double, dem::kMaxMinerals> dissolved_{};  ///< cumulative by mineral id (mol)
  long step_ = 0;
  double t_ = 0.0, dt_ = 0.0;          ///< (s)
  bool done_ = false;
};

/// Runs the alteration on the sample in `engine` (built, bonded): apply the path, then coupled
/// steps until the duration (or the cement is gone). `probe` measures permeability when given.
AlterationResult run_alteration(dem::DemEngine& engine, ChemistryModel& chem, const AlterationSpec& spec,
                                const AlterationObserver& obs = {}, const PermeabilityProbe& probe = {});

/// The same, with the chemistry made by `make` once the sample is on the path (a model that
/// builds on the geometry, e.g. the pore network, sees the consolidated sample).
using ChemistryFactory = std::function<std::unique_ptr<ChemistryModel>(const dem::DemEngine&)>;
AlterationResult run_alteration(dem::DemEngine& engine, const ChemistryFactory& make, const AlterationSpec& spec,
                                const AlterationObserver& obs = {}, const PermeabilityProbe& probe = {},
                                std::unique_ptr<ChemistryModel>* keep = nullptr);

/// Total cement volume of the intact bonds (m^3) by mineral id, at the current geometry.
std::array<double, dem::kMaxMinerals> cement_volumes(const dem::DemEngine& engine);

}  // namespace rd::coupler
