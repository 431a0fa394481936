// Shared helpers of the kinematics tests: the robot files of share/robots and
// seeded random joint readings / offsets.
#pragma once

#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "robocal/robot_io.h"
#include "robocal/robot_model.h"
#include "test_paths.h"

namespace robocal::kinematics_test {

inline std::string RobotFile(const std::string& name) {
  return std::string(robocal::test_paths::DataDir()) + "/../../share/robots/" + name + ".json";
}

inline RobotModel LoadTestRobot(const std::string& name) {
  const StatusOr<RobotModel> robot = LoadRobotModel(RobotFile(name));
  if (!robot.ok()) ADD_FAILURE() << robot.message();
  return robot.ok() ? *robot : RobotModel();
}

inline const std::vector<std::string>& AllRobotNames() {
  static const std::vector<std::string> names = {"ur3e", "ur5e", "ur10e", "ur16e",
                                                 "ur5e_on_linear_track"};
  return names;
}

// Revolute readings uniform in [-pi, pi], prismatic ones in [-0.5, 0.5] m.
inline std::vector<double> RandomReadings(const RobotModel& robot, std::mt19937& rng) {
  std::uniform_real_distribution<double> angle(-M_PI, M_PI), slide(-0.5, 0.5);
  std::vector<double> q;
  for (const NominalJoint& joint : robot.joints) {
    q.push_back(joint.type == JointType::kRevolute ? angle(rng) : slide(rng));
  }
  return q;
}

// Offsets uniform in +-scale * (paper Table 1 amplitudes): 0.05 deg for the
// angles, 0.2 mm for d and a.
inline std::vector<double> RandomOffsets(const RobotModel& robot, std::mt19937& rng,
                                         double scale = 1.0) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const double angle = scale * 0.05 * M_PI / 180.0, length = scale * 0.2e-3;
  std::vector<double> offsets;
  for (int i = 0; i < robot.NumJoints(); ++i) {
    offsets.push_back(angle * unit(rng));   // theta
    offsets.push_back(length * unit(rng));  // d
    offsets.push_back(length * unit(rng));  // a
    offsets.push_back(angle * unit(rng));   // alpha
    offsets.push_back(angle * unit(rng));   // beta
  }
  return offsets;
}

}  // namespace robocal::kinematics_test
