# Chemistry: knows nothing of DEM or the pore network.
add_library(reactdem_chem
  thermo_db.cpp)
target_include_directories(reactdem_chem PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(reactdem_chem PUBLIC reactdem_common fmt::fmt)
reactdem_warnings(reactdem_chem)
