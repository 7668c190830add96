// reactdem: when a long run writes its checkpoint and when it stops early. A run asks between
// two chunks of work (a consolidation chunk, a history row, a coupled step): checkpoint_due()
// after output.checkpoint_interval of wall time, or at once when a stop was asked (SIGINT,
// SIGTERM: common/process.hpp; or --time-limit, as LAMMPS' `timer timeout`); after writing the
// checkpoint, stop_if_asked() ends the run with StopRequested (exit 5) and the way to continue.
#pragma once
#include <chrono>
#include <filesystem>
#include <string>

namespace rd::app {

class RunControl {
 public:
  /// `interval_s`: wall seconds between checkpoints (s); `time_limit_s`: wall seconds this process
  /// may run before it checkpoints and stops (s), <= 0 for no limit.
  RunControl(double interval_s, double time_limit_s);
  bool checkpoint_due() const;
  void checkpoint_written() { last_ = std::chrono::steady_clock::now(); }
  /// Why the run should stop ("SIGTERM", "the time limit of 3600 s"), empty when it should not.
  std::string stop_reason() const;
  /// Throws StopRequested when a stop was asked. `resume` says how to continue the run in `out`
  /// ("reactdem run --resume OUT", or why it cannot be resumed).
  void stop_if_asked(const std::string& resume) const;

 private:
  double interval_s_, time_limit_s_;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace rd::app
