// reactdem: progress of a long run. On a terminal: one line rewritten in place (step, simulated
// time, wall time, ETA) every 0.25 s; on a redirected stderr: a full line every 10 s; and always,
// when a log file is given, a thermo-style line in it (OUT/run.log) at every stage change and at
// most every 2 s: wall_s, stage, step, t_s, percent, eta_s. `quiet` silences stderr only.
#pragma once
#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>

namespace rd::app {

class Progress {
 public:
  /// `log_file` empty: no log. The folder is created.
  explicit Progress(bool quiet, const std::filesystem::path& log_file = {});
  /// `fraction` of the whole job done (0..1) in the named stage.
  void update(const std::string& stage, long step, double sim_time, double fraction);
  /// A free line in the log (and on a redirected stderr unless quiet).
  void note(const std::string& line);
  void done();

 private:
  bool terminal_, quiet_;
  std::ofstream log_;
  std::string stage_;
  std::chrono::steady_clock::time_point start_, last_screen_, last_log_;
  double wall() const;
};

}  // namespace rd::app
