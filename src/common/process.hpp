// reactdem: process set-up shared by the program and the benchmarks.
#pragma once

namespace rd {

/// The process environment reactdem runs best in, set before main's work by re-executing the
/// program once (/proc/self/exe, same arguments), because both settings are read only when the
/// process starts:
/// - OMP_WAIT_POLICY=passive: idle OpenMP threads sleep instead of spinning, which on a shared or
///   loaded machine is the difference between 0.5 and 5.5 M particle-steps/s on two threads
///   (issue 11, measured);
/// - GLIBC_TUNABLES=glibc.malloc.hugetlb=1: glibc's malloc asks for transparent huge pages
///   (madvise) for the heap and its large blocks. The pore network's build and flow solve touch
///   ~90 MB of fresh memory once; with 2 MB pages they ran in 0.51-0.60 s instead of 0.69-0.73 s
///   (8000 grains, one thread, interleaved runs, 2026-12-24; bench/results/
///   pore_2026-12-24_be009fd11911.md). No number changes: only where the memory lies. Ignored
///   where the kernel has THP off or glibc is older than 2.35.
/// A variable the user has set is kept as it is. Returns normally when nothing needs doing or
/// when the re-execution fails (the run then goes on as it is).
void default_process_environment(char** argv);

/// The variables default_process_environment sets, with the value it gives each one unset; the
/// provenance of every output records them (app/provenance.cpp).
struct ProcessSetting {
  const char* name;
  const char* value;
};
inline constexpr ProcessSetting kProcessEnvironment[] = {{"OMP_WAIT_POLICY", "passive"},
                                                         {"GLIBC_TUNABLES", "glibc.malloc.hugetlb=1"}};

/// Installs handlers for SIGINT and SIGTERM that only record the signal: a long run checks
/// stop_signal() between two chunks of work, writes its checkpoint and ends (exit 5). A second
/// signal of either kind ends the process at once (the default action), for a run that hangs.
void install_stop_handlers();
/// The signal that asked the run to stop (SIGINT or SIGTERM), 0 when none did.
int stop_signal();

}  // namespace rd
