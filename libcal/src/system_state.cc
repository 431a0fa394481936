#include "robocal/system_state.h"

#include <cstdlib>

#include "robocal/kinematics.h"

namespace robocal {
namespace {

const char* const kPoseNames[kPoseSize] = {"tx", "ty", "tz", "alpha", "beta", "gamma"};

bool IsPoseAngle(int index) { return index >= kPoseAlpha; }

int PoseIndexOf(const std::string& name) {
  for (int k = 0; k < kPoseSize; ++k) {
    if (name == kPoseNames[k]) return k;
  }
  return -1;
}

int JointParameterOf(const std::string& name) {
  for (int k = 0; k < kParametersPerJoint; ++k) {
    if (name == JointParameterNameLocal(k)) return k;
  }
  return -1;
}

}  // namespace
}  // namespace robocal
