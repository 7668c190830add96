# Pore network: knows nothing of DEM or chemistry. CGAL is linked here alone (header-only, GMP).
find_package(CGAL REQUIRED)
add_library(reactdem_pore
  packing.cpp
  geometry.cpp
  builder.cpp
  conductance.cpp
  flow.cpp
  amg.cpp
  nearest.cpp)
reactdem_module_includes(reactdem_pore pore)
target_link_libraries(reactdem_pore PUBLIC reactdem_common Eigen3::Eigen fmt::fmt PRIVATE CGAL::CGAL)
reactdem_warnings(reactdem_pore)
# GCC 12 reports false null dereferences inside Eigen 3.4 sparse storage and CGAL 5.5 cell bases.
set_source_files_properties(flow.cpp amg.cpp builder.cpp PROPERTIES COMPILE_OPTIONS -Wno-null-dereference)
