// reactdem: PNG plots by the small matplotlib scripts in scripts/ (Debian's python3-matplotlib).
#pragma once
#include <filesystem>
#include <string>

namespace rd::app {
/// Runs scripts/<script> on the output folder `out`; its log goes to out/plot.log. A failure warns
/// (the data files are complete without the plot) unless `quiet`.
void run_plot_script(const std::string& script, const std::filesystem::path& out, bool quiet);
}  // namespace rd::app
