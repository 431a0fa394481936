#include "robocal/parameter_selection.h"

#include <cmath>
#include <random>
#include <set>

#include <ceres/jet.h>
#include <Eigen/Core>
#include <Eigen/SVD>

#include "robocal/kinematics.h"
#include "robocal/parameter_name.h"

namespace robocal {
namespace {

// The kind of the joint parameter names ("joint2.theta", parameter_name.h).
constexpr char kJointKind[] = "joint";

constexpr int kPoseColumns = 12;  // world-base (6) then hand-eye (6)
constexpr int kJetSize = kPoseColumns + kParametersPerJoint * kMaxJoints;
using Jet = ceres::Jet<double, kJetSize>;

// A column whose part orthogonal to the kept ones is below this (columns are
// normalised to length 1) adds nothing identifiable.
constexpr double kIndependenceTolerance = 1e-7;

std::vector<std::vector<double>> RandomConfigurations(const RobotModel& robot, int count) {
  std::mt19937 rng(20240613u);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI), slide(-1.0, 1.0);
  std::vector<std::vector<double>> configurations(static_cast<size_t>(count));
  for (std::vector<double>& q : configurations) {
    for (const NominalJoint& joint : robot.joints) {
      q.push_back(joint.type == JointType::kRevolute ? angle(rng) : slide(rng));
    }
  }
  return configurations;
}

Eigen::MatrixXd NormalisedPoseJacobian(const RobotModel& robot, int num_configurations) {
  Eigen::MatrixXd jacobian =
      PoseOffsetJacobian(robot, RandomConfigurations(robot, num_configurations));
  for (Eigen::Index c = 0; c < jacobian.cols(); ++c) {
    const double norm = jacobian.col(c).norm();
    if (norm > 0.0) jacobian.col(c) /= norm;
  }
  return jacobian;
}

// Greedy independence test by Gram-Schmidt (two passes for stability).
class IndependentColumns {
 public:
  bool AddIfIndependent(const Eigen::VectorXd& column) {
    Eigen::VectorXd rest = column;
    for (int pass = 0; pass < 2; ++pass) {
      for (const Eigen::VectorXd& b : basis_) rest -= b.dot(rest) * b;
    }
    const double norm = rest.norm();
    if (norm < kIndependenceTolerance) return false;
    basis_.push_back(rest / norm);
    return true;
  }

 private:
  std::vector<Eigen::VectorXd> basis_;
};

// Rule 1 and 2 of the header: may offset `parameter` of joint `joint` (0-based) be estimated?
bool StructuralCandidate(const RobotModel& robot, int joint, int parameter) {
  const NominalJoint& nominal = robot.joints[static_cast<size_t>(joint)];
  if (joint == robot.NumJoints() - 1) return false;  // last joint: hand-eye absorbs it
  if (joint == 0 && (parameter == kJointTheta || parameter == kJointD)) return false;
  const bool parallel = NominallyParallelAxes(nominal);
  if (parameter == kJointD) return !parallel;
  if (parameter == kJointBeta) return parallel;
  return true;
}

}  // namespace

Eigen::MatrixXd PoseOffsetJacobian(const RobotModel& robot,
                                   const std::vector<std::vector<double>>& configurations) {
  const int n = robot.NumJoints();
  ROBOCAL_CHECK(n >= 1 && n <= kMaxJoints, "robot with " << n << " joints");
  const int columns = kPoseColumns + kParametersPerJoint * n;
  Eigen::MatrixXd jacobian(6 * static_cast<Eigen::Index>(configurations.size()), columns);
  std::vector<Jet> parameters(static_cast<size_t>(columns));
  for (int c = 0; c < columns; ++c) parameters[static_cast<size_t>(c)] = Jet(0.0, c);
  const std::vector<double> zero(static_cast<size_t>(kParametersPerJoint * n), 0.0);
  for (size_t k = 0; k < configurations.size(); ++k) {
    const std::vector<double>& q = configurations[k];
    ROBOCAL_CHECK(static_cast<int>(q.size()) == n, "configuration " << k << " has " << q.size()
                                                                    << " readings for " << n
                                                                    << " joints");
    const Rigid3<Jet> T = RigidFromPose(parameters.data()) *
                          ForwardKinematics<Jet>(robot, q.data(), parameters.data() + kPoseColumns) *
                          RigidFromPose(parameters.data() + 6);
    const Rigid3<Jet> error =
        ForwardKinematics<double>(robot, q.data(), zero.data()).Inverse().Cast<Jet>() * T;
    const Eigen::Matrix<Jet, 3, 3>& r = error.rotation;
    const Jet rows[6] = {error.translation(0), error.translation(1), error.translation(2),
                         (r(2, 1) - r(1, 2)) * 0.5, (r(0, 2) - r(2, 0)) * 0.5,
                         (r(1, 0) - r(0, 1)) * 0.5};
    for (int row = 0; row < 6; ++row) {
      jacobian.row(static_cast<Eigen::Index>(6 * k) + row) = rows[row].v.head(columns).transpose();
    }
  }
  return jacobian;
}

int MinimalParameterCount(const RobotModel& robot) {
  return 4 * robot.NumRevolute() + 2 * robot.NumPrismatic() + 6;
}

bool NominallyParallelAxes(const NominalJoint& joint) {
  return std::abs(std::sin(joint.alpha)) < kParallelAxesTolerance;
}

std::vector<bool> DefaultEstimatedOffsets(const RobotModel& robot) {
  const int n = robot.NumJoints();
  std::vector<bool> estimated(static_cast<size_t>(kParametersPerJoint * n), false);
  const Eigen::MatrixXd jacobian = NormalisedPoseJacobian(robot, 12);
  IndependentColumns independent;
  for (int c = 0; c < kPoseColumns; ++c) independent.AddIfIndependent(jacobian.col(c));
  for (int joint = 0; joint < n; ++joint) {
    for (int parameter = 0; parameter < kParametersPerJoint; ++parameter) {
      if (!StructuralCandidate(robot, joint, parameter)) continue;
      const int index = kParametersPerJoint * joint + parameter;
      estimated[static_cast<size_t>(index)] =
          independent.AddIfIndependent(jacobian.col(kPoseColumns + index));
    }
  }
  return estimated;
}

int CountEstimated(const std::vector<bool>& estimated) {
  int count = 0;
  for (bool e : estimated) count += e ? 1 : 0;
  return count;
}

std::string OffsetName(int index) {
  ROBOCAL_CHECK(index >= 0, "negative offset index " << index);
  return FormatSuffixIndexedName(kJointKind, index / kParametersPerJoint + 1,
                                 JointParameterName(index % kParametersPerJoint));
}

bool IsJointParameterName(const std::string& name) {
  const ParameterName prefix = ParameterNamePrefix(name);
  return prefix.kind == kJointKind && prefix.index_style == ParameterName::IndexStyle::kSuffix;
}

StatusOr<int> OffsetIndexFromName(const RobotModel& robot, const std::string& name) {
  const std::string expected = "expected joint<i>.theta|d|a|alpha|beta with i in 1.." +
                               std::to_string(robot.NumJoints()) + " (robot " + robot.name + ")";
  ParameterName parsed;
  if (!ParseParameterName(name, &parsed) || parsed.kind != kJointKind ||
      parsed.index_style != ParameterName::IndexStyle::kSuffix) {
    return Status::Error("parameter \"" + name + "\": " + expected);
  }
  const int joint = parsed.index;
  if (joint < 1 || joint > robot.NumJoints()) {
    return Status::Error("parameter \"" + name + "\": no joint " + std::to_string(joint) + "; " +
                         expected);
  }
  for (int p = 0; p < kParametersPerJoint; ++p) {
    if (parsed.component == JointParameterName(p)) return kParametersPerJoint * (joint - 1) + p;
  }
  return Status::Error("parameter \"" + name + "\": unknown joint parameter \"" +
                       parsed.component + "\"; " + expected);
}

int PoseJacobianRank(const RobotModel& robot, const std::vector<bool>& estimated,
                     int num_configurations) {
  ROBOCAL_CHECK(static_cast<int>(estimated.size()) == kParametersPerJoint * robot.NumJoints(),
                "mask of " << estimated.size() << " entries");
  const Eigen::MatrixXd full = NormalisedPoseJacobian(robot, num_configurations);
  std::vector<int> columns;
  for (int c = 0; c < kPoseColumns; ++c) columns.push_back(c);
  for (size_t i = 0; i < estimated.size(); ++i) {
    if (estimated[i]) columns.push_back(kPoseColumns + static_cast<int>(i));
  }
  Eigen::MatrixXd selected(full.rows(), static_cast<Eigen::Index>(columns.size()));
  for (size_t c = 0; c < columns.size(); ++c) selected.col(static_cast<Eigen::Index>(c)) = full.col(columns[c]);
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(selected);
  const Eigen::VectorXd& singular = svd.singularValues();
  int rank = 0;
  for (Eigen::Index i = 0; i < singular.size(); ++i) {
    if (singular(i) > 1e-7 * singular(0)) ++rank;
  }
  return rank;
}

}  // namespace robocal
