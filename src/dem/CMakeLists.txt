add_library(reactdem_dem
  boundary.cpp
  compression.cpp
  curve_metrics.cpp
  dem_config.cpp
  engine.cpp
  neighbor.cpp
  sample_builder.cpp
  storage.cpp)
reactdem_module_includes(reactdem_dem dem)
target_link_libraries(reactdem_dem PUBLIC reactdem_common Eigen3::Eigen OpenMP::OpenMP_CXX fmt::fmt)
reactdem_warnings(reactdem_dem)
