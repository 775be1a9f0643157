find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per test file; each ctest entry is one GoogleTest case.
function(dunes_test file)
  get_filename_component(name ${file} NAME_WE)
  add_executable(${name} ${file})
  target_link_libraries(${name} PRIVATE dunes_core GTest::gtest_main)
  target_compile_options(${name} PRIVATE ${DUNES_WARNINGS})
  target_compile_definitions(${name} PRIVATE DUNES_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             DUNES_CLI="$<TARGET_FILE:dunes>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

file(GLOB unit_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
file(GLOB verification_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/verification/test_*.cpp)
foreach(t ${unit_tests} ${verification_tests})
  dunes_test(${t})
endforeach()

# libFuzzer targets (the `fuzz` preset); CI runs the GoogleTest fuzz tests above instead.
option(DUNES_BUILD_FUZZERS "Build the libFuzzer targets of tests/fuzz (clang with libFuzzer)" OFF)
if(DUNES_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
