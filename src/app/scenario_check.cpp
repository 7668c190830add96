// reactdem: validation of a scenario of any kind without running it (`reactdem run --check`).
#include "app/alteration_scenario.hpp"
#include "app/chem_scenario.hpp"
#include "app/scenario.hpp"
#include "app/transport_scenario.hpp"

namespace rd::app {

void check_scenario(ConfigDocument& doc) {
  const std::string kind = scenario_kind(doc);
  if (kind == "batch") parse_batch_scenario(doc);
  else if (kind == "transport") check_transport_scenario(doc);
  else if (kind == "alteration") check_alteration_scenario(doc);
  else parse_compression_scenario(doc);
}

}  // namespace rd::app
