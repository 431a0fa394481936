// What the per-capture cost functions share (reprojection_cost.cc for
// images, scan_plane_cost.cc for scans): the Jet layout of the pose and
// offset slots (kPoseJetSize, reprojection_cost.h) and the checks of the
// kinematic-mode constructors.
#pragma once

#include <vector>

#include <ceres/jet.h>

#include "robocal/reprojection_cost.h"
#include "robocal/robot_model.h"
#include "robocal/status.h"

namespace robocal::cost_internal {

// One Jet over the hand-eye (6), world-base (6) and offset (5 n) slots.
using PoseJet = ceres::Jet<double, kPoseJetSize>;
constexpr int kHandEyeSlot = 0;
constexpr int kWorldBaseSlot = kPoseSize;
constexpr int kOffsetSlot = 2 * kPoseSize;

// Seeds Jets with value values[k] and derivative slot first_slot + k.
inline void SeedJets(const double* values, int count, int first_slot, PoseJet* jets) {
  for (int k = 0; k < count; ++k) jets[k] = PoseJet(values[k], first_slot + k);
}

// A kinematic-mode cost needs a robot with at most kMaxJoints joints and
// one reading per joint (programmer errors: ROBOCAL_CHECK).
inline void CheckKinematicInputs(const RobotModel* robot, const std::vector<double>& joints) {
  ROBOCAL_CHECK(robot != nullptr, "null robot");
  ROBOCAL_CHECK(robot->NumJoints() <= kMaxJoints, robot->NumJoints() << " joints");
  ROBOCAL_CHECK(static_cast<int>(joints.size()) == robot->NumJoints(),
                joints.size() << " readings for " << robot->NumJoints() << " joints");
}

}  // namespace robocal::cost_internal
