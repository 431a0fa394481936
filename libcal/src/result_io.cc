#include "robocal/result_io.h"

#include <cmath>
#include <limits>

#include <nlohmann/json.hpp>

#include "robocal/file_io.h"
#include "robocal/parameter_blocks.h"

namespace robocal {
namespace {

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

// Field access with messages "<file>: <path>: expected ...".
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  Status Error(const std::string& path, const std::string& expected) const {
    return Status::Error(file_ + ": " + path + ": expected " + expected);
  }
  const json* Find(const json& object, const std::string& key) const {
    const auto it = object.find(key);
    return it == object.end() ? nullptr : &*it;
  }
  Status Number(const json& object, const std::string& key, const std::string& path,
                double* value) const {
    const json* node = Find(object, key);
    if (node == nullptr || !node->is_number()) return Error(path + key, "a number");
    *value = node->get<double>();
    return Status::Ok();
  }
  // null -> `if_null`.
  Status NumberOrNull(const json& object, const std::string& key, const std::string& path,
                      double if_null, double* value) const {
    const json* node = Find(object, key);
    if (node != nullptr && node->is_null()) {
      *value = if_null;
      return Status::Ok();
    }
    return Number(object, key, path, value);
  }
  Status Numbers(const json& object, const std::string& key, const std::string& path, int size,
                 std::vector<double>* values) const {
    const json* node = Find(object, key);
    const std::string what =
        size < 0 ? "an array of numbers" : "an array of " + std::to_string(size) + " numbers";
    if (node == nullptr || !node->is_array()) return Error(path + key, what);
    if (size >= 0 && static_cast<int>(node->size()) != size) return Error(path + key, what);
    values->clear();
    for (const json& item : *node) {
      if (!item.is_number()) return Error(path + key, what);
      values->push_back(item.get<double>());
    }
    return Status::Ok();
  }
  Status Strings(const json& object, const std::string& key, const std::string& path,
                 std::vector<std::string>* values) const {
    const json* node = Find(object, key);
    if (node == nullptr || !node->is_array()) return Error(path + key, "an array of strings");
    values->clear();
    for (const json& item : *node) {
      if (!item.is_string()) return Error(path + key, "an array of strings");
      values->push_back(item.get<std::string>());
    }
    return Status::Ok();
  }
  Status String(const json& object, const std::string& key, const std::string& path,
                std::string* value) const {
    const json* node = Find(object, key);
    if (node == nullptr || !node->is_string()) return Error(path + key, "a string");
    *value = node->get<std::string>();
    return Status::Ok();
  }
  Status Matrix(const json& object, const std::string& key, const std::string& path, int size,
                Eigen::MatrixXd* m) const {
    const json* node = Find(object, key);
    const std::string what = std::to_string(size) + " x " + std::to_string(size) + " numbers";
    if (node == nullptr || !node->is_array() || static_cast<int>(node->size()) != size) {
      return Error(path + key, what);
    }
    m->resize(size, size);
    for (int i = 0; i < size; ++i) {
      const json& row = (*node)[i];
      if (!row.is_array() || static_cast<int>(row.size()) != size) return Error(path + key, what);
      for (int j = 0; j < size; ++j) {
        if (!row[j].is_number()) return Error(path + key, what);
        (*m)(i, j) = row[j].get<double>();
      }
    }
    return Status::Ok();
  }

 private:
  std::string file_;
};

Status ParseState(const Reader& reader, const json& node, SystemState* state) {
  if (!node.is_object()) return reader.Error("state", "an object");
  const json* robot = reader.Find(node, "robot");
  if (robot == nullptr || !robot->is_object()) return reader.Error("state.robot", "an object");
  ROBOCAL_RETURN_IF_ERROR(reader.String(*robot, "name", "state.robot.", &state->robot.name));
  const json* joints = reader.Find(*robot, "joints");
  if (joints == nullptr || !joints->is_array() || joints->empty() ||
      static_cast<int>(joints->size()) > kMaxJoints) {
    return reader.Error("state.robot.joints",
                        "an array of 1.." + std::to_string(kMaxJoints) + " joints");
  }
  state->robot.joints.clear();
  for (size_t i = 0; i < joints->size(); ++i) {
    const json& item = (*joints)[i];
    const std::string path = "state.robot.joints[" + std::to_string(i) + "].";
    if (!item.is_object()) return reader.Error(path, "an object");
    NominalJoint joint;
    std::string type;
    ROBOCAL_RETURN_IF_ERROR(reader.String(item, "type", path, &type));
    if (type != "revolute" && type != "prismatic") {
      return reader.Error(path + "type", "\"revolute\" or \"prismatic\"");
    }
    joint.type = type == "revolute" ? JointType::kRevolute : JointType::kPrismatic;
    ROBOCAL_RETURN_IF_ERROR(reader.Number(item, "theta", path, &joint.theta));
    ROBOCAL_RETURN_IF_ERROR(reader.Number(item, "d", path, &joint.d));
    ROBOCAL_RETURN_IF_ERROR(reader.Number(item, "a", path, &joint.a));
    ROBOCAL_RETURN_IF_ERROR(reader.Number(item, "alpha", path, &joint.alpha));
    ROBOCAL_RETURN_IF_ERROR(reader.Number(item, "beta", path, &joint.beta));
    state->robot.joints.push_back(joint);
  }
  ROBOCAL_RETURN_IF_ERROR(reader.Numbers(node, "offsets", "state.",
                                         kParametersPerJoint * state->robot.NumJoints(),
                                         &state->offsets));
  std::vector<double> pose;
  ROBOCAL_RETURN_IF_ERROR(reader.Numbers(node, "hand_eye", "state.", kPoseSize, &pose));
  state->hand_eye = Eigen::Map<const Pose6d>(pose.data());
  const json* world_base = reader.Find(node, "world_base");
  if (world_base == nullptr || !world_base->is_array() || world_base->empty()) {
    return reader.Error("state.world_base", "an array of poses (6 numbers each)");
  }
  state->world_base.clear();
  for (size_t l = 0; l < world_base->size(); ++l) {
    const json wrapper = {{"pose", (*world_base)[l]}};
    ROBOCAL_RETURN_IF_ERROR(reader.Numbers(wrapper, "pose",
                                           "state.world_base[" + std::to_string(l) + "]/",
                                           kPoseSize, &pose));
    state->world_base.push_back(Eigen::Map<const Pose6d>(pose.data()));
  }
  ROBOCAL_RETURN_IF_ERROR(reader.String(node, "sensor_plugin", "state.", &state->sensor_plugin));
  ROBOCAL_RETURN_IF_ERROR(reader.String(node, "distortion", "state.", &state->distortion));
  ROBOCAL_RETURN_IF_ERROR(
      reader.Strings(node, "intrinsic_names", "state.", &state->intrinsic_names));
  ROBOCAL_RETURN_IF_ERROR(
      reader.Strings(node, "intrinsic_units", "state.", &state->intrinsic_units));
  ROBOCAL_RETURN_IF_ERROR(reader.Numbers(node, "intrinsics", "state.",
                                         static_cast<int>(state->intrinsic_names.size()),
                                         &state->intrinsics));
  if (state->intrinsic_units.size() != state->intrinsic_names.size()) {
    return reader.Error("state.intrinsic_units",
                        std::to_string(state->intrinsic_names.size()) + " units");
  }
  // Model extensions (parameter_blocks.h); optional, absent in older files.
  state->extensions.clear();
  if (const json* extensions = reader.Find(node, "extensions")) {
    if (!extensions->is_object()) {
      return reader.Error("state.extensions", "an object of number arrays by extension name");
    }
    for (const auto& [kind, values] : extensions->items()) {
      const auto* extension =
          dynamic_cast<const ExtensionBlockKind*>(ParameterBlockRegistry::Global().Find(kind));
      if (extension == nullptr) {
        return reader.Error("state.extensions." + kind, "a known model extension");
      }
      const int size = static_cast<int>(extension->Layout(*state).size());
      ROBOCAL_RETURN_IF_ERROR(reader.Numbers(*extensions, kind, "state.extensions.", size,
                                             &state->extensions[kind]));
    }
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
  ojson residuals = ojson::array();
  for (const ObservationResidual& r : result.residuals) {
    residuals.push_back({{"capture", r.capture},
                         {"station", r.station},
                         {"point_id", r.point_id},
                         {"dx_px", r.dx_px},
                         {"dy_px", r.dy_px}});
  }
  ojson root = {
      {"format", kResultFormatName},
      {"version", kResultFormatVersion},
      {"dataset", dataset_path},
      {"converged", result.converged},
      {"iterations", result.iterations},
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
      {"residuals", residuals},
      {"notes", result.notes},
      {"state", StateJson(result.state)}};
  return root.dump(1) + "\n";
}

Status WriteCalibrationResult(const CalibrationResult& result, const std::string& dataset_path,
                              const std::string& path) {
  return WriteFileAtomically(path, CalibrationResultJson(result, dataset_path));
}

StatusOr<SystemState> ReadResultState(const std::string& path) {
  StatusOr<json> root = ParseResultFile(path);
  if (!root.ok()) return root.status();
  const Reader reader(path);
  const json* state_node = reader.Find(*root, "state");
  if (state_node == nullptr) return reader.Error("state", "an object");
  SystemState state;
  ROBOCAL_RETURN_IF_ERROR(ParseState(reader, *state_node, &state));
  return state;
}

StatusOr<CalibrationResult> ReadCalibrationResult(const std::string& path) {
  StatusOr<json> parsed = ParseResultFile(path);
  if (!parsed.ok()) return parsed.status();
  const json& root = *parsed;
  const Reader reader(path);
  CalibrationResult result;
  const json* state_node = reader.Find(root, "state");
  if (state_node == nullptr) return reader.Error("state", "an object");
  ROBOCAL_RETURN_IF_ERROR(ParseState(reader, *state_node, &result.state));

  double number = 0.0;
  const json* converged = reader.Find(root, "converged");
  if (converged == nullptr || !converged->is_boolean()) return reader.Error("converged", "true or false");
  result.converged = converged->get<bool>();
  ROBOCAL_RETURN_IF_ERROR(reader.Number(root, "iterations", "", &number));
  result.iterations = static_cast<int>(number);
  ROBOCAL_RETURN_IF_ERROR(reader.Number(root, "sigma0", "", &result.sigma0));
  ROBOCAL_RETURN_IF_ERROR(reader.Number(root, "redundancy", "", &number));
  result.redundancy = static_cast<int>(number);
  ROBOCAL_RETURN_IF_ERROR(reader.Number(root, "num_observations", "", &number));
  result.num_observations = static_cast<int>(number);
  ROBOCAL_RETURN_IF_ERROR(reader.Number(root, "num_unknowns", "", &number));
  result.num_unknowns = static_cast<int>(number);
  ROBOCAL_RETURN_IF_ERROR(reader.Number(root, "rms_px", "", &result.rms_px));
  ROBOCAL_RETURN_IF_ERROR(reader.Number(root, "smallest_relative_eigenvalue", "",
                                        &result.smallest_relative_eigenvalue));
  ROBOCAL_RETURN_IF_ERROR(reader.String(root, "linear_solver", "", &result.linear_solver));
  ROBOCAL_RETURN_IF_ERROR(reader.String(root, "solver_message", "", &result.solver_message));
  const json* thresholds = reader.Find(root, "F_threshold");
  if (thresholds == nullptr || !thresholds->is_object()) return reader.Error("F_threshold", "an object");
  ROBOCAL_RETURN_IF_ERROR(
      reader.Number(*thresholds, "alpha_0.01", "F_threshold.", &result.F_threshold_alpha_01));
  ROBOCAL_RETURN_IF_ERROR(
      reader.Number(*thresholds, "alpha_0.001", "F_threshold.", &result.F_threshold_alpha_001));
  const json* timings = reader.Find(root, "timings");
  if (timings == nullptr || !timings->is_object()) return reader.Error("timings", "an object");
  ROBOCAL_RETURN_IF_ERROR(reader.Number(*timings, "jacobian_s", "timings.", &result.timings.jacobian_s));
  ROBOCAL_RETURN_IF_ERROR(reader.Number(*timings, "solve_s", "timings.", &result.timings.solve_s));
  ROBOCAL_RETURN_IF_ERROR(
      reader.Number(*timings, "covariance_s", "timings.", &result.timings.covariance_s));
  ROBOCAL_RETURN_IF_ERROR(reader.Number(*timings, "total_s", "timings.", &result.timings.total_s));

  const json* parameters = reader.Find(root, "parameters");
  if (parameters == nullptr || !parameters->is_array()) {
    return reader.Error("parameters", "an array of {name, value, std, unit, estimated, T}");
  }
  for (size_t k = 0; k < parameters->size(); ++k) {
    const json& item = (*parameters)[k];
    const std::string path_k = "parameters[" + std::to_string(k) + "].";
    if (!item.is_object()) return reader.Error(path_k, "an object");
    ParameterEstimate p;
    ROBOCAL_RETURN_IF_ERROR(reader.String(item, "name", path_k, &p.name));
    ROBOCAL_RETURN_IF_ERROR(reader.Number(item, "value", path_k, &p.value));
    ROBOCAL_RETURN_IF_ERROR(reader.Number(item, "std", path_k, &p.std));
    ROBOCAL_RETURN_IF_ERROR(reader.String(item, "unit", path_k, &p.unit));
    const json* estimated = reader.Find(item, "estimated");
    if (estimated == nullptr || !estimated->is_boolean()) {
      return reader.Error(path_k + "estimated", "true or false");
    }
    p.estimated = estimated->get<bool>();
    // null T: infinite for an estimated parameter (sigma = 0), NaN otherwise.
    const double null_T = p.estimated ? std::numeric_limits<double>::infinity()
                                      : std::numeric_limits<double>::quiet_NaN();
    ROBOCAL_RETURN_IF_ERROR(reader.NumberOrNull(item, "T", path_k, null_T, &p.T));
    ROBOCAL_RETURN_IF_ERROR(reader.NumberOrNull(item, "p_value", path_k,
                                                std::numeric_limits<double>::quiet_NaN(),
                                                &p.p_value));
    p.significant = item.value("significant", false);
    p.highly_significant = item.value("highly_significant", false);
    result.parameters.push_back(p);
  }
  ROBOCAL_RETURN_IF_ERROR(reader.Strings(root, "estimated_names", "", &result.estimated_names));
  const int n = static_cast<int>(result.estimated_names.size());
  ROBOCAL_RETURN_IF_ERROR(reader.Matrix(root, "covariance", "", n, &result.covariance));
  ROBOCAL_RETURN_IF_ERROR(reader.Matrix(root, "correlation", "", n, &result.correlation));
  const json* residuals = reader.Find(root, "residuals");
  if (residuals == nullptr || !residuals->is_array()) return reader.Error("residuals", "an array");
  for (size_t k = 0; k < residuals->size(); ++k) {
    const json& item = (*residuals)[k];
    const std::string path_k = "residuals[" + std::to_string(k) + "].";
    if (!item.is_object()) return reader.Error(path_k, "an object");
    ObservationResidual r;
    double capture = 0, station = 0, point_id = 0;
    ROBOCAL_RETURN_IF_ERROR(reader.Number(item, "capture", path_k, &capture));
    ROBOCAL_RETURN_IF_ERROR(reader.Number(item, "station", path_k, &station));
    ROBOCAL_RETURN_IF_ERROR(reader.Number(item, "point_id", path_k, &point_id));
    ROBOCAL_RETURN_IF_ERROR(reader.Number(item, "dx_px", path_k, &r.dx_px));
    ROBOCAL_RETURN_IF_ERROR(reader.Number(item, "dy_px", path_k, &r.dy_px));
    r.capture = static_cast<int>(capture);
    r.station = static_cast<int>(station);
    r.point_id = static_cast<int>(point_id);
    result.residuals.push_back(r);
  }
  if (reader.Find(root, "notes") != nullptr) {
    ROBOCAL_RETURN_IF_ERROR(reader.Strings(root, "notes", "", &result.notes));
  }
  return result;
}

}  // namespace robocal
