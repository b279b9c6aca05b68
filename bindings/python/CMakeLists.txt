# The Python package `walkrun` (docs/python.md): the pybind11 module walkrun._walkrun (src/*.cpp) and the thin Python
# layer walkrun/*.py, assembled in ${PROJECT_BINARY_DIR}/python/walkrun so that
#   PYTHONPATH=build/python /usr/bin/python3 -c "import walkrun"
# works after a build, and installed by `cmake --install` into the interpreter's site-packages (Python3_SITEARCH).
# Python3 and pybind11 were found by cmake/WalkrunPythonDetect.cmake.
set(WALKRUN_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/walkrun)

pybind11_add_module(_walkrun MODULE
  src/module.cpp src/errors.cpp src/scenario.cpp src/plan.cpp src/verify.cpp src/simulate.cpp src/json.cpp)
target_include_directories(_walkrun PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_options(_walkrun PRIVATE ${WALKRUN_WARNINGS})
target_link_libraries(_walkrun PRIVATE walkrun::core walkrun::io walkrun::verify walkrun::sim)
# The module links walkrun::verify (SUNDIALS) and walkrun::sim (Simbody, which exports its own N_Vector functions):
# SUNDIALS' libraries must come first in DT_NEEDED, as for the CLI (scripts/cmake/WalkrunTargets.cmake).
walkrun_sundials_before_simbody(_walkrun)
set_target_properties(_walkrun PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${WALKRUN_PYTHON_PACKAGE_DIR})

# The pure-Python files, copied next to the module at build time (edits reach build/python on the next build).
set(_py_sources walkrun/__init__.py walkrun/_errors.py walkrun/_results.py)
set(_py_outputs)
foreach(_f ${_py_sources})
  add_custom_command(OUTPUT ${PROJECT_BINARY_DIR}/python/${_f}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/${_f} ${PROJECT_BINARY_DIR}/python/${_f}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${_f} COMMENT "walkrun Python: ${_f}")
  list(APPEND _py_outputs ${PROJECT_BINARY_DIR}/python/${_f})
endforeach()
add_custom_target(walkrun_python ALL DEPENDS ${_py_outputs} _walkrun)

# Installation: Python3_SITEARCH of the interpreter built for (Debian: /usr/lib/python3/dist-packages), an absolute
# path outside CMAKE_INSTALL_PREFIX, in its own component `python` (DESTDIR stages it; the C++ part's consumer test
# installs the other component only).
set(WALKRUN_PYTHON_INSTALL_DIR ${Python3_SITEARCH} CACHE PATH "Where cmake --install puts the walkrun Python package")
install(TARGETS _walkrun LIBRARY DESTINATION ${WALKRUN_PYTHON_INSTALL_DIR}/walkrun COMPONENT python)
install(FILES ${_py_sources} DESTINATION ${WALKRUN_PYTHON_INSTALL_DIR}/walkrun COMPONENT python)

if(BUILD_TESTING)
  # The pytest suite (bindings/python/tests), run by the interpreter built for, against build/python and the CLI.
  add_test(NAME python_bindings
    COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${PROJECT_BINARY_DIR}/python PYTHONDONTWRITEBYTECODE=1
            WALKRUN_CLI=$<TARGET_FILE:walkrun> WALKRUN_SCENARIO_DIR=${PROJECT_SOURCE_DIR}/scenarios
            WALKRUN_TEST_OUT=${PROJECT_BINARY_DIR}/python-test-out
            ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  # `cmake --install --component python` staged under DESTDIR, then imported and used from there.
  add_test(NAME python_install
    COMMAND ${CMAKE_COMMAND} -DBINARY_DIR=${PROJECT_BINARY_DIR} -DWORK_DIR=${PROJECT_BINARY_DIR}/python-install-test
            -DSITE_DIR=${WALKRUN_PYTHON_INSTALL_DIR} -DPYTHON=${Python3_EXECUTABLE}
            -DSCENARIO=${PROJECT_SOURCE_DIR}/scenarios/walk.yaml -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/install_test.cmake)
endif()
