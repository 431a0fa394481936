// SystemState: parameter names, units, flatten/set round trip.
#include <gtest/gtest.h>

#include "robocal/robot_io.h"
#include "robocal/system_state.h"

namespace robocal {
namespace {

SystemState MakeState() {
  SystemState state;
  state.robot = LoadRobotModelByName("ur5e").value();
  state.offsets.assign(30, 0.0);
  for (size_t k = 0; k < state.offsets.size(); ++k) state.offsets[k] = 1e-4 * (k + 1);
  state.hand_eye << 0.05, 0.03, 0.1, 0.3, 0.5, 0.7;
  state.world_base = {Pose6d::Constant(0.2), Pose6d::Constant(-0.1)};
  state.intrinsic_names = {"c", "kappa", "sx", "sy", "cx", "cy"};
  state.intrinsic_units = {"m", "m^-2", "m/px", "m/px", "px", "px"};
  state.intrinsics = {0.00843, 2000.0, 5.21e-6, 5.2e-6, 645.0, 502.0};
  return state;
}

TEST(SystemState, FlattenOrderNamesAndUnits) {
  const SystemState state = MakeState();
  const std::vector<NamedValue> values = FlattenState(state);
  ASSERT_EQ(values.size(), 30u + 6u + 12u + 6u);
  EXPECT_EQ(values[0].name, "joint1.theta");
  EXPECT_EQ(values[0].unit, "rad");
  EXPECT_EQ(values[6].name, "joint2.d");
  EXPECT_EQ(values[6].unit, "m");
  EXPECT_EQ(values[7].name, "joint2.a");
  EXPECT_EQ(values[29].name, "joint6.beta");
  EXPECT_EQ(values[30].name, "hand_eye.tx");
  EXPECT_EQ(values[30].unit, "m");
  EXPECT_EQ(values[35].name, "hand_eye.gamma");
  EXPECT_EQ(values[35].unit, "rad");
  EXPECT_EQ(values[36].name, "world_base[0].tx");
  EXPECT_EQ(values[47].name, "world_base[1].gamma");
  EXPECT_EQ(values[48].name, "camera.c");
  EXPECT_EQ(values[49].unit, "m^-2");
  EXPECT_DOUBLE_EQ(values[7].value, state.offsets[7]);
  EXPECT_DOUBLE_EQ(values[53].value, 502.0);
}

TEST(SystemState, SetAndFindEveryFlattenedName) {
  const SystemState original = MakeState();
  SystemState state = MakeState();
  const std::vector<NamedValue> values = FlattenState(original);
  for (size_t k = 0; k < values.size(); ++k) {
    ASSERT_TRUE(SetNamedValue(values[k].name, 1000.0 + k, &state).ok()) << values[k].name;
    EXPECT_EQ(UnitOfParameter(values[k].name, state), values[k].unit) << values[k].name;
  }
  const std::vector<NamedValue> changed = FlattenState(state);
  for (size_t k = 0; k < changed.size(); ++k) {
    EXPECT_EQ(changed[k].name, values[k].name);
    EXPECT_DOUBLE_EQ(changed[k].value, 1000.0 + k);
    EXPECT_DOUBLE_EQ(GetNamedValue(values[k].name, state).value(), 1000.0 + k);
  }
}

TEST(SystemState, UnknownNamesAreErrors) {
  SystemState state = MakeState();
  for (const std::string name :
       {"joint0.theta", "joint7.a", "joint2.length", "joint.a", "jointx.a", "hand_eye.tw",
        "world_base[2].tx", "world_base[].tx", "world_base[0.tx", "camera.K1", "camera", ""}) {
    const Status status = SetNamedValue(name, 1.0, &state);
    EXPECT_FALSE(status.ok()) << name;
    EXPECT_NE(status.message().find("\"" + name + "\""), std::string::npos) << status.message();
    EXPECT_EQ(FindNamedValue(name, &state), nullptr) << name;
  }
}

TEST(SystemState, EmptyOffsetsMeanZeroAndAreCreatedOnWrite) {
  SystemState state = MakeState();
  state.offsets.clear();
  const Rigid3d nominal = state.T_b_t({0.1, -1.0, 1.2, 0.3, 0.4, 0.5});
  const std::vector<NamedValue> values = FlattenState(state);
  EXPECT_DOUBLE_EQ(values[7].value, 0.0);
  ASSERT_TRUE(SetNamedValue("joint2.a", 1e-3, &state).ok());
  ASSERT_EQ(state.offsets.size(), 30u);
  EXPECT_DOUBLE_EQ(state.offsets[7], 1e-3);
  const Rigid3d moved = state.T_b_t({0.1, -1.0, 1.2, 0.3, 0.4, 0.5});
  EXPECT_GT((moved.translation - nominal.translation).norm(), 1e-4);
}

TEST(SystemState, PosesFollowEquationOne) {
  const SystemState state = MakeState();
  const Rigid3d expected = RigidFromPose(state.hand_eye);
  EXPECT_TRUE(state.T_s_t().rotation.isApprox(expected.rotation, 1e-15));
  EXPECT_TRUE(state.T_b_w(1).translation.isApprox(Eigen::Vector3d::Constant(-0.1), 1e-15));
}

}  // namespace
}  // namespace robocal
