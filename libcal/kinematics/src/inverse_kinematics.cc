#include "robocal/inverse_kinematics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>

#include <Eigen/Cholesky>

#include "robocal/kinematics.h"
#include "robocal/kinematics_jacobian.h"

namespace robocal {
namespace {

constexpr double kStructureTolerance = 1e-9;

bool Near(double value, double expected) { return std::abs(value - expected) < kStructureTolerance; }

// Pose error of T against the target, base coordinates:
//   e = (t - t*, omega) with exp([omega]x) = R R*^T.
Eigen::Matrix<double, 6, 1> PoseError(const Rigid3d& T, const Rigid3d& target) {
  Eigen::Matrix<double, 6, 1> e;
  e.head<3>() = T.translation - target.translation;
  e.tail<3>() = RotationVector(T.rotation * target.rotation.transpose());
  return e;
}

bool Converged(const Eigen::Matrix<double, 6, 1>& e, double tolerance) {
  return e.head<3>().norm() < tolerance && e.tail<3>().norm() < tolerance;
}

// Revolute readings moved by multiples of 2 pi to the nearest of the seed.
std::vector<double> NearestToSeed(const RobotModel& robot, std::vector<double> q,
                                  const std::vector<double>& seed) {
  for (size_t i = 0; i < q.size(); ++i) {
    if (robot.joints[i].type == JointType::kRevolute) q[i] = seed[i] + WrapAngle(q[i] - seed[i]);
  }
  return q;
}

double JointDistance(const std::vector<double>& a, const std::vector<double>& b) {
  double sum = 0.0;
  for (size_t i = 0; i < a.size(); ++i) sum += (a[i] - b[i]) * (a[i] - b[i]);
  return std::sqrt(sum);
}

struct Attempt {
  bool converged = false;
  std::vector<double> q;
  Eigen::Matrix<double, 6, 1> error = Eigen::Matrix<double, 6, 1>::Constant(
      std::numeric_limits<double>::infinity());
};

// Levenberg-Marquardt in the damped-least-squares form, valid for any number
// of joints (J is 6 x n, n < 6, = 6 or > 6):
//   dq = -J^T (J J^T + lambda I)^-1 e,
// lambda shrinks after a successful step and grows after a failed one; for a
// 6-joint arm away from singularities it tends to the Newton step.
Attempt LevenbergMarquardt(const RobotModel& robot, const std::vector<double>& offsets,
                           const Rigid3d& target, std::vector<double> q,
                           const InverseKinematicsOptions& options) {
  Attempt attempt;
  Rigid3d T;
  Eigen::Matrix<double, 6, Eigen::Dynamic> J = JointJacobian(robot, q, offsets, &T);
  Eigen::Matrix<double, 6, 1> e = PoseError(T, target);
  double lambda = 1e-4;
  for (int iteration = 0; iteration < options.max_iterations; ++iteration) {
    if (Converged(e, options.tolerance)) break;
    const Eigen::Matrix<double, 6, 6> JJt = J * J.transpose();
    bool improved = false;
    while (lambda < 1e10) {
      const Eigen::Matrix<double, 6, 6> damped =
          JJt + lambda * Eigen::Matrix<double, 6, 6>::Identity();
      const Eigen::VectorXd step = -(J.transpose() * damped.ldlt().solve(e));
      std::vector<double> trial = q;
      for (size_t i = 0; i < trial.size(); ++i) trial[i] += step(static_cast<Eigen::Index>(i));
      Rigid3d T_trial;
      const Eigen::Matrix<double, 6, Eigen::Dynamic> J_trial =
          JointJacobian(robot, trial, offsets, &T_trial);
      const Eigen::Matrix<double, 6, 1> e_trial = PoseError(T_trial, target);
      if (e_trial.squaredNorm() < e.squaredNorm()) {
        q = trial;
        J = J_trial;
        e = e_trial;
        lambda = std::max(lambda * 0.1, 1e-14);
        improved = true;
        break;
      }
      lambda *= 10.0;
    }
    if (!improved) break;  // no descent left: a local minimum or the noise floor
  }
  attempt.converged = Converged(e, options.tolerance);
  attempt.q = q;
  attempt.error = e;
  return attempt;
}

void CheckSizes(const RobotModel& robot, const std::vector<double>& offsets,
                const std::vector<double>& q, const char* what) {
  ROBOCAL_CHECK(static_cast<int>(q.size()) == robot.NumJoints(),
                what << " has " << q.size() << " entries for " << robot.NumJoints() << " joints");
  ROBOCAL_CHECK(offsets.empty() ||
                    static_cast<int>(offsets.size()) == kParametersPerJoint * robot.NumJoints(),
                "expected " << kParametersPerJoint * robot.NumJoints() << " offsets, got "
                            << offsets.size());
}

}  // namespace

bool IsUrLike(const RobotModel& robot) {
  if (robot.NumJoints() != 6 || robot.NumPrismatic() != 0) return false;
  const double alpha[6] = {M_PI / 2, 0.0, 0.0, M_PI / 2, -M_PI / 2, 0.0};
  for (int i = 0; i < 6; ++i) {
    const NominalJoint& joint = robot.joints[static_cast<size_t>(i)];
    if (!Near(joint.alpha, alpha[i]) || !Near(joint.beta, 0.0)) return false;
  }
  const auto& j = robot.joints;
  return Near(j[0].a, 0.0) && Near(j[3].a, 0.0) && Near(j[4].a, 0.0) && Near(j[5].a, 0.0) &&
         Near(j[1].d, 0.0) && Near(j[2].d, 0.0) && !Near(j[1].a, 0.0) && !Near(j[2].a, 0.0) &&
         !Near(j[5].d, 0.0);
}

// Analytic solution of T_0_6 = T_0_1 ... T_5_6 for the UR structure, with
// theta_i the full joint angles (reading + theta~_i). Derivation:
//  - p5 = p6 - d6 z6 (the wrist point), and p5 . z1 = d4 with
//    z1 = (sin th1, -cos th1, 0): R sin(th1 - phi) = d4, (R, phi) polar of p5_xy.
//  - z5 . z1 = cos th5, so cos th5 = (p6 . z1 - d4) / d6.
//  - z1 in tool coordinates: R_0_6^T z1 = (s5 c6, -s5 s6, c5) gives th6.
//  - T_1_4 = T_0_1^-1 T_0_6 T_5_6^-1 T_4_5^-1 is a planar 3R chain about z1:
//    p_1_3 = p_1_4 - d4 e_z = (a2 c2 + a3 c23, a2 s2 + a3 s23, 0), and
//    R_1_4 = R_z(th2 + th3 + th4) R_x(pi/2).
std::vector<std::vector<double>> UrInverseKinematics(const RobotModel& robot, const Rigid3d& T_b_t,
                                                     double theta6_at_singularity) {
  ROBOCAL_CHECK(IsUrLike(robot), "robot " << robot.name << " has no UR structure");
  const auto& j = robot.joints;
  const double d1 = j[0].d, a2 = j[1].a, a3 = j[2].a, d4 = j[3].d, d5 = j[4].d, d6 = j[5].d;
  const Eigen::Vector3d p6 = T_b_t.translation;
  const Eigen::Vector3d z6 = T_b_t.rotation.col(2);
  const Eigen::Vector3d p5 = p6 - d6 * z6;
  const double radius = std::hypot(p5.x(), p5.y());
  std::vector<std::vector<double>> solutions;
  if (radius < std::abs(d4) || radius == 0.0) return solutions;
  const double phi = std::atan2(p5.y(), p5.x());
  const double shoulder = std::asin(std::clamp(d4 / radius, -1.0, 1.0));
  for (const double theta1 : {phi + shoulder, phi + M_PI - shoulder}) {
    const Eigen::Vector3d z1(std::sin(theta1), -std::cos(theta1), 0.0);
    const double cos5 = (p6.dot(z1) - d4) / d6;
    if (std::abs(cos5) > 1.0 + 1e-12) continue;
    const double acos5 = std::acos(std::clamp(cos5, -1.0, 1.0));
    for (const double theta5 : {acos5, -acos5}) {
      const double sin5 = std::sin(theta5);
      double theta6 = theta6_at_singularity + j[5].theta;
      if (std::abs(sin5) > 1e-12) {
        const Eigen::Vector3d u = T_b_t.rotation.transpose() * z1;
        theta6 = std::atan2(-u.y() / sin5, u.x() / sin5);
      }
      const Rigid3d T_0_1 = DhhmJointTransform(theta1, d1, j[0].a, j[0].alpha, j[0].beta);
      const Rigid3d T_4_5 = DhhmJointTransform(theta5, d5, j[4].a, j[4].alpha, j[4].beta);
      const Rigid3d T_5_6 = DhhmJointTransform(theta6, d6, j[5].a, j[5].alpha, j[5].beta);
      const Rigid3d T_1_4 = T_0_1.Inverse() * T_b_t * T_5_6.Inverse() * T_4_5.Inverse();
      const Eigen::Vector3d p13 = T_1_4.translation - Eigen::Vector3d(0.0, 0.0, d4);
      const double cos3 = (p13.head<2>().squaredNorm() - a2 * a2 - a3 * a3) / (2.0 * a2 * a3);
      if (std::abs(cos3) > 1.0 + 1e-12) continue;
      const double acos3 = std::acos(std::clamp(cos3, -1.0, 1.0));
      for (const double theta3 : {acos3, -acos3}) {
        const double theta2 = std::atan2(p13.y(), p13.x()) -
                              std::atan2(a3 * std::sin(theta3), a2 + a3 * std::cos(theta3));
        const double theta234 = std::atan2(T_1_4.rotation(1, 0), T_1_4.rotation(0, 0));
        const double theta4 = theta234 - theta2 - theta3;
        const double theta[6] = {theta1, theta2, theta3, theta4, theta5, theta6};
        std::vector<double> q(6);
        for (int i = 0; i < 6; ++i) q[static_cast<size_t>(i)] = WrapAngle(theta[i] - j[static_cast<size_t>(i)].theta);
        solutions.push_back(q);
      }
    }
  }
  return solutions;
}

StatusOr<std::vector<double>> RefineInverseKinematics(const RobotModel& robot,
                                                      const std::vector<double>& offsets,
                                                      const Rigid3d& T_b_t_target,
                                                      const std::vector<double>& start,
                                                      const InverseKinematicsOptions& options) {
  CheckSizes(robot, offsets, start, "start");
  const Attempt attempt = LevenbergMarquardt(robot, offsets, T_b_t_target, start, options);
  if (!attempt.converged) {
    std::ostringstream message;
    message << "inverse kinematics (robot " << robot.name << "): not converged from the start: "
            << "pose error " << attempt.error.head<3>().norm() << " m, "
            << attempt.error.tail<3>().norm() << " rad, expected below " << options.tolerance;
    return Status::Error(message.str());
  }
  return attempt.q;
}

StatusOr<std::vector<double>> SolveInverseKinematics(const RobotModel& robot,
                                                     const std::vector<double>& offsets,
                                                     const Rigid3d& T_b_t_target,
                                                     const std::vector<double>& seed,
                                                     const InverseKinematicsOptions& options) {
  CheckSizes(robot, offsets, seed, "seed");
  Attempt best;
  double best_distance = std::numeric_limits<double>::infinity();
  Attempt closest_failure;
  int starts = 0;
  auto try_start = [&](const std::vector<double>& start) {
    ++starts;
    Attempt attempt = LevenbergMarquardt(robot, offsets, T_b_t_target, start, options);
    attempt.q = NearestToSeed(robot, attempt.q, seed);
    if (!attempt.converged) {
      if (attempt.error.norm() < closest_failure.error.norm()) closest_failure = attempt;
      return;
    }
    const double distance = JointDistance(attempt.q, seed);
    if (distance < best_distance) {
      best_distance = distance;
      best = attempt;
    }
  };

  // Analytic starts (nominal model), then the seed itself.
  if (IsUrLike(robot)) {
    for (const std::vector<double>& q : UrInverseKinematics(robot, T_b_t_target, seed[5])) {
      try_start(NearestToSeed(robot, q, seed));
    }
  }
  try_start(seed);  // also for UR-like arms: the seed's own branch may lie
                    // outside the nominal model's reach (shoulder singularity)
  // Seeded random restarts for the general solver.
  if (!best.converged) {
    std::mt19937 rng(options.random_seed);
    std::uniform_real_distribution<double> angle(-M_PI, M_PI);
    std::uniform_real_distribution<double> slide(-options.prismatic_range, options.prismatic_range);
    for (int restart = 0; restart < options.restarts; ++restart) {
      std::vector<double> start = seed;
      for (size_t i = 0; i < start.size(); ++i) {
        start[i] = robot.joints[i].type == JointType::kRevolute ? angle(rng) : seed[i] + slide(rng);
      }
      try_start(start);
    }
  }
  if (!best.converged) {
    std::ostringstream message;
    message << "inverse kinematics (robot " << robot.name << "): target not reachable: best pose "
            << "error " << closest_failure.error.head<3>().norm() << " m, "
            << closest_failure.error.tail<3>().norm() << " rad after " << starts
            << " starts, expected below " << options.tolerance;
    return Status::Error(message.str());
  }
  return best.q;
}

}  // namespace robocal
