// Fuzz target: robot model files (docs/kinematics.md), LoadRobotModel on a
// file robot.json holding the input; a robot that loads is also posed once
// (forward kinematics at its zero joints).
#include <vector>

#include "fuzz_input.h"
#include "robocal/kinematics.h"
#include "robocal/robot_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = robocal::fuzz::WriteInput("robot.json", data, size);
  const auto robot = robocal::LoadRobotModel(path);
  if (robot.ok()) {
    const std::vector<double> zero(static_cast<std::size_t>(robot->NumJoints()), 0.0);
    (void)robocal::ForwardKinematics(*robot, zero);
  }
  return 0;
}
