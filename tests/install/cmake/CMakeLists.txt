# A downstream CMake project of an installed crossdyn (tests/test_install.sh).
cmake_minimum_required(VERSION 3.25)
project(crossdyn_downstream LANGUAGES C)
find_package(crossdyn 0.1 REQUIRED)
add_executable(downstream ${CMAKE_CURRENT_SOURCE_DIR}/../downstream.c)
target_link_libraries(downstream PRIVATE crossdyn::crossdyn m)
