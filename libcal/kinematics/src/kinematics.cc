#include "robocal/kinematics.h"

namespace robocal {

// Paper eq. (6) with double offsets; an empty `offsets` means the nominal model.
Rigid3d ForwardKinematics(const RobotModel& robot, const std::vector<double>& readings,
                          const std::vector<double>& offsets) {
  const int n = robot.NumJoints();
  ROBOCAL_CHECK(static_cast<int>(readings.size()) == n,
                "expected " << n << " joint readings, got " << readings.size());
  if (offsets.empty()) {
    const std::vector<double> zero(static_cast<size_t>(kParametersPerJoint * n), 0.0);
    return ForwardKinematics<double>(robot, readings.data(), zero.data());
  }
  ROBOCAL_CHECK(static_cast<int>(offsets.size()) == kParametersPerJoint * n,
                "expected " << kParametersPerJoint * n << " offsets, got " << offsets.size());
  return ForwardKinematics<double>(robot, readings.data(), offsets.data());
}

}  // namespace robocal
