#include "report_input.h"

#include <cmath>
#include <filesystem>
#include <map>
#include <system_error>

#include <nlohmann/json.hpp>

#include "json_node.h"
#include "scan_scene.h"

#include "robocal/dataset.h"
#include "robocal/file_io.h"
#include "robocal/plugin_context.h"
#include "robocal/result_io.h"
#include "robocal/scan_pipeline.h"
#include "robocal/sensor_kind_registry.h"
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
    if (bool flag = false; entry.Field("significant").ReadBool(&flag).ok()) row.significant = flag;
    if (bool flag = false; entry.Field("highly_significant").ReadBool(&flag).ok()) {
      row.highly_significant = flag;
    }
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

// notes, rejected_points, rejected_captures, F_threshold, estimated_names and
// correlation (a square matrix of their size, else left out with a note).
void ReadDiagnostics(const JsonNode& root, ReportInput* input) {
  (void)root.Field("notes").ReadTextList(&input->result_notes);
  const JsonNode points = root.Field("rejected_points");
  for (size_t k = 0; points.IsArray() && k < points.Size(); ++k) {
    const JsonNode entry = points.Element(k);
    if (!entry.IsObject()) continue;
    RejectedRow row;
    row.capture = IntField(entry, {"capture"}).value_or(0);
    (void)entry.Field("label").ReadText(&row.label);
    row.point_id = IntField(entry, {"point_id"});
    row.T = NumberField(entry, {"T"});
    row.critical = NumberField(entry, {"critical"});
    row.reason = "gross error";
    input->rejected.push_back(row);
  }
  const JsonNode captures = root.Field("rejected_captures");
  for (size_t k = 0; captures.IsArray() && k < captures.Size(); ++k) {
    const JsonNode entry = captures.Element(k);
    if (!entry.IsObject()) continue;
    RejectedRow row;
    row.capture = IntField(entry, {"capture"}).value_or(0);
    (void)entry.Field("label").ReadText(&row.label);
    (void)entry.Field("reason").ReadText(&row.reason);
    input->rejected.push_back(row);
  }
  const JsonNode thresholds = root.Field("F_threshold");
  if (thresholds.IsObject()) {
    input->F_threshold_01 = NumberField(thresholds, {"alpha_0.01"});
    input->F_threshold_001 = NumberField(thresholds, {"alpha_0.001"});
  }
  std::vector<std::string> names;
  if (!root.Field("estimated_names").ReadTextList(&names).ok() || names.empty()) return;
  const JsonNode matrix = root.Field("correlation");
  const int n = static_cast<int>(names.size());
  Eigen::MatrixXd correlation(n, n);
  bool complete = matrix.IsArray() && static_cast<int>(matrix.Size()) == n;
  for (int r = 0; complete && r < n; ++r) {
    std::vector<double> row;
    complete = matrix.Element(r).ReadNumberArray(n, &row).ok();
    for (int c = 0; complete && c < n; ++c) correlation(r, c) = row[c];
  }
  if (!complete) {
    input->notes.push_back("result.json \"correlation\" is not a " + std::to_string(n) + " x " +
                           std::to_string(n) + " matrix: no correlation figure");
    return;
  }
  input->estimated_names = names;
  input->correlation = correlation;
}

// evaluation.json of `robocal evaluate`: models.nominal / models.calibrated.
Status ReadEvaluation(const std::string& evaluation_file, ReportInput* input) {
  StatusOr<nlohmann::json> document = internal::ParseJsonFile(evaluation_file);
  ROBOCAL_RETURN_IF_ERROR(document.status());
  const JsonNode root = JsonNode::Root(*document, evaluation_file);
  const JsonNode models = root.Field("models");
  if (!models.IsObject()) {
    return Status::Error(evaluation_file + ": \"models\": expected an object with \"nominal\" "
                         "and \"calibrated\"");
  }
  for (const char* model : {"nominal", "calibrated"}) {
    const JsonNode entry = models.Field(model);
    EvaluationRow row;
    row.model = model;
    // Cameras: E_RMS_px; 3D sensors: E_RMS_m (shown in mm).
    std::optional<double> rms = NumberField(entry, {"E_RMS_px"});
    if (const std::optional<double> rms_m = NumberField(entry, {"E_RMS_m"}); !rms && rms_m) {
      rms = *rms_m * 1e3;
      row.E_RMS_unit = "mm";
    }
    const std::optional<double> translation = NumberField(entry, {"E_T_m"});
    const std::optional<double> rotation = NumberField(entry, {"E_R_rad"});
    if (!rms || !translation || !rotation) {
      return Status::Error(evaluation_file + ": \"models." + model +
                           "\": expected numbers E_RMS_px (or E_RMS_m), E_T_m, E_R_rad");
    }
    row.E_RMS = *rms;
    row.E_T_m = *translation;
    row.E_R_rad = *rotation;
    row.poses = IntField(entry, {"poses_evaluated"}).value_or(0);
    input->evaluation.push_back(row);
  }
  input->evaluation_file = evaluation_file;
  return Status::Ok();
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
    capture.index = static_cast<int>(k);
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
    if (row.name.rfind("joint", 0) == 0) (void)SetNamedValue(row.name, row.value, &state);
  }
  if (!input->state) input->state = state;
  std::vector<CaptureScene> captures;
  int index = 0;
  for (size_t l = 0; l < dataset.stations.size(); ++l) {
    for (const Capture& capture : dataset.stations[l].captures) {
      const int capture_index = index++;
      Rigid3d T_b_t;
      const bool joints_known =
          capture.joints && static_cast<int>(capture.joints->size()) == state.robot.NumJoints();
      if (capture.T_b_t) {
        T_b_t = *capture.T_b_t;
      } else if (joints_known) {
        T_b_t = state.T_b_t(*capture.joints);
      } else {
        continue;
      }
      CaptureScene scene;
      scene.index = capture_index;
      scene.station = static_cast<int>(l);
      scene.T_b_s = T_b_t * input->T_s_t->Inverse();
      if (joints_known) scene.joints = *capture.joints;
      captures.push_back(scene);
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

// A dataset of a registered sensor kind: that kind's figures.
void AddKindFigures(const SensorKindEntry& kind, const std::string& dataset_file, ReportInput* input) {
  input->sensor_kind = kind.name;
  if (!kind.report) {
    input->notes.push_back(dataset_file + " is a " + kind.name + " dataset, whose kind has no figures of its own");
    return;
  }
  StatusOr<KindReport> report = kind.report(input->result_file, dataset_file);
  if (!report.ok()) {
    input->notes.push_back(kind.name + " figures not rendered: " + report.message());
    return;
  }
  for (KindReportFigure& figure : report->figures) {
    input->kind_figures.push_back({figure.file, figure.title, figure.caption, std::move(figure.content)});
  }
  if (!input->state || !input->T_s_t) {
    input->notes.push_back("no estimated state or hand_eye.* in the result: the robot is not drawn");
    return;
  }
  for (size_t j = 0; j < report->captures.size(); ++j) {
    const KindReportCapture& capture = report->captures[j];
    if (static_cast<int>(capture.joints.size()) != input->state->robot.NumJoints()) continue;
    CaptureScene scene;
    scene.index = static_cast<int>(j);
    scene.station = capture.station;
    scene.T_b_s = input->state->T_b_t(capture.joints) * input->T_s_t->Inverse();
    scene.joints = capture.joints;
    input->captures.push_back(scene);
  }
}

void AddDataset(const std::string& dataset_file, ReportInput* input) {
  if (const SensorKindEntry* kind = FindSensorKindOfDataset(dataset_file)) {
    AddKindFigures(*kind, dataset_file, input);
    return;
  }
  StatusOr<Dataset> dataset = LoadDataset(dataset_file);
  if (!dataset.ok()) {
    input->notes.push_back("dataset not used: " + dataset.message());
    return;
  }
  if (input->camera.width_px <= 0) {
    input->camera.width_px = dataset->sensor.image_width;
    input->camera.height_px = dataset->sensor.image_height;
  }
  AddCapturePoses(*dataset, input);
  if (IsCloudDataset(*dataset)) {
    AddScanScene(*dataset, input);  // a surface target: no plate, no image points
    return;
  }
  AddTargetGeometry(*dataset, input);
  AddObservedPositions(*dataset, input);
}

}  // namespace

StatusOr<ReportInput> LoadReportInput(const std::string& result_file,
                                      const std::string& dataset_file,
                                      const std::string& evaluation_file,
                                      bool look_beside_result) {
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
  (void)root.Field("sigma0_unit").ReadText(&input.sigma0_unit);
  input.rms_distance_m = NumberField(root, {"rms_distance_m"});
  ReadResiduals(root, &input);
  ReadDiagnostics(root, &input);
  ReadSceneFromResult(root, &input);
  if (root.Field("state").IsObject()) {
    StatusOr<SystemState> state = ReadResultState(result_file);
    if (state.ok()) {
      input.state = *state;
    } else {
      input.notes.push_back("robot not drawn from result.json \"state\": " + state.message());
    }
  }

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

  std::string evaluation_path = evaluation_file;
  if (evaluation_path.empty() && look_beside_result) {
    const fs::path beside_result = fs::path(result_file).parent_path() / "evaluation.json";
    std::error_code ec;
    if (fs::is_regular_file(beside_result, ec)) evaluation_path = beside_result.string();
  }
  if (!evaluation_path.empty()) {
    const Status read = ReadEvaluation(evaluation_path, &input);
    if (!read.ok() && !evaluation_file.empty()) return read;
    if (!read.ok()) input.notes.push_back("evaluation not shown: " + read.message());
  }
  return input;
}

}  // namespace robocal::report
