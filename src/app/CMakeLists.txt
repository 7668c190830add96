add_library(reactdem_app_lib
  progress.cpp
  provenance.cpp
  run_output.cpp
  run_control.cpp
  run_checkpoint.cpp
  sample_file.cpp
  ensemble.cpp
  studies.cpp
  scenario.cpp
  scenario_check.cpp
  plotting.cpp
  chem_scenario.cpp
  pore_bridge.cpp
  transport_scenario.cpp
  alteration_scenario.cpp
  diagnose_models.cpp
  diagnose_sample.cpp
  diagnose_triaxial.cpp
  diagnose_alteration.cpp
  diagnose_study.cpp)
reactdem_module_includes(reactdem_app_lib app)
target_link_libraries(reactdem_app_lib PUBLIC reactdem_analysis reactdem_coupler reactdem_dem reactdem_pore reactdem_chem reactdem_io reactdem_common CLI11::CLI11 nlohmann_json::nlohmann_json NLopt::nlopt
  OpenSSL::Crypto)
add_dependencies(reactdem_app_lib reactdem_git_stamp)
target_include_directories(reactdem_app_lib PRIVATE ${CMAKE_BINARY_DIR}/generated)  # git_commit.hpp only
target_compile_definitions(reactdem_app_lib PRIVATE
  REACTDEM_VERSION="${PROJECT_VERSION}"
  REACTDEM_BUILD_TYPE="${CMAKE_BUILD_TYPE}"
  REACTDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
reactdem_warnings(reactdem_app_lib)

add_executable(reactdem main.cpp)
target_link_libraries(reactdem PRIVATE reactdem_app_lib)
target_compile_definitions(reactdem PRIVATE REACTDEM_VERSION="${PROJECT_VERSION}")
reactdem_warnings(reactdem)

# `cmake --install BUILD --prefix DIR`: DIR/bin/reactdem with its plot scripts and builtin
# database in DIR/share/reactdem, where the binary looks for them first (plotting.hpp).
install(TARGETS reactdem RUNTIME DESTINATION bin)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/scripts/ DESTINATION share/reactdem/scripts FILES_MATCHING PATTERN "plot_*.py")
install(FILES ${PROJECT_SOURCE_DIR}/data/reactdem_co2brine.dat ${PROJECT_SOURCE_DIR}/data/pitzer.dat
        DESTINATION share/reactdem/data)
