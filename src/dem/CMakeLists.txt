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
# -fno-math-errno: std::sqrt becomes the bare sqrtsd. With errno GCC guards every root with a
# compare and a branch to the library call that sets errno for a negative argument; nothing here
# reads errno, and the root itself is the same IEEE operation, so no result changes (the
# benchmark's state digests are the same), only the branches and their scheduling go.
# -ffp-contract=off: no multiply-add is fused even where a build enables FMA (-march=native), so
# the packs of simd.hpp and the scalar walls stay the same IEEE operations, and so the same bits.
target_compile_options(reactdem_dem PRIVATE -fno-math-errno -ffp-contract=off)
