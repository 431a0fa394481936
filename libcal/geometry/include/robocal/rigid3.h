// Rigid 3D transforms and the (tx, ty, tz, alpha, beta, gamma) pose vector.
//
// Frame convention (docs/conventions.md, "Frames"): T_a_b maps points from
// frame b to frame a, p_a = T_a_b * p_b, so inner indices cancel:
// T_s_w = T_s_t * T_t_b * T_b_w. This is the paper's ^aH_b.
//
// The templates take any scalar (double or ceres::Jet) so that the adjustment
// can differentiate through them.
#pragma once

#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace robocal {

template <typename T>
struct Rigid3 {
  using Matrix3 = Eigen::Matrix<T, 3, 3>;
  using Vector3 = Eigen::Matrix<T, 3, 1>;

  Matrix3 rotation = Matrix3::Identity();
  Vector3 translation = Vector3::Zero();

  static Rigid3 Identity() { return Rigid3(); }

  Rigid3() = default;
  Rigid3(const Matrix3& r, const Vector3& t) : rotation(r), translation(t) {}

  // (T_a_b * T_b_c) = T_a_c.
  Rigid3 operator*(const Rigid3& other) const {
    return Rigid3(rotation * other.rotation, rotation * other.translation + translation);
  }
  // p_a = T_a_b * p_b.
  Vector3 operator*(const Vector3& p) const { return rotation * p + translation; }
  // T_b_a = (T_a_b)^-1.
  Rigid3 Inverse() const {
    const Matrix3 rt = rotation.transpose();
    return Rigid3(rt, -(rt * translation));
  }
  Eigen::Matrix<T, 4, 4> Matrix() const {
    Eigen::Matrix<T, 4, 4> m = Eigen::Matrix<T, 4, 4>::Identity();
    m.template topLeftCorner<3, 3>() = rotation;
    m.template topRightCorner<3, 1>() = translation;
    return m;
  }
  template <typename U>
  Rigid3<U> Cast() const {
    return Rigid3<U>(rotation.template cast<U>(), translation.template cast<U>());
  }
};

using Rigid3d = Rigid3<double>;

// Elementary transforms of the kinematic chain (paper eqs. 3-5):
// rotations R_x, R_y, R_z by an angle and translations T_x, T_z by a distance.
template <typename T>
Rigid3<T> RotationX(const T& angle) {
  using std::cos; using std::sin;
  Rigid3<T> r;
  const T c = cos(angle), s = sin(angle);
  r.rotation << T(1), T(0), T(0), T(0), c, -s, T(0), s, c;
  return r;
}
template <typename T>
Rigid3<T> RotationY(const T& angle) {
  using std::cos; using std::sin;
  Rigid3<T> r;
  const T c = cos(angle), s = sin(angle);
  r.rotation << c, T(0), s, T(0), T(1), T(0), -s, T(0), c;
  return r;
}
template <typename T>
Rigid3<T> RotationZ(const T& angle) {
  using std::cos; using std::sin;
  Rigid3<T> r;
  const T c = cos(angle), s = sin(angle);
  r.rotation << c, -s, T(0), s, c, T(0), T(0), T(0), T(1);
  return r;
}
template <typename T>
Rigid3<T> TranslationX(const T& distance) {
  Rigid3<T> r;
  r.translation(0) = distance;
  return r;
}
template <typename T>
Rigid3<T> TranslationZ(const T& distance) {
  Rigid3<T> r;
  r.translation(2) = distance;
  return r;
}

// The camera chain of the paper (eq. 19), composed in this one place:
//   T_s_w = T_s_t * T_t_b * T_b_w,   T_t_b = (T_b_t)^-1,
// i.e. p_s = T_s_t * T_b_t^-1 * T_b_w * p_w. Evaluated left to right.
template <typename T>
Rigid3<T> SensorFromWorld(const Rigid3<T>& T_s_t, const Rigid3<T>& T_b_t, const Rigid3<T>& T_b_w) {
  return T_s_t * T_b_t.Inverse() * T_b_w;
}

// The same chain solved for the flange pose: T_b_t = T_b_w * T_s_w^-1 * T_s_t
// (the pose the robot must reach so that the sensor sees the world at T_s_w).
template <typename T>
Rigid3<T> BaseFromTool(const Rigid3<T>& T_b_w, const Rigid3<T>& T_s_w, const Rigid3<T>& T_s_t) {
  return T_b_w * T_s_w.Inverse() * T_s_t;
}

// The same chain solved for the world-base pose: T_b_w = T_b_t * T_s_t^-1 * T_s_w.
template <typename T>
Rigid3<T> BaseFromWorld(const Rigid3<T>& T_b_t, const Rigid3<T>& T_s_t, const Rigid3<T>& T_s_w) {
  return T_b_t * T_s_t.Inverse() * T_s_w;
}

// Layout of a pose vector, fixed in docs/conventions.md ("Poses").
enum PoseIndex { kPoseTx = 0, kPoseTy, kPoseTz, kPoseAlpha, kPoseBeta, kPoseGamma };
constexpr int kPoseSize = 6;
using Pose6d = Eigen::Matrix<double, 6, 1>;

// Paper eq. (1): pose = (tx, ty, tz, alpha, beta, gamma),
//   R = R_x(alpha) R_y(beta) R_z(gamma),  t = (tx, ty, tz).
template <typename T>
Rigid3<T> RigidFromPose(const T* pose) {
  Rigid3<T> r = RotationX(pose[kPoseAlpha]) * RotationY(pose[kPoseBeta]) * RotationZ(pose[kPoseGamma]);
  r.translation << pose[kPoseTx], pose[kPoseTy], pose[kPoseTz];
  return r;
}

inline Rigid3d RigidFromPose(const Pose6d& pose) { return RigidFromPose(pose.data()); }

// Inverse of eq. (1). With R = R_x(a) R_y(b) R_z(g):
//   R(0,2) = sin b,  R(1,2) = -sin a cos b,  R(2,2) = cos a cos b,
//   R(0,1) = -cos b sin g,  R(0,0) = cos b cos g.
// Returns beta in [-pi/2, pi/2]; alpha and gamma in (-pi, pi]. At the
// singularity |beta| = pi/2, alpha is set to 0 and gamma carries the rotation.
Pose6d PoseFromRigid(const Rigid3d& rigid);

// Wraps an angle to (-pi, pi].
double WrapAngle(double angle);

// Rotation angle (rad, in [0, pi]) of R_a^T R_b; translation distance |t_a - t_b|.
double RotationAngleBetween(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b);

}  // namespace robocal
