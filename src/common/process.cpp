#include "common/process.hpp"

#include <unistd.h>

#include <cstdlib>
#include <cstring>

namespace rd {

void default_passive_openmp_wait(char** argv) {
  if (std::getenv("OMP_WAIT_POLICY") != nullptr) return;
  // Under valgrind /proc/self/exe is the tool, not the program (its preload library is in
  // LD_PRELOAD): leave the policy alone there.
  if (const char* pre = std::getenv("LD_PRELOAD"); pre != nullptr && std::strstr(pre, "vgpreload") != nullptr) return;
  if (setenv("OMP_WAIT_POLICY", "passive", 0) != 0) return;
  execv("/proc/self/exe", argv);  // returns only on failure: go on as we are
}

}  // namespace rd
