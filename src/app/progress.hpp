// reactdem: progress line (step, simulated time, wall time, ETA) on a terminal; silent otherwise.
#pragma once
#include <chrono>
#include <string>

namespace rd::app {

class Progress {
 public:
  /// Enabled only when stderr is a terminal and `quiet` is false.
  explicit Progress(bool quiet);
  /// `fraction` of the whole job done (0..1) in the named stage.
  void update(const std::string& stage, long step, double sim_time, double fraction);
  void done();

 private:
  bool on_;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace rd::app
