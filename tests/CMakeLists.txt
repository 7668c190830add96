find_package(GTest REQUIRED)
include(GoogleTest)

# The reference databases and PHREEQC cases, copied into tests/data (tests/data/reference/README.md),
# so that a clone tests on its own; point it at another folder of the same layout to test against it.
set(REACTDEM_SHARED_DIR "${CMAKE_CURRENT_SOURCE_DIR}/data" CACHE PATH "the reference folder (holds reference/phreeqc/...)")

# reactdem_test(<target> <label> LINK <module targets> SOURCES <files>)
# One test program per module and label: a module's tests link that module (and what it links)
# only, so each module builds and passes its tests without the modules above it (DESIGN.md).
function(reactdem_test name label)
  cmake_parse_arguments(T "" "" "LINK;SOURCES" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LINK} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE REACTDEM_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
    REACTDEM_SHARED_DIR="${REACTDEM_SHARED_DIR}" REACTDEM_SOURCE_DIR_FOR_TESTS="${PROJECT_SOURCE_DIR}")
  reactdem_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS ${label} ENVIRONMENT "OMP_WAIT_POLICY=passive")
endfunction()

reactdem_test(test_common unit LINK reactdem_common SOURCES
  unit/test_config.cpp)
reactdem_test(test_dem_unit unit LINK reactdem_dem SOURCES
  unit/test_neighbor.cpp
  unit/test_engine_api.cpp
  unit/test_curve_metrics.cpp
  unit/test_team_share.cpp
  unit/test_simd_kernels.cpp)
# The pack-against-scalar checks are compiled as the DEM is (src/dem/CMakeLists.txt: no fused multiply-add).
target_compile_options(test_dem_unit PRIVATE -ffp-contract=off)
reactdem_test(test_dem physics LINK reactdem_dem SOURCES
  physics/test_contacts.cpp
  physics/test_bonds.cpp
  physics/test_conservation.cpp
  physics/test_damping_rolling.cpp
  physics/test_triaxial.cpp
  physics/test_servo_determinism.cpp
  physics/test_law_matrix.cpp
  physics/test_checkpoint.cpp)
reactdem_test(test_chem_unit unit LINK reactdem_chem SOURCES
  unit/test_thermo_db.cpp
  unit/test_pitzer.cpp
  unit/test_chem_core.cpp)
reactdem_test(test_chem physics LINK reactdem_chem SOURCES
  physics/test_chem_phreeqc.cpp
  physics/test_chem_pitzer.cpp
  physics/test_rate_laws.cpp
  physics/test_chem_models.cpp
  physics/test_batch_reactor.cpp
  physics/test_transport.cpp)
reactdem_test(test_pore physics LINK reactdem_pore SOURCES
  physics/test_pore_network.cpp)
reactdem_test(test_pore_unit unit LINK reactdem_pore SOURCES
  unit/test_amg.cpp)
# The coupler (above dem, pore and chem): network transport and alteration under constant boundary stress.
reactdem_test(test_coupler_unit unit LINK reactdem_coupler SOURCES
  unit/test_remap.cpp)
reactdem_test(test_coupler physics LINK reactdem_coupler SOURCES
  physics/test_network_transport.cpp
  physics/test_alteration.cpp)
# The application layer: outputs, scenario input errors, the diagnosis study front end.
reactdem_test(test_app unit LINK reactdem_app_lib SOURCES
  unit/test_fuzz.cpp
  unit/test_io.cpp
  unit/test_analysis.cpp
  input_errors/test_input_errors.cpp)
# The diagnosis of measured data (src/analysis through the app's forward models).
reactdem_test(test_diagnosis physics LINK reactdem_app_lib SOURCES
  physics/test_diagnosis.cpp)
reactdem_test(test_diagnosis_triaxial physics LINK reactdem_app_lib SOURCES
  physics/test_diagnosis_triaxial.cpp)
reactdem_test(test_prescribed_laws physics LINK reactdem_coupler SOURCES
  physics/test_prescribed_laws.cpp)
reactdem_test(test_diagnosis_alteration physics LINK reactdem_app_lib SOURCES
  physics/test_diagnosis_alteration.cpp)
reactdem_test(test_diagnosis_matrix slow LINK reactdem_app_lib SOURCES
  physics/test_diagnosis_matrix.cpp)

# Command-line behaviour: exit codes, messages, outputs of a short default run, export.
add_test(NAME cli.default_run_and_export
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_cli.sh $<TARGET_FILE:reactdem> ${CMAKE_CURRENT_BINARY_DIR}/cli_out)
set_tests_properties(cli.default_run_and_export PROPERTIES LABELS regression TIMEOUT 600)
add_test(NAME cli.sample_sweep_calibrate
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_studies.sh $<TARGET_FILE:reactdem> ${CMAKE_CURRENT_BINARY_DIR}/studies_out)
set_tests_properties(cli.sample_sweep_calibrate PROPERTIES LABELS regression TIMEOUT 900)
add_test(NAME cli.format2_sample
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_format2_sample.sh $<TARGET_FILE:reactdem>
                 ${CMAKE_CURRENT_SOURCE_DIR}/data/format2 ${CMAKE_CURRENT_BINARY_DIR}/format2_out)
set_tests_properties(cli.format2_sample PROPERTIES LABELS regression TIMEOUT 300)
add_test(NAME cli.chemistry
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_chem_cli.sh $<TARGET_FILE:reactdem> ${CMAKE_CURRENT_BINARY_DIR}/chem_out)
set_tests_properties(cli.chemistry PROPERTIES LABELS regression TIMEOUT 300)
add_test(NAME cli.pore_transport
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_pore_cli.sh $<TARGET_FILE:reactdem> ${CMAKE_CURRENT_BINARY_DIR}/pore_out)
set_tests_properties(cli.pore_transport PROPERTIES LABELS regression TIMEOUT 300)
add_test(NAME cli.alteration
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_alteration_cli.sh $<TARGET_FILE:reactdem> ${CMAKE_CURRENT_BINARY_DIR}/alteration_out)
set_tests_properties(cli.alteration PROPERTIES LABELS regression TIMEOUT 300)
add_test(NAME cli.alteration_pair_blocks
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_alteration_blocks.sh $<TARGET_FILE:reactdem> ${CMAKE_CURRENT_BINARY_DIR}/alteration_blocks_out)
set_tests_properties(cli.alteration_pair_blocks PROPERTIES LABELS regression TIMEOUT 600)
add_test(NAME cli.diagnose
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_diagnose_cli.sh $<TARGET_FILE:reactdem> ${CMAKE_CURRENT_BINARY_DIR}/diagnose_out)
set_tests_properties(cli.diagnose PROPERTIES LABELS regression TIMEOUT 300)
add_test(NAME cli.installed
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_install_cli.sh ${CMAKE_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/install_out)
set_tests_properties(cli.installed PROPERTIES LABELS regression TIMEOUT 300)
add_test(NAME cli.resume
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_resume_cli.sh $<TARGET_FILE:reactdem> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/resume_out)
set_tests_properties(cli.resume PROPERTIES LABELS regression TIMEOUT 600)
add_test(NAME cli.sample_file_errors
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_sample_file_errors.sh $<TARGET_FILE:reactdem> ${CMAKE_CURRENT_BINARY_DIR}/sample_errors_out)
set_tests_properties(cli.sample_file_errors PROPERTIES LABELS regression TIMEOUT 300)
