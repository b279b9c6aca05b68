# Whole-body simulation (thesis ch. 7–8), being built up: the robot model (URDF via urdfdom) and its Simbody
# multibody system. Depends on the core only; the CLI will be its only user in src/.
include(${PROJECT_SOURCE_DIR}/scripts/cmake/WalkrunFindUrdfdom.cmake)
walkrun_add_library(sim
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/robot_model.cpp ${CMAKE_CURRENT_SOURCE_DIR}/simbody_robot.cpp
  PUBLIC_DEPS walkrun::core
  PRIVATE_DEPS PkgConfig::URDFDOM ${Simbody_LIBRARIES})
target_include_directories(walkrun_sim PRIVATE ${Simbody_INCLUDE_DIR})
# The shipped models: the source tree while building; tests and the CLI use toro_urdf_path().
target_compile_definitions(walkrun_sim PRIVATE WALKRUN_SIM_MODEL_DIR="${CMAKE_CURRENT_SOURCE_DIR}/models")
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/models DESTINATION ${CMAKE_INSTALL_DATADIR}/walkrun)
# Simbody 3.7's headers do not compile as C++20 (its ID types' operator== becomes ambiguous with C++20's rewritten
# comparisons), so the one file that includes them is compiled as C++17; its header exposes no Simbody type.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/simbody_robot.cpp PROPERTIES COMPILE_OPTIONS "-std=c++17")
