# The CI-sized flume validation (validation/README.md): cases a-f and the reversals g, i at
# 2048 cells, checked for the t_c function, the collapse, the regression against
# validation/reference/flume_nx4096.csv and mass conservation. About 1 minute of CPU, run on
# both cores (the subset runs two cases at a time). Optimised builds only: under the debug
# preset's sanitizers the same runs would take far longer than the test's timeout.
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  add_test(NAME validation_flume_ci
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/ci_subset.py
                   --dunes $<TARGET_FILE:dunes> --out ${CMAKE_CURRENT_BINARY_DIR}/flume_ci -j 2)
  set_tests_properties(validation_flume_ci PROPERTIES PROCESSORS 2 TIMEOUT 600
                                                      LABELS validation)
  # A barchan that keeps two horns and a slip face for 2 t_c (validation/minimal_barchan.py
  # --ci: the aeolian barchan at 256 x 64 cells, about 40 s).
  add_test(NAME validation_barchan_ci
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/minimal_barchan.py --ci
                   --dunes $<TARGET_FILE:dunes> --out ${CMAKE_CURRENT_BINARY_DIR}/barchan_ci)
  set_tests_properties(validation_barchan_ci PROPERTIES TIMEOUT 600 LABELS validation)
endif()
