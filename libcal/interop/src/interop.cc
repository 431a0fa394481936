// Exporters of a calibrated system (robocal/interop.h, docs/interop.md).
#include "robocal/interop.h"

#include <cctype>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <sstream>

#include <Eigen/Geometry>
#include <Eigen/QR>

#include "robocal/kinematics.h"

namespace robocal {
namespace {

// Shortest text that reads back to the same double.
std::string Num(double value) {
  if (value == 0.0) return "0";  // also turns -0 into 0
  char buffer[32];
  for (int precision = 15; precision <= 17; ++precision) {
    std::snprintf(buffer, sizeof(buffer), "%.*g", precision, value);
    if (std::strtod(buffer, nullptr) == value) break;
  }
  return buffer;
}

std::string Vec(const Eigen::Vector3d& v, const char* separator = " ") {
  return Num(v.x()) + separator + Num(v.y()) + separator + Num(v.z());
}

std::string List(const std::vector<double>& values) {
  std::string text = "[";
  for (size_t i = 0; i < values.size(); ++i) text += (i ? ", " : "") + Num(values[i]);
  return text + "]";
}

// `text` inside an XML attribute value in double quotes: & < > " ' as
// entities, other control characters (not allowed in XML 1.0) as '?'.
std::string XmlAttribute(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default:
        out += (static_cast<unsigned char>(c) < 0x20 && c != '\t') ? '?' : c;
    }
  }
  return out;
}

// `text` as a YAML double-quoted scalar: \\ and \" escaped, control
// characters as \xNN, so that no name ends the line or starts a new key.
std::string YamlQuoted(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
      char escaped[8];
      std::snprintf(escaped, sizeof(escaped), "\\x%02x", static_cast<unsigned char>(c));
      out += escaped;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

// Calibrated constants of joint i (nominal + offset, eqs. 9-13 without q_i).
struct JointConstants {
  double theta, d, a, alpha, beta;
};

JointConstants Constants(const SystemState& state, int i) {
  const NominalJoint& joint = state.robot.joints[i];
  const auto offset = [&](int parameter) {
    const size_t index = static_cast<size_t>(kParametersPerJoint * i + parameter);
    return index < state.offsets.size() ? state.offsets[index] : 0.0;
  };
  return {joint.theta + offset(kJointTheta), joint.d + offset(kJointD),
          joint.a + offset(kJointA), joint.alpha + offset(kJointAlpha),
          joint.beta + offset(kJointBeta)};
}

// FNV-1a, 64 bit: a stable fingerprint of the exported numbers.
std::string Fingerprint(const std::string& text) {
  std::uint64_t hash = 14695981039346656037ull;
  for (unsigned char c : text) {
    hash ^= c;
    hash *= 1099511628211ull;
  }
  char buffer[24];
  std::snprintf(buffer, sizeof(buffer), "%016" PRIx64, hash);
  return buffer;
}

// URDF and the UR file hold the DHHM chain only: a result with model
// extensions (parameter_blocks.h) enabled is not representable.
Status CheckNoExtensions(const SystemState& state, const char* format) {
  if (state.extensions.empty()) return Status::Ok();
  return Status::Error("state.extensions: \"" + state.extensions.begin()->first +
                       "\" is enabled, which " + format +
                       " cannot represent (expected a result without model extensions)");
}

}  // namespace

Eigen::Vector3d RollPitchYawFromRotation(const Eigen::Matrix3d& r) {
  // R = Rz(y) Ry(p) Rx(r): R(2,0) = -sin p, R(2,1) = cos p sin r,
  // R(2,2) = cos p cos r, R(1,0) = sin y cos p, R(0,0) = cos y cos p.
  const double pitch = std::atan2(-r(2, 0), std::hypot(r(0, 0), r(1, 0)));
  if (std::hypot(r(0, 0), r(1, 0)) < 1e-12) {
    // Gimbal lock: only yaw -/+ roll is defined; put it all in yaw.
    const double yaw = std::atan2(-r(0, 1), r(1, 1));
    return Eigen::Vector3d(0.0, pitch, yaw);
  }
  return Eigen::Vector3d(std::atan2(r(2, 1), r(2, 2)), pitch, std::atan2(r(1, 0), r(0, 0)));
}

Eigen::Matrix3d RotationFromRollPitchYaw(const Eigen::Vector3d& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

JointOrigins CalibratedJointOrigins(const SystemState& state) {
  JointOrigins origins;
  Rigid3d previous_k = Rigid3d::Identity();  // K_0 = I
  for (int i = 0; i < state.robot.NumJoints(); ++i) {
    const JointConstants k = Constants(state, i);
    const Rigid3d h = RotationZ(k.theta) * TranslationZ(k.d);
    origins.joints.push_back(previous_k * h);
    previous_k = TranslationX(k.a) * RotationX(k.alpha) * RotationY(k.beta);
  }
  origins.flange = previous_k;
  return origins;
}

Status CheckFrameName(const std::string& name, const std::string& what) {
  bool valid = !name.empty() && name.front() != '/' && name.front() != '-';
  for (const char c : name) {
    valid = valid && (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' ||
                      c == '-' || c == '/');
  }
  if (valid) return Status::Ok();
  return Status::Error(what + ": expected a frame name of letters, digits and _ . - / (not "
                       "starting with / or -), got " + YamlQuoted(name));
}

Status CheckExportFrames(const ExportFrames& frames, const std::string& what) {
  ROBOCAL_RETURN_IF_ERROR(CheckFrameName(frames.parent, what + ".parent"));
  ROBOCAL_RETURN_IF_ERROR(CheckFrameName(frames.child, what + ".child"));
  if (frames.parent == frames.child) {
    return Status::Error(what + ": expected different parent and child frames, got \"" +
                         frames.parent + "\" for both");
  }
  return Status::Ok();
}

namespace {

// The unit quaternion of a rotation, sign chosen with qw >= 0.
Eigen::Quaterniond UnitQuaternion(const Eigen::Matrix3d& rotation) {
  Eigen::Quaterniond q(rotation);
  q.normalize();
  if (q.w() < 0.0) q.coeffs() *= -1.0;
  return q;
}

// The YAML of `hand-eye` and `world-base`: `comment` (lines starting with
// "# "), then the frames and T_parent_child in the forms tf users need.
std::string TransformYaml(const Rigid3d& T, const ExportFrames& frames,
                          const std::string& comment, const std::string& extra_keys) {
  const Eigen::Quaterniond q = UnitQuaternion(T.rotation);
  const Eigen::Vector3d& t = T.translation;
  const Eigen::Matrix4d m = T.Matrix();
  const std::string ros1_arguments = Vec(t) + " " + Num(q.x()) + " " + Num(q.y()) + " " +
                                     Num(q.z()) + " " + Num(q.w());
  const std::string ros2 = Ros2StaticTransformCommand(T, frames);
  std::ostringstream out;
  out << comment << "# ROS 2: " << ros2 << "\n"
      << "parent_frame: " << YamlQuoted(frames.parent) << "\n"
      << "child_frame: " << YamlQuoted(frames.child) << "\n"
      << extra_keys << "translation_m: [" << Vec(t, ", ") << "]\n"
      << "quaternion_xyzw: " << List({q.x(), q.y(), q.z(), q.w()}) << "\n"
      << "static_transform_publisher: \"" << ros1_arguments << "\"\n"
      << "ros2_static_transform_publisher: " << YamlQuoted(ros2) << "\n"
      << "matrix:\n";
  for (int row = 0; row < 4; ++row) {
    out << "  - " << List({m(row, 0), m(row, 1), m(row, 2), m(row, 3)}) << "\n";
  }
  return out.str();
}

}  // namespace

std::string Ros2StaticTransformCommand(const Rigid3d& T, const ExportFrames& frames) {
  const Eigen::Quaterniond q = UnitQuaternion(T.rotation);
  const Eigen::Vector3d& t = T.translation;
  return "ros2 run tf2_ros static_transform_publisher --x " + Num(t.x()) + " --y " + Num(t.y()) +
         " --z " + Num(t.z()) + " --qx " + Num(q.x()) + " --qy " + Num(q.y()) + " --qz " +
         Num(q.z()) + " --qw " + Num(q.w()) + " --frame-id " + frames.parent +
         " --child-frame-id " + frames.child;
}

Rigid3d HandEyeTransform(const SystemState& state) { return state.T_s_t().Inverse(); }

std::string HandEyeYaml(const SystemState& state, const ExportFrames& frames) {
  return TransformYaml(
      HandEyeTransform(state), frames,
      "# robocal hand-eye: T_t_s, the pose of the sensor frame " + frames.child +
          " in the flange (tool) frame " + frames.parent +
          ",\n# p_flange = T_t_s * p_sensor (the inverse of result.json's hand_eye = T_s_t).\n",
      "");
}

StatusOr<std::string> WorldBaseYaml(const SystemState& state, int station,
                                    const ExportFrames& frames) {
  const int stations = static_cast<int>(state.world_base.size());
  if (station < 0 || station >= stations) {
    return Status::Error("state.world_base: expected a station in 0.." +
                         std::to_string(stations - 1) + ", got " + std::to_string(station));
  }
  return TransformYaml(
      state.T_b_w(station), frames,
      "# robocal world-base: T_b_w of station " + std::to_string(station) +
          ", the pose of the world (calibration object) frame " + frames.child +
          "\n# in the robot base frame " + frames.parent +
          ", p_base = T_b_w * p_world (result.json's world_base[" + std::to_string(station) +
          "] as it is).\n",
      "station: " + std::to_string(station) + "\n");
}

StatusOr<std::string> RobotUrdf(const SystemState& state, const std::string& robot_name,
                                const ExportFrames& frames) {
  ROBOCAL_RETURN_IF_ERROR(CheckExportFrames(frames, "frames"));
  ROBOCAL_RETURN_IF_ERROR(CheckNoExtensions(state, "URDF"));
  const auto origin = [](const Rigid3d& o) {
    return "<origin xyz=\"" + Vec(o.translation) + "\" rpy=\"" +
           Vec(RollPitchYawFromRotation(o.rotation)) + "\"/>";
  };
  const std::string name = XmlAttribute(robot_name.empty() ? "robot" : robot_name);
  const std::string hand_eye_joint =
      "  <joint name=\"hand_eye\" type=\"fixed\">\n"
      "    <parent link=\"" + frames.parent + "\"/>\n    <child link=\"" + frames.child +
      "\"/>\n    " + origin(HandEyeTransform(state)) + "\n  </joint>\n";
  std::ostringstream out;
  out << "<?xml version=\"1.0\"?>\n";
  const int n = state.robot.NumJoints();
  if (n == 0) {
    // A hand-eye-only result: no kinematics, the sensor on the flange only.
    out << "<!-- Written by robocal export urdf from a hand-eye-only result (docs/interop.md):\n"
           "     link " << frames.child << " (the sensor) on link " << frames.parent
        << " (the flange), T_t_s = result.json's hand_eye^-1. -->\n"
        << "<robot name=\"" << name << "\">\n"
        << "  <link name=\"" << frames.parent << "\"/>\n  <link name=\"" << frames.child
        << "\"/>\n"
        << hand_eye_joint << "</robot>\n";
    return out.str();
  }
  const auto link = [](int i) {
    return i == 0 ? std::string("base") : "link_" + std::to_string(i);
  };
  for (const std::string& frame : {frames.parent, frames.child}) {
    for (int i = 0; i <= n; ++i) {
      if (frame == link(i)) {
        return Status::Error("frames: expected flange and sensor names other than the chain's "
                             "links base, link_1 .. link_" + std::to_string(n) + ", got \"" +
                             frame + "\"");
      }
    }
  }
  const JointOrigins origins = CalibratedJointOrigins(state);
  out << "<!-- Written by robocal export urdf: the calibrated DHHM chain (docs/interop.md).\n"
         "     Joint values are robocal's readings (rad / m). Limits are placeholders. -->\n"
      << "<robot name=\"" << name << "\">\n";
  for (int i = 0; i <= n; ++i) out << "  <link name=\"" << link(i) << "\"/>\n";
  out << "  <link name=\"" << frames.parent << "\"/>\n  <link name=\"" << frames.child
      << "\"/>\n";
  for (int i = 0; i < n; ++i) {
    const bool revolute = state.robot.joints[i].type == JointType::kRevolute;
    out << "  <joint name=\"joint_" << i + 1 << "\" type=\""
        << (revolute ? "revolute" : "prismatic") << "\">\n"
        << "    <parent link=\"" << link(i) << "\"/>\n"
        << "    <child link=\"" << link(i + 1) << "\"/>\n"
        << "    " << origin(origins.joints[i]) << "\n"
        << "    <axis xyz=\"0 0 1\"/>\n"
        << (revolute ? "    <limit lower=\"-6.283185307179586\" upper=\"6.283185307179586\" "
                       "effort=\"0\" velocity=\"0\"/>\n"
                     : "    <limit lower=\"-10\" upper=\"10\" effort=\"0\" velocity=\"0\"/>\n")
        << "  </joint>\n";
  }
  out << "  <joint name=\"flange_joint\" type=\"fixed\">\n"
      << "    <parent link=\"" << link(n) << "\"/>\n    <child link=\"" << frames.parent
      << "\"/>\n"
      << "    " << origin(origins.flange) << "\n  </joint>\n"
      << hand_eye_joint << "</robot>\n";
  return out.str();
}

StatusOr<std::string> UrKinematicsYaml(const SystemState& state, bool allow_flange_rest) {
  if (state.robot.NumJoints() != 6 || state.robot.NumRevolute() != 6) {
    return Status::Error("state.robot.joints: expected 6 revolute joints (a Universal Robots arm), "
                         "got " + std::to_string(state.robot.NumJoints()) + " joints" +
                         (state.robot.NumJoints() == 0
                              ? " (a hand-eye-only result has no kinematics: export hand-eye, "
                                "world-base, urdf or a camera format)"
                              : ""));
  }
  ROBOCAL_RETURN_IF_ERROR(CheckNoExtensions(state, "the UR kinematics file"));
  const JointOrigins origins = CalibratedJointOrigins(state);
  const double rest_angle = Eigen::AngleAxisd(origins.flange.rotation).angle();
  const double rest_length = origins.flange.translation.norm();
  const bool has_rest = rest_angle > 1e-12 || rest_length > 1e-12;
  if (has_rest && !allow_flange_rest) {
    return Status::Error("joint6.a/alpha/beta: expected a6 = alpha6 = beta6 = 0 (ur_description "
                         "has no transform after wrist_3), got a fixed rest of " +
                         Num(rest_length) + " m, " + Num(rest_angle) +
                         " rad (use the urdf export, or --allow-flange-rest)");
  }
  static const char* const kNames[6] = {"shoulder", "upper_arm", "forearm",
                                        "wrist_1",  "wrist_2",   "wrist_3"};
  std::ostringstream body;
  for (int i = 0; i < 6; ++i) {
    const Rigid3d& o = origins.joints[i];
    const Eigen::Vector3d rpy = RollPitchYawFromRotation(o.rotation);
    body << "  " << kNames[i] << ":\n"
         << "    x: " << Num(o.translation.x()) << "\n"
         << "    y: " << Num(o.translation.y()) << "\n"
         << "    z: " << Num(o.translation.z()) << "\n"
         << "    roll: " << Num(rpy.x()) << "\n"
         << "    pitch: " << Num(rpy.y()) << "\n"
         << "    yaw: " << Num(rpy.z()) << "\n";
  }
  std::ostringstream out;
  out << "# Written by robocal export ur-kinematics (docs/interop.md): the calibrated DHHM\n"
         "# chain as ur_description's joint origins, T = Trans(x, y, z) Rz(yaw) Ry(pitch)"
         " Rx(roll),\n# each followed by the joint's rotation about its z axis.\n"
      << (has_rest ? "# NOT in this file: the rest after wrist_3, O_flange = Tx(a6) Rx(alpha6) "
                     "Ry(beta6), xyz rpy = " +
                         Vec(origins.flange.translation) + " " +
                         Vec(RollPitchYawFromRotation(origins.flange.rotation)) +
                         ".\n# The sensor in wrist_3_link is then O_flange * T_t_s, xyz rpy = " +
                         Vec((origins.flange * HandEyeTransform(state)).translation) + " " +
                         Vec(RollPitchYawFromRotation(
                             (origins.flange * HandEyeTransform(state)).rotation)) +
                         "\n"
                   : std::string())
      << "kinematics:\n"
      << body.str() << "  hash: calib_robocal_" << Fingerprint(body.str()) << "\n";
  return out.str();
}

Eigen::Vector2d OpenCvProject(const OpenCvCamera& c, const Eigen::Vector3d& p_s) {
  // x' = X/Z, y' = Y/Z, r^2 = x'^2 + y'^2,
  // x'' = x' (1 + k1 r^2 + k2 r^4 + k3 r^6) + 2 p1 x' y' + p2 (r^2 + 2 x'^2)
  // y'' = y' (1 + k1 r^2 + k2 r^4 + k3 r^6) + p1 (r^2 + 2 y'^2) + 2 p2 x' y'
  // u = fx x'' + cx, v = fy y'' + cy.
  const double x = p_s.x() / p_s.z(), y = p_s.y() / p_s.z();
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (c.k1 + r2 * (c.k2 + r2 * c.k3));
  const double xd = x * radial + 2.0 * c.p1 * x * y + c.p2 * (r2 + 2.0 * x * x);
  const double yd = y * radial + c.p1 * (r2 + 2.0 * y * y) + 2.0 * c.p2 * x * y;
  return Eigen::Vector2d(c.fx * xd + c.cx, c.fy * yd + c.cy);
}

namespace {

// A value no reader can use (c = 1e308 m gives fx = inf) is refused, not
// written as "inf".
Status CheckFinite(const std::vector<std::pair<const char*, double>>& values) {
  for (const auto& [what, value] : values) {
    if (!std::isfinite(value)) {
      return Status::Error(std::string("state.intrinsics: the fitted ") + what + " is " +
                           Num(value) + ": expected finite camera parameters");
    }
  }
  return Status::Ok();
}

}  // namespace

StatusOr<OpenCvCamera> FitOpenCvCamera(const ProjectiveSensor& sensor,
                                       const std::vector<double>& intrinsics, int image_width,
                                       int image_height, double grid_step_px) {
  if (static_cast<int>(intrinsics.size()) != sensor.NumParameters()) {
    return Status::Error("state.intrinsics: expected the " + std::to_string(sensor.NumParameters()) +
                         " interior orientation values of the " + sensor.Name() + " sensor, got " +
                         std::to_string(intrinsics.size()));
  }
  if (image_width <= 0 || image_height <= 0) {
    return Status::Error("sensor.image_width/image_height: expected the image size in px, got " +
                         std::to_string(image_width) + " x " + std::to_string(image_height));
  }
  // OpenCV's distortion has the identity as its Jacobian on the optical axis,
  // so there u = fx x + cx, v = fy y + cy to first order: the pixel of
  // p_s = (0, 0, 1) is (cx, cy) and d pixel / d (x, y) there is diag(fx, fy).
  // Both come from the sensor's own projection; no model is written twice.
  Eigen::Vector2d centre;
  Eigen::Matrix<double, 2, 3> d_pixel_d_point;
  if (!sensor.Project(intrinsics.data(), Eigen::Vector3d(0.0, 0.0, 1.0), &centre,
                      &d_pixel_d_point, nullptr) ||
      !(d_pixel_d_point(0, 0) > 0.0) || !(d_pixel_d_point(1, 1) > 0.0)) {
    return Status::Error("state.intrinsics: expected a camera that images its optical axis "
                         "(the projection of (0, 0, 1) failed or has no positive focal length)");
  }
  OpenCvCamera camera;
  camera.image_width = image_width;
  camera.image_height = image_height;
  camera.source_model = sensor.DistortionModel().empty() ? sensor.Name() : sensor.DistortionModel();
  camera.fx = d_pixel_d_point(0, 0);
  camera.fy = d_pixel_d_point(1, 1);
  camera.cx = centre.x();
  camera.cy = centre.y();
  ROBOCAL_RETURN_IF_ERROR(CheckFinite({{"camera_matrix fx", camera.fx},
                                       {"camera_matrix fy", camera.fy},
                                       {"camera_matrix cx", camera.cx},
                                       {"camera_matrix cy", camera.cy}}));

  // For each pixel of the grid the sensor's ray (x, y, 1) is OpenCV's
  // normalised undistorted point n_u, and n_d = ((u - cx) / fx, (v - cy) / fy)
  // its normalised distorted point. OpenCV's n_d(n_u) is linear in
  // (k1 k2 p1 p2 k3): a linear least-squares fit in pixels (rows scaled by
  // fx, fy). Pixels outside the model's invertible domain have no ray and
  // are left out.
  struct Sample {
    Eigen::Vector2d n_u, n_d;
  };
  std::vector<Sample> samples;
  for (double row = 0.0; row <= image_height - 1 + 1e-9; row += grid_step_px) {
    for (double col = 0.0; col <= image_width - 1 + 1e-9; col += grid_step_px) {
      Eigen::Vector3d ray;
      if (!sensor.Unproject(intrinsics.data(), Eigen::Vector2d(col, row), &ray)) continue;
      samples.push_back({ray.head<2>() / ray.z(),
                         Eigen::Vector2d((col - camera.cx) / camera.fx, (row - camera.cy) / camera.fy)});
    }
  }
  if (samples.size() < 10) {
    return Status::Error("state.intrinsics: the distortion leaves fewer than 10 valid grid points");
  }
  const int n = static_cast<int>(samples.size());
  Eigen::MatrixXd a(2 * n, 5);
  Eigen::VectorXd b(2 * n);
  for (int i = 0; i < n; ++i) {
    const double x = samples[i].n_u.x(), y = samples[i].n_u.y(), r2 = x * x + y * y;
    // columns k1 k2 p1 p2 k3
    a.row(2 * i) << x * r2, x * r2 * r2, 2.0 * x * y, r2 + 2.0 * x * x, x * r2 * r2 * r2;
    a.row(2 * i + 1) << y * r2, y * r2 * r2, r2 + 2.0 * y * y, 2.0 * x * y, y * r2 * r2 * r2;
    b(2 * i) = samples[i].n_d.x() - x;
    b(2 * i + 1) = samples[i].n_d.y() - y;
    a.row(2 * i) *= camera.fx;
    b(2 * i) *= camera.fx;
    a.row(2 * i + 1) *= camera.fy;
    b(2 * i + 1) *= camera.fy;
  }
  // Scale the columns so that QR sees numbers of one size.
  Eigen::VectorXd scale(5);
  for (int j = 0; j < 5; ++j) {
    const double norm = a.col(j).norm();
    scale(j) = norm > 0.0 ? 1.0 / norm : 1.0;
    a.col(j) *= scale(j);
  }
  const Eigen::VectorXd solution = a.colPivHouseholderQr().solve(b).cwiseProduct(scale);
  camera.k1 = solution(0);
  camera.k2 = solution(1);
  camera.p1 = solution(2);
  camera.p2 = solution(3);
  camera.k3 = solution(4);

  double sum2 = 0.0;
  for (const Sample& sample : samples) {
    const Eigen::Vector2d pixel = OpenCvProject(camera, sample.n_u.homogeneous());
    const Eigen::Vector2d target(camera.fx * sample.n_d.x() + camera.cx,
                                 camera.fy * sample.n_d.y() + camera.cy);
    const double error = (pixel - target).norm();
    camera.max_error_px = std::max(camera.max_error_px, error);
    sum2 += error * error;
  }
  camera.rms_error_px = std::sqrt(sum2 / n);
  camera.grid_points = n;
  ROBOCAL_RETURN_IF_ERROR(CheckFinite(
      {{"distortion_coefficients k1", camera.k1}, {"distortion_coefficients k2", camera.k2},
       {"distortion_coefficients p1", camera.p1}, {"distortion_coefficients p2", camera.p2},
       {"distortion_coefficients k3", camera.k3}}));
  return camera;
}

std::string OpenCvCameraYaml(const OpenCvCamera& c) {
  const auto matrix = [](int rows, int cols, const std::vector<double>& data) {
    return std::string(" !!opencv-matrix\n   rows: ") + std::to_string(rows) +
           "\n   cols: " + std::to_string(cols) + "\n   dt: d\n   data: " + List(data) + "\n";
  };
  std::ostringstream out;
  out << "%YAML:1.0\n---\n"
      << "image_width: " << c.image_width << "\n"
      << "image_height: " << c.image_height << "\n"
      << "camera_matrix:" << matrix(3, 3, {c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1})
      << "distortion_coefficients:" << matrix(1, 5, {c.k1, c.k2, c.p1, c.p2, c.k3})
      << "source_model: \"" << c.source_model << "\"\n"
      << "fit_max_error_px: " << Num(c.max_error_px) << "\n"
      << "fit_rms_error_px: " << Num(c.rms_error_px) << "\n"
      << "fit_grid_points: " << c.grid_points << "\n";
  return out.str();
}

std::string RosCameraInfoYaml(const OpenCvCamera& c, const std::string& camera_name) {
  const auto matrix = [](int rows, int cols, const std::vector<double>& data) {
    return "\n  rows: " + std::to_string(rows) + "\n  cols: " + std::to_string(cols) +
           "\n  data: " + List(data) + "\n";
  };
  std::ostringstream out;
  out << "# Written by robocal export ros-camera-info from the " << c.source_model
      << " model (docs/interop.md).\n"
      << "# OpenCV plumb_bob fit over " << c.grid_points << " grid points: max error "
      << Num(c.max_error_px) << " px, rms " << Num(c.rms_error_px) << " px.\n"
      << "image_width: " << c.image_width << "\n"
      << "image_height: " << c.image_height << "\n"
      << "camera_name: " << YamlQuoted(camera_name.empty() ? "camera" : camera_name) << "\n"
      << "camera_matrix:" << matrix(3, 3, {c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1})
      << "distortion_model: plumb_bob\n"
      << "distortion_coefficients:" << matrix(1, 5, {c.k1, c.k2, c.p1, c.p2, c.k3})
      << "rectification_matrix:" << matrix(3, 3, {1, 0, 0, 0, 1, 0, 0, 0, 1})
      << "projection_matrix:"
      << matrix(3, 4, {c.fx, 0, c.cx, 0, 0, c.fy, c.cy, 0, 0, 0, 1, 0});
  return out.str();
}

}  // namespace robocal
