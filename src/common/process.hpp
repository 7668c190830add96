// reactdem: process set-up shared by the program and the benchmarks.
#pragma once

namespace rd {

/// OpenMP's wait policy is read once, when the runtime loads (before main), so it cannot be set
/// from inside the program. With OMP_WAIT_POLICY unset this sets it to "passive" and re-executes
/// the program (/proc/self/exe, same arguments): idle threads then sleep instead of spinning, which
/// on a shared or loaded machine is the difference between 0.5 and 5.5 M particle-steps/s on two
/// threads (issue 11, measured). A user's own OMP_WAIT_POLICY is kept. Returns normally when
/// nothing needs doing or when the re-execution fails (the run then goes on with the default).
void default_passive_openmp_wait(char** argv);

/// Installs handlers for SIGINT and SIGTERM that only record the signal: a long run checks
/// stop_signal() between two chunks of work, writes its checkpoint and ends (exit 5). A second
/// signal of either kind ends the process at once (the default action), for a run that hangs.
void install_stop_handlers();
/// The signal that asked the run to stop (SIGINT or SIGTERM), 0 when none did.
int stop_signal();

}  // namespace rd
