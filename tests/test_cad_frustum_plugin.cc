// The cad_frustum plugin answers its interface honestly: a non-planar object
// whose control points are the CAD vertices, and no image detection.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "robocal/plugin_registry.h"
#include "robocal/share_files.h"

namespace robocal {
namespace {

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::unique_ptr<TargetModel> CreateFrustum(const std::string& json, std::string* message) {
  const PluginRegistry registry({std::string(ROBOCAL_BINARY_DIR) + "/plugins"});
  auto target = registry.CreateTarget("cad_frustum", json, "");
  if (!target.ok()) {
    *message = target.message();
    return nullptr;
  }
  return std::move(target).value();
}

TEST(CadFrustumPluginTest, LoadsTheFrustumWedgeAsANonPlanarTarget) {
  const StatusOr<std::string> file = FindShareFile("targets/frustum_wedge.json");
  ASSERT_TRUE(file.ok()) << file.message();
  std::string message;
  const auto target = CreateFrustum(ReadText(*file), &message);
  ASSERT_NE(target, nullptr) << message;
  EXPECT_EQ(target->Name(), "cad_frustum");
  EXPECT_FALSE(target->IsPlanar());
  ASSERT_EQ(target->ControlPoints().size(), 12u);  // 8 frustum + 4 tilted-plane corners
  // The origin of w is the centre of the frustum's square top (paper Sec. 7.3).
  Eigen::Vector3d top_centre = Eigen::Vector3d::Zero();
  for (int i = 0; i < 4; ++i) top_centre += target->ControlPoints()[i].p_w / 4.0;
  EXPECT_LT(top_centre.norm(), 1e-12);
  // 150 x 100 mm footprint, in metres.
  const Eigen::Vector4d extent = target->PlateExtent();
  EXPECT_NEAR(extent[1] - extent[0], 0.150, 1e-12);
  EXPECT_NEAR(extent[3] - extent[2], 0.100, 1e-12);
  EXPECT_GT(target->Reflectance(0.0, 0.0), 0.0);
  EXPECT_LT(target->Reflectance(0.2, 0.0), 0.0);
  // Not all control points lie in one plane.
  double max_abs_z = 0.0;
  for (const ControlPoint& point : target->ControlPoints()) {
    max_abs_z = std::max(max_abs_z, std::abs(point.p_w.z()));
  }
  EXPECT_NEAR(max_abs_z, 0.036, 1e-9);
}

TEST(CadFrustumPluginTest, ImageDetectionSaysItDoesNotApply) {
  const StatusOr<std::string> file = FindShareFile("targets/frustum_wedge.json");
  ASSERT_TRUE(file.ok()) << file.message();
  std::string message;
  const auto target = CreateFrustum(ReadText(*file), &message);
  ASSERT_NE(target, nullptr) << message;
  GrayImage image;
  image.width = 4;
  image.height = 4;
  image.pixels.assign(16, 128);
  const Detection detection = target->Detect(image);
  EXPECT_FALSE(detection.found);
  EXPECT_EQ(detection.message,
            "cad_frustum: image detection does not apply; this target is matched in point clouds");
}

TEST(CadFrustumPluginTest, BadDefinitionNamesTheField) {
  std::string message;
  EXPECT_EQ(CreateFrustum("not json", &message), nullptr);
  EXPECT_NE(message.find("not valid JSON"), std::string::npos) << message;
  EXPECT_EQ(CreateFrustum(R"({"vertices_mm": [[0,0,0],[1,0,0],[0,1,0],[0,0,"x"]],
                              "triangles": [[0,1,2]]})", &message), nullptr);
  EXPECT_NE(message.find("vertices_mm[3]: expected an array of 3 numbers"), std::string::npos)
      << message;
  EXPECT_EQ(CreateFrustum(R"({"vertices_mm": [[0,0,0],[1,0,0],[0,1,0],[0,0,1]],
                              "triangles": [[0,1,7]]})", &message), nullptr);
  EXPECT_NE(message.find("triangles[0]: expected 3 distinct vertex indices in [0, 3]"),
            std::string::npos) << message;
}

}  // namespace
}  // namespace robocal
