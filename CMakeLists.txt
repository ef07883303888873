cmake_minimum_required(VERSION 3.25)
project(topomap VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Topology-driven surface mappings with exact feature alignment")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# The libraries also go into the Python module (a shared object).
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")

option(TOPOMAP_BUILD_TESTS "Build the Boost.Test suites" ON)
option(TOPOMAP_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(TOPOMAP_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(TOPOMAP_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only)" OFF)
option(TOPOMAP_PYTHON "Build the Python module (pybind11, numpy; not with TOPOMAP_SANITIZE)" ON)
set(TOPOMAP_PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The interpreter the Python module is built and tested for (Debian's)")
set(TOPOMAP_EXTERNAL_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/data/external"
    CACHE PATH "Where setup.sh unpacked the libcgal-demo meshes")

# --- dependencies: all from Debian 12 packages, nothing downloaded ---------------------------
set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE)
find_package(CGAL 5.5 REQUIRED)
find_package(Boost 1.74 REQUIRED COMPONENTS unit_test_framework)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(GMP REQUIRED)
find_package(MPFR REQUIRED)
find_package(CHOLMOD REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)

# Warnings for project code only (dependencies are included as SYSTEM by their targets).
add_library(topomap_warnings INTERFACE)
target_compile_options(topomap_warnings INTERFACE -Wall -Wextra -Wpedantic
  # GCC 12 reports a false -Wrestrict inside libstdc++'s string concatenation (GCC bug 105651).
  $<$<AND:$<CXX_COMPILER_ID:GNU>,$<VERSION_LESS:$<CXX_COMPILER_VERSION>,13>>:-Wno-restrict>)
if(TOPOMAP_SANITIZE)
  # Any undefined behaviour stops the program, so a test cannot pass over it.
  target_compile_options(topomap_warnings INTERFACE -fsanitize=address,undefined -fno-sanitize-recover=all
                                                    -fno-omit-frame-pointer)
  target_link_options(topomap_warnings INTERFACE -fsanitize=address,undefined -fno-sanitize-recover=all)
endif()
if(TOPOMAP_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "TOPOMAP_FUZZ needs clang (libFuzzer), e.g. CXX=clang++-16")
  endif()
  # Coverage for libFuzzer in all project code; the fuzz targets link the fuzzer's main.
  target_compile_options(topomap_warnings INTERFACE -fsanitize=fuzzer-no-link)
endif()

add_subdirectory(exact)
add_subdirectory(src)
add_subdirectory(tests/support)

if(TOPOMAP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  if(TOPOMAP_FUZZ)
    add_subdirectory(tests/fuzz)
  endif()
endif()
if(TOPOMAP_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
add_subdirectory(data/generator)
if(NOT TOPOMAP_SANITIZE)
  add_subdirectory(paper_repro)  # the overlay gallery's data (run.sh)
endif()
