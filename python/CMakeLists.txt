# The Python package `dunes`: the pure-Python layer (python/dunes/) and the compiled extension
# `_dunes` (python/src/), assembled in ${CMAKE_CURRENT_BINARY_DIR}/dunes. Put
# ${CMAKE_CURRENT_BINARY_DIR} on PYTHONPATH to `import dunes`.
pybind11_add_module(_dunes MODULE NO_EXTRAS src/module.cpp) # NO_EXTRAS: no LTO, a quick link
target_link_libraries(_dunes PRIVATE dunes_app)
target_compile_options(_dunes PRIVATE ${DUNES_WARNINGS})
set_target_properties(_dunes PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/dunes)

file(GLOB package_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/dunes/*.py)
foreach(f ${package_files})
  get_filename_component(name ${f} NAME)
  configure_file(${f} ${CMAKE_CURRENT_BINARY_DIR}/dunes/${name} COPYONLY)
endforeach()

# Installed where Debian's Python looks under a prefix: PREFIX/lib/python3/dist-packages/dunes.
set(DUNES_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING
    "Python package directory under the install prefix")
install(TARGETS _dunes LIBRARY DESTINATION ${DUNES_PYTHON_INSTALL_DIR}/dunes)
install(FILES ${package_files} DESTINATION ${DUNES_PYTHON_INSTALL_DIR}/dunes)

if(DUNES_BUILD_TESTS)
  set(python_env "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR}" "MPLBACKEND=Agg")
  # pytest (Debian's python3-pytest) on the built package: control, values, names, open_run on
  # a short run's output and on a file a run is still writing (python/tests/; about 3 s of CPU).
  add_test(NAME python_tests
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_tests PROPERTIES
    ENVIRONMENT "${python_env};DUNES_CLI=$<TARGET_FILE:dunes>" TIMEOUT 300)
  # The example, at a tiny size: 64 cells, two phases of half a t_c each (about 2 s of CPU).
  add_test(NAME example_reversing_flow
           COMMAND ${Python_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/reversing_flow.py --nx 64
                   --phases 2 --every-tc 0.5 --out ${CMAKE_CURRENT_BINARY_DIR}/example_reversing_flow)
  set_tests_properties(example_reversing_flow PROPERTIES ENVIRONMENT "${python_env}" TIMEOUT 120)
  # pyproject.toml: pip builds the package into a fresh virtual environment (with the system's
  # site packages), offline, and the installed package runs a tiny model (about a minute with
  # ccache's cache warm). Label pip_install: `ctest -L pip_install`.
  add_test(NAME pip_install
           COMMAND ${PROJECT_SOURCE_DIR}/tests/pip_install/check_pip_install.sh ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/pip_install)
  set_tests_properties(pip_install PROPERTIES TIMEOUT 600 LABELS pip_install)
endif()
