cmake_minimum_required(VERSION 3.25)
project(reactdem VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(REACTDEM_WERROR "Treat warnings as errors (on in CI)" OFF)
option(REACTDEM_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(REACTDEM_TESTS "Build the GoogleTest suite" ON)
option(REACTDEM_BENCH "Build the benchmark programs in bench/" ON)

include(cmake/Warnings.cmake)
include(cmake/Dependencies.cmake)
include(cmake/Modules.cmake)

# Provenance baked into the binary: the git commit, stamped at every build (cmake/GitStamp.cmake
# writes generated/git_commit.hpp, rewritten only when it changes; src/app/provenance.cpp reads it).
set(REACTDEM_GIT_STAMP ${CMAKE_BINARY_DIR}/generated/git_commit.hpp)
add_custom_target(reactdem_git_stamp ALL
                  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${REACTDEM_GIT_STAMP} -P ${CMAKE_SOURCE_DIR}/cmake/GitStamp.cmake
                  BYPRODUCTS ${REACTDEM_GIT_STAMP}
                  COMMENT "git commit stamp")

add_subdirectory(src/common)
add_subdirectory(src/io)
add_subdirectory(src/dem)
add_subdirectory(src/chem)
add_subdirectory(src/pore)
add_subdirectory(src/coupler)
add_subdirectory(src/analysis)
add_subdirectory(src/app)

if(REACTDEM_TESTS)
  enable_testing()
  if(EXISTS ${CMAKE_SOURCE_DIR}/tests/CMakeLists.txt)
    add_subdirectory(tests)
  endif()
endif()
if(REACTDEM_BENCH AND EXISTS ${CMAKE_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
