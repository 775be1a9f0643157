cmake_minimum_required(VERSION 3.25)
project(dunes VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

include(GNUInstallDirs)

option(DUNES_WERROR "Treat compiler warnings as errors" OFF)
option(DUNES_BUILD_TESTS "Build the test suite" ON)
option(DUNES_BUILD_BENCH "Build the benchmarks" ON)
option(DUNES_MPI "Build dunes-mpi, the MPI sweep runner, when Open MPI is found" ON)
option(DUNES_NATIVE "Compile for this machine's processor (-march=native): faster steps, binaries \
that may not run on another processor, results that differ from a portable build by round-off" OFF)
if(DUNES_NATIVE)
  # No contraction into fused multiply-adds: they would round a row swept alone differently from
  # the same row swept beside others, and the model relies on those being equal (a reversed run
  # mirrors a forward one, a uniform sliced bed equals its profile).
  add_compile_options(-march=native -ffp-contract=off)
endif()

# Every dependency is a Debian package (see scripts/setup).
find_package(SUNDIALS REQUIRED) # ARKODE, for the adaptive integrators (SUNDIALS::arkode_shared)
find_package(netCDF REQUIRED)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)

# -Wno-restrict: GCC 12 reports false positives inside std::string concatenation (PR 105651).
set(DUNES_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -Wno-restrict)
if(DUNES_WERROR)
  list(APPEND DUNES_WARNINGS -Werror)
endif()

# Version string with the git commit, for `dunes --version` and output metadata: rewritten at
# every build (cmake/git_version.cmake), since a build tree outlives many commits.
add_custom_target(dunes_version
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}
          -DINPUT=${CMAKE_CURRENT_SOURCE_DIR}/src/version.cpp.in
          -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/version.cpp -DPROJECT_VERSION=${PROJECT_VERSION}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/git_version.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/version.cpp
  COMMENT "version.cpp: the commit being built")

# Two libraries, the floors of the house (docs/architecture.md), from the bottom: dunes_model, the
# model and its integration (base, physics, closures, model, simulation), which needs only FFTW and
# SUNDIALS; dunes_app, what runs it for a user (scenes, netCDF files, diagnostics, observers, runs,
# the BMI, sweeps), on top of it. The build refuses a file that includes a header of a floor above
# its own (cmake/check_layers.py).
add_library(dunes_model
  src/params.cpp
  src/grid.cpp
  src/vectorised.cpp
  src/parallel.cpp
  src/frame.cpp
  src/io/archive.cpp
  src/physics/transforms.cpp
  src/physics/shear.cpp
  src/physics/shear2d.cpp
  src/physics/weng.cpp
  src/physics/bubble.cpp
  src/physics/transport.cpp
  src/physics/saturation.cpp
  src/physics/oblique_bubble.cpp
  src/physics/oblique_saturation.cpp
  src/physics/exner.cpp
  src/physics/avalanche.cpp
  src/physics/avalanche_lines.cpp
  src/physics/stability.cpp
  src/physics/transverse.cpp
  src/physics/flow_history.cpp
  src/physics/stiff_flux.cpp
  src/closures/slice_closure.cpp
  src/closures/full_closure.cpp
  src/closures/oblique_flux.cpp
  src/model.cpp
  src/model_along_flow.cpp
  src/model_at_angle.cpp
  src/linear_response.cpp
  src/initial.cpp
  src/integrators/explicit.cpp
  src/integrators/adaptive.cpp
  src/integrators/rosenbrock.cpp
  src/simulation.cpp
  src/breakdown.cpp
)
add_library(dunes::model ALIAS dunes_model)
# The floors, checked before the model is compiled: a file that includes a header of a floor above
# its own, or a library holding a source of another floor, fails the build (cmake/check_layers.py).
file(GLOB_RECURSE dunes_layered_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*
     ${CMAKE_CURRENT_SOURCE_DIR}/include/dunes/*)
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/layers.stamp
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cmake/check_layers.py ${CMAKE_CURRENT_SOURCE_DIR}
          --model-sources $<TARGET_PROPERTY:dunes_model,SOURCES>
          --app-sources $<TARGET_PROPERTY:dunes_app,SOURCES>
  COMMAND ${CMAKE_COMMAND} -E touch ${CMAKE_CURRENT_BINARY_DIR}/layers.stamp
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmake/check_layers.py ${dunes_layered_files}
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
  COMMAND_EXPAND_LISTS
  COMMENT "The floors of the house (cmake/check_layers.py)")
add_custom_target(dunes_layers DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/layers.stamp)
add_dependencies(dunes_model dunes_layers)
target_include_directories(dunes_model PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(dunes_model PUBLIC cxx_std_20) # the public headers use C++20
# Threads within a run: the pool of src/parallel.cpp, on std::thread.
find_package(Threads REQUIRED)
target_link_libraries(dunes_model
  PUBLIC Threads::Threads
  PRIVATE PkgConfig::FFTW3 SUNDIALS::arkode_shared SUNDIALS::nvecserial_shared)

add_library(dunes_app
  ${CMAKE_CURRENT_BINARY_DIR}/version.cpp
  src/progress.cpp
  src/fields.cpp
  src/io/param_table.cpp
  src/io/scene.cpp
  src/io/netcdf.cpp
  src/io/files.cpp
  src/io/checkpoint.cpp
  src/io/output.cpp
  src/io/profile_reader.cpp
  src/observers/diagnostics_sampler.cpp
  src/observers/record_writer.cpp
  src/observers/phase_book.cpp
  src/observers/checkpointer.cpp
  src/run.cpp
  src/run_summary.cpp
  src/bmi.cpp
  src/check.cpp
  src/stability_report.cpp
  src/memory_budget.cpp
  src/reference_docs.cpp
  src/diagnostics/shape.cpp
  src/diagnostics/steady.cpp
  src/diagnostics/static_fraction.cpp
  src/diagnostics/timescale.cpp
  src/diagnostics/tracker.cpp
  src/diagnostics/central_slice.cpp
  src/diagnostics/horns.cpp
  src/sweep/spec.cpp
  src/sweep/member.cpp
  src/sweep/index.cpp
  src/sweep/workers.cpp
  src/sweep/member_files.cpp
)
add_dependencies(dunes_app dunes_version)
# dunes::core, the application library with the model under it, as in the build tree.
add_library(dunes::core ALIAS dunes_app)
# FFTW for version.cpp, which names the versions of the libraries a build uses.
target_link_libraries(dunes_app
  PUBLIC dunes_model
  PRIVATE netCDF::netcdf tomlplusplus::tomlplusplus PkgConfig::FFTW3)
# Position independent, to link into the Python module too.
set_target_properties(dunes_model PROPERTIES EXPORT_NAME model POSITION_INDEPENDENT_CODE ON)
set_target_properties(dunes_app PROPERTIES EXPORT_NAME core POSITION_INDEPENDENT_CODE ON)
foreach(library dunes_model dunes_app)
  target_compile_options(${library} PRIVATE ${DUNES_WARNINGS})
  # Nothing reads errno after a math function or the floating-point exception flags, so the
  # libraries are compiled without keeping them: no result changes, and the kernels' loops with
  # selects and square roots vectorise.
  target_compile_options(${library} PRIVATE -fno-math-errno -fno-trapping-math)
endforeach()

add_executable(dunes src/cli/main.cpp src/cli/sweep_command.cpp)
target_link_libraries(dunes PRIVATE dunes_app CLI11::CLI11)
target_sources(dunes PRIVATE src/cli/config_command.cpp src/cli/compare_command.cpp)
target_compile_options(dunes PRIVATE ${DUNES_WARNINGS})

# MPI sweeps: a separate executable, so that `dunes` needs neither MPI nor mpirun; `dunes sweep`
# under mpirun execs it (src/cli/sweep_mpi.cpp).
if(DUNES_MPI)
  find_package(MPI COMPONENTS CXX QUIET)
endif()
if(MPI_CXX_FOUND)
  add_executable(dunes-mpi src/cli/sweep_mpi.cpp src/cli/sweep_command.cpp)
  target_link_libraries(dunes-mpi PRIVATE dunes_app CLI11::CLI11 MPI::MPI_CXX)
  target_compile_options(dunes-mpi PRIVATE ${DUNES_WARNINGS})
  install(TARGETS dunes-mpi RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  add_dependencies(dunes dunes-mpi) # the command it execs is always built beside it
endif()

# Install: the CLI, the libraries, the public headers and the CMake package `dunes` (dunes::core,
# dunes::model); dunesConfig.cmake finds the dependencies the installed static libraries link with.
include(CMakePackageConfigHelpers)
set(DUNES_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/dunes)
install(TARGETS dunes RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS dunes_model dunes_app EXPORT dunesTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/dunes DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
# The figure scripts, the shipped scenes and the example, under share/dunes/: a scene's
# initial.file is relative to its folder, so the folders are installed whole.
install(PROGRAMS scripts/plot_run.py scripts/plot_planform.py scripts/plot_sweep.py
  DESTINATION ${CMAKE_INSTALL_DATADIR}/dunes/scripts)
install(DIRECTORY configs/ DESTINATION ${CMAKE_INSTALL_DATADIR}/dunes/configs)
install(DIRECTORY examples/ DESTINATION ${CMAKE_INSTALL_DATADIR}/dunes/examples)
install(EXPORT dunesTargets NAMESPACE dunes:: DESTINATION ${DUNES_INSTALL_CMAKEDIR})
configure_package_config_file(cmake/dunesConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/dunesConfig.cmake
  INSTALL_DESTINATION ${DUNES_INSTALL_CMAKEDIR})
# Before 1.0 a minor version may change the interface.
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/dunesConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/dunesConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/dunesConfigVersion.cmake
  DESTINATION ${DUNES_INSTALL_CMAKEDIR})

if(DUNES_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  add_subdirectory(validation)
endif()

# The Python package (python/) where Debian's pybind11-dev is installed, for Debian's Python.
# Not in sanitizer builds: an instrumented module cannot be loaded by an uninstrumented Python.
if(NOT DEFINED Python_EXECUTABLE)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG QUIET)
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  message(STATUS "sanitizer build: the Python package is not built")
elseif(pybind11_FOUND)
  add_subdirectory(python)
else()
  message(STATUS "pybind11 not found: the Python package is not built")
endif()

if(DUNES_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  endif()
endif()
