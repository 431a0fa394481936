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

// Coupled joints (docs/kinematics.md "Coupled joints"): the model's joint
// angles q (n, one per joint of the chain, rad or m) from the controller's
// readings r (m <= n, the values a dataset's captures carry):
//   q = C r + q0,   C an n x m matrix of rank m, q0 an n-vector.
// Reading k has the type and unit of joint reading_joints[k] (deg / mm in
// joints_deg). No coupling (an empty matrix): q = r, m = n.
struct JointCoupling {
  std::vector<double> matrix;       // C, n x m, row-major
  std::vector<double> offset;       // q0, n entries (SI)
  std::vector<int> reading_joints;  // m strictly increasing joint indices (0-based)

  bool Empty() const { return matrix.empty(); }
  int NumReadings() const { return static_cast<int>(reading_joints.size()); }
  double Factor(int joint, int reading) const {
    return matrix[static_cast<size_t>(joint * NumReadings() + reading)];
  }
};

struct RobotModel {
  std::string name;
  std::vector<NominalJoint> joints;
  JointCoupling coupling;  // empty = readings are the joint angles

  int NumJoints() const { return static_cast<int>(joints.size()); }
  bool Coupled() const { return !coupling.Empty(); }
  // m: the readings per capture (NumJoints() without coupling).
  int NumReadings() const { return Coupled() ? coupling.NumReadings() : NumJoints(); }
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
