# Analysis: measured data, residual statistics, the mechanism library and the diagnosis. Above chem
# (and the drivers, through the ForwardModel seam the app implements); below app.
add_library(reactdem_analysis
  measured.cpp
  statistics.cpp
  mechanisms.cpp
  diagnosis.cpp)
reactdem_module_includes(reactdem_analysis analysis)
find_package(Boost 1.74 REQUIRED)  # header-only Boost.Math (Student t, normal) for the p-values
target_link_libraries(reactdem_analysis PUBLIC reactdem_common fmt::fmt nlohmann_json::nlohmann_json Eigen3::Eigen
                      PRIVATE NLopt::nlopt Boost::headers OpenMP::OpenMP_CXX)
reactdem_warnings(reactdem_analysis)
