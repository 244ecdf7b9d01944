cmake_minimum_required(VERSION 3.25)
project(redmill VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Redundant-angle optimisation for robotic milling from impact-test campaigns")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(BUILD_SHARED_LIBS "Build the redmill:: libraries as shared libraries" ON)
option(REDMILL_BUILD_TESTS "Build the GoogleTest suites" ON)
option(REDMILL_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(REDMILL_BUILD_TOOLS "Build the redmill command line" ON)
option(REDMILL_WERROR "Treat compiler warnings as errors" OFF)
option(REDMILL_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(REDMILL_BUILD_SLOW_TESTS "Build the *_slow_test suites (label slow)" ON)
option(REDMILL_BUILD_FUZZERS "Build the libFuzzer targets of fuzz/ (clang; own build folder, scripts/fuzz.sh)" OFF)

# MPI (docs/mpi.md): `mpirun -np N redmill optimize|placement` shares the work among N ranks. On by
# default when an MPI library is found; it stays private to the redmill executable.
if(REDMILL_BUILD_TOOLS)
  find_package(MPI COMPONENTS C QUIET)
endif()
set(redmill_mpi_default OFF)
if(MPI_C_FOUND)
  set(redmill_mpi_default ON)
endif()
option(REDMILL_MPI "Build redmill with MPI: mpirun -np N redmill optimize|placement shares the work"
       ${redmill_mpi_default})
if(REDMILL_MPI AND NOT REDMILL_BUILD_TOOLS)
  set(REDMILL_MPI OFF)
endif()
if(REDMILL_MPI AND NOT MPI_C_FOUND)
  message(FATAL_ERROR "REDMILL_MPI=ON but no MPI library was found (Debian: libopenmpi-dev)")
endif()

include(GNUInstallDirs)
find_program(REDMILL_CCACHE ccache)
if(REDMILL_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  # Paths under the source tree are hashed relative to it, so two clones of the project (a CI
  # checkout and a developer's) share cached objects.
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${PROJECT_SOURCE_DIR}
      CCACHE_NOHASHDIR=1 ${REDMILL_CCACHE})
endif()
include(cmake/RedmillModule.cmake)
include(cmake/RedmillDependencies.cmake)

add_compile_options(-Wall -Wextra)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  # GCC 12 reports a false -Wrestrict inside libstdc++ for `"literal" + std::string` at -O2+
  # (GCC bug 105329, fixed in 13).
  add_compile_options(-Wno-restrict)
endif()
if(REDMILL_WERROR)
  add_compile_options(-Werror)
endif()
if(REDMILL_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # The sanitizers' instrumentation makes GCC's flow analysis report -Wmaybe-uninitialized inside
    # libstdc++ (std::regex, std::function); the Release build keeps the warning.
    add_compile_options(-Wno-maybe-uninitialized)
  endif()
  add_link_options(-fsanitize=address,undefined)
endif()
if(REDMILL_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "REDMILL_BUILD_FUZZERS needs clang (CC=clang-14 CXX=clang++-14)")
  endif()
  # Every library is instrumented for coverage and the sanitizers; the fuzz targets add the driver.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# Modules, lowest layer first: modal <- fitting <- idw; robot and stability use modal's types;
# planner composes them all; cellsim (the synthetic cell, not installed) sits beside the planner.
add_subdirectory(modal)
add_subdirectory(fitting)
add_subdirectory(idw)
add_subdirectory(robot)
add_subdirectory(stability)
add_subdirectory(planner)
add_subdirectory(robotprog)
add_subdirectory(cellsim)
if(REDMILL_BUILD_TOOLS)
  add_subdirectory(tools)
endif()

if(REDMILL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(REDMILL_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(REDMILL_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

include(cmake/RedmillInstall.cmake)
