# An outside project as a user would write it: C++ only, find_package(mop), one program per
# public target, each linking only that target. Built and run by tests/install/install_test.cmake.
cmake_minimum_required(VERSION 3.25)
project(mop_consumer CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(mop REQUIRED)
# MOP_TARGETS: comma-separated module names (core,io,...), given by install_test.cmake.
string(REPLACE "," ";" MOP_TARGETS "${MOP_TARGETS}")
foreach(m IN LISTS MOP_TARGETS)
  add_executable(use_${m} use_${m}.cpp)
  target_link_libraries(use_${m} PRIVATE mop::${m})
endforeach()
