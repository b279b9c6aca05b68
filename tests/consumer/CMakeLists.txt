# A downstream project: finds an installed walkrun and plans a walk with it.
cmake_minimum_required(VERSION 3.25)
project(walkrun_consumer LANGUAGES CXX)
find_package(walkrun REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE walkrun::io walkrun::core)
