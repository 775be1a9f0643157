find_package(GTest REQUIRED)
include(GoogleTest)

# The tests of the model alone link the model's library alone: no symbol of the model may live in
# the application library (the floors of docs/architecture.md).
set(dunes_model_tests
  test_archive test_avalanche_lines test_breakdown test_bubble test_exner test_flow_history test_full_closure test_grid
  test_initial test_largest test_linear_response test_model test_oblique_bubble test_oblique_flux test_oblique_saturation test_parallel test_saturation test_shear test_shear2d test_slice_closure
  test_stiff_flux test_transport test_transverse test_vectorised test_weng test_v1_v2_shear test_v3_saturation
  test_v4_linear_stability test_v6_avalanche test_v7_bubble test_v8_steady_dune test_v11_full_kernel
  test_v12_rosenbrock test_v13_two_flows)

# One executable per test file; each ctest entry is one GoogleTest case.
function(dunes_test_executable file)
  get_filename_component(name ${file} NAME_WE)
  add_executable(${name} ${file})
  if(name IN_LIST dunes_model_tests)
    target_link_libraries(${name} PRIVATE dunes_model GTest::gtest_main)
  else()
    target_link_libraries(${name} PRIVATE dunes_app GTest::gtest_main)
  endif()
  target_compile_options(${name} PRIVATE ${DUNES_WARNINGS})
  target_compile_definitions(${name} PRIVATE DUNES_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             DUNES_CLI="$<TARGET_FILE:dunes>")
endfunction()
function(dunes_test file)
  dunes_test_executable(${file})
  get_filename_component(name ${file} NAME_WE)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

# The extremes matrix is one ctest entry, so that the table it prints at the end holds every case.
set(extremes ${CMAKE_CURRENT_SOURCE_DIR}/test_extremes.cpp)
file(GLOB unit_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
list(REMOVE_ITEM unit_tests ${extremes})
file(GLOB verification_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/verification/test_*.cpp)
foreach(t ${unit_tests} ${verification_tests})
  dunes_test(${t})
endforeach()
dunes_test_executable(${extremes})
# Under the sanitizers (the debug preset) its long run takes 10^5 steps instead of 10^6, and says so.
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  target_compile_definitions(test_extremes PRIVATE DUNES_EXTREMES_LONG_STEPS=100000)
endif()
add_test(NAME extremes_matrix COMMAND test_extremes)
set_tests_properties(extremes_matrix PROPERTIES TIMEOUT 600)

# The plotting scripts on short real runs (Debian's python3-matplotlib, -xarray, -netcdf4).
add_test(NAME plot_scripts
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/plot_scripts.sh $<TARGET_FILE:dunes> ${PROJECT_SOURCE_DIR})

# The installed package: `cmake --install` into a temporary prefix, then a project outside the
# tree finds it with find_package(dunes) and runs a scene through the BMI, and the installed
# Python package (where the build has one) runs it from Python (about 20 s).
add_test(NAME install_consumer
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_consumer/check_install.sh ${CMAKE_COMMAND}
          ${PROJECT_BINARY_DIR} ${CMAKE_CXX_COMPILER} ${CMAKE_GENERATOR} "${CMAKE_BUILD_TYPE}"
          "${CMAKE_CXX_FLAGS}" $<IF:$<TARGET_EXISTS:_dunes>,1,0>)
set_tests_properties(install_consumer PROPERTIES TIMEOUT 300)

# libFuzzer targets (the `fuzz` preset); CI runs the GoogleTest fuzz tests above instead.
option(DUNES_BUILD_FUZZERS "Build the libFuzzer targets of tests/fuzz (clang with libFuzzer)" OFF)
if(DUNES_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

# The floors of the house (cmake/check_layers.py, which the build also runs): a self-test that
# planted upward includes fail, then the tree itself (< 1 s).
add_test(NAME layers
         COMMAND ${PROJECT_SOURCE_DIR}/cmake/check_layers.py ${PROJECT_SOURCE_DIR} --self-test)

# The version names the commit being built (cmake/git_version.cmake; < 1 s).
add_test(NAME version_commit
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/version_commit.sh $<TARGET_FILE:dunes> ${PROJECT_SOURCE_DIR})

# docs/parameters.md against the tables it is generated from (dunes config --markdown; < 1 s).
add_test(NAME docs_parameters
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/docs_parameters.sh $<TARGET_FILE:dunes> ${PROJECT_SOURCE_DIR})

# docs/physics.md against the code: every cited §N or §N.M has its heading, every heading's
# "Implemented in:" names files and names that exist; first a self-test of those checks (< 1 s).
add_test(NAME physics_sections
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/physics_sections.py ${PROJECT_SOURCE_DIR} --self-test)

# bench/accuracy_trade.py end to end on tiny grids of case c and of the barchan (about 2 minutes
# of CPU on both cores; optimised builds only, like the validation subset).
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  add_test(NAME accuracy_trade
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/accuracy_trade.sh $<TARGET_FILE:dunes>
                   ${PROJECT_SOURCE_DIR})
  set_tests_properties(accuracy_trade PROPERTIES PROCESSORS 2 TIMEOUT 600)
endif()

# The map of a small sweep's index (scripts/plot_sweep.py); about 5 s.
add_test(NAME plot_sweep
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/plot_sweep.sh $<TARGET_FILE:dunes> ${PROJECT_SOURCE_DIR})

# The same small sweep on two worker processes and under `mpirun -n 2`: equal indexes, the
# numbers bitwise (wall times aside); about 10 s.
if(TARGET dunes-mpi)
  find_program(DUNES_MPIEXEC NAMES mpirun mpiexec HINTS ${MPIEXEC_EXECUTABLE})
  add_test(NAME sweep_mpi
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sweep_mpi.sh $<TARGET_FILE:dunes> ${DUNES_MPIEXEC}
                   ${PROJECT_SOURCE_DIR})
  set_tests_properties(sweep_mpi PROPERTIES TIMEOUT 120)
endif()

# LICENSE, CITATION.cff and CHANGELOG.md against each other and the project's version (< 1 s).
add_test(NAME project_files COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/project_files.py ${PROJECT_SOURCE_DIR})
