# `cmake --install` of the Python component staged under DESTDIR (the real destination, the interpreter's
# site-packages, is an absolute path), then the staged package imported and used by the interpreter built for.
file(REMOVE_RECURSE ${WORK_DIR})
execute_process(COMMAND ${CMAKE_COMMAND} -E env DESTDIR=${WORK_DIR}
                        ${CMAKE_COMMAND} --install ${BINARY_DIR} --component python
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "installing the python component failed")
endif()
set(_site ${WORK_DIR}${SITE_DIR})
file(GLOB _module ${_site}/walkrun/_walkrun*.so)
if(NOT EXISTS ${_site}/walkrun/__init__.py OR NOT _module)
  message(FATAL_ERROR "no walkrun package (__init__.py and _walkrun*.so) in ${_site}/walkrun")
endif()
execute_process(
  COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${_site} PYTHONDONTWRITEBYTECODE=1 ${PYTHON} -c
          "import walkrun, sys; assert walkrun.__file__.startswith(sys.argv[1]), walkrun.__file__; p = walkrun.plan(sys.argv[2]); assert walkrun.verify(p).passed; print(walkrun.__file__, p)"
          ${_site} ${SCENARIO}
  RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the installed walkrun package did not import and plan")
endif()
