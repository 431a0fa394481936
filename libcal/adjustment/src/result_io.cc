#include "robocal/result_io.h"

#include <functional>
#include <array>
#include <charconv>
#include <cmath>
#include <limits>

#include <nlohmann/json.hpp>

#include "json_node.h"
#include "robocal/file_io.h"
#include "robocal/parameter_blocks.h"

namespace robocal {
namespace {

using internal::JsonNode;
using nlohmann::json;
// Written with the keys in the documented order (name first).
using ojson = nlohmann::ordered_json;

// null for NaN / infinity (JSON has neither).
ojson NumberOrNull(double value) { return std::isfinite(value) ? ojson(value) : ojson(nullptr); }

ojson MatrixJson(const Eigen::MatrixXd& m) {
  ojson rows = ojson::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    ojson row = ojson::array();
    for (Eigen::Index j = 0; j < m.cols(); ++j) row.push_back(m(i, j));
    rows.push_back(row);
  }
  return rows;
}

ojson StateJson(const SystemState& state) {
  ojson joints = ojson::array();
  for (const NominalJoint& joint : state.robot.joints) {
    joints.push_back({{"type", joint.type == JointType::kRevolute ? "revolute" : "prismatic"},
                      {"theta", joint.theta},
                      {"d", joint.d},
                      {"a", joint.a},
                      {"alpha", joint.alpha},
                      {"beta", joint.beta}});
  }
  ojson world_base = ojson::array();
  for (const Pose6d& pose : state.world_base) {
    world_base.push_back(std::vector<double>(pose.data(), pose.data() + kPoseSize));
  }
  ojson extensions = ojson::object();
  for (const auto& [kind, values] : state.extensions) extensions[kind] = values;
  return {{"robot", {{"name", state.robot.name}, {"joints", joints}}},
          {"offsets", state.offsets},
          {"hand_eye", std::vector<double>(state.hand_eye.data(), state.hand_eye.data() + kPoseSize)},
          {"world_base", world_base},
          {"sensor_plugin", state.sensor_plugin},
          {"distortion", state.distortion},
          {"intrinsic_names", state.intrinsic_names},
          {"intrinsic_units", state.intrinsic_units},
          {"intrinsics", state.intrinsics},
          {"extensions", extensions}};
}

Status ParseState(const JsonNode& node, SystemState* state) {
  if (!node.IsObject()) return node.Expected("an object");
  const JsonNode robot = node.Field("robot");
  if (!robot.IsObject()) return robot.Expected("an object");
  ROBOCAL_RETURN_IF_ERROR(robot.Field("name").ReadText(&state->robot.name));
  // An empty array: a hand-eye-only result (flange poses, no kinematics;
  // docs/interop.md "Results without a robot").
  const JsonNode joints = robot.Field("joints");
  if (!joints.IsArray() || joints.Size() > static_cast<size_t>(kMaxJoints)) {
    return joints.Expected("an array of 0.." + std::to_string(kMaxJoints) +
                           " joints (0: a hand-eye-only result)");
  }
  state->robot.joints.clear();
  for (size_t i = 0; i < joints.Size(); ++i) {
    const JsonNode item = joints.Element(i);
    if (!item.IsObject()) return item.Expected("an object");
    NominalJoint joint;
    std::string type;
    ROBOCAL_RETURN_IF_ERROR(item.Field("type").ReadText(&type));
    if (type != "revolute" && type != "prismatic") {
      return item.Field("type").Expected("\"revolute\" or \"prismatic\"");
    }
    joint.type = type == "revolute" ? JointType::kRevolute : JointType::kPrismatic;
    ROBOCAL_RETURN_IF_ERROR(item.Field("theta").ReadNumber(&joint.theta));
    ROBOCAL_RETURN_IF_ERROR(item.Field("d").ReadNumber(&joint.d));
    ROBOCAL_RETURN_IF_ERROR(item.Field("a").ReadNumber(&joint.a));
    ROBOCAL_RETURN_IF_ERROR(item.Field("alpha").ReadNumber(&joint.alpha));
    ROBOCAL_RETURN_IF_ERROR(item.Field("beta").ReadNumber(&joint.beta));
    state->robot.joints.push_back(joint);
  }
  ROBOCAL_RETURN_IF_ERROR(node.Field("offsets").ReadNumberArray(
      kParametersPerJoint * state->robot.NumJoints(), &state->offsets));
  std::vector<double> pose;
  ROBOCAL_RETURN_IF_ERROR(node.Field("hand_eye").ReadNumberArray(kPoseSize, &pose));
  state->hand_eye = Eigen::Map<const Pose6d>(pose.data());
  const JsonNode world_base = node.Field("world_base");
  if (!world_base.IsArray() || world_base.Size() == 0) {
    return world_base.Expected("an array of poses (6 numbers each)");
  }
  state->world_base.clear();
  for (size_t l = 0; l < world_base.Size(); ++l) {
    ROBOCAL_RETURN_IF_ERROR(world_base.Element(l).ReadNumberArray(kPoseSize, &pose));
    state->world_base.push_back(Eigen::Map<const Pose6d>(pose.data()));
  }
  ROBOCAL_RETURN_IF_ERROR(node.Field("sensor_plugin").ReadText(&state->sensor_plugin));
  ROBOCAL_RETURN_IF_ERROR(node.Field("distortion").ReadText(&state->distortion));
  ROBOCAL_RETURN_IF_ERROR(node.Field("intrinsic_names").ReadTextList(&state->intrinsic_names));
  ROBOCAL_RETURN_IF_ERROR(node.Field("intrinsic_units").ReadTextList(&state->intrinsic_units));
  ROBOCAL_RETURN_IF_ERROR(node.Field("intrinsics").ReadNumberArray(
      static_cast<int>(state->intrinsic_names.size()), &state->intrinsics));
  if (state->intrinsic_units.size() != state->intrinsic_names.size()) {
    return node.Field("intrinsic_units")
        .Expected(std::to_string(state->intrinsic_names.size()) + " units");
  }
  // Model extensions (parameter_blocks.h); optional, absent in older files.
  state->extensions.clear();
  const JsonNode extensions = node.Field("extensions");
  if (extensions.Exists()) {
    if (!extensions.IsObject()) {
      return extensions.Expected("an object of number arrays by extension name");
    }
    for (const auto& item : extensions.Value().items()) {
      const std::string& kind = item.key();
      const auto* extension =
          dynamic_cast<const ExtensionBlockKind*>(ParameterBlockRegistry::Global().Find(kind));
      if (extension == nullptr) return extensions.Field(kind).Expected("a known model extension");
      const int size = static_cast<int>(extension->Layout(*state).size());
      ROBOCAL_RETURN_IF_ERROR(
          extensions.Field(kind).ReadNumberArray(size, &state->extensions[kind]));
    }
  }
  return Status::Ok();
}

// An integer count stored as a JSON number (truncated like static_cast).
Status ReadCount(const JsonNode& node, int* out) {
  double number = 0.0;
  ROBOCAL_RETURN_IF_ERROR(node.ReadNumber(&number));
  *out = static_cast<int>(number);
  return Status::Ok();
}

Status ReadMatrix(const JsonNode& node, int size, Eigen::MatrixXd* m) {
  std::vector<std::vector<double>> rows;
  ROBOCAL_RETURN_IF_ERROR(node.ReadSquareMatrix(size, &rows));
  m->resize(size, size);
  for (int i = 0; i < size; ++i) {
    for (int j = 0; j < size; ++j) (*m)(i, j) = rows[i][j];
  }
  return Status::Ok();
}

StatusOr<json> ParseResultFile(const std::string& path) {
  StatusOr<std::string> text = ReadTextFile(path);
  if (!text.ok()) return text.status();
  json root = json::parse(*text, nullptr, /*allow_exceptions=*/false);
  if (root.is_discarded()) return Status::Error(path + ": not valid JSON");
  if (!root.is_object() || root.value("format", "") != kResultFormatName) {
    return Status::Error(path + ": format: expected \"" + std::string(kResultFormatName) + "\"");
  }
  if (root.value("version", 0) != kResultFormatVersion) {
    return Status::Error(path + ": version: expected " + std::to_string(kResultFormatVersion));
  }
  return root;
}

// A number as JSON text, the shortest that reads back to the same double;
// null for NaN and infinities (as nlohmann's dump writes them).
void AppendNumber(double value, std::string* text) {
  if (!std::isfinite(value)) {
    *text += "null";
    return;
  }
  char buffer[32];
  const std::to_chars_result written = std::to_chars(buffer, buffer + sizeof(buffer), value);
  text->append(buffer, written.ptr);
}

// One field of a table row: a number, or an array of three.
struct TableCell {
  TableCell(const char* name, double value) : name(name), values{value, 0.0, 0.0}, size(1) {}
  TableCell(const char* name, int value) : TableCell(name, static_cast<double>(value)) {}
  TableCell(const char* name, const Eigen::Vector3d& v) : name(name), values{v.x(), v.y(), v.z()},
                                                          size(3) {}
  const char* name;  // a JSON-safe literal
  std::array<double, 3> values;
  int size;
};
using TableRow = std::vector<TableCell>;

// Appends `,\n "key": [rows]` to the text of an object whose closing brace is
// cut off, one row per line as `{"name":value,"name":[x,y,z],...}`.
void AppendTable(const std::string& key, size_t num_rows, std::string* text,
                 const std::function<TableRow(size_t)>& row) {
  *text += ",\n \"" + key + "\": [";
  for (size_t i = 0; i < num_rows; ++i) {
    *text += i == 0 ? "\n  {" : ",\n  {";
    bool first = true;
    for (const TableCell& cell : row(i)) {
      if (!first) *text += ',';
      first = false;
      *text += '"';
      *text += cell.name;
      *text += "\":";
      if (cell.size > 1) *text += '[';
      for (int k = 0; k < cell.size; ++k) {
        if (k > 0) *text += ',';
        AppendNumber(cell.values[static_cast<size_t>(k)], text);
      }
      if (cell.size > 1) *text += ']';
    }
    *text += '}';
  }
  *text += num_rows == 0 ? "]" : "\n ]";
}

}  // namespace

std::string CalibrationResultJson(const CalibrationResult& result, const std::string& dataset_path) {
  ojson parameters = ojson::array();
  for (const ParameterEstimate& p : result.parameters) {
    parameters.push_back({{"name", p.name},
                          {"value", p.value},
                          {"std", p.std},
                          {"unit", p.unit},
                          {"estimated", p.estimated},
                          {"T", NumberOrNull(p.T)},
                          {"p_value", NumberOrNull(p.p_value)},
                          {"significant", p.significant},
                          {"highly_significant", p.highly_significant}});
  }
  ojson rejected_points = ojson::array();
  for (const RejectedPoint& point : result.rejected_points) {
    rejected_points.push_back({{"capture", point.capture},
                               {"label", point.capture_label},
                               {"point_id", point.point_id},
                               {"T", NumberOrNull(point.T)},
                               {"critical", point.critical},
                               {"dx_px", point.dx_px},
                               {"dy_px", point.dy_px}});
  }
  ojson rejected_captures = ojson::array();
  for (const RejectedCapture& capture : result.rejected_captures) {
    rejected_captures.push_back(
        {{"capture", capture.capture}, {"label", capture.label}, {"reason", capture.reason}});
  }
  ojson undetermined = ojson::array();
  for (const UndeterminedParameter& parameter : result.undetermined) {
    undetermined.push_back({{"name", parameter.name},
                            {"value", parameter.value},
                            {"std", parameter.std},
                            {"T", parameter.T},
                            {"variance_inflation", parameter.variance_inflation}});
  }
  ojson root = {
      {"format", kResultFormatName},
      {"version", kResultFormatVersion},
      {"dataset", dataset_path},
      {"dataset_fingerprint", result.dataset_fingerprint},
      {"converged", result.converged},
      {"iterations", result.iterations},
      {"last_step_in_sigma", result.last_step_in_sigma},
      {"sigma0", result.sigma0},
      {"redundancy", result.redundancy},
      {"num_observations", result.num_observations},
      {"num_unknowns", result.num_unknowns},
      {"rms_px", result.rms_px},
      {"smallest_relative_eigenvalue", result.smallest_relative_eigenvalue},
      {"linear_solver", result.linear_solver},
      {"solver_message", result.solver_message},
      {"F_threshold",
       {{"alpha_0.01", result.F_threshold_alpha_01}, {"alpha_0.001", result.F_threshold_alpha_001}}},
      {"timings",
       {{"jacobian_s", result.timings.jacobian_s},
        {"solve_s", result.timings.solve_s},
        {"covariance_s", result.timings.covariance_s},
        {"total_s", result.timings.total_s}}},
      {"parameters", parameters},
      {"estimated_names", result.estimated_names},
      {"covariance", MatrixJson(result.covariance)},
      {"correlation", MatrixJson(result.correlation)},
      {"rejected_points", rejected_points},
      {"rejected_captures", rejected_captures},
      {"undetermined_parameters", undetermined},
      {"notes", result.notes},
      {"state", StateJson(result.state)}};
  root["functional_model"] = result.functional_model;
  if (result.functional_model == "gauss_helmert") {
    // Scans: sigma0 and the conditions in metres.
    root["sigma0_unit"] = "m";
    root["rms_distance_m"] = result.rms_distance_m;
    root["correspondence_changes"] = result.correspondence_changes;
    root["outer_iterations"] = result.outer_iterations;
  }
  // The residual tables last, one compact row per line, appended as text: a
  // DOM of a million small objects would take a gigabyte (issue 25 item 6).
  std::string text = root.dump(1);
  ROBOCAL_CHECK(text.size() >= 2 && text.back() == '}', "a JSON object");
  text.resize(text.size() - 2);  // "\n}"
  AppendTable("residuals", result.residuals.size(), &text, [&result](size_t i) {
    const ObservationResidual& r = result.residuals[i];
    return TableRow{{"capture", r.capture},   {"station", r.station}, {"point_id", r.point_id},
                    {"dx_px", r.dx_px},       {"dy_px", r.dy_px}};
  });
  if (result.functional_model == "gauss_helmert") {
    // Scans: d and v per point (eqs. 28, 38-39).
    AppendTable("scan_residuals", result.scan_residuals.size(), &text, [&result](size_t i) {
      const ScanPointResidual& r = result.scan_residuals[i];
      return TableRow{{"scan", r.scan},
                      {"station", r.station},
                      {"point", r.point},
                      {"face", r.face},
                      {"distance_m", r.distance_m},
                      {"correction_m", r.correction_m}};
    });
  }
  text += "\n}\n";
  return text;
}

Status WriteCalibrationResult(const CalibrationResult& result, const std::string& dataset_path,
                              const std::string& path) {
  // The folder of `path` is created if needed (docs/cli.md: -o out/result.json
  // on a fresh folder); CheckOutputPath has checked before the work that it can be.
  return WriteFileAtomically(path, CalibrationResultJson(result, dataset_path),
                             MissingFolder::kCreate);
}

StatusOr<SystemState> ReadResultState(const std::string& path) {
  StatusOr<json> root = ParseResultFile(path);
  if (!root.ok()) return root.status();
  SystemState state;
  ROBOCAL_RETURN_IF_ERROR(ParseState(JsonNode::Root(*root, path).Field("state"), &state));
  return state;
}

StatusOr<CalibrationResult> ReadCalibrationResult(const std::string& path) {
  StatusOr<json> parsed = ParseResultFile(path);
  if (!parsed.ok()) return parsed.status();
  const JsonNode root = JsonNode::Root(*parsed, path);
  CalibrationResult result;
  ROBOCAL_RETURN_IF_ERROR(ParseState(root.Field("state"), &result.state));

  ROBOCAL_RETURN_IF_ERROR(root.Field("converged").ReadBool(&result.converged));
  ROBOCAL_RETURN_IF_ERROR(ReadCount(root.Field("iterations"), &result.iterations));
  ROBOCAL_RETURN_IF_ERROR(root.Field("sigma0").ReadNumber(&result.sigma0));
  ROBOCAL_RETURN_IF_ERROR(ReadCount(root.Field("redundancy"), &result.redundancy));
  ROBOCAL_RETURN_IF_ERROR(ReadCount(root.Field("num_observations"), &result.num_observations));
  ROBOCAL_RETURN_IF_ERROR(ReadCount(root.Field("num_unknowns"), &result.num_unknowns));
  ROBOCAL_RETURN_IF_ERROR(root.Field("rms_px").ReadNumber(&result.rms_px));
  ROBOCAL_RETURN_IF_ERROR(
      root.Field("smallest_relative_eigenvalue").ReadNumber(&result.smallest_relative_eigenvalue));
  ROBOCAL_RETURN_IF_ERROR(root.Field("linear_solver").ReadText(&result.linear_solver));
  ROBOCAL_RETURN_IF_ERROR(root.Field("solver_message").ReadText(&result.solver_message));
  const JsonNode thresholds = root.Field("F_threshold");
  if (!thresholds.IsObject()) return thresholds.Expected("an object");
  ROBOCAL_RETURN_IF_ERROR(thresholds.Field("alpha_0.01").ReadNumber(&result.F_threshold_alpha_01));
  ROBOCAL_RETURN_IF_ERROR(thresholds.Field("alpha_0.001").ReadNumber(&result.F_threshold_alpha_001));
  const JsonNode timings = root.Field("timings");
  if (!timings.IsObject()) return timings.Expected("an object");
  ROBOCAL_RETURN_IF_ERROR(timings.Field("jacobian_s").ReadNumber(&result.timings.jacobian_s));
  ROBOCAL_RETURN_IF_ERROR(timings.Field("solve_s").ReadNumber(&result.timings.solve_s));
  ROBOCAL_RETURN_IF_ERROR(timings.Field("covariance_s").ReadNumber(&result.timings.covariance_s));
  ROBOCAL_RETURN_IF_ERROR(timings.Field("total_s").ReadNumber(&result.timings.total_s));

  const auto read_parameter = [&result](const JsonNode& item) {
    ParameterEstimate p;
    ROBOCAL_RETURN_IF_ERROR(item.Field("name").ReadText(&p.name));
    ROBOCAL_RETURN_IF_ERROR(item.Field("value").ReadNumber(&p.value));
    ROBOCAL_RETURN_IF_ERROR(item.Field("std").ReadNumber(&p.std));
    ROBOCAL_RETURN_IF_ERROR(item.Field("unit").ReadText(&p.unit));
    ROBOCAL_RETURN_IF_ERROR(item.Field("estimated").ReadBool(&p.estimated));
    // null T: infinite for an estimated parameter (sigma = 0), NaN otherwise.
    const double null_T = p.estimated ? std::numeric_limits<double>::infinity()
                                      : std::numeric_limits<double>::quiet_NaN();
    ROBOCAL_RETURN_IF_ERROR(item.Field("T").ReadNumberOrNull(null_T, &p.T));
    ROBOCAL_RETURN_IF_ERROR(item.Field("p_value").ReadNumberOrNull(
        std::numeric_limits<double>::quiet_NaN(), &p.p_value));
    p.significant = item.Value().value("significant", false);
    p.highly_significant = item.Value().value("highly_significant", false);
    result.parameters.push_back(p);
    return Status::Ok();
  };
  ROBOCAL_RETURN_IF_ERROR(root.Field("parameters").ReadObjectArray(
      "an array of {name, value, std, unit, estimated, T}", "an object", read_parameter));
  ROBOCAL_RETURN_IF_ERROR(root.Field("estimated_names").ReadTextList(&result.estimated_names));
  const int n = static_cast<int>(result.estimated_names.size());
  ROBOCAL_RETURN_IF_ERROR(ReadMatrix(root.Field("covariance"), n, &result.covariance));
  ROBOCAL_RETURN_IF_ERROR(ReadMatrix(root.Field("correlation"), n, &result.correlation));
  const auto read_residual = [&result](const JsonNode& item) {
    ObservationResidual r;
    ROBOCAL_RETURN_IF_ERROR(ReadCount(item.Field("capture"), &r.capture));
    ROBOCAL_RETURN_IF_ERROR(ReadCount(item.Field("station"), &r.station));
    ROBOCAL_RETURN_IF_ERROR(ReadCount(item.Field("point_id"), &r.point_id));
    ROBOCAL_RETURN_IF_ERROR(item.Field("dx_px").ReadNumber(&r.dx_px));
    ROBOCAL_RETURN_IF_ERROR(item.Field("dy_px").ReadNumber(&r.dy_px));
    result.residuals.push_back(r);
    return Status::Ok();
  };
  ROBOCAL_RETURN_IF_ERROR(
      root.Field("residuals").ReadObjectArray("an array", "an object", read_residual));
  if (root.Has("notes")) ROBOCAL_RETURN_IF_ERROR(root.Field("notes").ReadTextList(&result.notes));
  if (root.Has("dataset_fingerprint")) {
    ROBOCAL_RETURN_IF_ERROR(root.Field("dataset_fingerprint").ReadText(&result.dataset_fingerprint));
  }
  // Convergence in sigma units (optional: results written before it).
  if (root.Has("last_step_in_sigma")) {
    ROBOCAL_RETURN_IF_ERROR(root.Field("last_step_in_sigma").ReadNumber(&result.last_step_in_sigma));
  }
  const auto read_undetermined = [&result](const JsonNode& item) {
    UndeterminedParameter parameter;
    ROBOCAL_RETURN_IF_ERROR(item.Field("name").ReadText(&parameter.name));
    ROBOCAL_RETURN_IF_ERROR(item.Field("value").ReadNumber(&parameter.value));
    ROBOCAL_RETURN_IF_ERROR(item.Field("std").ReadNumber(&parameter.std));
    ROBOCAL_RETURN_IF_ERROR(item.Field("T").ReadNumber(&parameter.T));
    ROBOCAL_RETURN_IF_ERROR(
        item.Field("variance_inflation").ReadNumber(&parameter.variance_inflation));
    result.undetermined.push_back(parameter);
    return Status::Ok();
  };
  if (root.Has("undetermined_parameters")) {
    ROBOCAL_RETURN_IF_ERROR(root.Field("undetermined_parameters")
                                .ReadObjectArray("an array", "an object", read_undetermined));
  }
  // Gross errors (optional: results written before they were detected).
  const auto read_rejected_point = [&result](const JsonNode& item) {
    RejectedPoint point;
    ROBOCAL_RETURN_IF_ERROR(ReadCount(item.Field("capture"), &point.capture));
    ROBOCAL_RETURN_IF_ERROR(item.Field("label").ReadText(&point.capture_label));
    ROBOCAL_RETURN_IF_ERROR(ReadCount(item.Field("point_id"), &point.point_id));
    ROBOCAL_RETURN_IF_ERROR(item.Field("T").ReadNumberOrNull(
        std::numeric_limits<double>::infinity(), &point.T));
    ROBOCAL_RETURN_IF_ERROR(item.Field("critical").ReadNumber(&point.critical));
    ROBOCAL_RETURN_IF_ERROR(item.Field("dx_px").ReadNumber(&point.dx_px));
    ROBOCAL_RETURN_IF_ERROR(item.Field("dy_px").ReadNumber(&point.dy_px));
    result.rejected_points.push_back(point);
    return Status::Ok();
  };
  if (root.Has("rejected_points")) {
    ROBOCAL_RETURN_IF_ERROR(root.Field("rejected_points")
                                .ReadObjectArray("an array", "an object", read_rejected_point));
  }
  const auto read_rejected_capture = [&result](const JsonNode& item) {
    RejectedCapture capture;
    ROBOCAL_RETURN_IF_ERROR(ReadCount(item.Field("capture"), &capture.capture));
    ROBOCAL_RETURN_IF_ERROR(item.Field("label").ReadText(&capture.label));
    ROBOCAL_RETURN_IF_ERROR(item.Field("reason").ReadText(&capture.reason));
    result.rejected_captures.push_back(capture);
    return Status::Ok();
  };
  if (root.Has("rejected_captures")) {
    ROBOCAL_RETURN_IF_ERROR(root.Field("rejected_captures")
                                .ReadObjectArray("an array", "an object", read_rejected_capture));
  }
  if (root.Has("functional_model")) {
    ROBOCAL_RETURN_IF_ERROR(root.Field("functional_model")
                                .ReadChoice({"gauss_markov", "gauss_helmert"},
                                            &result.functional_model));
  }
  if (result.functional_model == "gauss_helmert") {
    ROBOCAL_RETURN_IF_ERROR(root.Field("rms_distance_m").ReadNumber(&result.rms_distance_m));
    ROBOCAL_RETURN_IF_ERROR(ReadCount(root.Field("outer_iterations"), &result.outer_iterations));
    const JsonNode changes = root.Field("correspondence_changes");
    if (!changes.Value().is_array()) return changes.Expected("an array of counts");
    for (const auto& count : changes.Value()) {
      if (!count.is_number_integer() || count.get<long long>() < 0) {
        return changes.Expected("an array of counts (non-negative integers)");
      }
      result.correspondence_changes.push_back(count.get<int>());
    }
    const auto read_scan_residual = [&result](const JsonNode& item) {
      ScanPointResidual r;
      ROBOCAL_RETURN_IF_ERROR(ReadCount(item.Field("scan"), &r.scan));
      ROBOCAL_RETURN_IF_ERROR(ReadCount(item.Field("station"), &r.station));
      ROBOCAL_RETURN_IF_ERROR(ReadCount(item.Field("point"), &r.point));
      ROBOCAL_RETURN_IF_ERROR(ReadCount(item.Field("face"), &r.face));
      ROBOCAL_RETURN_IF_ERROR(item.Field("distance_m").ReadNumber(&r.distance_m));
      std::vector<double> v;
      ROBOCAL_RETURN_IF_ERROR(item.Field("correction_m").ReadNumberArray(3, &v));
      r.correction_m = Eigen::Vector3d(v[0], v[1], v[2]);
      result.scan_residuals.push_back(r);
      return Status::Ok();
    };
    ROBOCAL_RETURN_IF_ERROR(root.Field("scan_residuals")
                                .ReadObjectArray("an array", "an object", read_scan_residual));
  }
  return result;
}

}  // namespace robocal
