#include "synthetic_scan_scene.h"

#include <cmath>
#include <map>
#include <mutex>
#include <random>
#include <sstream>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include "robocal/kinematics.h"
#include "robocal/model_inverse_kinematics.h"
#include "robocal/parameter_blocks.h"
#include "robocal/plugin_registry.h"
#include "robocal/share_files.h"
#include "robocal/file_io.h"
#include "../test_paths.h"

namespace robocal::testing {
namespace {

constexpr double kDeg = M_PI / 180.0;

const PluginRegistry& BuiltPlugins() {
  static const PluginRegistry registry({std::string(robocal::test_paths::BinaryDir()) + "/plugins"});
  return registry;
}

Pose6d MakePose(double tx, double ty, double tz, double a_deg, double b_deg, double g_deg) {
  Pose6d p;
  p << tx, ty, tz, a_deg * kDeg, b_deg * kDeg, g_deg * kDeg;
  return p;
}

// Sensor at c_w looking at target_w (z_s along the line of sight), roll about it: T_w_s.
Rigid3d LookAt(const Eigen::Vector3d& c_w, const Eigen::Vector3d& target_w, double roll) {
  const Eigen::Vector3d z = (target_w - c_w).normalized();
  const Eigen::Vector3d helper =
      std::abs(z.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d x = helper.cross(z).normalized();
  const Eigen::Vector3d y = z.cross(x);
  const Eigen::Vector3d x_rolled = std::cos(roll) * x + std::sin(roll) * y;
  Eigen::Matrix3d R;
  R << x_rolled, z.cross(x_rolled), z;
  return Rigid3d(R, c_w);
}

struct AreaTriangle {
  Eigen::Vector3d a, b, c;
  int face;
  double area;
};

}  // namespace

RobotModel Ur3eModel() {
  RobotModel robot;
  robot.name = "ur3e";
  const double d[6] = {0.15185, 0, 0, 0.13105, 0.08535, 0.0921};
  const double a[6] = {0, -0.24355, -0.2132, 0, 0, 0};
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

const PointSensor& StructuredLightSensor(double sigma_m, bool along_ray) {
  static std::mutex mutex;
  static std::map<std::pair<double, bool>, std::unique_ptr<PointSensor>> cache;
  const std::lock_guard<std::mutex> lock(mutex);
  std::unique_ptr<PointSensor>& sensor = cache[{sigma_m, along_ray}];
  if (!sensor) {
    std::ostringstream json;
    json.precision(17);
    // sigma 0 is not a valid precision; noise-free scenes use a nominal 0.5 mm.
    json << R"({"plugin": "structured_light", "precision": {"model": ")"
         << (along_ray ? "along_ray" : "isotropic") << R"(", "sigma_mm": )"
         << (sigma_m > 0.0 ? sigma_m * 1e3 : 0.5) << R"(, "lateral_fraction": 0.3}})";
    auto created = BuiltPlugins().CreatePointSensor("structured_light", json.str());
    ROBOCAL_CHECK(created.ok(), created.message());
    sensor = std::move(created).value();
  }
  return *sensor;
}

const SurfaceTarget& FrustumWedgeTarget() {
  static const std::unique_ptr<SurfaceTarget> target = [] {
    const StatusOr<std::string> file = FindShareFile("targets/frustum_wedge.json");
    ROBOCAL_CHECK(file.ok(), file.message());
    const StatusOr<std::string> text = ReadTextFile(*file);
    ROBOCAL_CHECK(text.ok(), text.message());
    auto created = BuiltPlugins().CreateSurfaceTarget("cad_frustum", *text, "");
    ROBOCAL_CHECK(created.ok(), created.message());
    return std::move(created).value();
  }();
  return *target;
}

void SampleFacePoints(const SurfaceTarget& target, const PointSensor& sensor, const Rigid3d& T_s_w,
                      int count, bool noisy, std::mt19937_64* rng,
                      std::vector<Eigen::Vector3d>* points_s, std::vector<int>* faces) {
  std::uniform_real_distribution<double> uniform01(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::vector<AreaTriangle> triangles;
  double total_area = 0.0;
  const std::vector<SurfaceFace>& all_faces = target.Faces();
  for (size_t f = 0; f < all_faces.size(); ++f) {
    if (!all_faces[f].used_for_calibration) continue;
    for (int t : all_faces[f].triangles) {
      const Eigen::Vector3i& index = target.Triangles()[static_cast<size_t>(t)];
      AreaTriangle triangle{target.Vertices()[static_cast<size_t>(index(0))],
                            target.Vertices()[static_cast<size_t>(index(1))],
                            target.Vertices()[static_cast<size_t>(index(2))], static_cast<int>(f),
                            0.0};
      triangle.area = 0.5 * (triangle.b - triangle.a).cross(triangle.c - triangle.a).norm();
      total_area += triangle.area;
      triangles.push_back(triangle);
    }
  }
  const Eigen::Vector3d sensor_w = T_s_w.Inverse().translation;
  const size_t start = points_s->size();
  for (int tries = 0; tries < 20 * count && static_cast<int>(points_s->size() - start) < count;
       ++tries) {
    double pick = total_area * uniform01(*rng);
    size_t t = 0;
    while (t + 1 < triangles.size() && pick > triangles[t].area) pick -= triangles[t++].area;
    const AreaTriangle& triangle = triangles[t];
    double u = uniform01(*rng), v = uniform01(*rng);
    if (u + v > 1.0) { u = 1.0 - u; v = 1.0 - v; }
    Eigen::Vector3d p_w = triangle.a + u * (triangle.b - triangle.a) + v * (triangle.c - triangle.a);
    // Onto the face's plane exactly (the CAD vertices are rounded to 0.1 um).
    const SurfaceFace& face = all_faces[static_cast<size_t>(triangle.face)];
    p_w -= (face.normal_w.dot(p_w) - face.offset_m) * face.normal_w;
    // Seen from the front, at least 15 deg above the face, in range.
    const Eigen::Vector3d to_sensor = (sensor_w - p_w).normalized();
    if (face.normal_w.dot(to_sensor) < std::sin(15 * kDeg)) continue;
    Eigen::Vector3d m = T_s_w * p_w;
    if (m.z() < sensor.MinRange() || m.z() > sensor.MaxRange()) continue;
    if (noisy) {
      const Eigen::Matrix3d L = sensor.PointCovariance(m).llt().matrixL();
      m += L * Eigen::Vector3d(gauss(*rng), gauss(*rng), gauss(*rng));
    }
    points_s->push_back(m);
    faces->push_back(triangle.face);
  }
}

ScanScene MakeScanScene(const ScanSceneOptions& options) {
  ScanScene scene;
  scene.sensor = &StructuredLightSensor(options.noise_m, options.along_ray);
  scene.target = &FrustumWedgeTarget();
  scene.noise_m = options.noise_m;
  std::mt19937_64 rng(options.seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), uniform01(0.0, 1.0);

  SystemState& truth = scene.truth;
  truth.robot = Ur3eModel();
  const double amplitude[5] = {0.05 * kDeg, 0.2e-3, 0.2e-3, 0.05 * kDeg, 0.05 * kDeg};
  for (int i = 0; i < 6; ++i) {
    for (int k = 0; k < 5; ++k) {
      truth.offsets.push_back(options.offset_factor * amplitude[k] * unit(rng));
    }
  }
  truth.hand_eye = MakePose(0.05, 0.08, 0.10, 5, 355, 0);
  truth.sensor_plugin = scene.sensor->Name();
  SetIntrinsicLayout(*scene.sensor, &truth);
  std::fill(truth.intrinsics.begin(), truth.intrinsics.end(), 0.0);
  for (int l = 0; l < options.num_stations; ++l) {
    // Further stations: the object moved on the table and turned.
    Pose6d pose = MakePose(0.162 - 0.06 * l, -0.340 + 0.08 * l, 0.035, 347, 357, 15 + 40 * l);
    truth.world_base.push_back(pose);
  }

  const Eigen::Vector3d centre_w(0.0, 0.0, -0.015);

  for (int station = 0; station < options.num_stations; ++station) {
    const Rigid3d T_b_w = truth.T_b_w(station);
    int accepted = 0;
    for (int attempt = 0; attempt < 3000 && accepted < options.scans_per_station; ++attempt) {
      const double tilt = options.max_tilt_rad * std::sqrt(uniform01(rng));
      const double azimuth = M_PI * unit(rng);
      const Eigen::Vector3d direction(std::sin(tilt) * std::cos(azimuth),
                                      std::sin(tilt) * std::sin(azimuth), std::cos(tilt));
      const double distance =
          options.sphere ? 0.5 * (options.min_distance_m + options.max_distance_m)
                         : options.min_distance_m +
                               (options.max_distance_m - options.min_distance_m) * uniform01(rng);
      const Eigen::Vector3d look_at =
          options.sphere ? centre_w
                         : centre_w + Eigen::Vector3d(0.02 * unit(rng), 0.02 * unit(rng), 0.0);
      Rigid3d T_w_s = LookAt(centre_w + distance * direction, look_at, M_PI * unit(rng));
      if (options.translations_only) {
        T_w_s = LookAt(centre_w + Eigen::Vector3d(0, 0, distance), centre_w, 0.4);
        T_w_s.translation += Eigen::Vector3d(0.04 * unit(rng), 0.04 * unit(rng), 0.0);
      }
      const Rigid3d T_b_t = T_b_w * T_w_s * truth.T_s_t();
      StatusOr<std::vector<double>> q = Status::Error("no seed");
      for (int s = 0; s < 4 && !q.ok(); ++s) {
        q = SolveModelInverseKinematics(truth.robot, truth.offsets, T_b_t,
                                        RandomJointSeed(truth.robot, &rng));
      }
      if (!q.ok()) continue;
      // The pose the robot really reached, so the data agree with the model to rounding.
      const Rigid3d T_b_t_reached = truth.T_b_t(*q);
      const Rigid3d T_s_w = SensorFromWorld(truth.T_s_t(), T_b_t_reached, T_b_w);

      ScanObservations scan;
      scan.station = station;
      scan.label = "stations[" + std::to_string(station) + "].scans[" + std::to_string(accepted) + "]";
      if (options.hand_eye_only) {
        scan.T_b_t = T_b_t_reached;
      } else {
        scan.joints = *q;
      }
      scan.T_s_w = T_s_w;
      SampleFacePoints(*scene.target, *scene.sensor, T_s_w, options.points_per_scan,
                       options.noise_m > 0.0, &rng, &scan.points_s, &scan.faces);
      if (static_cast<int>(scan.points_s.size()) < options.points_per_scan) continue;
      scene.scans.push_back(std::move(scan));
      ++accepted;
    }
    ROBOCAL_CHECK(accepted == options.scans_per_station,
                  "station " << station << ": only " << accepted << " reachable scans");
  }
  scene.estimated =
      DefaultFreeParameterNames(truth, /*with_offsets=*/!options.hand_eye_only);
  return scene;
}

SystemState PerturbedScanStart(const ScanScene& scene, double pose_error_m,
                               double pose_error_rad, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  SystemState start = scene.truth;
  // Estimated offsets start at 0; the fixed ones stay at the truth.
  for (const std::string& name : scene.estimated) {
    if (name.rfind("joint", 0) == 0) *FindNamedValue(name, &start) = 0.0;
  }
  auto perturb = [&](Pose6d* pose) {
    for (int k = 0; k < 3; ++k) (*pose)(k) += pose_error_m * unit(rng);
    for (int k = 3; k < 6; ++k) (*pose)(k) += pose_error_rad * unit(rng);
  };
  perturb(&start.hand_eye);
  for (Pose6d& pose : start.world_base) perturb(&pose);
  return start;
}

ScanCalibrationInput ScanInputFor(const ScanScene& scene, const SystemState& start,
                                  bool exact_faces) {
  ScanCalibrationInput input;
  input.start = start;
  input.estimated = scene.estimated;
  input.scans = scene.scans;
  input.faces = scene.target->Faces();
  input.sensor = scene.sensor;
  if (!exact_faces) {
    for (ScanObservations& scan : input.scans) scan.faces.clear();
    input.assign_face = NearestFaceAssignment(*scene.target, 0.01);
  }
  return input;
}

}  // namespace robocal::testing
