// The geometry of the robot cell for the 3D figure (no VTK here): the joint
// frames of the robot from its forward kinematics (robocal/kinematics.h),
// and the capture chosen to show the robot at.
//
//   T_b_0 = I,  T_b_i = T_b_{i-1} * T_{i-1}_i(q_i, Delta_i)   (paper eqs. 5, 6)
// so T_b_n = T_b_t, the flange.
#pragma once

#include <vector>

#include "report_input.h"
#include "robocal/rigid3.h"
#include "robocal/robot_model.h"

namespace robocal::report {

// NumJoints() + 1 frames, base first, flange last. `offsets` empty = nominal.
std::vector<Rigid3d> JointFrames(const RobotModel& robot, const std::vector<double>& offsets,
                                 const std::vector<double>& joints);

// Index into input.captures of the first capture with joint readings that
// fit the robot of input.state, or -1.
int CaptureToDrawRobotAt(const ReportInput& input);

}  // namespace robocal::report
