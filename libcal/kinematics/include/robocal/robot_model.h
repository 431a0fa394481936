// Nominal robot model: a serial chain of revolute and prismatic joints with
// nominal DHHM parameters (paper Section 3.2, docs/conventions.md "Kinematics").
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "robocal/status.h"

namespace robocal {

enum class JointType { kRevolute, kPrismatic };

// Nominal DHHM parameters of one joint, SI (m, rad): theta~, d~, a~, alpha~, beta~.
// For a revolute joint `theta` is the constant offset added to the joint
// reading; for a prismatic joint `d` is.
struct NominalJoint {
  JointType type = JointType::kRevolute;
  double theta = 0.0;
  double d = 0.0;
  double a = 0.0;
  double alpha = 0.0;
  double beta = 0.0;
  // Limits of the joint reading q, SI (rad or m), from the robot file's
  // "limits_deg" (revolute) or "limits" (SI). Without them: revolute joints
  // [-2 pi, 2 pi] (DefaultJointLimits), prismatic joints unlimited.
  bool has_limits = false;
  double q_min = 0.0;
  double q_max = 0.0;
};

// The limits a reading of `joint` must lie in: its own, or the default.
std::pair<double, double> JointLimits(const NominalJoint& joint);

struct RobotModel {
  std::string name;
  std::vector<NominalJoint> joints;

  int NumJoints() const { return static_cast<int>(joints.size()); }
  int NumRevolute() const;
  int NumPrismatic() const;
};

// Offsets Delta of eqs. (9)-(13) are stored per joint in this order, five per
// joint, joint 1 first: offsets[5 * (i - 1) + kJointTheta] is Delta_theta_i.
enum JointParameter { kJointTheta = 0, kJointD, kJointA, kJointAlpha, kJointBeta };
constexpr int kParametersPerJoint = 5;
constexpr int kMaxJoints = 8;

// "theta", "d", "a", "alpha", "beta".
const char* JointParameterName(int parameter);

}  // namespace robocal
