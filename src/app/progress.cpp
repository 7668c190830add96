#include "app/progress.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cstdio>
#include <ctime>

namespace rd::app {

namespace {
constexpr auto kTerminalEvery = std::chrono::milliseconds(250);
constexpr auto kRedirectedEvery = std::chrono::seconds(10);
constexpr auto kLogEvery = std::chrono::seconds(2);
}  // namespace

Progress::Progress(bool quiet, const std::filesystem::path& log_file)
    : terminal_(isatty(fileno(stderr)) != 0), quiet_(quiet), start_(std::chrono::steady_clock::now()),
      last_screen_(start_ - std::chrono::hours(1)), last_log_(last_screen_) {
  if (log_file.empty()) return;
  std::filesystem::create_directories(log_file.parent_path().empty() ? "." : log_file.parent_path());
  log_.open(log_file, std::ios::app);
  const std::time_t now = std::time(nullptr);
  char date[64];
  std::strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%S", std::localtime(&now));
  log_ << fmt::format("# reactdem {} run log, started {}\n# wall_s stage step t_s percent eta_s\n",
                      REACTDEM_VERSION, date);
  log_.flush();
}

double Progress::wall() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }

void Progress::update(const std::string& stage, long step, double sim_time, double fraction) {
  const auto now = std::chrono::steady_clock::now();
  const double w = wall();
  const double eta = fraction > 1e-6 ? w * (1.0 - fraction) / fraction : 0.0;
  const bool new_stage = stage != stage_;
  stage_ = stage;
  if (log_.is_open() && (new_stage || now - last_log_ >= kLogEvery)) {
    last_log_ = now;
    log_ << fmt::format("{:.1f} {} {} {:.6e} {:.1f} {:.1f}\n", w, stage, step, sim_time, 100.0 * fraction, eta);
    log_.flush();
  }
  if (quiet_) return;
  if (terminal_) {
    if (now - last_screen_ < kTerminalEvery) return;
    last_screen_ = now;
    fmt::print(stderr, "\r{:<18} step {:>9}  t = {:.4e} s  wall {:6.1f} s  ETA {:6.1f} s  [{:3.0f} %]   ", stage, step,
               sim_time, w, eta, 100.0 * fraction);
  } else {
    if (now - last_screen_ < kRedirectedEvery) return;
    last_screen_ = now;
    fmt::print(stderr, "reactdem: {} step {} t = {:.4e} s, wall {:.0f} s, ETA {:.0f} s ({:.0f} %)\n", stage, step,
               sim_time, w, eta, 100.0 * fraction);
  }
  std::fflush(stderr);
}

void Progress::note(const std::string& line) {
  if (log_.is_open()) {
    log_ << fmt::format("# {:.1f} s: {}\n", wall(), line);
    log_.flush();
  }
  if (!quiet_ && !terminal_) fmt::print(stderr, "reactdem: {}\n", line);
}

void Progress::done() {
  if (log_.is_open()) {
    log_ << fmt::format("# done after {:.1f} s\n", wall());
    log_.flush();
  }
  if (!quiet_ && terminal_) fmt::print(stderr, "\n");
}

}  // namespace rd::app
