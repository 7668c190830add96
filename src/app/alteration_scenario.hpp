// reactdem: `scenario: alteration` - a sample built (or read), put on a boundary path, altered by
// prescribed dissolution (coupler/prescribed.hpp) under constant boundary stress, then optionally
// tested in a triaxial series side by side with the unaltered sample (the seed paper's comparison,
// computed). Keys: docs/alteration.md. Outputs: histories/alteration.csv (/histories/alteration in
// run.h5), particle and bond snapshots through time, summary.json `alteration: {initial, final}`
// with the CSV's keys, alteration.png.
#pragma once
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "app/scenario.hpp"
#include "common/config.hpp"

namespace rd::app {

/// Validates an alteration scenario without running it (reactdem run --check).
void check_alteration_scenario(ConfigDocument& doc);
nlohmann::json run_alteration_scenario(const RunOptions& opt);

}  // namespace rd::app

namespace rd::app {

struct CompareOptions {
  std::vector<std::string> scenarios;  ///< alteration scenario files
  std::filesystem::path out = "compare";
  int jobs = 2;
  std::vector<std::string> overrides;  ///< --set for every run
};
/// `reactdem compare A.yaml B.yaml ... --out DIR`: each alteration scenario runs in DIR/<n>_<stem>/
/// (`jobs` processes at a time); DIR/compare.csv holds one row per scenario (scenario, title, then
/// the final alteration row's keys) and DIR/compare.png overlays the histories that matter
/// (axial strain, k0, bonds intact, dissolved moles). Returns {scenarios: [...]} as written to
/// DIR/compare.json.
nlohmann::json run_compare(const CompareOptions& opt);

}  // namespace rd::app
