#include "cell_geometry.h"

#include "robocal/kinematics.h"
#include "robocal/status.h"

namespace robocal::report {

std::vector<Rigid3d> JointFrames(const RobotModel& robot, const std::vector<double>& offsets,
                                 const std::vector<double>& joints) {
  const int n = robot.NumJoints();
  ROBOCAL_CHECK(static_cast<int>(joints.size()) == n, joints.size() << " joints for " << n);
  std::vector<double> deltas = offsets;
  if (deltas.empty()) deltas.assign(static_cast<size_t>(kParametersPerJoint * n), 0.0);
  ROBOCAL_CHECK(static_cast<int>(deltas.size()) == kParametersPerJoint * n,
                deltas.size() << " offsets for " << n << " joints");
  std::vector<Rigid3d> frames = {Rigid3d::Identity()};
  for (int i = 0; i < n; ++i) {
    frames.push_back(frames.back() *
                     JointTransform(robot.joints[i], joints[i], deltas.data() + kParametersPerJoint * i));
  }
  return frames;
}

int CaptureToDrawRobotAt(const ReportInput& input) {
  if (!input.state || input.state->robot.NumJoints() == 0) return -1;
  for (size_t k = 0; k < input.captures.size(); ++k) {
    const auto& joints = input.captures[k].joints;
    if (joints && static_cast<int>(joints->size()) == input.state->robot.NumJoints()) {
      return static_cast<int>(k);
    }
  }
  return -1;
}

}  // namespace robocal::report
