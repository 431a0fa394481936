#include "robocal/scenario_io.h"

#include <cmath>

#include <nlohmann/json.hpp>

#include "dataset_internal.h"
#include "json_node.h"
#include "robocal/file_io.h"
#include "robocal/share_files.h"

namespace robocal {
namespace {

using internal::JsonNode;

constexpr double kDeg = M_PI / 180.0;
// The limits of docs/cli.md "Limits", for counts given in a scenario file
// (the same as simulate --poses and evaluate --poses).
constexpr int kMaxScenarioPoses = 10000;

// A positive count of at most `limit`: "<file>: <path>: expected at most N, got ...".
Status ReadBoundedCount(const JsonNode& node, int limit, int* out) {
  ROBOCAL_RETURN_IF_ERROR(node.ReadPositiveInt(out));
  if (*out > limit) return node.Expected("a positive integer of at most " + std::to_string(limit));
  return Status::Ok();
}

std::string FolderOf(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? "." : path.substr(0, slash);
}

// Resolves a path given in the scenario: absolute, relative to the scenario's
// folder, or relative to share/ (e.g. "robots/ur5e.json").
StatusOr<std::string> ResolvePath(const std::string& value, const std::string& base_dir) {
  if (!value.empty() && value[0] == '/') return value;
  const std::string local = base_dir + "/" + value;
  if (ReadTextFile(local).ok()) return local;
  return FindShareFile(value);
}

// {"translation_mm": [x, y, z], "rotation_deg": [a, b, g]} -> pose (m, rad).
Status ReadPoseMmDeg(const JsonNode& node, Pose6d* pose) {
  ROBOCAL_RETURN_IF_ERROR(node.ExpectObject({"translation_mm", "rotation_deg"}));
  std::vector<double> t, r;
  ROBOCAL_RETURN_IF_ERROR(node.Field("translation_mm").ReadNumberArray(3, &t));
  ROBOCAL_RETURN_IF_ERROR(node.Field("rotation_deg").ReadNumberArray(3, &r));
  for (int k = 0; k < 3; ++k) {
    (*pose)(k) = t[k] * 1e-3;
    (*pose)(3 + k) = r[k] * kDeg;
  }
  return Status::Ok();
}

Status ReadNumberMap(const JsonNode& node, std::map<std::string, double>* values) {
  if (!node.IsObject()) return node.Expected("an object of parameter values");
  for (auto it = node.Value().begin(); it != node.Value().end(); ++it) {
    double value = 0.0;
    ROBOCAL_RETURN_IF_ERROR(node.Field(it.key()).ReadNumber(&value));
    (*values)[it.key()] = value;
  }
  return Status::Ok();
}

Status ReadSensor(const JsonNode& node, Scenario* scenario) {
  ROBOCAL_RETURN_IF_ERROR(node.ExpectObject({"plugin", "distortion", "image_width", "image_height",
                                             "truth", "start", "precision", "working_range_m"}));
  nlohmann::json extra = nlohmann::json::object();
  for (const char* key : {"precision", "working_range_m"}) {
    if (node.Has(key)) extra[key] = node.Field(key).Value();
  }
  scenario->sensor_extra_json = extra.dump();
  ROBOCAL_RETURN_IF_ERROR(node.Field("plugin").ReadString(&scenario->sensor_plugin));
  if (node.Has("distortion")) {
    ROBOCAL_RETURN_IF_ERROR(node.Field("distortion").ReadString(&scenario->distortion));
  }
  ROBOCAL_RETURN_IF_ERROR(
      ReadBoundedCount(node.Field("image_width"), kMaxImageSidePx, &scenario->image_width));
  ROBOCAL_RETURN_IF_ERROR(
      ReadBoundedCount(node.Field("image_height"), kMaxImageSidePx, &scenario->image_height));
  ROBOCAL_RETURN_IF_ERROR(ReadNumberMap(node.Field("truth"), &scenario->camera_truth));
  ROBOCAL_RETURN_IF_ERROR(ReadNumberMap(node.Field("start"), &scenario->camera_start));
  return Status::Ok();
}

Status ReadTarget(const JsonNode& node, const PluginRegistry& plugins, Scenario* scenario) {
  ROBOCAL_RETURN_IF_ERROR(node.ExpectObject({"plugin", "definition", "fallback_grid"}));
  const std::string base_dir = FolderOf(scenario->path);
  if (node.Has("plugin") && node.Has("definition")) {
    std::string plugin, definition;
    ROBOCAL_RETURN_IF_ERROR(node.Field("plugin").ReadString(&plugin));
    ROBOCAL_RETURN_IF_ERROR(node.Field("definition").ReadString(&definition));
    StatusOr<std::string> file = ResolvePath(definition, base_dir);
    StatusOr<PluginRecord> record = plugins.Find(plugin, PluginKind::kTarget);
    if (file.ok() && record.ok()) {
      StatusOr<std::string> text = ReadTextFile(*file);
      ROBOCAL_RETURN_IF_ERROR(text.status());
      auto any_target = plugins.CreateTarget(plugin, *text, FolderOf(*file));
      if (any_target.ok() && (*any_target)->AsSurfaceTarget() != nullptr) {
        scenario->target_plugin = plugin;
        scenario->target_definition_file = *file;
        scenario->target_from_plugin = true;
        scenario->surface_target = true;
        scenario->poses.printed_side = 1;  // sensors above the object (z_w up)
        return Status::Ok();
      }
      auto target = plugins.CreatePointTarget(plugin, *text, FolderOf(*file));
      if (target.ok()) {
        scenario->target_plugin = plugin;
        scenario->target_definition_file = *file;
        scenario->control_points = (*target)->ControlPoints();
        scenario->poses.printed_side = (*target)->PrintedSide();
        scenario->target_from_plugin = true;
        return Status::Ok();
      }
      if (!node.Has("fallback_grid")) return target.status().WithPrefix(scenario->path + ": ");
    } else if (!node.Has("fallback_grid")) {
      return (file.ok() ? record.status() : file.status()).WithPrefix(scenario->path + ": target: ");
    }
  }
  const JsonNode grid = node.Field("fallback_grid");
  if (!grid.Exists()) return node.Error("expected \"plugin\" and \"definition\", or \"fallback_grid\"");
  ROBOCAL_RETURN_IF_ERROR(
      grid.ExpectObject({"layout", "width_mm", "height_mm", "spacing_mm", "radius_mm"}));
  std::string layout;
  ROBOCAL_RETURN_IF_ERROR(grid.Field("layout").ReadString(&layout));
  if (layout != "hexagonal") return grid.Field("layout").Expected("\"hexagonal\"");
  double width = 0, height = 0, spacing = 0, radius = 0;
  ROBOCAL_RETURN_IF_ERROR(grid.Field("width_mm").ReadPositiveNumber(&width));
  ROBOCAL_RETURN_IF_ERROR(grid.Field("height_mm").ReadPositiveNumber(&height));
  ROBOCAL_RETURN_IF_ERROR(grid.Field("spacing_mm").ReadPositiveNumber(&spacing));
  ROBOCAL_RETURN_IF_ERROR(grid.Field("radius_mm").ReadPositiveNumber(&radius));
  scenario->control_points = HexagonalGrid(width * 1e-3, height * 1e-3, spacing * 1e-3,
                                           radius * 1e-3);
  scenario->target_from_plugin = false;
  if (scenario->control_points.size() < 4) return grid.Error("fewer than 4 marks fit the plate");
  return Status::Ok();
}

Status ReadPoses(const JsonNode& node, PoseSampling* poses) {
  ROBOCAL_RETURN_IF_ERROR(node.ExpectObject(
      {"per_station", "min_visible_fraction", "max_tilt_deg", "distance_m", "aim_jitter_m"}));
  ROBOCAL_RETURN_IF_ERROR(
      ReadBoundedCount(node.Field("per_station"), kMaxScenarioPoses, &poses->per_station));
  ROBOCAL_RETURN_IF_ERROR(
      node.Field("min_visible_fraction").ReadNumber(&poses->min_visible_fraction));
  if (poses->min_visible_fraction < 0.0 || poses->min_visible_fraction > 1.0) {
    return node.Field("min_visible_fraction").Expected("a number in [0, 1]");
  }
  double tilt_deg = 0.0;
  ROBOCAL_RETURN_IF_ERROR(node.Field("max_tilt_deg").ReadPositiveNumber(&tilt_deg));
  poses->max_tilt = tilt_deg * kDeg;
  std::vector<double> distance;
  ROBOCAL_RETURN_IF_ERROR(node.Field("distance_m").ReadNumberArray(2, &distance));
  if (!(distance[0] > 0.0 && distance[1] >= distance[0])) {
    return node.Field("distance_m").Expected("[min, max] with 0 < min <= max");
  }
  poses->min_distance = distance[0];
  poses->max_distance = distance[1];
  if (node.Has("aim_jitter_m")) {
    ROBOCAL_RETURN_IF_ERROR(node.Field("aim_jitter_m").ReadNumber(&poses->aim_jitter));
  }
  return Status::Ok();
}

Status ReadScan(const JsonNode& node, ScanSettings* scan) {
  ROBOCAL_RETURN_IF_ERROR(node.ExpectObject({"focal_px", "projector_mm", "max_incidence_deg",
                                             "pixel_stride", "outlier_fraction", "outlier_range_mm",
                                             "table"}));
  if (node.Has("focal_px")) ROBOCAL_RETURN_IF_ERROR(node.Field("focal_px").ReadPositiveNumber(&scan->focal_px));
  if (node.Has("projector_mm")) {
    std::vector<double> p;
    ROBOCAL_RETURN_IF_ERROR(node.Field("projector_mm").ReadNumberArray(3, &p));
    scan->projector_s = 1e-3 * Eigen::Vector3d(p[0], p[1], p[2]);
  }
  if (node.Has("max_incidence_deg")) {
    double degrees = 0.0;
    ROBOCAL_RETURN_IF_ERROR(node.Field("max_incidence_deg").ReadPositiveNumber(&degrees));
    if (degrees > 90.0) return node.Field("max_incidence_deg").Expected("a number in (0, 90]");
    scan->max_incidence = degrees * kDeg;
  }
  if (node.Has("pixel_stride")) {
    ROBOCAL_RETURN_IF_ERROR(ReadBoundedCount(node.Field("pixel_stride"), 64, &scan->pixel_stride));
  }
  if (node.Has("outlier_fraction")) {
    ROBOCAL_RETURN_IF_ERROR(node.Field("outlier_fraction").ReadNumber(&scan->outlier_fraction));
    if (!(scan->outlier_fraction >= 0.0 && scan->outlier_fraction <= 1.0)) {
      return node.Field("outlier_fraction").Expected("a number in [0, 1]");
    }
  }
  if (node.Has("outlier_range_mm")) {
    double range_mm = 0.0;
    ROBOCAL_RETURN_IF_ERROR(node.Field("outlier_range_mm").ReadPositiveNumber(&range_mm));
    scan->outlier_range = range_mm * 1e-3;
  }
  if (node.Has("table")) {
    const JsonNode table = node.Field("table");
    if (table.Value().is_boolean() && !table.Value().get<bool>()) {
      scan->table = false;
      return Status::Ok();
    }
    ROBOCAL_RETURN_IF_ERROR(table.ExpectObject({"z_mm", "size_mm"}));
    if (table.Has("z_mm")) {
      double z_mm = 0.0;
      ROBOCAL_RETURN_IF_ERROR(table.Field("z_mm").ReadNumber(&z_mm));
      scan->table_z_w = z_mm * 1e-3;
    }
    if (table.Has("size_mm")) {
      std::vector<double> size;
      ROBOCAL_RETURN_IF_ERROR(table.Field("size_mm").ReadNumberArray(2, &size));
      if (!(size[0] > 0.0 && size[1] > 0.0)) {
        return table.Field("size_mm").Expected("[x, y] in mm, both > 0");
      }
      scan->table_size_x = size[0] * 1e-3;
      scan->table_size_y = size[1] * 1e-3;
    }
  }
  return Status::Ok();
}

Status ReadJointErrors(const JsonNode& node, JointErrorAmplitudes* errors) {
  ROBOCAL_RETURN_IF_ERROR(
      node.ExpectObject({"theta_deg", "d_mm", "a_mm", "alpha_deg", "beta_deg"}));
  double theta = 0, d = 0, a = 0, alpha = 0, beta = 0;
  ROBOCAL_RETURN_IF_ERROR(node.Field("theta_deg").ReadNumber(&theta));
  ROBOCAL_RETURN_IF_ERROR(node.Field("d_mm").ReadNumber(&d));
  ROBOCAL_RETURN_IF_ERROR(node.Field("a_mm").ReadNumber(&a));
  ROBOCAL_RETURN_IF_ERROR(node.Field("alpha_deg").ReadNumber(&alpha));
  ROBOCAL_RETURN_IF_ERROR(node.Field("beta_deg").ReadNumber(&beta));
  errors->theta = theta * kDeg;
  errors->d = d * 1e-3;
  errors->a = a * 1e-3;
  errors->alpha = alpha * kDeg;
  errors->beta = beta * kDeg;
  return Status::Ok();
}

// "joint_offsets": {"joint2": {"theta_deg": 0.053, "a_mm": -0.137, ...}, ...}:
// joints by name joint1..jointN, each with any of the five offsets (missing
// ones are 0). Bounded by kMaxJointOffset* so that a slip of the unit (mm
// written as m, or degrees as arc seconds) is refused, not simulated.
constexpr double kMaxJointOffsetMm = 50.0;
constexpr double kMaxJointOffsetDeg = 10.0;

Status ReadJointOffsets(const JsonNode& node, int num_joints, std::vector<double>* offsets) {
  std::vector<std::string> joints;
  for (int i = 1; i <= num_joints; ++i) joints.push_back("joint" + std::to_string(i));
  ROBOCAL_RETURN_IF_ERROR(node.ExpectObject(joints));
  offsets->assign(static_cast<size_t>(kParametersPerJoint * num_joints), 0.0);
  const char* const keys[kParametersPerJoint] = {"theta_deg", "d_mm", "a_mm", "alpha_deg",
                                                 "beta_deg"};
  for (int i = 0; i < num_joints; ++i) {
    const JsonNode joint = node.Field(joints[static_cast<size_t>(i)]);
    if (!joint.Exists()) continue;
    ROBOCAL_RETURN_IF_ERROR(
        joint.ExpectObject(std::vector<std::string>(keys, keys + kParametersPerJoint)));
    for (int k = 0; k < kParametersPerJoint; ++k) {
      const JsonNode field = joint.Field(keys[k]);
      if (!field.Exists()) continue;
      double value = 0.0;
      ROBOCAL_RETURN_IF_ERROR(field.ReadNumber(&value));
      const bool length = k == kJointD || k == kJointA;
      const double bound = length ? kMaxJointOffsetMm : kMaxJointOffsetDeg;
      if (std::abs(value) > bound) {
        return field.Expected("an offset of at most " + std::to_string(static_cast<int>(bound)) +
                              (length ? " mm" : " deg") + " in magnitude");
      }
      (*offsets)[static_cast<size_t>(kParametersPerJoint * i + k)] =
          value * (length ? 1e-3 : kDeg);
    }
  }
  return Status::Ok();
}

Status ReadScenario(const JsonNode& root, const PluginRegistry& plugins, Scenario* scenario) {
  ROBOCAL_RETURN_IF_ERROR(root.ExpectObject({"name", "description", "robot", "sensor", "hand_eye",
                                             "stations", "target", "poses", "joint_errors",
                                             "joint_offsets", "noise_px", "noise_mm", "scan", "evaluation"}));
  ROBOCAL_RETURN_IF_ERROR(root.Field("name").ReadString(&scenario->name));
  if (root.Has("description")) {
    ROBOCAL_RETURN_IF_ERROR(root.Field("description").ReadString(&scenario->description));
  }
  // The same forms as a dataset's "robot": a name under share/robots/, a file
  // or an inline object (docs/dataset-format.md).
  ROBOCAL_RETURN_IF_ERROR(
      internal::ReadRobotSection(root.Field("robot"), FolderOf(scenario->path), &scenario->robot));
  if (root.Field("robot").IsString()) {
    ROBOCAL_RETURN_IF_ERROR(root.Field("robot").ReadString(&scenario->robot_file));
  }

  ROBOCAL_RETURN_IF_ERROR(ReadSensor(root.Field("sensor"), scenario));
  ROBOCAL_RETURN_IF_ERROR(ReadPoseMmDeg(root.Field("hand_eye"), &scenario->hand_eye));
  const JsonNode stations = root.Field("stations");
  ROBOCAL_RETURN_IF_ERROR(stations.ExpectArray("stations"));
  if (stations.Size() == 0) return stations.Expected("at least one station");
  for (size_t l = 0; l < stations.Size(); ++l) {
    const JsonNode station = stations.Element(l);
    ROBOCAL_RETURN_IF_ERROR(station.ExpectObject({"name", "world_base"}));
    ScenarioStation value;
    value.name = "station" + std::to_string(l);
    if (station.Has("name")) ROBOCAL_RETURN_IF_ERROR(station.Field("name").ReadString(&value.name));
    ROBOCAL_RETURN_IF_ERROR(ReadPoseMmDeg(station.Field("world_base"), &value.world_base));
    scenario->stations.push_back(value);
  }
  ROBOCAL_RETURN_IF_ERROR(ReadTarget(root.Field("target"), plugins, scenario));
  ROBOCAL_RETURN_IF_ERROR(ReadPoses(root.Field("poses"), &scenario->poses));
  // Either the amplitudes of random errors or the offsets themselves.
  if (root.Has("joint_offsets")) {
    if (root.Has("joint_errors")) {
      return root.Field("joint_offsets").Expected(
          "either \"joint_errors\" (random offsets) or \"joint_offsets\" (given offsets), "
          "not both");
    }
    ROBOCAL_RETURN_IF_ERROR(ReadJointOffsets(root.Field("joint_offsets"),
                                             scenario->robot.NumJoints(), &scenario->joint_offsets));
  } else {
    ROBOCAL_RETURN_IF_ERROR(
        ReadJointErrors(root.Field("joint_errors"), &scenario->joint_errors));
  }
  if (scenario->surface_target) {
    double noise_mm = 0.0;
    ROBOCAL_RETURN_IF_ERROR(root.Field("noise_mm").ReadNumber(&noise_mm));
    if (noise_mm < 0.0) return root.Field("noise_mm").Expected("a number >= 0 (mm)");
    scenario->noise_m = noise_mm * 1e-3;
    scenario->noise_px = 0.0;
    if (root.Has("scan")) ROBOCAL_RETURN_IF_ERROR(ReadScan(root.Field("scan"), &scenario->scan));
  } else {
    ROBOCAL_RETURN_IF_ERROR(root.Field("noise_px").ReadNumber(&scenario->noise_px));
    if (scenario->noise_px < 0.0) return root.Field("noise_px").Expected("a number >= 0");
  }
  const JsonNode evaluation = root.Field("evaluation");
  if (evaluation.Exists()) {
    ROBOCAL_RETURN_IF_ERROR(evaluation.ExpectObject({"distance_m", "poses"}));
    ROBOCAL_RETURN_IF_ERROR(
        evaluation.Field("distance_m").ReadPositiveNumber(&scenario->evaluation_distance));
    ROBOCAL_RETURN_IF_ERROR(ReadBoundedCount(evaluation.Field("poses"), kMaxScenarioPoses,
                                             &scenario->evaluation_poses));
  }
  return Status::Ok();
}

}  // namespace

double JointErrorAmplitudes::Of(int joint_parameter) const {
  switch (joint_parameter) {
    case kJointTheta: return theta;
    case kJointD: return d;
    case kJointA: return a;
    case kJointAlpha: return alpha;
    case kJointBeta: return beta;
  }
  ROBOCAL_CHECK(false, "joint parameter " << joint_parameter);
  return 0.0;
}

std::string Scenario::SensorConfigJson() const {
  nlohmann::json sensor;
  sensor["plugin"] = sensor_plugin;
  if (!distortion.empty()) sensor["distortion"] = distortion;
  sensor["image_size_px"] = {image_width, image_height};
  nlohmann::json start = nlohmann::json::object();
  for (const auto& [name, value] : camera_start) start[name] = value;
  sensor["start"] = start;
  const nlohmann::json extra = nlohmann::json::parse(sensor_extra_json, nullptr, false);
  if (extra.is_object()) {
    for (auto it = extra.begin(); it != extra.end(); ++it) sensor[it.key()] = it.value();
  }
  if (surface_target && noise_m > 0.0) sensor["precision"]["sigma_mm"] = noise_m * 1e3;
  return sensor.dump();
}

StatusOr<Scenario> LoadScenario(const std::string& path, const PluginRegistry& plugins) {
  std::string file = path;
  if (!ReadTextFile(file).ok() && path.find('/') == std::string::npos) {
    const std::string name =
        path.size() > 5 && path.substr(path.size() - 5) == ".json" ? path : path + ".json";
    StatusOr<std::string> shared = FindShareFile("scenarios/" + name);
    if (shared.ok()) file = *shared;
  }
  StatusOr<std::string> text = ReadTextFile(file);
  ROBOCAL_RETURN_IF_ERROR(text.status());
  nlohmann::json document = nlohmann::json::parse(*text, nullptr, false);
  if (document.is_discarded()) return Status::Error(file + ": not valid JSON");
  Scenario scenario;
  scenario.path = file;
  ROBOCAL_RETURN_IF_ERROR(ReadScenario(JsonNode::Root(document, file), plugins, &scenario));
  return scenario;
}

StatusOr<Scenario> LoadDefaultScenario(const PluginRegistry& plugins) {
  return LoadScenario("paper_camera", plugins);
}

std::vector<ControlPoint> HexagonalGrid(double width, double height, double spacing,
                                        double radius) {
  ROBOCAL_CHECK(spacing > 0.0 && width > 0.0 && height > 0.0, "bad grid size");
  std::vector<ControlPoint> points;
  const double row_step = spacing * std::sqrt(3.0) / 2.0;
  const double half_w = width / 2.0 - radius, half_h = height / 2.0 - radius;
  const int rows = static_cast<int>(std::floor(2.0 * half_h / row_step)) + 1;
  const double y0 = -(rows - 1) * row_step / 2.0;
  const int even_columns = static_cast<int>(std::floor(2.0 * half_w / spacing)) + 1;
  const double even_x0 = -(even_columns - 1) * spacing / 2.0;
  for (int r = 0; r < rows; ++r) {
    // Odd rows are shifted by half a spacing: six equidistant neighbours.
    const double x0 = (r % 2 == 0) ? even_x0 : even_x0 + spacing / 2.0;
    const int columns = static_cast<int>(std::floor((half_w - x0) / spacing + 1e-9)) + 1;
    for (int c = 0; c < columns; ++c) {
      ControlPoint point;
      point.id = static_cast<int>(points.size());
      point.p_w = Eigen::Vector3d(x0 + c * spacing, y0 + r * row_step, 0.0);
      point.radius = radius;
      points.push_back(point);
    }
  }
  return points;
}

}  // namespace robocal
