#include "robocal/system_state.h"

#include <cstdlib>

#include "robocal/kinematics.h"

namespace robocal {
namespace {

// Same order as JointParameter (robot_model.h) and PoseIndex (rigid3.h).
const char* const kJointNames[kParametersPerJoint] = {"theta", "d", "a", "alpha", "beta"};
const char* const kPoseNames[kPoseSize] = {"tx", "ty", "tz", "alpha", "beta", "gamma"};

const char* JointUnit(int parameter) {
  return (parameter == kJointD || parameter == kJointA) ? "m" : "rad";
}
const char* PoseUnit(int index) { return index < kPoseAlpha ? "m" : "rad"; }

int IndexIn(const char* const* names, int count, const std::string& name) {
  for (int k = 0; k < count; ++k) {
    if (name == names[k]) return k;
  }
  return -1;
}

// Parses a non-negative decimal integer that fills `text` completely.
bool ParseIndex(const std::string& text, int* value) {
  if (text.empty() || text.size() > 6) return false;
  for (char ch : text) {
    if (ch < '0' || ch > '9') return false;
  }
  *value = std::atoi(text.c_str());
  return true;
}

void EnsureOffsets(SystemState* state) {
  const size_t size = static_cast<size_t>(kParametersPerJoint * state->robot.NumJoints());
  if (state->offsets.empty()) state->offsets.assign(size, 0.0);
}

// A parsed parameter name: which block it lives in and where.
struct ParameterAddress {
  enum Block { kJoint, kHandEye, kWorldBase, kCamera } block = kJoint;
  int index = 0;      // joint (0-based), station, or intrinsic index
  int component = 0;  // joint parameter or pose index
};

bool ParseName(const std::string& name, const SystemState& state, ParameterAddress* address) {
  const size_t dot = name.find('.');
  if (dot == std::string::npos) return false;
  const std::string head = name.substr(0, dot);
  const std::string tail = name.substr(dot + 1);
  if (head == "hand_eye") {
    address->block = ParameterAddress::kHandEye;
    address->component = IndexIn(kPoseNames, kPoseSize, tail);
    return address->component >= 0;
  }
  if (head == "camera") {
    address->block = ParameterAddress::kCamera;
    for (size_t k = 0; k < state.intrinsic_names.size(); ++k) {
      if (state.intrinsic_names[k] == tail) {
        address->index = static_cast<int>(k);
        return k < state.intrinsics.size();
      }
    }
    return false;
  }
  if (head.rfind("joint", 0) == 0) {
    int joint = 0;
    if (!ParseIndex(head.substr(5), &joint)) return false;
    if (joint < 1 || joint > state.robot.NumJoints()) return false;
    address->block = ParameterAddress::kJoint;
    address->index = joint - 1;
    address->component = IndexIn(kJointNames, kParametersPerJoint, tail);
    return address->component >= 0;
  }
  const std::string prefix = "world_base[";
  if (head.rfind(prefix, 0) == 0 && head.back() == ']') {
    int station = 0;
    if (!ParseIndex(head.substr(prefix.size(), head.size() - prefix.size() - 1), &station)) {
      return false;
    }
    if (station >= static_cast<int>(state.world_base.size())) return false;
    address->block = ParameterAddress::kWorldBase;
    address->index = station;
    address->component = IndexIn(kPoseNames, kPoseSize, tail);
    return address->component >= 0;
  }
  return false;
}

}  // namespace

Rigid3d SystemState::T_b_t(const std::vector<double>& joints) const {
  ROBOCAL_CHECK(static_cast<int>(joints.size()) == robot.NumJoints(),
                "expected " << robot.NumJoints() << " joint readings, got " << joints.size());
  if (offsets.empty()) {
    const std::vector<double> zero(static_cast<size_t>(kParametersPerJoint * robot.NumJoints()),
                                   0.0);
    return ForwardKinematics<double>(robot, joints.data(), zero.data());
  }
  ROBOCAL_CHECK(static_cast<int>(offsets.size()) == kParametersPerJoint * robot.NumJoints(),
                "offsets has " << offsets.size() << " entries");
  return ForwardKinematics<double>(robot, joints.data(), offsets.data());
}

std::vector<NamedValue> FlattenState(const SystemState& state) {
  std::vector<NamedValue> values;
  const int num_joints = state.robot.NumJoints();
  ROBOCAL_CHECK(state.offsets.empty() ||
                    static_cast<int>(state.offsets.size()) == kParametersPerJoint * num_joints,
                "offsets has " << state.offsets.size() << " entries for " << num_joints
                               << " joints");
  for (int i = 0; i < num_joints; ++i) {
    for (int k = 0; k < kParametersPerJoint; ++k) {
      const double value =
          state.offsets.empty() ? 0.0 : state.offsets[kParametersPerJoint * i + k];
      values.push_back({"joint" + std::to_string(i + 1) + "." + kJointNames[k], value,
                        JointUnit(k)});
    }
  }
  for (int k = 0; k < kPoseSize; ++k) {
    values.push_back({std::string("hand_eye.") + kPoseNames[k], state.hand_eye(k), PoseUnit(k)});
  }
  for (size_t l = 0; l < state.world_base.size(); ++l) {
    for (int k = 0; k < kPoseSize; ++k) {
      values.push_back({"world_base[" + std::to_string(l) + "]." + kPoseNames[k],
                        state.world_base[l](k), PoseUnit(k)});
    }
  }
  ROBOCAL_CHECK(state.intrinsic_names.size() == state.intrinsics.size(),
                state.intrinsic_names.size() << " intrinsic names for " << state.intrinsics.size()
                                             << " values");
  for (size_t k = 0; k < state.intrinsics.size(); ++k) {
    const std::string unit = k < state.intrinsic_units.size() ? state.intrinsic_units[k] : "";
    values.push_back({"camera." + state.intrinsic_names[k], state.intrinsics[k], unit});
  }
  return values;
}

double* FindNamedValue(const std::string& name, SystemState* state) {
  ROBOCAL_CHECK(state != nullptr, "null state");
  ParameterAddress address;
  if (!ParseName(name, *state, &address)) return nullptr;
  switch (address.block) {
    case ParameterAddress::kJoint:
      EnsureOffsets(state);
      return &state->offsets[kParametersPerJoint * address.index + address.component];
    case ParameterAddress::kHandEye:
      return &state->hand_eye(address.component);
    case ParameterAddress::kWorldBase:
      return &state->world_base[address.index](address.component);
    case ParameterAddress::kCamera:
      return &state->intrinsics[address.index];
  }
  return nullptr;
}

Status SetNamedValue(const std::string& name, double value, SystemState* state) {
  double* slot = FindNamedValue(name, state);
  if (slot == nullptr) {
    return Status::Error("unknown parameter \"" + name +
                         "\" (expected joint<i>.theta|d|a|alpha|beta, hand_eye.<tx..gamma>, "
                         "world_base[<l>].<tx..gamma> or camera.<name> of this system)");
  }
  *slot = value;
  return Status::Ok();
}

StatusOr<double> GetNamedValue(const std::string& name, const SystemState& state) {
  SystemState copy = state;
  const double* slot = FindNamedValue(name, &copy);
  if (slot == nullptr) return Status::Error("unknown parameter \"" + name + "\"");
  return *slot;
}

std::string UnitOfParameter(const std::string& name, const SystemState& state) {
  ParameterAddress address;
  if (!ParseName(name, state, &address)) return "";
  switch (address.block) {
    case ParameterAddress::kJoint:
      return JointUnit(address.component);
    case ParameterAddress::kHandEye:
    case ParameterAddress::kWorldBase:
      return PoseUnit(address.component);
    case ParameterAddress::kCamera:
      return static_cast<size_t>(address.index) < state.intrinsic_units.size()
                 ? state.intrinsic_units[address.index]
                 : "";
  }
  return "";
}

void SetIntrinsicLayout(const SensorModel& sensor, SystemState* state) {
  ROBOCAL_CHECK(state != nullptr, "null state");
  state->sensor_plugin = sensor.Name();
  state->distortion = sensor.DistortionModel();
  state->intrinsic_names.clear();
  state->intrinsic_units.clear();
  for (const ParameterInfo& info : sensor.Parameters()) {
    state->intrinsic_names.push_back(info.name);
    state->intrinsic_units.push_back(info.unit);
  }
  state->intrinsics.resize(state->intrinsic_names.size(), 0.0);
}

}  // namespace robocal
