add_library(reactdem_common
  config.cpp
  text.cpp
  units.cpp)
target_include_directories(reactdem_common PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(reactdem_common PUBLIC ${REACTDEM_YAML} fmt::fmt nlohmann_json::nlohmann_json)
reactdem_warnings(reactdem_common)
