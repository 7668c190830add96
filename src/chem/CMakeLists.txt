# Chemistry: knows nothing of DEM or the pore network.
find_path(SUNDIALS_INCLUDE_DIR cvode/cvode.h REQUIRED)
find_library(SUNDIALS_CVODE_LIB sundials_cvode REQUIRED)
find_library(SUNDIALS_NVECSERIAL_LIB sundials_nvecserial REQUIRED)
find_library(SUNDIALS_SUNLINSOLDENSE_LIB sundials_sunlinsoldense REQUIRED)
find_library(SUNDIALS_SUNMATRIXDENSE_LIB sundials_sunmatrixdense REQUIRED)
add_library(reactdem_chem
  thermo_db.cpp
  water.cpp
  system.cpp
  pitzer.cpp
  speciation.cpp
  peng_robinson.cpp
  brine.cpp
  duan_sun.cpp
  rates.cpp
  batch.cpp
  transport.cpp)
reactdem_module_includes(reactdem_chem chem)
target_include_directories(reactdem_chem SYSTEM PRIVATE ${SUNDIALS_INCLUDE_DIR})
target_link_libraries(reactdem_chem PUBLIC reactdem_common fmt::fmt Eigen3::Eigen OpenMP::OpenMP_CXX
  PRIVATE ${SUNDIALS_CVODE_LIB} ${SUNDIALS_NVECSERIAL_LIB} ${SUNDIALS_SUNLINSOLDENSE_LIB} ${SUNDIALS_SUNMATRIXDENSE_LIB})
# Small dense products: no OpenMP inside Eigen (cells are the parallel unit; results stay bit-identical).
target_compile_definitions(reactdem_chem PUBLIC EIGEN_DONT_PARALLELIZE)
reactdem_warnings(reactdem_chem)
# GCC 12 reports a false null dereference inside Eigen 3.4's sparse storage (as in src/pore).
set_source_files_properties(transport.cpp PROPERTIES COMPILE_OPTIONS -Wno-null-dereference)
