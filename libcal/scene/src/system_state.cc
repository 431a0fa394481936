#include "robocal/system_state.h"

#include "robocal/kinematics.h"
#include "robocal/parameter_blocks.h"
#include "robocal/parameter_name.h"

namespace robocal {
namespace {

// Where a named scalar lives: its block and index, found through the kind
// that the name's grammar names (parameter_name.h).
struct NamedSlot {
  ParameterBlock block;
  int index = -1;
};

bool FindSlot(const std::string& name, SystemState* state, NamedSlot* slot) {
  ParameterName parsed;
  if (!ParseParameterName(name, &parsed)) return false;
  const ParameterBlockKind* kind = ParameterBlockRegistry::Global().Find(parsed.kind);
  if (kind == nullptr) return false;
  for (ParameterBlock& block : kind->Blocks(state)) {
    for (int k = 0; k < block.Size(); ++k) {
      if (block.names[static_cast<size_t>(k)] == name) {
        slot->block = std::move(block);
        slot->index = k;
        return true;
      }
    }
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
  SystemState copy = state;  // blocks point into the state; empty offsets read as zeros
  std::vector<NamedValue> values;
  for (const ParameterBlock& block : ParameterBlocksOf(&copy)) {
    for (int k = 0; k < block.Size(); ++k) {
      const size_t i = static_cast<size_t>(k);
      values.push_back({block.names[i], block.values[k], block.units[i]});
    }
  }
  return values;
}

double* FindNamedValue(const std::string& name, SystemState* state) {
  ROBOCAL_CHECK(state != nullptr, "null state");
  NamedSlot slot;
  if (!FindSlot(name, state, &slot)) return nullptr;
  return slot.block.values + slot.index;
}

Status SetNamedValue(const std::string& name, double value, SystemState* state) {
  double* slot = FindNamedValue(name, state);
  if (slot == nullptr) {
    return Status::Error("unknown parameter \"" + name + "\" (expected " +
                         DescribeParameterNames() + " of this system)");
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
  SystemState copy = state;
  NamedSlot slot;
  if (!FindSlot(name, &copy, &slot)) return "";
  return slot.block.units[static_cast<size_t>(slot.index)];
}

void SetIntrinsicLayout(const SensorModel& sensor, SystemState* state) {
  ROBOCAL_CHECK(state != nullptr, "null state");
  state->sensor_plugin = sensor.Name();
  state->distortion = sensor.DistortionModel();
  state->intrinsic_names.clear();
  state->intrinsic_units.clear();
  state->intrinsic_fixed_by_default.clear();
  for (const ParameterInfo& info : sensor.Parameters()) {
    state->intrinsic_names.push_back(info.name);
    state->intrinsic_units.push_back(info.unit);
    state->intrinsic_fixed_by_default.push_back(info.fixed_by_default);
  }
  state->intrinsics.resize(state->intrinsic_names.size(), 0.0);
}

}  // namespace robocal
