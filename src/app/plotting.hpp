// reactdem: the program's own files (the plot scripts, the builtin database) and PNG plots by the
// small matplotlib scripts in scripts/ (Debian's python3-matplotlib).
//
// The files are found relative to the running binary: <bin>/../share/reactdem/{scripts,data} as
// `cmake --install` lays them out (so an installed or moved installation keeps working), else the
// source tree the binary was built from (a build folder).
#pragma once
#include <filesystem>
#include <string>
#include <vector>

namespace rd::app {
/// The folders searched, in order: the installed share/reactdem beside the binary, then the source tree.
std::vector<std::filesystem::path> resource_roots();
/// The first existing <root>/<relative> of resource_roots(); empty when none has it.
std::filesystem::path find_resource(const std::string& relative);
/// Runs scripts/<script> on the output folder `out`; its log goes to out/plot.log. A failure, or
/// scripts that cannot be found, warns (the data files are complete without the plot) unless `quiet`.
void run_plot_script(const std::string& script, const std::filesystem::path& out, bool quiet);
}  // namespace rd::app
