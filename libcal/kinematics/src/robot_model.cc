#include "robocal/robot_model.h"

#include <algorithm>

namespace robocal {

int RobotModel::NumRevolute() const {
  return static_cast<int>(std::count_if(joints.begin(), joints.end(), [](const NominalJoint& j) {
    return j.type == JointType::kRevolute;
  }));
}

int RobotModel::NumPrismatic() const { return NumJoints() - NumRevolute(); }

const char* JointParameterName(int parameter) {
  static const char* const kNames[kParametersPerJoint] = {"theta", "d", "a", "alpha", "beta"};
  ROBOCAL_CHECK(parameter >= 0 && parameter < kParametersPerJoint,
                "joint parameter index " << parameter << " out of range");
  return kNames[parameter];
}

}  // namespace robocal
