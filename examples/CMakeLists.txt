# Small programs that use mop's public API. Built inside the mop tree (MOP_BUILD_EXAMPLES) or,
# as a stand-alone project, against an installed mop: cmake -S examples -B b -Dmop_DIR=...
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  cmake_minimum_required(VERSION 3.25)
  project(mop_examples CXX)
  set(CMAKE_CXX_STANDARD 17)
  find_package(mop REQUIRED)
endif()

add_executable(example_project_points project_points.cpp)
target_link_libraries(example_project_points PRIVATE mop::core)

add_executable(example_kinect_statistics kinect_statistics.cpp)
target_link_libraries(example_kinect_statistics PRIVATE mop::scene mop::sim mop::io opencv_imgproc)
