#include "app/progress.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cstdio>

namespace rd::app {

Progress::Progress(bool quiet)
    : on_(!quiet && isatty(fileno(stderr))), start_(std::chrono::steady_clock::now()), last_(start_) {}

void Progress::update(const std::string& stage, long step, double sim_time, double fraction) {
  if (!on_) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_ < std::chrono::milliseconds(250)) return;
  last_ = now;
  const double wall = std::chrono::duration<double>(now - start_).count();
  const double eta = fraction > 1e-6 ? wall * (1.0 - fraction) / fraction : 0.0;
  fmt::print(stderr, "\r{:<18} step {:>9}  t = {:.4e} s  wall {:6.1f} s  ETA {:6.1f} s  [{:3.0f} %]   ", stage, step,
             sim_time, wall, eta, 100.0 * fraction);
  std::fflush(stderr);
}

void Progress::done() {
  if (on_) fmt::print(stderr, "\n");
}

}  // namespace rd::app
