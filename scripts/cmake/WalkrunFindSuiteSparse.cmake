# Imported targets SuiteSparse::klu, ::umfpack, ::cholmod, ::amd, ::colamd, ::btf,
# ::suitesparseconfig and the umbrella SuiteSparse::SuiteSparse. Used by the build and by an
# installed walkrunConfig.cmake (walkrun::core links KLU and UMFPACK).
# SuiteSparse 5.12 ships neither a CMake nor a pkg-config file: find headers and libraries.
find_path(SUITESPARSE_INCLUDE_DIR NAMES klu.h umfpack.h cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
foreach(_lib klu umfpack cholmod amd colamd btf suitesparseconfig)
  find_library(SUITESPARSE_${_lib}_LIBRARY NAMES ${_lib} REQUIRED)
  if(NOT TARGET SuiteSparse::${_lib})
    add_library(SuiteSparse::${_lib} UNKNOWN IMPORTED)
    set_target_properties(SuiteSparse::${_lib} PROPERTIES
      IMPORTED_LOCATION ${SUITESPARSE_${_lib}_LIBRARY}
      INTERFACE_INCLUDE_DIRECTORIES ${SUITESPARSE_INCLUDE_DIR})
  endif()
endforeach()
if(NOT TARGET SuiteSparse::SuiteSparse)
  add_library(SuiteSparse::SuiteSparse INTERFACE IMPORTED)
  target_link_libraries(SuiteSparse::SuiteSparse INTERFACE
    SuiteSparse::klu SuiteSparse::umfpack SuiteSparse::cholmod SuiteSparse::amd
    SuiteSparse::colamd SuiteSparse::btf SuiteSparse::suitesparseconfig)
endif()
