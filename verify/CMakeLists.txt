# Cross-checks and certificates of the planner (thesis ch. 3–6): SUNDIALS CVODE integration, SuiteSparse and
# Eigen solves of the global system, GiNaC re-derivations, adaptive quadrature, continuity/boundary/feasibility
# certificates, property sweeps, and the sparse-solve scaling study. Depends on the core, never the reverse.
# Every .cpp here is one module (include/walkrun/verify/<name>.h + verify/<name>.cpp + tests/<name>_test.cpp).
file(GLOB _verify_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
walkrun_add_library(verify
  SOURCES ${_verify_sources}
  PUBLIC_DEPS walkrun::core walkrun::io
  PRIVATE_DEPS SUNDIALS::cvode SUNDIALS::nvecserial SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense
               PkgConfig::GINAC SuiteSparse::SuiteSparse fmt::fmt PkgConfig::IPOPT)
