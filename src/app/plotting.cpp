#include "app/plotting.hpp"

#include <fmt/format.h>

#include <cstdlib>
#include <system_error>

#include "common/text.hpp"

#ifndef REACTDEM_SOURCE_DIR
#define REACTDEM_SOURCE_DIR "."
#endif

namespace rd::app {

namespace fs = std::filesystem;

std::vector<fs::path> resource_roots() {
  std::vector<fs::path> roots;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) roots.push_back(exe.parent_path().parent_path() / "share" / "reactdem");
  roots.emplace_back(REACTDEM_SOURCE_DIR);
  return roots;
}

fs::path find_resource(const std::string& relative) {
  for (const auto& r : resource_roots())
    if (fs::exists(r / relative)) return r / relative;
  return {};
}

void run_plot_script(const std::string& name, const fs::path& out, bool quiet) {
  const fs::path script = find_resource("scripts/" + name);
  if (script.empty()) {
    if (!quiet) {
      std::vector<std::string> where;
      for (const auto& r : resource_roots()) where.push_back((r / "scripts").string());
      fmt::print(stderr, "warning: no plot: scripts/{} was found in none of {} (install with 'cmake --install'); the "
                         "data files are complete\n",
                 name, join(where, ", "));
    }
    return;
  }
  // Debian's interpreter (python3-matplotlib is a Debian package), whatever python3 is first on PATH.
  const std::string py = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  const std::string cmd =
      fmt::format("{} '{}' '{}' > '{}' 2>&1", py, script.string(), out.string(), (out / "plot.log").string());
  if (std::system(cmd.c_str()) != 0 && !quiet)
    fmt::print(stderr, "warning: plotting failed (see {}); the data files are complete\n", (out / "plot.log").string());
}

}  // namespace rd::app
