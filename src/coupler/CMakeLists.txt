# Coupler: above dem, pore and chem (which never include each other); below app.
add_library(reactdem_coupler
  cement.cpp
  packing_sync.cpp
  prescribed.cpp
  boundary_path.cpp
  alteration.cpp
  network_transport.cpp
  computed.cpp
  remap.cpp)
reactdem_module_includes(reactdem_coupler coupler)
target_link_libraries(reactdem_coupler PUBLIC reactdem_dem reactdem_pore reactdem_chem reactdem_common fmt::fmt)
reactdem_warnings(reactdem_coupler)
# GCC 12 reports false null dereferences inside std::vector of vectors after inlining (as in pore).
set_source_files_properties(network_transport.cpp PROPERTIES COMPILE_OPTIONS -Wno-null-dereference)
