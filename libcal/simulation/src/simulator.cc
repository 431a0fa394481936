#include "robocal/simulator.h"

#include <algorithm>
#include <cmath>

#include "robocal/model_inverse_kinematics.h"
#include "robocal/joint_coupling.h"
#include "robocal/kinematics.h"
#include "robocal/parameter_selection.h"
#include "simulation_internal.h"

namespace robocal {
namespace {

// Adds `value` to the nominal DHHM parameter `parameter` of `joint`: folding
// an offset into the nominal model leaves eqs. (9)-(13) unchanged.
void FoldIntoNominal(int parameter, double value, NominalJoint* joint) {
  switch (parameter) {
    case kJointTheta: joint->theta += value; break;
    case kJointD: joint->d += value; break;
    case kJointA: joint->a += value; break;
    case kJointAlpha: joint->alpha += value; break;
    case kJointBeta: joint->beta += value; break;
    default: ROBOCAL_CHECK(false, "joint parameter " << parameter);
  }
}

// Why candidate poses were refused, for the error message.
struct RefusalCounts {
  int tilt = 0;
  int visibility = 0;
  int inverse_kinematics = 0;
};

}  // namespace

const char* FixedAtName(FixedAt fixed_at) {
  return fixed_at == FixedAt::kTruth ? "truth" : "nominal";
}

StatusOr<std::vector<double>> IntrinsicsByName(const SensorModel& sensor,
                                               const std::map<std::string, double>& values,
                                               const std::string& what) {
  std::vector<double> intrinsics;
  for (const ParameterInfo& info : sensor.Parameters()) {
    const auto it = values.find(info.name);
    if (it == values.end()) {
      return Status::Error(what + ": missing camera parameter \"" + info.name + "\" of the " +
                           sensor.Name() + " " + sensor.DistortionModel() + " model");
    }
    intrinsics.push_back(it->second);
  }
  if (values.size() != intrinsics.size()) {
    for (const auto& [name, value] : values) {
      bool known = false;
      for (const ParameterInfo& info : sensor.Parameters()) known = known || info.name == name;
      if (!known) {
        return Status::Error(what + ": \"" + name + "\" is not a parameter of the " +
                             sensor.Name() + " " + sensor.DistortionModel() + " model");
      }
    }
  }
  return intrinsics;
}

Eigen::Vector3d PlateCentre(const std::vector<ControlPoint>& points) {
  ROBOCAL_CHECK(!points.empty(), "no control points");
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const ControlPoint& point : points) sum += point.p_w;
  return sum / static_cast<double>(points.size());
}

// The optical axis v_w = (sin t cos f, sin t sin f, -side cos t), side =
// sampling.printed_side (the camera on the printed side), with cos t uniform
// in [cos max_tilt, 1] (uniform over the cone's solid angle), f uniform; the
// camera centre C_w = a_w - D v_w; x axis rotated by a uniform roll about v_w.
// R_w_s = [x_w y_w v_w], T_s_w = (R_w_s, C_w)^-1.
Rigid3d SampleCameraPose(const PoseSampling& sampling, const Eigen::Vector3d& plate_centre_w,
                         std::mt19937_64* rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double cos_tilt = 1.0 - unit(*rng) * (1.0 - std::cos(sampling.max_tilt));
  const double sin_tilt = std::sqrt(std::max(0.0, 1.0 - cos_tilt * cos_tilt));
  const double azimuth = 2.0 * M_PI * unit(*rng);
  const double roll = 2.0 * M_PI * unit(*rng);
  const double distance =
      sampling.min_distance + unit(*rng) * (sampling.max_distance - sampling.min_distance);
  const Eigen::Vector3d aim_w =
      plate_centre_w + Eigen::Vector3d(sampling.aim_jitter * (2.0 * unit(*rng) - 1.0),
                                       sampling.aim_jitter * (2.0 * unit(*rng) - 1.0), 0.0);
  const Eigen::Vector3d axis_w(sin_tilt * std::cos(azimuth), sin_tilt * std::sin(azimuth),
                               -sampling.printed_side * cos_tilt);
  // Any unit vector perpendicular to the axis, then the roll about it.
  Eigen::Vector3d x0 = axis_w.cross(Eigen::Vector3d::UnitY());
  if (x0.norm() < 1e-6) x0 = axis_w.cross(Eigen::Vector3d::UnitX());
  x0.normalize();
  const Eigen::Vector3d y0 = axis_w.cross(x0);
  const Eigen::Vector3d x_w = std::cos(roll) * x0 + std::sin(roll) * y0;
  const Eigen::Vector3d y_w = axis_w.cross(x_w);
  Rigid3d T_w_s;
  T_w_s.rotation.col(0) = x_w;
  T_w_s.rotation.col(1) = y_w;
  T_w_s.rotation.col(2) = axis_w;
  T_w_s.translation = aim_w - distance * axis_w;
  return T_w_s.Inverse();
}

// tilt = angle(z_s, z_w) = acos(|(R_s_w e_z)_z|).
double PlateTilt(const Rigid3d& T_s_w) {
  return std::acos(std::min(1.0, std::abs(T_s_w.rotation(2, 2))));
}

std::vector<ImagePoint> ProjectVisiblePoints(const ProjectiveSensor& sensor,
                                             const std::vector<double>& intrinsics,
                                             const Rigid3d& T_s_w,
                                             const std::vector<ControlPoint>& points,
                                             double noise_px, std::mt19937_64* rng) {
  std::vector<ImagePoint> visible;
  std::normal_distribution<double> noise(0.0, 1.0);
  const double max_x = sensor.ImageWidth() - 0.5, max_y = sensor.ImageHeight() - 0.5;
  for (const ControlPoint& point : points) {
    Eigen::Vector2d pixel;
    if (!sensor.Project(intrinsics.data(), T_s_w * point.p_w, &pixel, nullptr, nullptr)) continue;
    if (pixel.x() < -0.5 || pixel.y() < -0.5 || pixel.x() > max_x || pixel.y() > max_y) continue;
    ImagePoint observed;
    observed.id = point.id;
    observed.p_i = pixel;
    if (rng != nullptr && noise_px > 0.0) {
      observed.p_i += noise_px * Eigen::Vector2d(noise(*rng), noise(*rng));
    }
    visible.push_back(observed);
  }
  return visible;
}

namespace internal {

Status PrepareSimulation(const Scenario& scenario, const SensorModel& sensor,
                         const SimulationOptions& options, std::mt19937_64* rng,
                         Simulation* simulation) {
  StatusOr<std::vector<double>> true_intrinsics =
      IntrinsicsByName(sensor, scenario.camera_truth, scenario.path + ": sensor.truth");
  ROBOCAL_RETURN_IF_ERROR(true_intrinsics.status());
  ROBOCAL_RETURN_IF_ERROR(
      IntrinsicsByName(sensor, scenario.camera_start, scenario.path + ": sensor.start").status());
  simulation->seed = options.seed;
  simulation->error_factor = options.error_factor;
  simulation->fixed_at = options.fixed_at;
  simulation->scenario_name = scenario.name;

  // True offsets: uniform in +-(Table 1 amplitude x error factor), all joints
  // and all five parameters (the paper perturbs d and beta alike); or the
  // scenario's given offsets x the error factor (a replica of a measured
  // robot). The draws are made either way, so that a seed draws the same
  // poses and noise with given offsets as with random ones.
  const RobotModel& nominal = scenario.robot;
  const int num_joints = nominal.NumJoints();
  std::vector<double> true_offsets(static_cast<size_t>(kParametersPerJoint * num_joints));
  std::uniform_real_distribution<double> symmetric(-1.0, 1.0);
  const bool given = !scenario.joint_offsets.empty();
  for (int i = 0; i < num_joints; ++i) {
    for (int k = 0; k < kParametersPerJoint; ++k) {
      const size_t index = static_cast<size_t>(kParametersPerJoint * i + k);
      const double draw = symmetric(*rng);
      true_offsets[index] = options.error_factor * (given ? scenario.joint_offsets[index]
                                                          : scenario.joint_errors.Of(k) * draw);
    }
  }

  // The parameters the calibration does not estimate by default.
  RobotModel dataset_robot = nominal;
  std::vector<double> truth_offsets = true_offsets;
  const std::vector<bool> estimated = DefaultEstimatedOffsets(nominal);
  for (int i = 0; i < num_joints; ++i) {
    for (int k = 0; k < kParametersPerJoint; ++k) {
      if (estimated[kParametersPerJoint * i + k]) continue;
      const std::string name = OffsetName(kParametersPerJoint * i + k);
      simulation->fixed_parameters.push_back(name);
      if (options.fixed_at == FixedAt::kTruth) {
        double& offset = truth_offsets[kParametersPerJoint * i + k];
        FoldIntoNominal(k, offset, &dataset_robot.joints[i]);
        offset = 0.0;
        simulation->folded_parameters.push_back(name);
      }
    }
  }

  SystemState& truth = simulation->truth;
  truth.robot = dataset_robot;
  truth.offsets = truth_offsets;
  truth.hand_eye = scenario.hand_eye;
  for (const ScenarioStation& station : scenario.stations) truth.world_base.push_back(station.world_base);
  SetIntrinsicLayout(sensor, &truth);
  truth.intrinsics = *true_intrinsics;

  Dataset& dataset = simulation->dataset;
  dataset.robot = dataset_robot;
  dataset.sensor.plugin = scenario.sensor_plugin;
  dataset.sensor.distortion = scenario.distortion;
  dataset.sensor.image_width = scenario.image_width;
  dataset.sensor.image_height = scenario.image_height;
  dataset.sensor.start = scenario.camera_start;
  dataset.sensor.config_json = scenario.SensorConfigJson();
  if (scenario.target_from_plugin) {
    dataset.target.plugin = scenario.target_plugin;
    dataset.target.definition_file = scenario.target_definition_file;
  } else {
    dataset.target.control_points = scenario.control_points;
  }
  return Status::Ok();
}

Status DrawStationPoses(const Scenario& scenario, const SimulationOptions& options,
                        const Eigen::Vector3d& aim_w, int poses, const PoseVisibility& visible,
                        const PoseObservation& observe, std::mt19937_64* rng,
                        Simulation* simulation) {
  const SystemState& truth = simulation->truth;
  const int num_joints = truth.robot.NumJoints();
  const Rigid3d T_s_t = truth.T_s_t();
  for (size_t l = 0; l < scenario.stations.size(); ++l) {
    Station station;
    station.name = scenario.stations[l].name;
    const Rigid3d T_b_w = truth.T_b_w(static_cast<int>(l));
    for (int k = 0; k < poses; ++k) {
      RefusalCounts refused;
      bool found = false;
      for (int attempt = 0; attempt < options.max_attempts_per_pose && !found; ++attempt) {
        const Rigid3d T_s_w = SampleCameraPose(scenario.poses, aim_w, rng);
        if (PlateTilt(T_s_w) > scenario.poses.max_tilt) { ++refused.tilt; continue; }
        if (!visible(T_s_w)) { ++refused.visibility; continue; }
        // T_b_t = T_b_w * T_w_s * T_s_t, reached with the TRUE model.
        const Rigid3d T_b_t = BaseFromTool(T_b_w, T_s_w, T_s_t);
        // A random seed picks one of the arm's solution branches at random.
        StatusOr<std::vector<double>> joints = SolveModelInverseKinematics(
            truth.robot, truth.offsets, T_b_t, RandomJointSeed(truth.robot, rng));
        if (!joints.ok()) { ++refused.inverse_kinematics; continue; }
        // Readings as a controller reports them: revolute joints in (-pi, pi].
        for (int i = 0; i < num_joints; ++i) {
          if (truth.robot.joints[i].type == JointType::kRevolute) (*joints)[i] = WrapAngle((*joints)[i]);
        }
        // Coupled joints: the angles of the readings r = C^+ (q - q0) the
        // controller reports, q = C r + q0 (q unchanged for a square C, up to
        // rounding; a mimic joint follows its joint, the reached pose below).
        *joints = ReachableJointAngles(truth.robot, *joints);
        // The sensor pose the true robot actually reaches (equal up to the IK tolerance).
        const Rigid3d T_s_w_reached = SensorFromWorld(T_s_t, truth.T_b_t(*joints), T_b_w);
        // Fewer readings than joints: the reached pose must still see the object.
        if (truth.robot.NumReadings() < num_joints &&
            (PlateTilt(T_s_w_reached) > scenario.poses.max_tilt || !visible(T_s_w_reached))) {
          ++refused.visibility;
          continue;
        }
        Capture capture;
        capture.joints = *joints;
        SimulatedCapture simulated;
        simulated.station = static_cast<int>(l);
        simulated.joints = *joints;
        simulated.T_s_w = T_s_w_reached;
        simulated.tilt = PlateTilt(T_s_w_reached);
        ROBOCAL_RETURN_IF_ERROR(observe(static_cast<int>(simulation->captures.size()),
                                        T_s_w_reached, &capture, &simulated));
        simulation->captures.push_back(std::move(simulated));
        station.captures.push_back(std::move(capture));
        found = true;
      }
      if (!found) {
        return Status::Error(
            scenario.path + ": station " + std::to_string(l) + ": no valid pose " +
            std::to_string(k + 1) + " in " + std::to_string(options.max_attempts_per_pose) +
            " attempts (refused: tilt " + std::to_string(refused.tilt) + ", visibility " +
            std::to_string(refused.visibility) + ", inverse kinematics " +
            std::to_string(refused.inverse_kinematics) +
            "); widen poses.distance_m or move the " +
            (scenario.surface_target ? "object" : "plate") + " into reach");
      }
    }
    simulation->dataset.stations.push_back(std::move(station));
  }
  return Status::Ok();
}

}  // namespace internal

StatusOr<Simulation> Simulate(const Scenario& scenario, const ProjectiveSensor& sensor,
                              const SimulationOptions& options) {
  if (!(options.error_factor >= 0.0)) return Status::Error("error factor must be >= 0");
  const double noise_px = options.noise_px.value_or(scenario.noise_px);
  if (!(noise_px >= 0.0)) return Status::Error("noise must be >= 0 px");
  const int poses = options.poses.value_or(scenario.poses.per_station);
  if (poses < 1) return Status::Error("poses must be >= 1");

  Simulation simulation;
  simulation.noise_px = noise_px;
  // Two streams: model and poses, and pixel noise, so that runs that differ
  // only in the noise level share the robot and the poses.
  std::mt19937_64 rng(options.seed);
  std::seed_seq noise_sequence{options.seed, std::uint64_t{0x6e6f697365}};
  std::mt19937_64 noise_rng(noise_sequence);
  ROBOCAL_RETURN_IF_ERROR(internal::PrepareSimulation(scenario, sensor, options, &rng, &simulation));

  const std::vector<ControlPoint>& points = scenario.control_points;
  const size_t min_visible = static_cast<size_t>(
      std::ceil(scenario.poses.min_visible_fraction * static_cast<double>(points.size())));
  const std::vector<double>& intrinsics = simulation.truth.intrinsics;
  const auto visible = [&](const Rigid3d& T_s_w) {
    return ProjectVisiblePoints(sensor, intrinsics, T_s_w, points, 0.0, nullptr).size() >=
           min_visible;
  };
  const auto observe = [&](int, const Rigid3d& T_s_w, Capture* capture,
                           SimulatedCapture* simulated) {
    capture->source = ObservationSource::kPoints;
    capture->points = ProjectVisiblePoints(sensor, intrinsics, T_s_w, points, noise_px, &noise_rng);
    simulated->visible_fraction =
        static_cast<double>(capture->points.size()) / static_cast<double>(points.size());
    return Status::Ok();
  };
  ROBOCAL_RETURN_IF_ERROR(internal::DrawStationPoses(scenario, options, PlateCentre(points), poses,
                                                     visible, observe, &rng, &simulation));
  return simulation;
}

}  // namespace robocal
