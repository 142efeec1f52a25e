# A robot program outside the source tree, built against an installed motionslam.
cmake_minimum_required(VERSION 3.25)
project(robot_program C CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(motionslam 0.1 REQUIRED)
add_executable(robot_program main.cc)
target_link_libraries(robot_program PRIVATE motionslam::motionslam)
