add_library(reactdem_io
  atomic_file.cpp
  hdf5_file.cpp
  table.cpp
  vtk.cpp
  xdmf.cpp)
reactdem_module_includes(reactdem_io io)
target_include_directories(reactdem_io SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
target_compile_definitions(reactdem_io PRIVATE ${HDF5_DEFINITIONS})
target_link_libraries(reactdem_io PUBLIC reactdem_common PRIVATE ${HDF5_C_LIBRARIES})
reactdem_warnings(reactdem_io)
