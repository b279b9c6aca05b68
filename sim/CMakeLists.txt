# Whole-body simulation (thesis ch. 7–8), being built up: the robot model (URDF via urdfdom) and its Simbody
# multibody system. Depends on the core only; the CLI will be its only user in src/.
include(${PROJECT_SOURCE_DIR}/scripts/cmake/WalkrunFindUrdfdom.cmake)
walkrun_add_library(sim
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/robot_model.cpp ${CMAKE_CURRENT_SOURCE_DIR}/simbody_robot.cpp
          ${CMAKE_CURRENT_SOURCE_DIR}/qp_solver.cpp ${CMAKE_CURRENT_SOURCE_DIR}/render_context.cpp
          ${CMAKE_CURRENT_SOURCE_DIR}/render_mesh.cpp ${CMAKE_CURRENT_SOURCE_DIR}/render_png.cpp
          ${CMAKE_CURRENT_SOURCE_DIR}/render_video.cpp
          ${CMAKE_CURRENT_SOURCE_DIR}/whole_body_controller.cpp ${CMAKE_CURRENT_SOURCE_DIR}/simulation.cpp
          ${CMAKE_CURRENT_SOURCE_DIR}/simbody_world.cpp ${CMAKE_CURRENT_SOURCE_DIR}/sim_output.cpp
          ${CMAKE_CURRENT_SOURCE_DIR}/snapshots.cpp ${CMAKE_CURRENT_SOURCE_DIR}/robot_info.cpp
          ${CMAKE_CURRENT_SOURCE_DIR}/robustness.cpp
  PUBLIC_DEPS walkrun::core nlohmann_json::nlohmann_json
  PRIVATE_DEPS PkgConfig::URDFDOM ${Simbody_LIBRARIES} PkgConfig::OSMESA PNG::PNG fmt::fmt Threads::Threads)
target_include_directories(walkrun_sim PRIVATE ${Simbody_INCLUDE_DIR})
# The shipped models (toro_urdf_path()): an installed program finds them at the data directory relative to its
# own bin/ directory (/proc/self/exe, so a moved install prefix works too); programs in the build tree fall back to
# the source tree.
if(IS_ABSOLUTE "${CMAKE_INSTALL_BINDIR}" OR IS_ABSOLUTE "${CMAKE_INSTALL_DATADIR}")
  file(RELATIVE_PATH _walkrun_models_from_bin "${CMAKE_INSTALL_FULL_BINDIR}" "${CMAKE_INSTALL_FULL_DATADIR}/walkrun/models")
else()
  file(RELATIVE_PATH _walkrun_models_from_bin "/${CMAKE_INSTALL_BINDIR}" "/${CMAKE_INSTALL_DATADIR}/walkrun/models")
endif()
target_compile_definitions(walkrun_sim PRIVATE WALKRUN_SIM_MODEL_DIR="${CMAKE_CURRENT_SOURCE_DIR}/models"
                                               WALKRUN_SIM_MODELS_FROM_BINDIR="${_walkrun_models_from_bin}")
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/models DESTINATION ${CMAKE_INSTALL_DATADIR}/walkrun)
# Simbody 3.7's headers do not compile as C++20 (its ID types' operator== becomes ambiguous with C++20's rewritten
# comparisons), so the files that include them are compiled as C++17; their headers expose no Simbody type.
# -UNDEBUG: Debian's libSimTKcommon is built without NDEBUG, and StateImpl.h's CacheEntryInfo has debug-only
# members under #ifndef NDEBUG, so our inline copies must see the same layout (with NDEBUG, set_configuration()'s
# updQ() crashed in ListOfDependents::notePrerequisiteChange). -fvisibility-inlines-hidden keeps our copies of
# those inline internals from interposing on the library's own (without it a 20-line program crashed in
# realizeTopology() at -O2).
# One definition (issue 15): an inline function that these two TUs and a C++20/NDEBUG TU both instantiate is kept
# once by the linker, so its code must not depend on the flags. Only Simbody's headers need -UNDEBUG, and only these
# TUs include them; what else they share with the other TUs (11 functions: Eigen's assignment loop and
# throw_std_bad_alloc, a few destructors, std::to_chars) compiles to identical code, which CTest odr_check
# (tests/odr_check.sh) verifies by comparing the disassembly of every shared weak symbol. It found the one
# that differed — std::string's operator+(string&&, string&&), whose C++17 and C++20 code differ — and these TUs
# now build their messages with append() instead.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/simbody_robot.cpp ${CMAKE_CURRENT_SOURCE_DIR}/simbody_world.cpp
  PROPERTIES COMPILE_OPTIONS "-std=c++17;-UNDEBUG;-fvisibility-inlines-hidden")
