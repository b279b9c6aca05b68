# Cross-checks and certificates of the planner (thesis ch. 3–6): SUNDIALS CVODE integration, SuiteSparse and
# Eigen solves of the global system, GiNaC re-derivations, adaptive quadrature, continuity/boundary/feasibility
# certificates, property sweeps, and the sparse-solve scaling study. Depends on the core, never the reverse.
# Every module is include/walkrun/verify/<name>.h + verify/<name>.cpp + tests/<name>_test.cpp; a large module is
# split into verify/<name>_<part>.cpp files, the helpers they share in a private verify/<name>_internal.h
# (symbolic, scaling).
file(GLOB _verify_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM _verify_sources ${CMAKE_CURRENT_SOURCE_DIR}/ipopt_qp.cpp)
walkrun_add_library(verify
  SOURCES ${_verify_sources}
  PUBLIC_DEPS walkrun::core walkrun::io
  PRIVATE_DEPS SUNDIALS::cvode SUNDIALS::nvecserial SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense
               PkgConfig::GINAC SuiteSparse::SuiteSparse fmt::fmt)

# The Ipopt reference solver of the controller's QP, a library of its own used only by the tests: Debian's Ipopt
# links MUMPS' sequential build, whose libmpiseq defines stub MPI_Init/MPI_Comm_size — linked into the CLI they
# shadow Open MPI's and `mpirun walkrun verify --sweep` aborts.
walkrun_add_library(verify_ipopt
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/ipopt_qp.cpp
  PUBLIC_DEPS Eigen3::Eigen
  PRIVATE_DEPS PkgConfig::IPOPT)
