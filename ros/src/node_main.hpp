#pragma once
// The main() of the mop nodes: ros::init, then `run(nh, pnh)`; mop's errors end the node with
// a ROS_FATAL naming it: exit status 2 for a bad parameter (InvalidArgument), 1 for other errors
// (a missing or broken file), 0 after a clean shutdown (SIGINT).

#include <ros/ros.h>

#include "mop/core/error.hpp"

namespace mop::ros_nodes {

template <class Run>
int nodeMain(int argc, char** argv, const char* name, Run run) {
  ros::init(argc, argv, name);
  ros::NodeHandle nh, pnh("~");
  try {
    run(nh, pnh);
  } catch (const mop::InvalidArgument& e) {
    ROS_FATAL("%s: %s", name, e.what());
    return 2;
  } catch (const mop::Error& e) {
    ROS_FATAL("%s: %s", name, e.what());
    return 1;
  }
  ros::shutdown();
  return 0;
}

}  // namespace mop::ros_nodes
