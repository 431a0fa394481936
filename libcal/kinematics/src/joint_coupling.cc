#include "robocal/joint_coupling.h"

#include <cmath>
#include <sstream>

#include <Eigen/Dense>

#include "robocal/status.h"

namespace robocal {
namespace {

// Singular values of C below this fraction of the largest make C rank-deficient.
constexpr double kRankTolerance = 1e-9;

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

Eigen::Map<const RowMatrix> CouplingMatrix(const RobotModel& robot) {
  return Eigen::Map<const RowMatrix>(robot.coupling.matrix.data(), robot.NumJoints(),
                                     robot.coupling.NumReadings());
}

}  // namespace

// q = C r + q0.
std::vector<double> JointAnglesFromReadings(const RobotModel& robot, const std::vector<double>& readings) {
  ROBOCAL_CHECK(static_cast<int>(readings.size()) == robot.NumReadings(),
                "expected " << robot.NumReadings() << " joint readings, got " << readings.size());
  if (!robot.Coupled()) return readings;
  const int n = robot.NumJoints(), m = robot.NumReadings();
  std::vector<double> angles(robot.coupling.offset);
  for (int j = 0; j < n; ++j) {
    for (int k = 0; k < m; ++k) {
      const double factor = robot.coupling.Factor(j, k);
      if (factor != 0.0) angles[static_cast<size_t>(j)] += factor * readings[static_cast<size_t>(k)];
    }
  }
  return angles;
}

// r = argmin |C r + q0 - q| (column-pivoted QR; C has full column rank).
std::vector<double> ReadingsFromJointAngles(const RobotModel& robot, const std::vector<double>& angles) {
  ROBOCAL_CHECK(static_cast<int>(angles.size()) == robot.NumJoints(),
                "expected " << robot.NumJoints() << " joint angles, got " << angles.size());
  if (!robot.Coupled()) return angles;
  const int n = robot.NumJoints();
  Eigen::VectorXd shifted(n);
  for (int j = 0; j < n; ++j) shifted(j) = angles[static_cast<size_t>(j)] - robot.coupling.offset[static_cast<size_t>(j)];
  const Eigen::VectorXd readings = CouplingMatrix(robot).colPivHouseholderQr().solve(shifted);
  return std::vector<double>(readings.data(), readings.data() + readings.size());
}

// q' = C r(q) + q0.
std::vector<double> ReachableJointAngles(const RobotModel& robot, const std::vector<double>& angles) {
  if (!robot.Coupled()) return angles;
  return JointAnglesFromReadings(robot, ReadingsFromJointAngles(robot, angles));
}

std::string JointCouplingProblem(const RobotModel& robot) {
  if (!robot.Coupled()) return "";
  const JointCoupling& coupling = robot.coupling;
  const int n = robot.NumJoints(), m = coupling.NumReadings();
  const std::string size = std::to_string(n) + " x " + std::to_string(m);
  if (m < 1 || m > n) {
    return "expected 1 to " + std::to_string(n) + " readings (one per column of the matrix), got " +
           std::to_string(m);
  }
  if (coupling.matrix.size() != static_cast<size_t>(n * m)) {
    return "expected a " + size + " matrix (one row per joint, one column per reading)";
  }
  for (double value : coupling.matrix) {
    if (!std::isfinite(value)) return "expected finite factors in the matrix";
  }
  if (coupling.offset.size() != static_cast<size_t>(n)) {
    return "expected an offset of " + std::to_string(n) + " entries, got " + std::to_string(coupling.offset.size());
  }
  for (double value : coupling.offset) {
    if (!std::isfinite(value)) return "expected finite offsets";
  }
  for (int k = 0; k < m; ++k) {
    const int joint = coupling.reading_joints[static_cast<size_t>(k)];
    if (joint < 0 || joint >= n || (k > 0 && joint <= coupling.reading_joints[static_cast<size_t>(k - 1)])) {
      return "expected reading_joints to be " + std::to_string(m) + " strictly increasing joints of 1 to " +
             std::to_string(n);
    }
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(CouplingMatrix(robot));
  const Eigen::VectorXd& sigma = svd.singularValues();
  if (!(sigma(m - 1) > kRankTolerance * sigma(0))) {
    std::ostringstream text;
    text << "expected a " << size << " matrix of rank " << m
         << " (every reading identifiable), got one with singular values down to " << sigma(m - 1);
    return text.str();
  }
  return "";
}

}  // namespace robocal
