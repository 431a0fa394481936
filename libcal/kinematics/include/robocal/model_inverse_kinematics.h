// Inverse kinematics of a robot model whose nominal values carry small
// deviations (e.g. a dataset written with --fixed-at truth, whose nominal
// model holds the true values of the fixed offsets; docs/simulation.md).
//
// The kinematics depend on nominal + offset only (eqs. 9-13), so the model is
// re-expressed exactly as skeleton + offsets': every nominal length within
// kSnapLength of 0 and every nominal angle within kSnapAngle of a multiple of
// pi/2 is snapped there, and the difference moves into the offsets. A UR-like
// skeleton then takes the analytic branch of SolveInverseKinematics (all
// solutions, refined on the full model) instead of the general solver.
#pragma once

#include <random>
#include <vector>

#include "robocal/inverse_kinematics.h"
#include "robocal/rigid3.h"
#include "robocal/robot_model.h"
#include "robocal/status.h"

namespace robocal {

constexpr double kSnapLength = 5e-3;  // m
constexpr double kSnapAngle = 2e-2;   // rad

// The snapped skeleton of `robot`; *offsets (5 n, or empty = zero) are
// rewritten so that skeleton + offsets' = robot + offsets.
RobotModel SnapToSkeleton(const RobotModel& robot, std::vector<double>* offsets);

// SolveInverseKinematics on the snapped re-expression of (robot, offsets).
StatusOr<std::vector<double>> SolveModelInverseKinematics(const RobotModel& robot,
                                                          const std::vector<double>& offsets,
                                                          const Rigid3d& T_b_t_target,
                                                          const std::vector<double>& seed);

// A seed with every revolute reading uniform in (-pi, pi] and prismatic ones 0.
std::vector<double> RandomJointSeed(const RobotModel& robot, std::mt19937_64* rng);

}  // namespace robocal
