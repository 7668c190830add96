// reactdem DEM: servo-controlled compression tests on a built sample.
//   triaxial: every wall a stress servo to sigma_3, then both platens move at a constant axial
//             strain rate while the lateral wall (cylinder segments or side walls) holds sigma_3;
//   uniaxial: sigma_3 = 0, lateral walls removed;
//   oedometric: rigid lateral wall (zero lateral strain), constant axial strain rate.
// Strains are from wall positions (compression positive); stresses from wall forces.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "dem/boundary.hpp"
#include "dem/engine.hpp"

namespace rd::dem {

/// Inertia number I = eps_dot d sqrt(rho / p) below which a test is quasi-static (-): GDR MiDi
/// (2004), Eur. Phys. J. E 14, 341-365, quasi-static regime I < 1e-3.
inline constexpr double kQuasiStaticInertiaNumber = 1e-3;

enum class LateralBoundary : std::uint8_t { servo, rigid, free };

struct CompressionSpec {
  double confining_stress = 1e6;      ///< sigma_3 (Pa), compression positive
  LateralBoundary lateral = LateralBoundary::servo;
  double strain_rate = 1.0;           ///< axial strain rate (1/s), both platens share it
  double strain_limit = 0.02;         ///< stop at this axial strain (-)
  double post_peak_drop = 0.0;        ///< also stop when q < (1 - drop) q_peak after the peak (-); 0 = off
  long history_interval = 200;        ///< steps between history rows
  double min_strain = 0.005;          ///< no post-peak stop below this axial strain (-): the start of
                                      ///< loading has stress transients of a few % of sigma_3
  double consolidation_tolerance = 0.01;  ///< relative servo error accepted before loading (-)
  long max_consolidation_steps = 200000;
  bool operator==(const CompressionSpec&) const = default;
};

/// One row of the time history (SI, compression positive). Wall stresses are means over the
/// steps since the previous row; everything else is read at the row's step.
struct CompressionRow {
  double time, axial_strain, lateral_strain, volumetric_strain;
  double axial_stress, lateral_stress, deviatoric_stress;
  double love_zz, love_mean;
  double porosity, coordination, kinetic_energy, unbalanced_ratio, inertia_number;
  long step, bonds_intact, broken_tension, broken_shear, broken_dissolved;
};

/// Column names of CompressionRow, with units, in the order of to_vector().
const std::vector<std::string>& compression_columns();
std::vector<double> to_vector(const CompressionRow& r);

struct CompressionResult {
  std::vector<CompressionRow> rows;
  long consolidation_steps = 0;
  long loading_steps = 0;
  bool consolidated = true;           ///< false: the step cap ended consolidation before the tolerance
  double peak_deviatoric_stress = 0.0;
  double axial_strain_at_peak = 0.0;
  double max_inertia_number = 0.0;
  double max_confining_error = 0.0;   ///< max |sigma_lat / sigma_3 - 1| during loading (-)
  double max_confining_error_to_peak = 0.0;  ///< the same up to the peak of q (-)
};

/// Observer called after every history row (and may write snapshots / checkpoints).
using CompressionObserver = std::function<void(const DemEngine&, const CompressionRow&)>;

/// The test as a sequence of chunks, so that a run can stop between two of them, checkpoint
/// (save) and later continue (load) bit for bit. Each advance() is one consolidation chunk of
/// 200 steps or one history interval of loading; the state between two advances is this object
/// plus the engine.
class CompressionTest {
 public:
  /// `stop_after_peak` > 0 also ends the loading at that multiple of the strain at the running
  /// peak once the deviatoric stress has fallen below 90 % of it (the post-peak branch is then
  /// recorded).
  CompressionTest(CompressionSpec spec, double stop_after_peak = 0.0) : spec_(spec), stop_after_peak_(stop_after_peak) {}
  /// Runs the next chunk on `engine` (the sample with walls "bottom"/"top" + lateral boundary);
  /// `obs` sees every history row. Returns false once the test has ended (result() is final).
  bool advance(DemEngine& engine, const CompressionObserver& obs = {});
  bool done() const { return stage_ == Stage::done; }
  bool loading() const { return stage_ == Stage::loading || stage_ == Stage::done; }
  const CompressionResult& result() const { return res_; }
  const CompressionSpec& spec() const { return spec_; }

  /// The state between two advances (spec included) as archive bytes (common/archive.hpp), and
  /// back; load() refuses a buffer of another spec with InputError.
  std::vector<char> save() const;
  void load(const std::vector<char>& bytes);

 private:
  enum class Stage : std::uint8_t { start, consolidating, loading, done };
  void begin_loading(DemEngine& engine, const CompressionObserver& obs);
  CompressionRow record(DemEngine& engine, const CompressionObserver& obs, double sum_axial, double sum_lateral, long n_mean);
  template <class A, class T> friend void io_test(A& a, T& t);

  CompressionSpec spec_;
  double stop_after_peak_ = 0.0;
  Stage stage_ = Stage::start;
  CompressionResult res_;
  SampleGeometry g0_;                              ///< geometry at the start of loading
  double mean_d_ = 0.0, rho_dyn_ = 0.0;            ///< mean grain diameter (m), dynamic density (kg/m3)
  std::vector<double> error_strain_, error_value_; ///< (axial strain, servo error) per row (-)
};

/// Runs the whole test at once (CompressionTest::advance until it ends).
CompressionResult run_compression(DemEngine& engine, const CompressionSpec& spec, const CompressionObserver& obs = {},
                                  double stop_after_peak = 0.0);

}  // namespace rd::dem
