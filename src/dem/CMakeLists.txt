add_library(reactdem_dem
  bond_forces.cpp
  boundary.cpp
  boundary_forces.cpp
  checkpoint.cpp
  compression.cpp
  contact_history.cpp
  curve_metrics.cpp
  dem_config.cpp
  engine.cpp
  forces.cpp
  integrate.cpp
  measure.cpp
  neighbor.cpp
  pair_forces.cpp
  parallel_bond.cpp
  relax.cpp
  sample_builder.cpp
  servo.cpp
  spatial_sort.cpp
  storage.cpp
  time_step.cpp)
reactdem_module_includes(reactdem_dem dem)
target_link_libraries(reactdem_dem PUBLIC reactdem_common Eigen3::Eigen OpenMP::OpenMP_CXX fmt::fmt)
reactdem_warnings(reactdem_dem)
