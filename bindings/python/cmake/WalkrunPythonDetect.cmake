# Finds what the Python bindings (bindings/python) need — Debian's /usr/bin/python3 (the interpreter python3-numpy
# and python3-pytest serve) with its development files, and pybind11-dev — and sets WALKRUN_PYTHON_DEFAULT to ON when
# both are there. Included by the top-level CMakeLists.txt before option(WALKRUN_PYTHON …).
#
# /usr/bin/python3 is chosen explicitly: another python3 first on PATH (pyenv, a virtualenv, conda) has neither
# Debian's NumPy nor its pytest. Pass -DPython3_EXECUTABLE=… to build for another interpreter.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter the walkrun bindings are built for")
endif()
find_package(Python3 3.9 QUIET COMPONENTS Interpreter Development.Module)
if(Python3_FOUND)
  # pybind11's CMake config then uses this Python3 (its FindPython mode) instead of searching again.
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
if(Python3_FOUND AND pybind11_FOUND)
  set(WALKRUN_PYTHON_DEFAULT ON)
else()
  set(WALKRUN_PYTHON_DEFAULT OFF)
endif()
