cmake_minimum_required(VERSION 3.25)
project(mop VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Multimodal object perception for robotics")

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MOP_BUILD_TESTS "Build the GoogleTest suites" ON)
option(MOP_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(MOP_BUILD_EXAMPLES "Build the example programs" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(GNUInstallDirs)
include(MopDependencies)
include(MopModule)
include(MopSanitize)

# Modules, left to right along the data flow (DESIGN.md): a module links only modules before it.
set(MOP_MODULES core io sim fusion segment scene features learn classify active report bench)
foreach(m IN LISTS MOP_MODULES)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/${m}/CMakeLists.txt)
    add_subdirectory(src/${m})
  endif()
endforeach()

add_subdirectory(apps/mop)

if(MOP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
add_subdirectory(fuzz)
if(MOP_BUILD_BENCH AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
if(MOP_BUILD_EXAMPLES AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/examples/CMakeLists.txt)
  add_subdirectory(examples)
endif()
# Front ends for users' ecosystems, each built when its dependencies are found: the Python
# module `mop` (python/, pybind11) and the ROS 1 nodes (ros/).
option(MOP_BUILD_PYTHON "Build the Python module (needs pybind11)" ON)
option(MOP_BUILD_ROS "Build the ROS 1 nodes (needs ros-core-dev)" ON)
if(MOP_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(MOP_BUILD_ROS)
  add_subdirectory(ros)
endif()

# Package export: find_package(mop) after cmake --install.
include(CMakePackageConfigHelpers)
install(DIRECTORY include/mop DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
get_property(_mop_targets GLOBAL PROPERTY MOP_EXPORTED_TARGETS)
install(EXPORT mopTargets NAMESPACE mop:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mop)
configure_package_config_file(cmake/mopConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/mopConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mop)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/mopConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/mopConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/mopConfigVersion.cmake
              cmake/MopDependencies.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mop)
