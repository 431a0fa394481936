#include "robocal/robot_model.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace robocal {

int RobotModel::NumRevolute() const {
  return static_cast<int>(std::count_if(joints.begin(), joints.end(), [](const NominalJoint& j) {
    return j.type == JointType::kRevolute;
  }));
}

std::pair<double, double> JointLimits(const NominalJoint& joint) {
  if (joint.has_limits) return {joint.q_min, joint.q_max};
  if (joint.type == JointType::kRevolute) return {-2.0 * M_PI, 2.0 * M_PI};
  const double infinity = std::numeric_limits<double>::infinity();
  return {-infinity, infinity};
}

int RobotModel::NumPrismatic() const { return NumJoints() - NumRevolute(); }

const char* JointParameterName(int parameter) {
  static const char* const kNames[kParametersPerJoint] = {"theta", "d", "a", "alpha", "beta"};
  ROBOCAL_CHECK(parameter >= 0 && parameter < kParametersPerJoint,
                "joint parameter index " << parameter << " out of range");
  return kNames[parameter];
}

}  // namespace robocal
