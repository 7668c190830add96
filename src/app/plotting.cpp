#include "app/plotting.hpp"

#include <fmt/format.h>

#include <cstdlib>

#ifndef REACTDEM_SOURCE_DIR
#define REACTDEM_SOURCE_DIR "."
#endif

namespace rd::app {

namespace fs = std::filesystem;

void run_plot_script(const std::string& name, const fs::path& out, bool quiet) {
  const fs::path script = fs::path(REACTDEM_SOURCE_DIR) / "scripts" / name;
  if (!fs::exists(script)) return;
  // Debian's interpreter (python3-matplotlib is a Debian package), whatever python3 is first on PATH.
  const std::string py = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  const std::string cmd =
      fmt::format("{} '{}' '{}' > '{}' 2>&1", py, script.string(), out.string(), (out / "plot.log").string());
  if (std::system(cmd.c_str()) != 0 && !quiet)
    fmt::print(stderr, "warning: plotting failed (see {}); the data files are complete\n", (out / "plot.log").string());
}

}  // namespace rd::app
