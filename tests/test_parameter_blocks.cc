// The parameter-name grammar and the block registry (parameter_name.h,
// parameter_blocks.h).
#include "robocal/parameter_blocks.h"

#include <gtest/gtest.h>

#include "support/synthetic_scene.h"
#include "robocal/parameter_name.h"

namespace robocal {
namespace {

TEST(ParameterName, ParsesTheThreeForms) {
  ParameterName name;
  ASSERT_TRUE(ParseParameterName("joint2.theta", &name));
  EXPECT_EQ(name.kind, "joint");
  EXPECT_EQ(name.index, 2);
  EXPECT_EQ(name.index_style, ParameterName::IndexStyle::kSuffix);
  EXPECT_EQ(name.component, "theta");
  EXPECT_EQ(name.Full(), "joint2.theta");

  ASSERT_TRUE(ParseParameterName("world_base[11].gamma", &name));
  EXPECT_EQ(name.kind, "world_base");
  EXPECT_EQ(name.index, 11);
  EXPECT_EQ(name.index_style, ParameterName::IndexStyle::kBracket);
  EXPECT_EQ(name.Block(), "world_base[11]");

  ASSERT_TRUE(ParseParameterName("camera.K1", &name));
  EXPECT_EQ(name.kind, "camera");
  EXPECT_EQ(name.index, -1);
  EXPECT_EQ(name.component, "K1");

  ASSERT_TRUE(ParseParameterName("joint3.cyclic2.a", &name));
  EXPECT_EQ(name.component, "cyclic2.a");
}

TEST(ParameterName, RefusesMalformedNames) {
  ParameterName name;
  for (const char* bad : {"", "joint", "joint2", "joint2.", ".theta", "Joint2.theta",
                          "joint99999.theta", "world_base[].tx", "world_base[1.tx",
                          "world_base[-1].tx", "hand_eye..tx", "hand_eye.t x", "2joint.theta",
                          "camera.c.", "joint2.theta\n"}) {
    EXPECT_FALSE(ParseParameterName(bad, &name)) << "\"" << bad << "\"";
  }
}

TEST(ParameterName, PrefixNamesTheKindAlsoOfMalformedNames) {
  for (const char* text : {"joint2.theta", "joint2", "joint99999.d", "joint2.theta.x"}) {
    const ParameterName prefix = ParameterNamePrefix(text);
    EXPECT_EQ(prefix.kind, "joint") << text;
    EXPECT_EQ(prefix.index_style, ParameterName::IndexStyle::kSuffix) << text;
  }
  EXPECT_EQ(ParameterNamePrefix("world_base[x").index_style, ParameterName::IndexStyle::kBracket);
  EXPECT_EQ(ParameterNamePrefix("jointx.a").kind, "jointx");
  EXPECT_EQ(ParameterNamePrefix("joint.a").index_style, ParameterName::IndexStyle::kNone);
  EXPECT_EQ(ParameterNamePrefix("2joint.a").kind, "");
  EXPECT_EQ(ParameterNamePrefix("2joint.a").index_style, ParameterName::IndexStyle::kNone);
}

TEST(ParameterName, FormatsRoundTrip) {
  ParameterName name;
  for (const std::string& text :
       {FormatSuffixIndexedName("joint", 6, "beta"), FormatBracketIndexedName("world_base", 0, "tx"),
        FormatParameterName("hand_eye", "gamma")}) {
    ASSERT_TRUE(ParseParameterName(text, &name)) << text;
    EXPECT_EQ(name.Full(), text);
  }
}

TEST(ParameterBlocks, BuiltinBlocksInCanonicalOrder) {
  testing::SceneOptions options;
  options.num_stations = 2;
  options.poses_per_station = 4;
  testing::SyntheticScene scene = testing::MakeSyntheticScene(options);
  SystemState& state = scene.truth;
  const std::vector<ParameterBlock> blocks = ParameterBlocksOf(&state);
  ASSERT_EQ(blocks.size(), 5u);
  EXPECT_EQ(blocks[0].label, "joint");
  EXPECT_EQ(blocks[0].Size(), 30);
  EXPECT_EQ(blocks[0].values, state.offsets.data());
  EXPECT_EQ(blocks[1].label, "hand_eye");
  EXPECT_EQ(blocks[2].label, "world_base[0]");
  EXPECT_EQ(blocks[2].station, 0);
  EXPECT_EQ(blocks[3].label, "world_base[1]");
  EXPECT_EQ(blocks[3].values, state.world_base[1].data());
  EXPECT_EQ(blocks[4].label, "camera");
  EXPECT_EQ(blocks[0].names[7], "joint2.a");
  EXPECT_EQ(blocks[0].units[7], "m");
  EXPECT_EQ(blocks[0].units[8], "rad");
  EXPECT_EQ(blocks[3].names[5], "world_base[1].gamma");

  // FlattenState follows the same order and names.
  const std::vector<NamedValue> flat = FlattenState(state);
  size_t k = 0;
  for (const ParameterBlock& block : blocks) {
    for (int c = 0; c < block.Size(); ++c, ++k) {
      ASSERT_LT(k, flat.size());
      EXPECT_EQ(flat[k].name, block.names[static_cast<size_t>(c)]);
      EXPECT_EQ(flat[k].value, block.values[c]);
    }
  }
  EXPECT_EQ(k, flat.size());
}

TEST(ParameterBlocks, PhysicalRangesAndLookups) {
  testing::SyntheticScene scene = testing::MakeSyntheticScene(testing::SceneOptions());
  SystemState& state = scene.truth;
  for (const ParameterBlock& block : ParameterBlocksOf(&state)) {
    for (int c = 0; c < block.Size(); ++c) {
      const size_t i = static_cast<size_t>(c);
      EXPECT_LT(block.lower[i], block.upper[i]) << block.names[i];
      // The simulated truth lies inside every range.
      EXPECT_GE(block.values[c], block.lower[i]) << block.names[i];
      EXPECT_LE(block.values[c], block.upper[i]) << block.names[i];
    }
  }
  EXPECT_NE(FindNamedValue("joint6.beta", &state), nullptr);
  EXPECT_EQ(FindNamedValue("joint7.beta", &state), nullptr);  // 6-axis arm
  EXPECT_EQ(FindNamedValue("joint02.beta", &state), nullptr);  // one spelling per name
  EXPECT_EQ(FindNamedValue("world_base[1].tx", &state), nullptr);  // one station
  EXPECT_EQ(FindNamedValue("camera.nope", &state), nullptr);
  EXPECT_EQ(UnitOfParameter("hand_eye.alpha", state), "rad");
  const Status unknown = SetNamedValue("hand_eye.delta", 1.0, &state);
  EXPECT_FALSE(unknown.ok());
  EXPECT_NE(unknown.message().find("hand_eye.<tx|ty|tz|alpha|beta|gamma>"), std::string::npos)
      << unknown.message();
}

TEST(ParameterBlocks, DefaultFreeNamesMatchTheSensorAndTheParameterSelection) {
  testing::SyntheticScene scene = testing::MakeSyntheticScene(testing::SceneOptions());
  SystemState state = scene.truth;
  SetIntrinsicLayout(scene.camera, &state);
  const std::vector<std::string> names = DefaultFreeParameterNames(state, true);
  EXPECT_EQ(names, scene.estimated);
  const std::vector<std::string> hand_eye_only = DefaultFreeParameterNames(state, false);
  EXPECT_EQ(hand_eye_only.size(), names.size() - 18);
  EXPECT_EQ(hand_eye_only.front(), "hand_eye.tx");
}

TEST(ParameterBlocks, RegistryRefusesBadAndDuplicateKinds) {
  class NamedKind : public ExtensionBlockKind {
   public:
    explicit NamedKind(std::string name) : name_(std::move(name)) {}
    std::string Name() const override { return name_; }
    std::string Description() const override { return "test"; }
    std::vector<BlockParameterInfo> Layout(const SystemState&) const override { return {}; }

   private:
    std::string name_;
  };
  ParameterBlockRegistry& registry = ParameterBlockRegistry::Global();
  EXPECT_FALSE(registry.Register(std::make_unique<NamedKind>("hand_eye")).ok());
  EXPECT_FALSE(registry.Register(std::make_unique<NamedKind>("Bad-Name")).ok());
  SystemState state;
  EXPECT_FALSE(EnableExtensionBlock("hand_eye", &state).ok());  // built-ins are not extensions
  EXPECT_FALSE(EnableExtensionBlock("no_such_kind", &state).ok());
  EXPECT_TRUE(state.extensions.empty());
}

}  // namespace
}  // namespace robocal
