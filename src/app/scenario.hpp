// reactdem: scenarios. One YAML file describes a run; parse_* validates all of it before any
// work starts, so a bad key fails in milliseconds, not after an hour of simulation.
#pragma once
#include <chrono>
#include <filesystem>
#include <functional>
#include <optional>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "app/sample_file.hpp"
#include "common/config.hpp"
#include "dem/compression.hpp"
#include "dem/engine.hpp"
#include "dem/sample_builder.hpp"

namespace rd::app {

/// The values of the `scenario:` key (one list for every reader).
inline const std::vector<std::string> kScenarioKinds = {"compression", "triaxial", "batch", "transport", "alteration"};

struct OutputSpec {
  long snapshots = 4;               ///< particle/bond snapshots over the loading (>= 2: first and last)
  double snapshot_strain = 0.0;     ///< > 0: a snapshot every this much axial strain instead (-)
  double snapshot_time = 0.0;       ///< > 0: a snapshot every this much alteration time instead (s)
  double checkpoint_interval = 60;  ///< wall-clock seconds between rewrites of run.h5 (s)
  bool plot = true;                 ///< write PNG plots (needs python3-matplotlib)
  bool vtp = false;                 ///< also VTK particle dumps: vtp/<specimen>_NNNN.vtp and <specimen>.pvd
};

struct CompressionScenario {
  std::string title;
  unsigned long seed = 1;
  dem::DemParams dem;
  dem::SampleSpec sample;
  std::string sample_file;                ///< non-empty: read the sample from this file
  bool sample_file_bonds = true;          ///< false: install new bonds with dem.bond on the read packing
  dem::CompressionSpec test;              ///< confining_stress is set per run from `confining`
  std::vector<double> confining;          ///< sigma_3 of each test on the same sample (Pa)
  double stop_after_peak = 0.0;           ///< also stop at this multiple of the strain at peak (-), 0 = off
  OutputSpec output;
};

struct RunOptions {
  std::string scenario_file;            ///< empty: the embedded default
  std::filesystem::path out = "out";
  int threads = 0;                      ///< 0: OpenMP default
  bool quiet = false;
  std::vector<std::string> overrides;   ///< --set KEY=VALUE
  bool resume = false;                  ///< --resume: continue from OUT/checkpoint.bin
  bool overwrite = false;               ///< --overwrite: discard an interrupted run's checkpoint in OUT
  double time_limit = 0.0;              ///< --time-limit: checkpoint and stop after this wall time (s), 0 none
  std::vector<std::string> command_line;  ///< argv, for the provenance
};

/// Loads the scenario file (or the default) and applies the overrides.
std::unique_ptr<ConfigDocument> load_scenario(const RunOptions& opt);
/// Validates a scenario of any kind (compression, triaxial, batch, transport, alteration) as
/// `reactdem run --check` does: every key, nothing run. InputError on the first problem.
void check_scenario(ConfigDocument& doc);
/// Validates and reads a compression scenario; every key is checked.
CompressionScenario parse_compression_scenario(ConfigDocument& doc);
/// Loads `file` with `overrides` and validates it; returns the document (its effective config).
std::unique_ptr<ConfigDocument> validated_scenario(const std::string& file, const std::vector<std::string>& overrides,
                                                   CompressionScenario* out = nullptr);
/// The `sample:` section (built from a spec, or read from `file`) into sc.sample / sc.sample_file.
void parse_sample_section(ConfigDocument& doc, ConfigNode smp, CompressionScenario& sc);
/// The `test:` section (the triaxial or compression test) into sc.test / sc.confining.
void parse_test_section(ConfigNode t, CompressionScenario& sc);
OutputSpec parse_output_section(ConfigNode o);

class RunOutput;
class Progress;
class RunControl;

struct SampleResult {
  dem::BuildReport build;
  std::size_t bonds = 0;
  double diameter = 0.0, height = 0.0;  ///< m
  SampleState state;                    ///< of a built sample, for save_sample
};
/// Checkpoints of a sample build in progress (issue 12: the build is checkpointed too). Between
/// chunks of the build, when `control` says one is due, `save(engine checkpoint, build state,
/// generator)` writes it and a stop that was asked for ends the run (StopRequested, with
/// `resume_hint`). `resume_engine` and `resume_build`, when set, are such a checkpoint's: the build
/// goes on from there (the caller has restored the generator).
struct BuildCheckpoints {
  RunControl& control;
  std::string resume_hint;
  std::function<void(const std::vector<char>& engine, const std::vector<char>& build, const std::mt19937_64& rng)> save;
  const std::vector<char>* resume_engine = nullptr;
  const std::vector<char>* resume_build = nullptr;
};
/// Sets the engine's time step: dem.time_step if given (refused with InputError above the stability
/// limit), else the critical time step estimate with its safety factor.
void set_run_time_step(dem::DemEngine& engine, const CompressionScenario& sc);
/// Builds the sample (or reads it from sample.file), installs the bonds and sets the time step.
/// `checkpoints`: null for a build that is not checkpointed (reactdem sample, sweeps).
SampleResult prepare_sample(dem::DemEngine& engine, const CompressionScenario& sc, std::mt19937_64& rng, Progress& progress,
                            const BuildCheckpoints* checkpoints = nullptr);

struct SeriesResult {
  nlohmann::json tests;         ///< one object per confining stress (the summary's "triaxial" list)
  std::vector<double> peaks;    ///< peak deviatoric stress per test (Pa)
  long consolidation_steps = 0, loading_steps = 0;
  nlohmann::json mohr_coulomb;  ///< null with fewer than two tests
  /// Tests that did not run as asked (consolidation cut by its step cap, servo error >= 100 %):
  /// the run writes its outputs and then fails (exit 3) instead of reporting success.
  std::vector<std::string> failures;
  /// Tests that ran but not quasi-statically (max inertia number above
  /// dem::kQuasiStaticInertiaNumber): reported, not failed.
  std::vector<std::string> warnings;
};
/// Where a series stands between two chunks of work: what a run checkpoint holds of it.
struct SeriesState {
  SeriesResult result;                    ///< the tests finished so far
  std::size_t test = 0;                   ///< index of the test in progress (== tests: all done)
  std::optional<dem::DemEngine> engine;   ///< that test's engine (empty: not begun)
  std::optional<dem::CompressionTest> run;
  double next_snap = 0.0;                 ///< axial strain of the next snapshot (-)
  double test_wall = 0.0;                 ///< wall time of the test in progress before this process (s)
};
/// Called when `control` says a checkpoint is due (the state is complete between two chunks);
/// after it returns the series stops if a stop was asked (StopRequested with `resume_hint`).
using SeriesCheckpoint = std::function<void(const SeriesState&)>;

/// One test per sc.confining on a copy of `base`; histories `<prefix>triaxial_<s3>MPa` (or
/// `compression` for a single test without prefix), snapshots and events from `event_offset`.
/// `state` is where to begin: empty for a new series, a checkpoint's for a resumed one.
SeriesResult run_triaxial_series(const dem::DemEngine& base, const CompressionScenario& sc, RunOutput& out,
                                 Progress& progress, const std::string& prefix, double progress_from, double progress_span,
                                 int event_offset, RunControl& control, const SeriesCheckpoint& checkpoint,
                                 const std::string& resume_hint, SeriesState state = {});

struct RunCheckpoint;
/// The scenario of a run: `opt`'s file and overrides, or for --resume the checkpoint's (read into
/// `ckpt`; InputError when it is a checkpoint of another kind than `kind`).
std::unique_ptr<ConfigDocument> run_document(const RunOptions& opt, RunCheckpoint& ckpt, const std::string& kind);
/// The prepared sample's part of a run checkpoint (scenario, generator, engine image, numbers).
void store_sample(RunCheckpoint& c, const std::string& kind, const ConfigDocument& doc, const RunOptions& opt,
                  const dem::DemEngine& sample, const SampleResult& s, long build_steps, const std::mt19937_64& rng);
/// The sample of a run that checkpoints (a compression or alteration run, `kind`), when `ckpt` does
/// not hold it yet: built from the scenario, or, on --resume of a run stopped during its build, the
/// build `ckpt` holds continued (the same sample, bit for bit). During the build it writes
/// checkpoints of the build in progress when `control` says one is due and stops when asked
/// (BuildCheckpoints); `wall0` is when this process began (the checkpoint's wall time). Afterwards
/// `ckpt` holds the prepared sample (store_sample); `build_steps` is the build's steps.
SampleResult build_run_sample(dem::DemEngine& engine, const CompressionScenario& sc, const ConfigDocument& doc,
                              const RunOptions& opt, const std::string& kind, RunCheckpoint& ckpt, RunControl& control,
                              Progress& progress, const std::string& resume_hint,
                              std::chrono::steady_clock::time_point wall0, long& build_steps);
/// Whether a resumed run's checkpoint holds its prepared sample (false: it stopped during the build).
bool holds_sample(const RunCheckpoint& c);
/// And back: `sample` takes the image; returns the numbers, `build_steps` the build's steps.
SampleResult restore_sample(const RunCheckpoint& c, const std::filesystem::path& dir, dem::DemEngine& sample,
                            long& build_steps);

/// The series part of a run checkpoint: `state` (the test in progress, the finished tests) and
/// `out`'s contents into `c`, and back (`sc` gives the specs of the tests).
void fill_series(RunCheckpoint& c, const SeriesState& state, const RunOutput& out);
SeriesState series_from(const RunCheckpoint& c, const CompressionScenario& sc);
/// A finished series as JSON text (every field; doubles round-trip exactly), and back
/// (InputError when the text is damaged).
std::string series_json(const SeriesResult& r);
SeriesResult series_result(const std::string& text);

/// Runs a scenario; returns the summary written to summary.json.
nlohmann::json run_scenario(const RunOptions& opt);
/// Builds (or reads) the scenario's sample, bonds it and saves it to OUT/sample.h5 (`reactdem
/// sample`); returns a summary of the sample.
nlohmann::json make_sample(const RunOptions& opt);

}  // namespace rd::app
