// mop::sim: the iCub torso + right arm chain has the 10 joints of the public DH parameters
// (3 torso + 7 arm) and its limits are ordered.
#include <cstdio>

#include "mop/sim/icub_kinematics.hpp"

int main() {
  const mop::sim::DhChain arm = mop::sim::icubTorsoRightArm();
  const auto lo = arm.lowerLimits(), hi = arm.upperLimits();
  std::printf("sim: %zu joints\n", arm.size());
  return arm.size() == 10 && (hi - lo).minCoeff() > 0 ? 0 : 1;
}
