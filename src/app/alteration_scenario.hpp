// reactdem: `scenario: alteration` - a sample built (or read), put on a boundary path, altered by
// prescribed dissolution (coupler/prescribed.hpp) under constant boundary stress, then optionally
// tested in a triaxial series side by side with the unaltered sample (the seed paper's comparison,
// computed). Keys: docs/alteration.md. Outputs: histories/alteration.csv (/histories/alteration in
// run.h5), particle and bond snapshots through time, summary.json `alteration: {initial, final}`
// with the CSV's keys, alteration.png.
#pragma once
#include <nlohmann/json.hpp>

#include "app/scenario.hpp"
#include "common/config.hpp"

namespace rd::app {

/// Validates an alteration scenario without running it (reactdem run --check).
void check_alteration_scenario(ConfigDocument& doc);
nlohmann::json run_alteration_scenario(const RunOptions& opt);

}  // namespace rd::app
