add_library(reactdem_common
  config.cpp
  process.cpp
  text.cpp
  units.cpp)
reactdem_module_includes(reactdem_common common)
target_link_libraries(reactdem_common PUBLIC ${REACTDEM_YAML} fmt::fmt nlohmann_json::nlohmann_json)
reactdem_warnings(reactdem_common)
