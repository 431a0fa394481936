#include "report_input.h"

#include <cmath>
#include <filesystem>
#include <map>
#include <system_error>

#include <nlohmann/json.hpp>

#include "json_node.h"

#include "robocal/dataset.h"
#include "robocal/file_io.h"
#include "robocal/plugin_context.h"
#include "robocal/system_state.h"

namespace robocal::report {
namespace {

namespace fs = std::filesystem;
using internal::JsonNode;

constexpr const char* kPoseNames[6] = {"tx", "ty", "tz", "alpha", "beta", "gamma"};

// Lenient readers: the first of `keys` that holds the right kind of value,
// nullopt when none does (a report draws what it can).
std::optional<double> NumberField(const JsonNode& object, std::initializer_list<const char*> keys) {
  for (const char* key : keys) {
    double value = 0.0;
    if (object.Field(key).ReadNumber(&value).ok()) return value;
  }
  return std::nullopt;
}

std::optional<int> IntField(const JsonNode& object, std::initializer_list<const char*> keys) {
  for (const char* key : keys) {
    int value = 0;
    if (object.Field(key).ReadInt(&value).ok()) return value;
  }
  return std::nullopt;
}

std::optional<Eigen::Vector2d> PairField(const JsonNode& object,
                                         std::initializer_list<const char*> keys) {
  for (const char* key : keys) {
    std::vector<double> pair;
    if (object.Field(key).ReadNumberArray(2, &pair).ok()) return Eigen::Vector2d(pair[0], pair[1]);
  }
  return std::nullopt;
}

// A 4x4 (nested or flat, row-major) or 3x4 matrix; null otherwise.
std::optional<Rigid3d> RigidField(const JsonNode& object, const char* key) {
  const JsonNode matrix = object.Field(key);
  if (!matrix.IsArray()) return std::nullopt;
  std::vector<double> values;
  for (size_t r = 0; r < matrix.Size(); ++r) {
    const JsonNode row = matrix.Element(r);
    std::vector<double> numbers(1, 0.0);
    if (!(row.IsArray() ? row.ReadNumberArray(-1, &numbers) : row.ReadNumber(&numbers[0])).ok()) {
      return std::nullopt;
    }
    values.insert(values.end(), numbers.begin(), numbers.end());
  }
  if (values.size() != 16 && values.size() != 12) return std::nullopt;
  Rigid3d rigid;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) rigid.rotation(r, c) = values[4 * r + c];
    rigid.translation(r) = values[4 * r + 3];
  }
  return rigid;
}

void ReadParameters(const JsonNode& root, ReportInput* input) {
  const JsonNode parameters = root.Field("parameters");
  if (!parameters.IsArray()) {
    input->notes.push_back("result.json has no \"parameters\" array");
    return;
  }
  for (size_t k = 0; k < parameters.Size(); ++k) {
    const JsonNode entry = parameters.Element(k);
    ParameterRow row;
    if (!entry.Field("name").ReadText(&row.name).ok()) continue;
    const std::optional<double> value = NumberField(entry, {"value"});
    if (!value) continue;
    row.value = *value;
    row.std = NumberField(entry, {"std", "sigma"});
    // Optional fields: a missing or mistyped one keeps the default.
    (void)entry.Field("unit").ReadText(&row.unit);
    (void)entry.Field("estimated").ReadBool(&row.estimated);
    row.T = NumberField(entry, {"T"});
    input->parameters.push_back(row);
  }
}

std::map<std::string, double> ParameterValues(const ReportInput& input) {
  std::map<std::string, double> values;
  for (const ParameterRow& row : input.parameters) values[row.name] = row.value;
  return values;
}

// The pose `prefix`.tx .. `prefix`.gamma, when all six are present.
std::optional<Rigid3d> PoseFromParameters(const std::map<std::string, double>& values,
                                          const std::string& prefix) {
  Pose6d pose;
  for (int k = 0; k < 6; ++k) {
    const auto it = values.find(prefix + "." + kPoseNames[k]);
    if (it == values.end()) return std::nullopt;
    pose(k) = it->second;
  }
  return RigidFromPose(pose);
}

void ReadResiduals(const JsonNode& root, ReportInput* input) {
  const JsonNode residuals = root.Field("residuals");
  if (!residuals.IsArray()) {
    input->notes.push_back("result.json has no \"residuals\" array: no residual plots");
    return;
  }
  for (size_t k = 0; k < residuals.Size(); ++k) {
    const JsonNode entry = residuals.Element(k);
    if (!entry.IsObject()) continue;
    ResidualRow row;
    const std::optional<double> dx = NumberField(entry, {"dx_px", "vx_px"});
    const std::optional<double> dy = NumberField(entry, {"dy_px", "vy_px"});
    if (dx && dy) {
      row.v_px = Eigen::Vector2d(*dx, *dy);
    } else if (auto pair = PairField(entry, {"residual_px", "v_px"})) {
      row.v_px = *pair;
    } else {
      continue;
    }
    row.capture = IntField(entry, {"capture", "image"}).value_or(0);
    row.station = IntField(entry, {"station"}).value_or(0);
    row.point_id = IntField(entry, {"point_id", "id"}).value_or(0);
    const std::optional<double> x = NumberField(entry, {"x_px"});
    const std::optional<double> y = NumberField(entry, {"y_px"});
    if (x && y) {
      row.p_px = Eigen::Vector2d(*x, *y);
    } else {
      row.p_px = PairField(entry, {"observed_px", "p_px"});
    }
    input->residuals.push_back(row);
  }
}

// Scene geometry from the parameters and result.json's own capture poses.
void ReadSceneFromResult(const JsonNode& root, ReportInput* input) {
  const std::map<std::string, double> values = ParameterValues(*input);
  input->T_s_t = PoseFromParameters(values, "hand_eye");
  for (int l = 0;; ++l) {
    const std::optional<Rigid3d> T_b_w =
        PoseFromParameters(values, "world_base[" + std::to_string(l) + "]");
    if (!T_b_w) break;
    StationScene station;
    station.T_b_w = *T_b_w;
    input->stations.push_back(station);
  }
  const JsonNode captures = root.Field("captures");
  for (size_t k = 0; captures.IsArray() && k < captures.Size(); ++k) {
    const JsonNode entry = captures.Element(k);
    if (!entry.IsObject()) continue;
    CaptureScene capture;
    capture.station = IntField(entry, {"station"}).value_or(0);
    if (auto T_b_s = RigidField(entry, "T_b_s")) {
      capture.T_b_s = *T_b_s;
    } else if (auto T_b_t = RigidField(entry, "T_b_t"); T_b_t && input->T_s_t) {
      capture.T_b_s = *T_b_t * input->T_s_t->Inverse();
    } else {
      continue;
    }
    input->captures.push_back(capture);
  }
  input->camera.width_px = IntField(root, {"image_width_px", "image_width"}).value_or(0);
  input->camera.height_px = IntField(root, {"image_height_px", "image_height"}).value_or(0);
}

void SetFieldOfView(ReportInput* input) {
  const std::map<std::string, double> values = ParameterValues(*input);
  const auto c = values.find("camera.c");
  const auto sx = values.find("camera.sx");
  const auto sy = values.find("camera.sy");
  CameraShape& camera = input->camera;
  if (c == values.end() || sx == values.end() || sy == values.end() || c->second <= 0.0 ||
      camera.width_px <= 0 || camera.height_px <= 0) {
    return;
  }
  // Pinhole approximation x_u = c * x_s / z_s (paper eq. 15), distortion ignored.
  camera.half_fov_x = std::atan(0.5 * camera.width_px * sx->second / c->second);
  camera.half_fov_y = std::atan(0.5 * camera.height_px * sy->second / c->second);
}

// Plate outline and control points of the dataset's target, per station.
void AddTargetGeometry(const Dataset& dataset, ReportInput* input) {
  std::vector<Eigen::Vector3d> points_w;
  std::optional<Eigen::Vector4d> extent;
  if (!dataset.target.plugin.empty() && !dataset.target.definition_file.empty()) {
    StatusOr<std::string> text = ReadTextFile(dataset.target.definition_file);
    if (text.ok()) {
      auto target = GlobalPluginRegistry().CreatePointTarget(
          dataset.target.plugin, *text, fs::path(dataset.target.definition_file).parent_path());
      if (target.ok()) {
        extent = (*target)->PlateExtent();
        for (const ControlPoint& point : (*target)->ControlPoints()) points_w.push_back(point.p_w);
      } else {
        input->notes.push_back("target not drawn from its plugin: " + target.message());
      }
    } else {
      input->notes.push_back("target definition not read: " + text.message());
    }
  }
  if (points_w.empty()) {
    for (const ControlPoint& point : dataset.target.control_points) points_w.push_back(point.p_w);
  }
  if (!extent && !points_w.empty()) {
    Eigen::Vector4d box(points_w[0].x(), points_w[0].x(), points_w[0].y(), points_w[0].y());
    for (const Eigen::Vector3d& p_w : points_w) {
      box[0] = std::min(box[0], p_w.x());
      box[1] = std::max(box[1], p_w.x());
      box[2] = std::min(box[2], p_w.y());
      box[3] = std::max(box[3], p_w.y());
    }
    extent = box;
  }
  for (StationScene& station : input->stations) {
    station.plate_extent_w = extent;
    station.control_points_w = points_w;
  }
}

// Camera poses from the dataset's joints (or flange poses), the estimated
// offsets and T_s_t: T_b_s = T_b_t(q, Delta) * T_s_t^-1.
void AddCapturePoses(const Dataset& dataset, ReportInput* input) {
  if (!input->T_s_t) {
    input->notes.push_back("no hand_eye.* parameters: camera frusta not drawn");
    return;
  }
  SystemState state;
  state.robot = dataset.robot;
  for (const ParameterRow& row : input->parameters) {
    if (row.name.rfind("joint", 0) == 0) SetNamedValue(row.name, row.value, &state);
  }
  std::vector<CaptureScene> captures;
  for (size_t l = 0; l < dataset.stations.size(); ++l) {
    for (const Capture& capture : dataset.stations[l].captures) {
      Rigid3d T_b_t;
      if (capture.T_b_t) {
        T_b_t = *capture.T_b_t;
      } else if (capture.joints &&
                 static_cast<int>(capture.joints->size()) == state.robot.NumJoints()) {
        T_b_t = state.T_b_t(*capture.joints);
      } else {
        continue;
      }
      captures.push_back({static_cast<int>(l), T_b_t * input->T_s_t->Inverse()});
    }
  }
  input->captures = captures;
}

// Observed pixel positions of the residuals from the dataset's points, by
// (capture index in dataset order, point id).
void AddObservedPositions(const Dataset& dataset, ReportInput* input) {
  std::vector<const Capture*> captures;
  for (const Station& station : dataset.stations) {
    for (const Capture& capture : station.captures) captures.push_back(&capture);
  }
  for (ResidualRow& row : input->residuals) {
    if (row.p_px || row.capture < 0 || row.capture >= static_cast<int>(captures.size())) continue;
    for (const ImagePoint& point : captures[row.capture]->points) {
      if (point.id == row.point_id) row.p_px = point.p_i;
    }
  }
}

void AddDataset(const std::string& dataset_file, ReportInput* input) {
  StatusOr<Dataset> dataset = LoadDataset(dataset_file);
  if (!dataset.ok()) {
    input->notes.push_back("dataset not used: " + dataset.message());
    return;
  }
  if (input->camera.width_px <= 0) {
    input->camera.width_px = dataset->sensor.image_width;
    input->camera.height_px = dataset->sensor.image_height;
  }
  AddTargetGeometry(*dataset, input);
  AddCapturePoses(*dataset, input);
  AddObservedPositions(*dataset, input);
}

}  // namespace

StatusOr<ReportInput> LoadReportInput(const std::string& result_file,
                                      const std::string& dataset_file) {
  StatusOr<nlohmann::json> document = internal::ParseJsonFile(result_file);
  ROBOCAL_RETURN_IF_ERROR(document.status());
  const JsonNode root = JsonNode::Root(*document, result_file);
  if (!root.IsObject()) return Status::Error(result_file + ": expected a JSON object");

  ReportInput input;
  input.result_file = result_file;
  ReadParameters(root, &input);
  input.sigma0 = NumberField(root, {"sigma0", "sigma0_px"});
  input.redundancy = IntField(root, {"redundancy"});
  input.iterations = IntField(root, {"iterations"});
  if (bool converged = false; root.Field("converged").ReadBool(&converged).ok()) {
    input.converged = converged;
  }
  input.rms_px = NumberField(root, {"rms_px"});
  input.num_observations = IntField(root, {"num_observations"});
  ReadResiduals(root, &input);
  ReadSceneFromResult(root, &input);

  std::string dataset_path = dataset_file;
  if (dataset_path.empty() && root.Field("dataset").ReadString(&dataset_path).ok()) {
    // Relative to result.json first, else as given (relative to the working folder).
    const fs::path beside_result = fs::path(result_file).parent_path() / dataset_path;
    std::error_code ec;
    if (fs::path(dataset_path).is_relative() && fs::exists(beside_result, ec)) {
      dataset_path = beside_result.string();
    }
  }
  if (!dataset_path.empty()) {
    AddDataset(dataset_path, &input);
  } else if (input.captures.empty()) {
    input.notes.push_back(
        "no dataset and no capture poses in result.json: camera frusta not drawn");
  }
  SetFieldOfView(&input);
  return input;
}

}  // namespace robocal::report
