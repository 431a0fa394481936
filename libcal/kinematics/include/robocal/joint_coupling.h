// Coupled joints (robot_model.h JointCoupling; docs/kinematics.md "Coupled
// joints"): the conversion between the controller's readings r (m, what a
// dataset's captures carry) and the model's joint angles q (n, what the
// kinematic chain, its effects and inverse kinematics work on):
//   q = C r + q0.
// Without coupling q = r, and every function here returns its input as is
// (the fast path: no arithmetic, so results stay bit-for-bit the same).
#pragma once

#include <string>
#include <vector>

#include "robocal/robot_model.h"

namespace robocal {

// q = C r + q0; `readings` has robot.NumReadings() entries.
std::vector<double> JointAnglesFromReadings(const RobotModel& robot, const std::vector<double>& readings);

// r = argmin_r |C r + q0 - q| (least squares; exact when q = C r + q0 for
// some r, e.g. always for a square C): `angles` has robot.NumJoints() entries.
std::vector<double> ReadingsFromJointAngles(const RobotModel& robot, const std::vector<double>& angles);

// q' = C r(q) + q0 with r(q) as above: the angles the coupled robot can
// take nearest to `angles` (q itself for a square C, up to rounding).
std::vector<double> ReachableJointAngles(const RobotModel& robot, const std::vector<double>& angles);

// What is wrong with robot.coupling, "" when nothing: C with NumJoints() rows
// and 1 to NumJoints() columns, finite, of rank m (every reading
// identifiable); q0 with NumJoints() finite entries; reading_joints m
// strictly increasing joint indices. The readers name the field.
std::string JointCouplingProblem(const RobotModel& robot);

}  // namespace robocal
