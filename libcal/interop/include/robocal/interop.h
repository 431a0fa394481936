// Export of a calibrated system to the files other tools read
// (docs/interop.md): the hand-eye for ROS tf, the arm as URDF, the Universal
// Robots kinematics YAML, and the camera in OpenCV's and ROS's camera YAML.
// Every function returns the whole file text (or an error naming the field);
// writing it is the caller's job (WriteFileAtomically), so nothing is ever
// half written.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "robocal/rigid3.h"
#include "robocal/sensor_model.h"
#include "robocal/status.h"
#include "robocal/system_state.h"

namespace robocal {

// ---------------------------------------------------------------------------
// Geometry shared by the exporters, public so that tests can check it.

// URDF / ROS "rpy", fixed axes: R = Rz(yaw) Ry(pitch) Rx(roll); returns
// (roll, pitch, yaw) with pitch in [-pi/2, pi/2].
Eigen::Vector3d RollPitchYawFromRotation(const Eigen::Matrix3d& rotation);
Eigen::Matrix3d RotationFromRollPitchYaw(const Eigen::Vector3d& rpy);

// The calibrated chain split into URDF joint origins. With the DHHM joint
// transform (eq. 5) of joint i and its calibrated constants (nominal +
// offset, the reading q_i left out),
//   T_{i-1}_{i}(q_i) = H_i M_i(q_i) K_i,
//   H_i = Rz(theta_i) Tz(d_i),  K_i = Tx(a_i) Rx(alpha_i) Ry(beta_i),
//   M_i = Rz(q_i) (revolute) or Tz(q_i) (prismatic),
// and since H_i and M_i commute (both rotate about / move along z),
//   T_b_t(q) = O_1 M_1(q_1) O_2 M_2(q_2) ... O_n M_n(q_n) O_flange
// with the joint origins O_1 = H_1, O_i = K_{i-1} H_i and O_flange = K_n.
struct JointOrigins {
  std::vector<Rigid3d> joints;  // O_1 .. O_n, the parent of joint i to the joint frame
  Rigid3d flange;               // O_flange = K_n, last joint frame to the flange t
};
JointOrigins CalibratedJointOrigins(const SystemState& state);

// ---------------------------------------------------------------------------
// The formats.

// The frames of an exported transform: ROS tf frame ids, URDF link names.
// The transform is the child in the parent frame, p_parent = T * p_child.
struct ExportFrames {
  std::string parent;
  std::string child;
};
constexpr const char* kDefaultFlangeFrame = "flange";
constexpr const char* kDefaultSensorFrame = "sensor";
constexpr const char* kDefaultBaseFrame = "base";
constexpr const char* kDefaultWorldFrame = "world";

// A frame name every target format takes as it is (a tf2 frame id, a URDF
// link name, a word of a shell command line, a plain YAML scalar): letters,
// digits, '_', '.', '-', '/', not starting with '/' (tf2 refuses that) or
// '-'. Error: "<what>: expected a frame name of ..., got \"<name>\"".
Status CheckFrameName(const std::string& name, const std::string& what);
// Both names valid and different (<what>.parent, <what>.child in errors).
Status CheckExportFrames(const ExportFrames& frames, const std::string& what);

// The ROS 2 command that publishes T_parent_child on /tf_static:
//   ros2 run tf2_ros static_transform_publisher --x X --y Y --z Z
//       --qx QX --qy QY --qz QZ --qw QW --frame-id PARENT --child-frame-id CHILD
// (one line; quaternion unit, qw >= 0; numbers read back to the same double).
std::string Ros2StaticTransformCommand(const Rigid3d& T_parent_child, const ExportFrames& frames);

// `hand-eye`: T_t_s = T_s_t^-1, the sensor in the flange frame, as
// translation [m] + unit quaternion (x y z qx qy qz qw, the order of ROS
// static_transform_publisher), the ROS 2 command line
// (Ros2StaticTransformCommand) and a 4 x 4 matrix, in YAML; frames default
// to flange -> sensor. Frames must be valid (CheckExportFrames).
std::string HandEyeYaml(const SystemState& state,
                        const ExportFrames& frames = {kDefaultFlangeFrame, kDefaultSensorFrame});
Rigid3d HandEyeTransform(const SystemState& state);  // T_t_s

// `world-base`: T_b_w of station `station` (result.json's world_base[l] as it
// is: the world / calibration object in the robot base frame), in the YAML of
// HandEyeYaml; frames default to base -> world. Errors: no such station.
StatusOr<std::string> WorldBaseYaml(const SystemState& state, int station,
                                    const ExportFrames& frames = {kDefaultBaseFrame,
                                                                  kDefaultWorldFrame});

// `urdf`: links base, link_1 .. link_n, flange, sensor; joints joint_1 ..
// joint_n (revolute / prismatic about z, origins of CalibratedJointOrigins),
// a fixed joint link_n -> flange and the fixed hand-eye joint flange -> sensor.
// `frames` renames flange and sensor (not to base or link_<i>). A state
// without a robot (hand-eye-only result) gives the two links and the fixed
// hand-eye joint alone. Errors: model extensions, bad frame names.
StatusOr<std::string> RobotUrdf(const SystemState& state, const std::string& robot_name,
                                const ExportFrames& frames = {kDefaultFlangeFrame,
                                                              kDefaultSensorFrame});

// `ur-kinematics`: the calibration YAML of the Universal Robots ROS driver and
// ur_description: kinematics: shoulder, upper_arm, forearm, wrist_1, wrist_2,
// wrist_3, each x y z roll pitch yaw (= O_1 .. O_6), plus hash. Errors: not six
// revolute joints, or O_flange not the identity (ur_description has no place
// for it; 1e-12 m / rad) unless `allow_flange_rest`: then the file is written
// with O_flange and the sensor pose in wrist_3_link (O_flange * T_t_s) in a
// comment, and only the chain up to wrist_3_link is exact.
StatusOr<std::string> UrKinematicsYaml(const SystemState& state, bool allow_flange_rest = false);

// OpenCV's pinhole camera with the five coefficients of its standard model
// (k1 k2 p1 p2 k3), fitted to a robocal camera (docs/interop.md).
struct OpenCvCamera {
  int image_width = 0;
  int image_height = 0;
  double fx = 0.0, fy = 0.0, cx = 0.0, cy = 0.0;  // px
  double k1 = 0.0, k2 = 0.0, p1 = 0.0, p2 = 0.0, k3 = 0.0;
  std::string source_model;   // the camera's distortion model, e.g. "division"
  double max_error_px = 0.0;  // largest |OpenCV - robocal| pixel over the fit grid
  double rms_error_px = 0.0;
  int grid_points = 0;
};

// OpenCV's projection of a point (X, Y, Z) in the camera frame, Z > 0.
Eigen::Vector2d OpenCvProject(const OpenCvCamera& camera, const Eigen::Vector3d& p_s);

// Fits OpenCV's model to a camera, given as the sensor with its interior
// orientation (any ProjectiveSensor: the fit uses only its Project and
// Unproject), over a grid of `grid_step_px` across the image. Errors name
// the field that is missing or wrong.
StatusOr<OpenCvCamera> FitOpenCvCamera(const ProjectiveSensor& camera,
                                       const std::vector<double>& intrinsics, int image_width,
                                       int image_height, double grid_step_px = 8.0);

// `opencv-camera`: cv::FileStorage YAML (%YAML:1.0, opencv-matrix nodes).
std::string OpenCvCameraYaml(const OpenCvCamera& camera);
// `ros-camera-info`: the YAML of camera_calibration_parsers (plumb_bob).
std::string RosCameraInfoYaml(const OpenCvCamera& camera, const std::string& camera_name);

}  // namespace robocal
