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

# Provenance baked into the binary (git commit, compiler); the run writes it into every output.
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE REACTDEM_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
execute_process(COMMAND git status --porcelain --untracked-files=no WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE _dirty OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT REACTDEM_GIT_COMMIT)
  set(REACTDEM_GIT_COMMIT "unknown")
elseif(_dirty)
  set(REACTDEM_GIT_COMMIT "${REACTDEM_GIT_COMMIT}-dirty")
endif()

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
