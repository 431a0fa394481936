#include "metrology_simulation.h"

#include <cmath>
#include <filesystem>
#include <random>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "dataset_internal.h"
#include "json_node.h"
#include "metrology_calibration.h"
#include "metrology_noise.h"
#include "robocal/file_io.h"
#include "robocal/parameter_blocks.h"
#include "robocal/parameter_selection.h"
#include "robocal/share_files.h"

namespace robocal::metrology {
namespace {

using internal::JsonNode;
constexpr double kMm = 1e-3;
constexpr double kDeg = M_PI / 180.0;

Status ReadPoseMmDeg(const JsonNode& node, Pose6d* pose) {
  ROBOCAL_RETURN_IF_ERROR(node.ExpectObject({"translation_mm", "rotation_deg"}));
  std::vector<double> t, r;
  ROBOCAL_RETURN_IF_ERROR(node.Field("translation_mm").ReadNumberArray(3, &t));
  ROBOCAL_RETURN_IF_ERROR(node.Field("rotation_deg").ReadNumberArray(3, &r));
  *pose << t[0] * kMm, t[1] * kMm, t[2] * kMm, r[0] * kDeg, r[1] * kDeg, r[2] * kDeg;
  return Status::Ok();
}

Status ReadPoses(const JsonNode& node, MetrologyScenario* scenario) {
  ROBOCAL_RETURN_IF_ERROR(
      node.ExpectObject({"home_deg", "spread_deg", "captures_per_station", "holdout_per_station"}));
  const int n = scenario->robot.NumJoints();
  std::vector<double> home;
  ROBOCAL_RETURN_IF_ERROR(node.Field("home_deg").ReadNumberArray(n, &home));
  scenario->home.clear();
  for (int i = 0; i < n; ++i) {
    scenario->home.push_back(JointFromDegreesOrMm(scenario->robot, i, home[static_cast<size_t>(i)]));
  }
  if (node.Has("spread_deg")) {
    ROBOCAL_RETURN_IF_ERROR(node.Field("spread_deg").ReadPositiveNumber(&scenario->spread));
    scenario->spread *= kDeg;
  }
  if (node.Has("captures_per_station")) {
    ROBOCAL_RETURN_IF_ERROR(
        node.Field("captures_per_station").ReadPositiveInt(&scenario->captures_per_station));
  }
  if (node.Has("holdout_per_station")) {
    ROBOCAL_RETURN_IF_ERROR(node.Field("holdout_per_station").ReadInt(&scenario->holdout_per_station));
  }
  return Status::Ok();
}

// l = f(x) + L z with f(x) the prediction (the residual against a zero
// measurement) and L the sensor's covariance factor.
void AddMeasurement(const MetrologyConfig& sensor, const Eigen::VectorXd& predicted, double noise,
                    std::mt19937_64* rng, MetrologyCapture* capture) {
  std::normal_distribution<double> normal(0.0, 1.0);
  if (sensor.kind == MetrologyKind::kTracker6Dof) {
    Vector6d z;
    for (int k = 0; k < 6; ++k) z(k) = normal(*rng);
    const Vector6d e = noise * CovarianceFactor<6>(PoseCovariance(sensor)) * z;
    const Eigen::Vector3d rotation = predicted.tail<3>();
    const Eigen::Vector3d perturbation = e.tail<3>();
    Rigid3d T_w_s;
    T_w_s.translation = predicted.head<3>() + e.head<3>();
    T_w_s.rotation =
        Eigen::AngleAxisd(rotation.norm(), rotation.norm() > 0 ? rotation.normalized() : Eigen::Vector3d::UnitX())
            .toRotationMatrix();
    if (perturbation.norm() > 0) {
      T_w_s.rotation = T_w_s.rotation *
                       Eigen::AngleAxisd(perturbation.norm(), perturbation.normalized()).toRotationMatrix();
    }
    capture->T_w_s = T_w_s;
    return;
  }
  for (size_t i = 0; i < capture->reflectors.size(); ++i) {
    const Eigen::Vector3d p = predicted.segment<3>(3 * static_cast<Eigen::Index>(i));
    Eigen::Vector3d z;
    for (int k = 0; k < 3; ++k) z(k) = normal(*rng);
    capture->p_w[i] = p + noise * CovarianceFactor<3>(PointCovariance(sensor, p)) * z;
  }
}

}  // namespace

StatusOr<MetrologyScenario> LoadMetrologyScenario(const std::string& path) {
  const std::string absolute = std::filesystem::absolute(path).lexically_normal().string();
  StatusOr<std::string> text = ReadTextFile(absolute);
  if (!text.ok()) return text.status();
  const nlohmann::json document = nlohmann::json::parse(*text, nullptr, false);
  if (document.is_discarded()) return Status::Error(absolute + ": not valid JSON");
  const JsonNode root = JsonNode::Root(document, absolute);
  ROBOCAL_RETURN_IF_ERROR(root.ExpectObject({"format", "version", "name", "description", "robot",
                                             "sensor", "stations", "hand_eye", "reflectors_mm",
                                             "poses"}));
  std::string format;
  ROBOCAL_RETURN_IF_ERROR(root.Field("format").ReadChoice({kMetrologyScenarioFormatName}, &format));
  for (const char* key : {"robot", "sensor", "stations", "poses"}) {
    if (!root.Has(key)) return root.Field(key).Expected("an entry (required)");
  }
  MetrologyScenario scenario;
  scenario.path = absolute;
  scenario.name = std::filesystem::path(absolute).stem().string();
  if (root.Has("name")) ROBOCAL_RETURN_IF_ERROR(root.Field("name").ReadString(&scenario.name));
  const std::string base_dir = std::filesystem::path(absolute).parent_path().string();
  ROBOCAL_RETURN_IF_ERROR(internal::ReadRobotSection(root.Field("robot"), base_dir, &scenario.robot));
  StatusOr<MetrologyConfig> sensor = ParseMetrologyConfig(root.Field("sensor").Value().dump());
  if (!sensor.ok()) return sensor.status().WithPrefix(absolute + ": ");
  scenario.sensor = std::move(sensor).value();
  const JsonNode stations = root.Field("stations");
  ROBOCAL_RETURN_IF_ERROR(stations.ExpectArray("an array of tracker stations"));
  if (stations.Size() == 0) return stations.Expected("at least one station");
  for (size_t l = 0; l < stations.Size(); ++l) {
    const JsonNode station = stations.Element(l);
    ROBOCAL_RETURN_IF_ERROR(station.ExpectObject({"name", "world_base"}));
    std::string name = "station " + std::to_string(l);
    if (station.Has("name")) ROBOCAL_RETURN_IF_ERROR(station.Field("name").ReadText(&name));
    Pose6d pose;
    ROBOCAL_RETURN_IF_ERROR(ReadPoseMmDeg(station.Field("world_base"), &pose));
    scenario.station_names.push_back(name);
    scenario.world_base.push_back(pose);
  }
  if (scenario.sensor.kind == MetrologyKind::kTracker6Dof) {
    if (!root.Has("hand_eye")) return root.Field("hand_eye").Expected("the true body pose T_s_t");
    ROBOCAL_RETURN_IF_ERROR(ReadPoseMmDeg(root.Field("hand_eye"), &scenario.hand_eye));
  } else {
    const JsonNode reflectors = root.Field("reflectors_mm");
    if (!reflectors.IsObject()) return reflectors.Expected("the true reflector offsets {\"<name>\": [x, y, z]}");
    for (const Reflector& reflector : scenario.sensor.reflectors) {
      std::vector<double> mm;
      ROBOCAL_RETURN_IF_ERROR(reflectors.Field(reflector.name).ReadNumberArray(3, &mm));
      scenario.reflectors_t.emplace_back(mm[0] * kMm, mm[1] * kMm, mm[2] * kMm);
    }
  }
  ROBOCAL_RETURN_IF_ERROR(ReadPoses(root.Field("poses"), &scenario));
  return scenario;
}

const char* MetrologyScenarioFolder() { return ROBOCAL_METROLOGY_SCENARIO_DIR; }

StatusOr<MetrologyScenario> FindMetrologyScenario(const std::string& name_or_path) {
  if (std::filesystem::exists(name_or_path)) return LoadMetrologyScenario(name_or_path);
  StatusOr<std::string> shared = FindShareFile("scenarios/" + name_or_path + ".json");
  if (shared.ok()) return LoadMetrologyScenario(*shared);
  // The kind's own scenarios (plugins/metrology/scenarios, installed into share/).
  const std::string own = std::string(MetrologyScenarioFolder()) + "/" + name_or_path + ".json";
  if (std::filesystem::exists(own)) return LoadMetrologyScenario(own);
  return Status::Error(name_or_path + ": expected a scenario file or a metrology scenario "
                       "(metrology_tracker, metrology_6dof)");
}

StatusOr<MetrologySimulation> SimulateMetrology(const MetrologyScenario& scenario,
                                                const MetrologySimulationOptions& options) {
  std::mt19937_64 rng(options.seed);
  std::uniform_real_distribution<double> symmetric(-1.0, 1.0);
  const RobotModel& robot = scenario.robot;
  const int n = robot.NumJoints();

  MetrologySimulation simulation;
  SystemState& truth = simulation.truth;
  truth.robot = robot;
  truth.offsets.assign(static_cast<size_t>(kParametersPerJoint * n), 0.0);
  const std::vector<bool> estimated = DefaultEstimatedOffsets(robot);
  for (size_t c = 0; c < truth.offsets.size(); ++c) {
    const double draw = symmetric(rng);  // drawn for every parameter, so seeds agree
    if (estimated[c]) {
      truth.offsets[c] = options.error_factor * scenario.joint_errors.Of(static_cast<int>(c) % kParametersPerJoint) * draw;
    }
  }
  truth.hand_eye = scenario.sensor.kind == MetrologyKind::kTracker6Dof ? scenario.hand_eye : Pose6d::Zero();
  truth.world_base = scenario.world_base;
  const MetrologySensor sensor(scenario.sensor);
  truth.sensor_plugin = sensor.Name();
  SetIntrinsicLayout(sensor, &truth);
  truth.intrinsics.clear();
  for (const Eigen::Vector3d& r : scenario.reflectors_t) {
    truth.intrinsics.insert(truth.intrinsics.end(), {r.x(), r.y(), r.z()});
  }
  for (const auto& [kind, values] : options.hidden_extensions) {
    ROBOCAL_RETURN_IF_ERROR(EnableExtensionBlock(kind, &truth));
    if (truth.extensions[kind].size() != values.size()) {
      return Status::Error("hidden extension " + kind + ": expected " +
                           std::to_string(truth.extensions[kind].size()) + " values, got " +
                           std::to_string(values.size()));
    }
    truth.extensions[kind] = values;
  }

  const int per_station =
      options.captures_per_station > 0 ? options.captures_per_station : scenario.captures_per_station;
  for (MetrologyDataset* dataset : {&simulation.dataset, &simulation.holdout}) {
    dataset->path = scenario.path;
    dataset->robot = robot;
    dataset->sensor = scenario.sensor;
    dataset->station_names = scenario.station_names;
  }
  for (int part = 0; part < 2; ++part) {
    MetrologyDataset& dataset = part == 0 ? simulation.dataset : simulation.holdout;
    const int count = part == 0 ? per_station : scenario.holdout_per_station;
    for (int l = 0; l < static_cast<int>(scenario.world_base.size()); ++l) {
      for (int j = 0; j < count; ++j) {
        MetrologyCapture capture;
        capture.station = l;
        for (int i = 0; i < n; ++i) {
          capture.joints.push_back(scenario.home[static_cast<size_t>(i)] + scenario.spread * symmetric(rng));
        }
        capture.time_s = static_cast<double>(dataset.captures.size());
        capture.label = "stations[" + std::to_string(l) + "].captures[" + std::to_string(j) + "]";
        if (scenario.sensor.kind == MetrologyKind::kTracker6Dof) {
          capture.T_w_s = Rigid3d();
        } else {
          for (size_t k = 0; k < scenario.sensor.reflectors.size(); ++k) {
            capture.reflectors.push_back(static_cast<int>(k));
            capture.p_w.push_back(Eigen::Vector3d::Zero());
          }
        }
        dataset.captures.push_back(capture);
      }
    }
    // The prediction of the truth: the residual against zero measurements.
    StatusOr<std::vector<MetrologyResidual>> predicted =
        PredictResiduals(truth, scenario.sensor, dataset.captures);
    if (!predicted.ok()) return predicted.status();
    std::vector<Eigen::VectorXd> rows(dataset.captures.size());
    for (const MetrologyResidual& r : *predicted) {
      Eigen::VectorXd& row = rows[static_cast<size_t>(r.capture)];
      row.conservativeResize(row.size() + r.error.size());
      row.tail(r.error.size()) = r.error;
    }
    for (size_t j = 0; j < dataset.captures.size(); ++j) {
      AddMeasurement(scenario.sensor, rows[j], options.noise_factor, &rng, &dataset.captures[j]);
    }
  }
  return simulation;
}

}  // namespace robocal::metrology
