# walkrun_add_library(<part> SOURCES ... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...])
#
# Makes the library target walkrun_<part> with the alias walkrun::<part>, the build
# include path include/ and install include path, warnings, and install/export rules
# so that an installed walkrun is found with find_package(walkrun).
set(WALKRUN_WARNINGS -Wall -Wextra -Wpedantic)

function(walkrun_add_library part)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  set(target walkrun_${part})
  add_library(${target} ${ARG_SOURCES})
  add_library(walkrun::${part} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${part} OUTPUT_NAME walkrun_${part}
                                             POSITION_INDEPENDENT_CODE ON)
  target_compile_features(${target} PUBLIC cxx_std_20)
  target_compile_options(${target} PRIVATE ${WALKRUN_WARNINGS})
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${target} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  install(TARGETS ${target} EXPORT walkrunTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
          RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endfunction()

# For an executable that links both walkrun::verify (SUNDIALS) and walkrun::sim (Simbody): libSimTKmath exports its
# bundled, older N_Vector functions (N_VNew_Serial, N_VConst, …) under SUNDIALS' names, and the dynamic linker binds
# each name to the first library in DT_NEEDED order that defines it. So SUNDIALS' libraries go first — as link
# options, which come before the objects and every library on the link line (without this, walkrun verify failed
# with "CVodeSetLinearSolver: LS must be non-NULL"; the verify_* CLI tests catch it).
function(walkrun_sundials_before_simbody target)
  target_link_options(${target} PRIVATE "LINKER:--no-as-needed"
    -lsundials_nvecserial -lsundials_cvode)
endfunction()

# Installs the headers, the export set and walkrunConfig.cmake.
function(walkrun_install_package)
  include(CMakePackageConfigHelpers)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/walkrun DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(EXPORT walkrunTargets NAMESPACE walkrun:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/walkrun)
  configure_package_config_file(${PROJECT_SOURCE_DIR}/scripts/cmake/walkrunConfig.cmake.in
    ${PROJECT_BINARY_DIR}/walkrunConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/walkrun)
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/walkrunConfigVersion.cmake
    COMPATIBILITY SameMinorVersion)
  install(FILES ${PROJECT_BINARY_DIR}/walkrunConfig.cmake ${PROJECT_BINARY_DIR}/walkrunConfigVersion.cmake
                ${PROJECT_SOURCE_DIR}/scripts/cmake/WalkrunFindSuiteSparse.cmake
                ${PROJECT_SOURCE_DIR}/scripts/cmake/WalkrunFindPLplot.cmake
                ${PROJECT_SOURCE_DIR}/scripts/cmake/WalkrunFindUrdfdom.cmake
          DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/walkrun)
endfunction()
