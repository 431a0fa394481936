#include "robocal/dhhm_conversion.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <Eigen/Geometry>

#include "robocal/kinematics.h"
#include "robocal/parameter_selection.h"

namespace robocal {
namespace {

// Structural conditions (axis 1 on the root's z, tip frame a DHHM frame) hold
// to this, in m and rad; URDF files give 6 to 17 digits.
constexpr double kGeometryTolerance = 1e-9;
// Below this (m) an offset vector has no direction.
constexpr double kZeroLength = 1e-12;

struct Line {
  Eigen::Vector3d point;
  Eigen::Vector3d direction;  // unit
};

struct DhhmParameters {
  double theta = 0.0, d = 0.0, a = 0.0, alpha = 0.0, beta = 0.0;
};

std::string Vector(const Eigen::Vector3d& v) {
  std::ostringstream text;
  text.precision(6);
  text << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return text.str();
}

// Angle from a to b about the unit axis n (a, b normal to n).
double AngleAbout(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& n) {
  return std::atan2(a.cross(b).dot(n), a.dot(b));
}

// Eq. (5) from frame F (z on axis i, origin on it) to the frame whose z is on
// `next` (axis i+1), see the header for the two forms.
DhhmParameters NextFrame(const Rigid3d& F, const Line& next) {
  const Eigen::Vector3d z = F.rotation.col(2), x_previous = F.rotation.col(0);
  const Eigen::Vector3d& o = F.translation;
  const Eigen::Vector3d& zn = next.direction;
  const Eigen::Vector3d normal = z.cross(zn);
  const double s = normal.norm(), c = z.dot(zn);
  DhhmParameters p;
  if (s < kParallelAxesTolerance) {
    // Hayati: d = 0; origin where axis i+1 meets the plane through o normal to z.
    const Eigen::Vector3d origin = next.point + ((o - next.point).dot(z) / c) * zn;
    const Eigen::Vector3d v = origin - o;
    p.a = v.norm();
    const Eigen::Vector3d x = p.a > kZeroLength ? Eigen::Vector3d(v / p.a) : x_previous;
    p.theta = AngleAbout(x_previous, x, z);
    // z_next = R_x(alpha) R_y(beta) e_z = (sin b, -sin a cos b, cos a cos b) in (x, z × x, z).
    p.beta = std::asin(std::clamp(zn.dot(x), -1.0, 1.0));
    p.alpha = std::atan2(-zn.dot(z.cross(x)), zn.dot(z));
    return p;
  }
  // Classic DH: feet of the common normal, o + u z on axis i and next.point + w zn on axis i+1.
  const Eigen::Vector3d x = normal / s;
  const Eigen::Vector3d w0 = o - next.point;
  const double u = (c * zn.dot(w0) - z.dot(w0)) / (1.0 - c * c);
  const double w = zn.dot(w0) + u * c;
  p.d = u;
  p.a = ((next.point + w * zn) - (o + u * z)).dot(x);
  p.theta = AngleAbout(x_previous, x, z);
  p.alpha = std::atan2(s, c);
  return p;
}

// Eq. (5) of the last joint: T (frame n-1 -> tip) = R_z(theta) T_z(d) T_x(a) R_x(alpha) R_y(beta).
StatusOr<DhhmParameters> TipFrame(const Rigid3d& T, const std::string& where) {
  const Eigen::Vector3d& p = T.translation;
  const Eigen::Matrix3d& R = T.rotation;
  DhhmParameters out;
  out.d = p.z();
  out.a = std::hypot(p.x(), p.y());
  if (out.a > kZeroLength) {
    out.theta = std::atan2(p.y(), p.x());
  } else {
    out.a = 0.0;
    // On the axis theta is free: choose it so that R_z(-theta) R has (0, 1) = 0.
    out.theta = std::atan2(-R(0, 1), R(1, 1));
  }
  const Eigen::Matrix3d rest = RotationZ(-out.theta).rotation * R;  // = R_x(alpha) R_y(beta)
  if (std::abs(rest(0, 1)) > kGeometryTolerance) {
    return Status::Error(where + ": expected a frame that eq. (5) reaches from the last joint's axis " +
                         "(on the axis, or with its y axis normal to the common normal; the y axis " +
                         "has " + std::to_string(rest(0, 1)) +
                         " along it): give a tip link on the last axis (e.g. the flange)");
  }
  out.alpha = std::atan2(rest(2, 1), rest(1, 1));
  out.beta = std::atan2(rest(0, 2), rest(0, 0));
  return out;
}

}  // namespace

StatusOr<std::vector<NominalJoint>> DhhmFromSerialChain(const SerialChain& chain,
                                                        const std::string& file_for_messages) {
  const int n = static_cast<int>(chain.joints.size());
  ROBOCAL_CHECK(n >= 1 && n <= kMaxJoints, "chain of " << n << " moving joints");
  const std::vector<Rigid3d> frames = ChainJointFramesAtZero(chain);
  std::vector<Line> axes;
  for (int k = 0; k < n; ++k) {
    const ChainJoint& joint = chain.joints[static_cast<size_t>(k)];
    axes.push_back({frames[static_cast<size_t>(k)].translation,
                    (frames[static_cast<size_t>(k)].rotation * joint.axis).normalized()});
  }
  const ChainJoint& first = chain.joints.front();
  const bool on_z = (axes[0].direction - Eigen::Vector3d::UnitZ()).norm() < kGeometryTolerance;
  const bool through_origin = first.type == JointType::kPrismatic ||
                              axes[0].point.head<2>().norm() < kGeometryTolerance;
  if (!on_z || !through_origin) {
    return Status::Error(
        file_for_messages + ": joint \"" + first.name + "\" (the first moving joint) " +
        (first.type == JointType::kPrismatic ? "slides along " : "turns about ") +
        Vector(axes[0].direction) + " through " + Vector(axes[0].point) + " in the frame of the root link \"" +
        chain.root_link + "\": expected the root's +z axis" +
        (first.type == JointType::kPrismatic ? "" : " through its origin") +
        " (the DHHM base frame is the root link; make the root a link whose z axis is joint 1's axis)");
  }
  std::vector<NominalJoint> joints(static_cast<size_t>(n));
  Rigid3d F = Rigid3d::Identity();  // frame i-1 in root coordinates
  for (int i = 0; i < n; ++i) {
    const ChainJoint& source = chain.joints[static_cast<size_t>(i)];
    DhhmParameters p;
    if (i + 1 < n) {
      p = NextFrame(F, axes[static_cast<size_t>(i) + 1]);
    } else {
      const Rigid3d T_root_tip = frames.back() * chain.T_last_tip;
      StatusOr<DhhmParameters> tip = TipFrame(
          F.Inverse() * T_root_tip, file_for_messages + ": tip link \"" + chain.tip_link + "\"");
      if (!tip.ok()) return tip.status();
      p = *tip;
    }
    NominalJoint& joint = joints[static_cast<size_t>(i)];
    joint.type = source.type;
    joint.theta = p.theta;
    joint.d = p.d;
    joint.a = p.a;
    joint.alpha = p.alpha;
    joint.beta = p.beta;
    joint.has_limits = source.has_limits;
    joint.q_min = source.q_min;
    joint.q_max = source.q_max;
    F = F * DhhmJointTransform(p.theta, p.d, p.a, p.alpha, p.beta);
  }
  // The construction reproduces the zero configuration (and with it every
  // configuration: joint i moves about / along z of frame i-1 as in the chain).
  RobotModel check;
  check.joints = joints;
  const std::vector<double> zero(static_cast<size_t>(n), 0.0);
  const Rigid3d difference = ForwardKinematics(check, zero).Inverse() * ChainForwardKinematics(chain, zero);
  ROBOCAL_CHECK(difference.translation.norm() < 1e-9 &&
                    (difference.rotation - Eigen::Matrix3d::Identity()).norm() < 1e-9,
                "DHHM conversion of " << file_for_messages << " does not reproduce the zero pose");
  return joints;
}

}  // namespace robocal
