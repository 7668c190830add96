// reactdem: what a run leaves in its output folder.
//   summary.json          headline numbers
//   run.h5                effective config, provenance, histories (tables), particle and bond
//                         snapshots, bond-break events; rewritten atomically at every checkpoint
//                         (attribute status = "partial" until the run completes)
//   run.xdmf              ParaView sidecar for the snapshots in run.h5 (particles, bonds, walls) of the
//                         run's first specimen; particles.xdmf, bonds.xdmf, walls.xdmf one kind each;
//                         with several specimens (a triaxial series) also <specimen>.xdmf (all
//                         grids) and <specimen>_{particles,bonds,walls}.xdmf, each one time series
//   histories/<name>.csv  CSV copies of the history tables
//   vtp/, <specimen>.pvd  with output.vtp: VTK particle dumps and their time series
//   run.log               the log (app/progress.hpp)
//   checkpoint.bin        until the run completes: what --resume continues from (app/run_checkpoint.hpp)
#pragma once
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "dem/engine.hpp"
#include "io/table.hpp"

namespace rd::app {

struct Snapshot {
  double time = 0.0;
  std::string specimen;                            ///< the test it belongs to (its history name)
  std::string label;
  std::vector<double> position, velocity, force;   // N x 3 row-major
  std::vector<double> radius;
  std::vector<std::int64_t> id, mineral;          ///< mineral: ids into `minerals`
  std::vector<std::string> minerals;               ///< the engine's mineral table (DemParams::minerals)
  std::vector<std::int64_t> connectivity;          // M x 2 particle indices of this snapshot
  std::vector<std::int64_t> bond_id, cement;
  std::vector<double> bond_radius, bond_normal_force, bond_force;  // bond_force M x 3 (on j)
  // The boundary as quadrilaterals: planar walls (platens, box walls) over the particles' extent
  // and each cylinder segment at its own radius.
  std::vector<double> wall_position;               ///< 4W x 3 corner positions (m)
  std::vector<std::int64_t> wall_connectivity;     ///< W x 4 corner indices
  std::vector<double> wall_stress;                 ///< W normal stress on the wall (Pa), compression +
  std::vector<std::int64_t> wall_kind;             ///< W: 0 planar wall, 1 cylinder segment
};

/// Fields on points (pores of a network) at one time, written to run.h5 under /<name> with a
/// ParaView sidecar <name>.xdmf (one vertex cell per point).
struct PointFields {
  std::string name;                    ///< "pores"
  double time = 0.0;                   ///< s
  std::vector<double> position;        ///< N x 3 row-major (m)
  struct Field {
    std::string name, unit;
    std::vector<double> values;        ///< N
  };
  std::vector<Field> fields;
};

/// Captures a snapshot of the engine's particles, bonds and walls; `specimen` names the test (one
/// XDMF time series per specimen), `detail` completes the label ("axial_strain=0.0100").
Snapshot capture(const dem::DemEngine& engine, const std::string& specimen, const std::string& detail);

class RunOutput {
 public:
  RunOutput(std::filesystem::path dir, nlohmann::json config, nlohmann::json provenance);

  /// The table of a named history (created with `columns` on first use).
  io::Table& history(const std::string& name, const std::vector<std::string>& columns);
  void add_snapshot(Snapshot s) { snapshots_.push_back(std::move(s)); }
  void set_points(PointFields p) { points_[p.name] = std::move(p); }
  /// A numeric dataset at an absolute path of run.h5 (with its unit as attribute "units").
  void set_dataset(const std::string& path, std::vector<double> values, const std::string& unit) {
    datasets_[path] = {std::move(values), unit};
  }
  /// The bond-break events of test `test` (a triaxial series runs several on one sample).
  void set_events(int test, const std::vector<dem::BondEvent>& ev) { events_[test] = ev; }
  /// Writes run.h5 (+ XDMF, CSVs) atomically; `complete` marks the final write.
  void write(bool complete);
  /// Also write VTK particle dumps (io/vtk.hpp): vtp/<specimen>_NNNN.vtp per snapshot and
  /// <specimen>.pvd per specimen (output.vtp).
  void set_vtp(bool on) { vtp_ = on; }
  /// Doubts about accepted input (ConfigDocument::warnings): printed on stderr now (unless
  /// `quiet`) and written to summary.json `input_warnings`.
  void set_input_warnings(const std::vector<std::string>& warnings, bool quiet);
  /// Writes summary.json atomically (the provenance, effective config and input warnings are added).
  void write_summary(nlohmann::json summary) const;
  const std::filesystem::path& dir() const { return dir_; }
  /// Everything added so far (histories, snapshots, events, point fields, datasets) as archive
  /// bytes for a run checkpoint, and back (config and provenance are the running process's own).
  std::vector<char> save() const;
  void load(const std::vector<char>& bytes);

 private:
  std::filesystem::path dir_;
  nlohmann::json config_, provenance_;
  std::vector<std::string> input_warnings_;
  bool vtp_ = false;
  std::map<std::string, io::Table> histories_;
  std::vector<Snapshot> snapshots_;
  std::map<int, std::vector<dem::BondEvent>> events_;
  std::map<std::string, PointFields> points_;
  std::map<std::string, std::pair<std::vector<double>, std::string>> datasets_;
  template <class A, class O> friend void io_output(A& a, O& o);
  void write_vtp() const;
};

/// Reads a history table back from a run file (for `reactdem export`).
io::Table read_history(const std::string& h5file, const std::string& name);

}  // namespace rd::app
