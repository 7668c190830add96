// reactdem: provenance written into every output (commit, compiler, libraries, threads, host).
#pragma once
#include <nlohmann/json.hpp>

namespace rd::app {
nlohmann::json provenance(int threads);
}
