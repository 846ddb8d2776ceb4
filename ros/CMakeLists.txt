# ROS 1 nodes (Debian's ros-core-dev 1.16): built when roscpp, pcl_conversions and the message
# headers are found (scripts/setup.sh installs them). mop_tabletop_node, mop_active_node and mop_pcd_to_bag land
# in <build>/ros/ and are installed with mop (bin/).
find_package(roscpp CONFIG QUIET)
find_package(pcl_conversions CONFIG QUIET)
find_path(MOP_ROS_MSGS_INCLUDE NAMES sensor_msgs/PointCloud2.h visualization_msgs/MarkerArray.h)
if(NOT roscpp_FOUND OR NOT pcl_conversions_FOUND OR NOT MOP_ROS_MSGS_INCLUDE)
  message(STATUS "mop: ROS nodes not built (ROS 1 not found; scripts/setup.sh installs "
                 "ros-core-dev, libpcl-conversions-dev)")
  return()
endif()
message(STATUS "mop: ROS nodes (roscpp ${roscpp_VERSION})")

# ROS's catkin configs give include directories and libraries (no targets); their headers are
# system headers for our -Werror.
add_library(mop_roscpp INTERFACE)
target_include_directories(mop_roscpp SYSTEM INTERFACE ${roscpp_INCLUDE_DIRS}
  ${pcl_conversions_INCLUDE_DIRS} ${MOP_ROS_MSGS_INCLUDE})
target_link_libraries(mop_roscpp INTERFACE ${roscpp_LIBRARIES})

add_executable(mop_tabletop_node src/tabletop_node.cpp)
target_link_libraries(mop_tabletop_node PRIVATE mop::scene mop::classify mop_roscpp)
mop_strict_warnings(mop_tabletop_node)
install(TARGETS mop_tabletop_node RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# Active recognition of a held object (std_srvs comes with ros-core-dev).
add_executable(mop_active_node src/active_node.cpp)
target_link_libraries(mop_active_node PRIVATE mop::active mop::sim mop_roscpp)
mop_strict_warnings(mop_active_node)
install(TARGETS mop_active_node RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# Recorded clouds into a bag (Python: rosbag and the mop module), next to the nodes.
configure_file(scripts/mop_pcd_to_bag ${CMAKE_CURRENT_BINARY_DIR}/mop_pcd_to_bag COPYONLY)
install(PROGRAMS scripts/mop_pcd_to_bag DESTINATION ${CMAKE_INSTALL_BINDIR})

# Tests: a real rosmaster on a free port, a bag of the real clouds played with rosbag, the
# markers compared with `mop scene --json` (Debian's python3 with rospy and rosbag; the bag is
# written with the Python module, so the tests need it).
if(MOP_BUILD_TESTS AND TARGET mop_python)
  execute_process(COMMAND /usr/bin/python3 -c
                  "import rospy, rosbag, sensor_msgs.msg, visualization_msgs.msg, geometry_msgs.msg, std_srvs.srv, pytest"
                  RESULT_VARIABLE _mop_rospy OUTPUT_QUIET ERROR_QUIET)
  if(_mop_rospy EQUAL 0)
    # ros.tabletop: the real clouds from a bag; ros.active: mop_active_node driven by the
    # rendered rig against `mop active recognize`.
    foreach(_node tabletop active)
      add_test(NAME ros.${_node}
        COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider
                ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_${_node}_node.py)
      mop_test_timeout(_mop_timeout_900 900)
      set_tests_properties(ros.${_node} PROPERTIES
        ENVIRONMENT "${MOP_SANITIZER_PRELOAD};PYTHONPATH=${PROJECT_BINARY_DIR}/python;MOP_ROS_BIN=${CMAKE_CURRENT_BINARY_DIR};MOP_CLI=$<TARGET_FILE:mop>;MOP_SHARED_DIR=${PROJECT_SOURCE_DIR}/../shared;MOP_TEST_TMP=${PROJECT_BINARY_DIR}/test_tmp"
        TIMEOUT ${_mop_timeout_900} RUN_SERIAL TRUE)
    endforeach()
  else()
    message(STATUS "mop: ROS tests not registered (python3-rospy, python3-rosbag, "
                   "python3-sensor-msgs, python3-visualization-msgs, python3-geometry-msgs, "
                   "python3-std-srvs or python3-pytest missing)")
  endif()
endif()
