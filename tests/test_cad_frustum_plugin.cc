// The cad_frustum plugin is a surface target: the CAD triangles of the
// frustum wedge grouped into its planar faces, handed to the host.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "robocal/plugin_registry.h"
#include "robocal/share_files.h"
#include "test_paths.h"

namespace robocal {
namespace {

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

const PluginRegistry& BuiltPlugins() {
  static const PluginRegistry registry({std::string(robocal::test_paths::BinaryDir()) + "/plugins"});
  return registry;
}

std::unique_ptr<SurfaceTarget> CreateFrustum(const std::string& json, std::string* message) {
  auto target = BuiltPlugins().CreateSurfaceTarget("cad_frustum", json, "");
  if (!target.ok()) {
    *message = target.message();
    return nullptr;
  }
  return std::move(target).value();
}

TEST(CadFrustumPluginTest, GroupsTheFrustumWedgeIntoItsPlanarFaces) {
  const StatusOr<std::string> file = FindShareFile("targets/frustum_wedge.json");
  ASSERT_TRUE(file.ok()) << file.message();
  std::string message;
  const auto target = CreateFrustum(ReadText(*file), &message);
  ASSERT_NE(target, nullptr) << message;
  EXPECT_EQ(target->Name(), "cad_frustum");
  EXPECT_EQ(target->AsPointTarget(), nullptr);
  EXPECT_EQ(target->Vertices().size(), 12u);  // 8 frustum + 4 tilted-plane corners
  EXPECT_EQ(target->Triangles().size(), 18u);
  // Frustum top, four frustum sides, the tilted plane (8 triangles around
  // the frustum's foot), as named in the definition.
  const std::vector<SurfaceFace>& faces = target->Faces();
  ASSERT_EQ(faces.size(), 6u);
  std::set<int> seen;
  for (const SurfaceFace& face : faces) {
    EXPECT_NEAR(face.normal_w.norm(), 1.0, 1e-12) << face.name;
    for (int t : face.triangles) {
      EXPECT_TRUE(seen.insert(t).second) << "triangle " << t << " in two faces";
      // Every vertex of the face's triangles lies in its plane (to the
      // rounding of the CAD file's vertices).
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3d& p = target->Vertices()[target->Triangles()[t][k]];
        EXPECT_NEAR(face.normal_w.dot(p), face.offset_m, 1e-7) << face.name;
      }
    }
    EXPECT_TRUE(face.used_for_calibration) << face.name;  // all seen from above
  }
  EXPECT_EQ(seen.size(), 18u);
  const auto named = [&](const std::string& name) {
    return std::find_if(faces.begin(), faces.end(),
                        [&](const SurfaceFace& f) { return f.name == name; });
  };
  ASSERT_NE(named("frustum_top"), faces.end());
  EXPECT_NEAR(named("frustum_top")->normal_w.z(), 1.0, 1e-9);
  EXPECT_NEAR(named("frustum_top")->offset_m, 0.0, 1e-9);  // origin on the top
  ASSERT_NE(named("tilted_plane"), faces.end());
  EXPECT_EQ(named("tilted_plane")->triangles.size(), 8u);
  // z = -24 mm + 0.16 x: normal (-0.16, 0, 1) / |.|.
  EXPECT_NEAR(named("tilted_plane")->normal_w.x() / named("tilted_plane")->normal_w.z(), -0.16,
              1e-6);
}

TEST(CadFrustumPluginTest, VerticalAndDownwardFacesAreNotUsed) {
  // A unit cube: only its top (normal +z) faces a sensor above it.
  const std::string cube = R"({"vertices_mm": [[0,0,0],[10,0,0],[10,10,0],[0,10,0],
                                               [0,0,10],[10,0,10],[10,10,10],[0,10,10]],
    "triangles": [[4,5,6],[4,6,7],[0,2,1],[0,3,2],[0,1,5],[0,5,4],
                  [1,2,6],[1,6,5],[2,3,7],[2,7,6],[3,0,4],[3,4,7]]})";
  std::string message;
  const auto target = CreateFrustum(cube, &message);
  ASSERT_NE(target, nullptr) << message;
  ASSERT_EQ(target->Faces().size(), 6u);
  int used = 0;
  for (const SurfaceFace& face : target->Faces()) {
    EXPECT_EQ(face.triangles.size(), 2u);
    if (face.used_for_calibration) {
      ++used;
      EXPECT_NEAR(face.normal_w.z(), 1.0, 1e-12);
      EXPECT_NEAR(face.offset_m, 0.010, 1e-12);
    }
  }
  EXPECT_EQ(used, 1);
}

TEST(CadFrustumPluginTest, IsNotAPointTarget) {
  const StatusOr<std::string> file = FindShareFile("targets/frustum_wedge.json");
  ASSERT_TRUE(file.ok()) << file.message();
  const auto target = BuiltPlugins().CreatePointTarget("cad_frustum", ReadText(*file), "");
  ASSERT_FALSE(target.ok());
  EXPECT_NE(target.message().find("is a surface target"), std::string::npos) << target.message();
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
  EXPECT_EQ(CreateFrustum(R"({"vertices_mm": [[0,0,0],[1,0,0],[0,1,0],[0,0,1]],
                              "triangles": [[0,1,2]],
                              "faces": [{"name": "top", "triangles": [0, 4]}]})", &message),
            nullptr);
  EXPECT_NE(message.find("faces[0].triangles: expected triangle indices in [0, 0]"),
            std::string::npos) << message;
  EXPECT_EQ(CreateFrustum(R"({"vertices_mm": [[0,0,0],[1,0,0],[0,1,0],[0,0,1]],
                              "triangles": [[0,1,2]], "faces": [{"triangles": [0]}]})", &message),
            nullptr);
  EXPECT_NE(message.find("faces[0].name"), std::string::npos) << message;
}

}  // namespace
}  // namespace robocal
