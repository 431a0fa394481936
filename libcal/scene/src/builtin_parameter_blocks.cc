// The four built-in parameter-block kinds (parameter_blocks.h), in canonical
// order: joint offsets, hand-eye pose, world-base poses, interior orientation.
#include <cmath>

#include "robocal/parameter_blocks.h"
#include "robocal/parameter_name.h"
#include "robocal/parameter_selection.h"

namespace robocal::internal {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Same order as JointParameter (robot_model.h) and PoseIndex (rigid3.h).
const char* const kJointComponents[kParametersPerJoint] = {"theta", "d", "a", "alpha", "beta"};
const char* const kPoseComponents[kPoseSize] = {"tx", "ty", "tz", "alpha", "beta", "gamma"};

// Physical range of a kinematic offset: a manufacturing or mounting error,
// far below a link length or a right angle.
constexpr double kMaxOffsetLength_m = 0.2;
constexpr double kMaxOffsetAngle_rad = 0.35;  // 20 deg
// Pose translations: a sensor within reach of the flange, a base within a cell.
constexpr double kMaxHandEyeDistance_m = 5.0;
constexpr double kMaxWorldBaseDistance_m = 100.0;

// A pose block (eq. 1): <label>.tx|ty|tz [m] within +-max_distance_m,
// .alpha|beta|gamma [rad].
ParameterBlock PoseBlock(const std::string& kind, const std::string& label, double* values,
                         double max_distance_m, int station) {
  ParameterBlock block;
  block.kind = kind;
  block.label = label;
  block.values = values;
  block.station = station;
  for (int k = 0; k < kPoseSize; ++k) {
    block.names.push_back(label + "." + kPoseComponents[k]);
    const bool translation = k < kPoseAlpha;
    block.units.push_back(translation ? "m" : "rad");
    block.lower.push_back(translation ? -max_distance_m : -kInf);
    block.upper.push_back(translation ? max_distance_m : kInf);
  }
  return block;
}

// Pose kinds: every pose parameter is estimated by default.
class PoseKind : public ParameterBlockKind {
 public:
  std::vector<bool> FreeByDefault(const SystemState&, const ParameterBlock& block) const override {
    return std::vector<bool>(static_cast<size_t>(block.Size()), true);
  }
};

// joint<i>.<theta|d|a|alpha|beta>: the offsets Delta of eqs. (9)-(13), one
// block over all joints (the forward kinematics takes them together).
class JointOffsetsKind : public ParameterBlockKind {
 public:
  std::string Name() const override { return "joint"; }
  std::string Description() const override {
    return "kinematic offsets Delta of the DHHM model (paper eqs. 9-13)";
  }
  std::string NamePattern() const override { return "joint<i>.theta|d|a|alpha|beta"; }
  std::vector<ParameterBlock> Blocks(SystemState* state) const override {
    const int num_joints = state->robot.NumJoints();
    const size_t size = static_cast<size_t>(kParametersPerJoint * num_joints);
    if (state->offsets.empty()) state->offsets.assign(size, 0.0);
    ROBOCAL_CHECK(state->offsets.size() == size,
                  "offsets has " << state->offsets.size() << " entries for " << num_joints
                                 << " joints");
    ParameterBlock block;
    block.kind = Name();
    block.label = "joint";
    block.values = state->offsets.data();
    for (int i = 0; i < num_joints; ++i) {
      for (int k = 0; k < kParametersPerJoint; ++k) {
        block.names.push_back(FormatSuffixIndexedName("joint", i + 1, kJointComponents[k]));
        const bool length = k == kJointD || k == kJointA;
        block.units.push_back(length ? "m" : "rad");
        block.lower.push_back(length ? -kMaxOffsetLength_m : -kMaxOffsetAngle_rad);
        block.upper.push_back(length ? kMaxOffsetLength_m : kMaxOffsetAngle_rad);
      }
    }
    return {block};
  }
  // Parameter selection of paper Sections 3.2-3.3 (parameter_selection.h).
  std::vector<bool> FreeByDefault(const SystemState& state,
                                  const ParameterBlock& /*block*/) const override {
    return DefaultEstimatedOffsets(state.robot);
  }
};

// hand_eye.<tx..gamma>: T_s_t.
class HandEyeKind : public PoseKind {
 public:
  std::string Name() const override { return "hand_eye"; }
  std::string Description() const override { return "hand-eye pose T_s_t (tool -> sensor)"; }
  std::string NamePattern() const override { return "hand_eye.<tx|ty|tz|alpha|beta|gamma>"; }
  std::vector<ParameterBlock> Blocks(SystemState* state) const override {
    return {PoseBlock(Name(), "hand_eye", state->hand_eye.data(), kMaxHandEyeDistance_m, -1)};
  }
};

// world_base[<l>].<tx..gamma>: T_b_w of station l.
class WorldBaseKind : public PoseKind {
 public:
  std::string Name() const override { return "world_base"; }
  std::string Description() const override {
    return "pose T_b_w of the object (world) in the robot base frame, one per station";
  }
  std::string NamePattern() const override {
    return "world_base[<l>].<tx|ty|tz|alpha|beta|gamma>";
  }
  std::vector<ParameterBlock> Blocks(SystemState* state) const override {
    std::vector<ParameterBlock> blocks;
    for (size_t l = 0; l < state->world_base.size(); ++l) {
      const std::string label = "world_base[" + std::to_string(l) + "]";
      blocks.push_back(PoseBlock(Name(), label, state->world_base[l].data(),
                                 kMaxWorldBaseDistance_m, static_cast<int>(l)));
    }
    return blocks;
  }
};

// camera.<name>: the interior orientation i, names and units from the sensor
// plugin (ProjectiveSensor::Parameters()).
class InteriorOrientationKind : public ParameterBlockKind {
 public:
  std::string Name() const override { return "camera"; }
  std::string Description() const override {
    return "interior orientation of the sensor (names from its plugin)";
  }
  std::string NamePattern() const override { return "camera.<name>"; }
  std::vector<ParameterBlock> Blocks(SystemState* state) const override {
    ROBOCAL_CHECK(state->intrinsic_names.size() == state->intrinsics.size(),
                  state->intrinsic_names.size() << " intrinsic names for "
                                                << state->intrinsics.size() << " values");
    if (state->intrinsics.empty()) return {};
    ParameterBlock block;
    block.kind = Name();
    block.label = "camera";
    block.values = state->intrinsics.data();
    for (size_t k = 0; k < state->intrinsics.size(); ++k) {
      block.names.push_back(FormatParameterName("camera", state->intrinsic_names[k]));
      block.units.push_back(k < state->intrinsic_units.size() ? state->intrinsic_units[k] : "");
      block.lower.push_back(-kInf);
      block.upper.push_back(kInf);
    }
    return {block};
  }
  std::vector<bool> FreeByDefault(const SystemState& state,
                                  const ParameterBlock& block) const override {
    std::vector<bool> free(static_cast<size_t>(block.Size()), true);
    for (size_t k = 0; k < free.size() && k < state.intrinsic_fixed_by_default.size(); ++k) {
      free[k] = !state.intrinsic_fixed_by_default[k];
    }
    return free;
  }
};

}  // namespace

std::vector<std::unique_ptr<ParameterBlockKind>> BuiltinParameterBlockKinds() {
  std::vector<std::unique_ptr<ParameterBlockKind>> kinds;
  kinds.push_back(std::make_unique<JointOffsetsKind>());
  kinds.push_back(std::make_unique<HandEyeKind>());
  kinds.push_back(std::make_unique<WorldBaseKind>());
  kinds.push_back(std::make_unique<InteriorOrientationKind>());
  return kinds;
}

}  // namespace robocal::internal
