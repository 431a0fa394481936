#include "synthetic_scene.h"

#include <cmath>

#include <ceres/jet.h>

#include "robocal/kinematics.h"
#include "robocal/robot_model.h"

namespace robocal::testing {
namespace {

constexpr double kDeg = M_PI / 180.0;

template <typename T>
bool ProjectDivision(const T* i, const T* p, T* pixel) {
  using std::sqrt;
  if (!(p[2] > T(1e-9))) return false;
  const T xu = i[0] * p[0] / p[2], yu = i[0] * p[1] / p[2];
  const T discriminant = T(1.0) - T(4.0) * i[1] * (xu * xu + yu * yu);
  if (!(discriminant > T(0.0))) return false;
  const T factor = T(2.0) / (T(1.0) + sqrt(discriminant));
  pixel[0] = factor * xu / i[2] + i[4];
  pixel[1] = factor * yu / i[3] + i[5];
  return true;
}

// Pose error [t - t_target; log(R_target^T R)] (6).
Eigen::Matrix<double, 6, 1> PoseError(const Rigid3d& actual, const Rigid3d& target) {
  Eigen::Matrix<double, 6, 1> e;
  e.head<3>() = actual.translation - target.translation;
  const Eigen::AngleAxisd delta(target.rotation.transpose() * actual.rotation);
  e.tail<3>() = delta.angle() * delta.axis();
  return e;
}

// Damped Newton inverse kinematics with a central-difference Jacobian.
bool SolveIk(const RobotModel& robot, const std::vector<double>& offsets, const Rigid3d& T_b_t,
             std::vector<double>* q) {
  for (int iteration = 0; iteration < 100; ++iteration) {
    const Eigen::Matrix<double, 6, 1> e =
        PoseError(ForwardKinematics<double>(robot, q->data(), offsets.data()), T_b_t);
    if (e.norm() < 1e-13) return true;
    Eigen::Matrix<double, 6, 6> J;
    for (int k = 0; k < 6; ++k) {
      std::vector<double> plus = *q, minus = *q;
      plus[k] += 1e-7;
      minus[k] -= 1e-7;
      J.col(k) = (PoseError(ForwardKinematics<double>(robot, plus.data(), offsets.data()), T_b_t) -
                  PoseError(ForwardKinematics<double>(robot, minus.data(), offsets.data()), T_b_t)) /
                 2e-7;
    }
    const Eigen::Matrix<double, 6, 1> step =
        (J.transpose() * J + 1e-12 * Eigen::Matrix<double, 6, 6>::Identity())
            .ldlt()
            .solve(-J.transpose() * e);
    for (int k = 0; k < 6; ++k) (*q)[k] += std::clamp(step(k), -0.2, 0.2);
  }
  return PoseError(ForwardKinematics<double>(robot, q->data(), offsets.data()), T_b_t).norm() <
         1e-11;
}

Pose6d MakePose(double tx, double ty, double tz, double a_deg, double b_deg, double g_deg) {
  Pose6d p;
  p << tx, ty, tz, a_deg * kDeg, b_deg * kDeg, g_deg * kDeg;
  return p;
}

// Camera at c_w looking at target_w with roll about its axis: T_w_s.
Rigid3d LookAt(const Eigen::Vector3d& c_w, const Eigen::Vector3d& target_w, double roll) {
  const Eigen::Vector3d z = (target_w - c_w).normalized();
  Eigen::Vector3d helper = std::abs(z.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  Eigen::Vector3d x = helper.cross(z).normalized();
  Eigen::Vector3d y = z.cross(x);
  const Eigen::Vector3d x_rolled = std::cos(roll) * x + std::sin(roll) * y;
  y = z.cross(x_rolled);
  Eigen::Matrix3d R;
  R << x_rolled, y, z;
  return Rigid3d(R, c_w);
}

}  // namespace

TestDivisionCamera::TestDivisionCamera(int width, int height)
    : width_(width),
      height_(height),
      parameters_({{"c", "m", false},
                   {"kappa", "m^-2", false},
                   {"sx", "m/px", false},
                   {"sy", "m/px", true},
                   {"cx", "px", false},
                   {"cy", "px", false}}) {}

bool TestDivisionCamera::Project(const double* intrinsics, const Eigen::Vector3d& p_s,
                                 Eigen::Vector2d* pixel, Eigen::Matrix<double, 2, 3>* d_pixel_d_point,
                                 Eigen::Matrix<double, 2, Eigen::Dynamic>* d_pixel_d_intrinsics) const {
  using Jet = ceres::Jet<double, 9>;
  Jet i[6], p[3], out[2];
  for (int k = 0; k < 3; ++k) p[k] = Jet(p_s(k), k);
  for (int k = 0; k < 6; ++k) i[k] = Jet(intrinsics[k], 3 + k);
  if (!ProjectDivision(i, p, out)) return false;
  for (int r = 0; r < 2; ++r) {
    (*pixel)(r) = out[r].a;
    if (d_pixel_d_point != nullptr) d_pixel_d_point->row(r) = out[r].v.head<3>().transpose();
    if (d_pixel_d_intrinsics != nullptr) {
      d_pixel_d_intrinsics->resize(2, 6);
      d_pixel_d_intrinsics->row(r) = out[r].v.tail<6>().transpose();
    }
  }
  return true;
}

bool TestDivisionCamera::Unproject(const double* i, const Eigen::Vector2d& pixel,
                                   Eigen::Vector3d* ray_s) const {
  const double xd = (pixel.x() - i[4]) * i[2], yd = (pixel.y() - i[5]) * i[3];
  const double factor = 1.0 / (1.0 + i[1] * (xd * xd + yd * yd));
  *ray_s = Eigen::Vector3d(factor * xd / i[0], factor * yd / i[0], 1.0);
  return true;
}

RobotModel Ur5eModel() {
  RobotModel robot;
  robot.name = "ur5e";
  const double d[6] = {0.1625, 0, 0, 0.1333, 0.0997, 0.0996};
  const double a[6] = {0, -0.425, -0.3922, 0, 0, 0};
  const double alpha[6] = {M_PI / 2, 0, 0, M_PI / 2, -M_PI / 2, 0};
  for (int k = 0; k < 6; ++k) {
    NominalJoint joint;
    joint.d = d[k];
    joint.a = a[k];
    joint.alpha = alpha[k];
    robot.joints.push_back(joint);
  }
  return robot;
}

std::vector<std::string> Ur5eDefaultEstimatedOffsets() {
  return {"joint1.a",     "joint1.alpha", "joint2.theta", "joint2.a",     "joint2.alpha",
          "joint2.beta",  "joint3.theta", "joint3.a",     "joint3.alpha", "joint3.beta",
          "joint4.theta", "joint4.d",     "joint4.a",     "joint4.alpha", "joint5.theta",
          "joint5.d",     "joint5.a",     "joint5.alpha"};
}

SyntheticScene MakeSyntheticScene(const SceneOptions& options) {
  SyntheticScene scene;
  std::mt19937_64 rng(options.seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);

  SystemState& truth = scene.truth;
  truth.robot = Ur5eModel();
  // Table 1 amplitudes: theta, d, a, alpha, beta.
  const double amplitude[5] = {0.05 * kDeg, 0.2e-3, 0.2e-3, 0.05 * kDeg, 0.05 * kDeg};
  for (int i = 0; i < 6; ++i) {
    for (int k = 0; k < 5; ++k) truth.offsets.push_back(options.offset_factor * amplitude[k] * unit(rng));
  }
  truth.hand_eye = MakePose(0.05, 0.03, 0.10, 20, 30, 40);
  truth.sensor_plugin = scene.camera.Name();
  truth.distortion = scene.camera.DistortionModel();
  for (const ParameterInfo& info : scene.camera.Parameters()) {
    truth.intrinsic_names.push_back(info.name);
    truth.intrinsic_units.push_back(info.unit);
  }
  truth.intrinsics = {8.43e-3, 2000.0, 5.21e-6, 5.2e-6, 645.0, 502.0};

  // Target: 9 x 7 grid, 30 mm pitch, in the plane z = 0 of w.
  int id = 0;
  for (int row = 0; row < 7; ++row) {
    for (int col = 0; col < 9; ++col) {
      scene.control_points.push_back({id++, Eigen::Vector3d(0.03 * col, 0.03 * row, 0.0), 0.0});
    }
  }
  const Eigen::Vector3d centre_w(0.12, 0.09, 0.0);

  for (int station = 0; station < options.num_stations; ++station) {
    // Home configuration of this station; the plate is put 0.5 m in front of
    // the camera there, slightly rotated.
    std::vector<double> home = {0.7 * station, -1.9, 1.6, -1.4, -1.57, 0.3};
    const Rigid3d T_b_t_home =
        ForwardKinematics<double>(truth.robot, home.data(), truth.offsets.data());
    const Rigid3d T_s_w_home = LookAt(centre_w + Eigen::Vector3d(0.0, 0.0, -0.5), centre_w,
                                      0.3 + 0.5 * station)
                                   .Inverse();
    const Rigid3d T_b_w = BaseFromWorld(T_b_t_home, truth.T_s_t(), T_s_w_home);
    truth.world_base.push_back(PoseFromRigid(T_b_w));

    int accepted = 0;
    for (int attempt = 0; attempt < 2000 && accepted < options.poses_per_station; ++attempt) {
      // Viewpoint: direction within max_tilt of the plate normal (-z side),
      // distance 0.4..0.6 m (sphere: 0.5 m and look-at the centre exactly).
      const double tilt = options.max_tilt_rad * std::sqrt(0.5 * (unit(rng) + 1.0));
      const double azimuth = M_PI * unit(rng);
      const Eigen::Vector3d direction(std::sin(tilt) * std::cos(azimuth),
                                      std::sin(tilt) * std::sin(azimuth), -std::cos(tilt));
      const double distance = options.sphere ? 0.5 : 0.5 + 0.1 * unit(rng);
      const Eigen::Vector3d look_at =
          options.sphere ? centre_w : centre_w + Eigen::Vector3d(0.04 * unit(rng), 0.04 * unit(rng), 0.0);
      const double roll = 0.3 + 0.5 * station + 0.6 * unit(rng);
      const Rigid3d T_w_s = LookAt(centre_w + distance * direction, look_at, roll);
      const Rigid3d T_b_t = T_b_w * T_w_s * truth.T_s_t();
      std::vector<double> q = home;
      if (!SolveIk(truth.robot, truth.offsets, T_b_t, &q)) continue;

      CaptureObservations capture;
      capture.station = station;
      capture.label = "stations[" + std::to_string(station) + "].captures[" +
                      std::to_string(accepted) + "]";
      if (options.hand_eye_only) {
        capture.T_b_t = T_b_t;
      } else {
        capture.joints = q;
      }
      // The pose the robot really reached (IK residual ~1e-13), so that the
      // observations agree with the model to rounding.
      const Rigid3d T_b_t_reached =
          ForwardKinematics<double>(truth.robot, q.data(), truth.offsets.data());
      if (options.hand_eye_only) capture.T_b_t = T_b_t_reached;
      const Rigid3d T_s_w = SensorFromWorld(truth.T_s_t(), T_b_t_reached, T_b_w);
      for (const ControlPoint& point : scene.control_points) {
        Eigen::Vector2d pixel;
        if (!scene.camera.Project(truth.intrinsics.data(), T_s_w * point.p_w, &pixel, nullptr,
                                  nullptr)) {
          continue;
        }
        if (pixel.x() < 0 || pixel.y() < 0 || pixel.x() > scene.camera.ImageWidth() - 1 ||
            pixel.y() > scene.camera.ImageHeight() - 1) {
          continue;
        }
        pixel += options.noise_px * Eigen::Vector2d(gauss(rng), gauss(rng));
        capture.points.push_back({point.id, pixel});
      }
      if (capture.points.size() < 0.6 * scene.control_points.size()) continue;
      scene.captures.push_back(std::move(capture));
      ++accepted;
    }
  }

  scene.estimated = options.hand_eye_only ? std::vector<std::string>{}
                                          : Ur5eDefaultEstimatedOffsets();
  for (const NamedValue& value : FlattenState(truth)) {
    const std::string& name = value.name;
    if (name.rfind("hand_eye.", 0) == 0 || name.rfind("world_base[", 0) == 0) {
      scene.estimated.push_back(name);
    }
  }
  for (const ParameterInfo& info : scene.camera.Parameters()) {
    if (!info.fixed_by_default) scene.estimated.push_back("camera." + info.name);
  }
  return scene;
}

SystemState PerturbedStart(const SyntheticScene& scene, double pose_error_m,
                           double pose_error_rad, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  SystemState start = scene.truth;
  for (const std::string& name : scene.estimated) {
    if (name.rfind("joint", 0) == 0) *FindNamedValue(name, &start) = 0.0;
  }
  auto perturb = [&](Pose6d* pose) {
    for (int k = 0; k < 3; ++k) (*pose)(k) += pose_error_m * unit(rng);
    for (int k = 3; k < 6; ++k) (*pose)(k) += pose_error_rad * unit(rng);
  };
  perturb(&start.hand_eye);
  for (Pose6d& pose : start.world_base) perturb(&pose);
  start.intrinsics = {8e-3, 0.0, 5.2e-6, 5.2e-6, 640.0, 512.0};
  return start;
}

CalibrationProblemInput InputFor(const SyntheticScene& scene, const SystemState& start) {
  CalibrationProblemInput input;
  input.start = start;
  input.estimated = scene.estimated;
  input.captures = scene.captures;
  input.control_points = scene.control_points;
  input.sensor = &scene.camera;
  return input;
}

}  // namespace robocal::testing
