# Every dependency of walkrun, found once here so that each part only links it.
# All come from Debian packages installed by scripts/install-deps.sh.
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)

# --- planner core and I/O ---------------------------------------------------------
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(PNG REQUIRED)

# --- verification -------------------------------------------------------------------
find_package(SUNDIALS 6.4 REQUIRED)       # SUNDIALS::cvode, nvecserial, sunmatrixdense, sunlinsoldense
find_package(Boost 1.74 REQUIRED COMPONENTS unit_test_framework)
pkg_check_modules(GINAC REQUIRED IMPORTED_TARGET ginac)

# SuiteSparse (KLU, UMFPACK, …): its own module, installed with walkrun since the core links it.
include(${CMAKE_CURRENT_LIST_DIR}/WalkrunFindSuiteSparse.cmake)

# --- simulation and rendering ---------------------------------------------------------
find_package(Simbody 3.7 REQUIRED)        # ${Simbody_LIBRARIES}, header Simbody.h
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)   # link -lOSMesa alone, never -lGL before it
# Ipopt: the reference solver the controller's active-set QP is cross-checked against (verify/ipopt_qp.cpp).
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)

# --- benchmarks (optional; on by default in Release builds, never run by CI) ---------------
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  set(_bench_default ON)
else()
  set(_bench_default OFF)
endif()
find_package(benchmark QUIET)
if(NOT benchmark_FOUND)
  set(_bench_default OFF)
endif()
option(WALKRUN_BUILD_BENCHMARKS "Build build/bin/walkrun-bench (Google Benchmark)" ${_bench_default})

message(STATUS "walkrun dependencies: Eigen ${Eigen3_VERSION}, SUNDIALS ${SUNDIALS_VERSION}, "
               "SuiteSparse (${SUITESPARSE_INCLUDE_DIR}), Boost ${Boost_VERSION}, Simbody ${Simbody_VERSION}, "
               "OSMesa ${OSMESA_VERSION}, GiNaC ${GINAC_VERSION}, yaml-cpp ${yaml-cpp_VERSION}, "
               "nlohmann_json ${nlohmann_json_VERSION}, CLI11 ${CLI11_VERSION}, fmt ${fmt_VERSION}, "
               "benchmarks ${WALKRUN_BUILD_BENCHMARKS}")
