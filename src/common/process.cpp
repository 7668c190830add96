#include "common/process.hpp"

#include <signal.h>
#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <cstring>

namespace rd {
namespace {
// The one global of the program: a signal handler can reach nothing else (POSIX allows it to
// write only a volatile sig_atomic_t).
volatile std::sig_atomic_t g_stop_signal = 0;

extern "C" void record_stop(int sig) {
  g_stop_signal = sig;
  // The next SIGINT/SIGTERM takes the default action: a second Ctrl-C ends a hung run.
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
}
}  // namespace

void install_stop_handlers() {
  struct sigaction sa {};
  sa.sa_handler = record_stop;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

int stop_signal() { return g_stop_signal; }

void default_process_environment(char** argv) {
  // Under valgrind /proc/self/exe is the tool, not the program (its preload library is in
  // LD_PRELOAD): leave the environment alone there.
  if (const char* pre = std::getenv("LD_PRELOAD"); pre != nullptr && std::strstr(pre, "vgpreload") != nullptr) return;
  bool changed = false;
  for (const ProcessSetting& v : kProcessEnvironment)
    if (std::getenv(v.name) == nullptr) changed |= setenv(v.name, v.value, 0) == 0;
  if (changed) execv("/proc/self/exe", argv);  // returns only on failure: go on as we are
}

}  // namespace rd
