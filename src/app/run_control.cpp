#include "app/run_control.hpp"

#include <fmt/format.h>

#include <csignal>

#include "common/error.hpp"
#include "common/process.hpp"

namespace rd::app {

RunControl::RunControl(double interval_s, double time_limit_s)
    : interval_s_(interval_s), time_limit_s_(time_limit_s), start_(std::chrono::steady_clock::now()), last_(start_) {}

bool RunControl::checkpoint_due() const {
  const auto now = std::chrono::steady_clock::now();
  return std::chrono::duration<double>(now - last_).count() > interval_s_ || !stop_reason().empty();
}

std::string RunControl::stop_reason() const {
  if (const int sig = stop_signal(); sig != 0) return sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : fmt::format("signal {}", sig);
  if (time_limit_s_ > 0.0 &&
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count() > time_limit_s_)
    return fmt::format("the time limit of {:g} s (--time-limit)", time_limit_s_);
  return {};
}

void RunControl::stop_if_asked(const std::string& resume) const {
  const std::string why = stop_reason();
  if (!why.empty()) throw StopRequested(fmt::format("stopped on {} after writing the checkpoint; {}", why, resume));
}

}  // namespace rd::app
