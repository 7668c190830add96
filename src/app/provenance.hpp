// reactdem: provenance written into every output (commit with a "-dirty" suffix for a tree with
// uncommitted changes, compiler, libraries, threads, host, date; the command line and the
// SHA-256 of the scenario text when given).
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace rd::app {
nlohmann::json provenance(int threads, const std::vector<std::string>& command_line = {},
                          const std::string& scenario_text = {});
/// SHA-256 of `text`, 64 lowercase hex digits (OpenSSL).
std::string sha256_hex(const std::string& text);
}
