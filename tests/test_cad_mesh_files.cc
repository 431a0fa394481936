// The cad_frustum target from CAD files (STL, OBJ, PLY; plugins/cad_frustum/
// mesh_file.h): the same faces as the JSON definition, and strict messages
// for malformed files.
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "robocal/plugin_registry.h"
#include "robocal/share_files.h"
#include "test_paths.h"

namespace robocal {
namespace {

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

const PluginRegistry& BuiltPlugins() {
  static const PluginRegistry registry({std::string(robocal::test_paths::BinaryDir()) + "/plugins"});
  return registry;
}

class CadMeshFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = (std::filesystem::temp_directory_path() /
            ("robocal_mesh_" + std::to_string(::getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name()))
               .string();
    std::filesystem::create_directories(dir_);
    json_ = nlohmann::json::parse(ReadText(FindShareFile("targets/frustum_wedge.json").value()));
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  void Write(const std::string& name, const std::string& bytes) {
    std::ofstream(dir_ + "/" + name, std::ios::binary) << bytes;
  }
  // A definition naming `file` in `unit`.
  StatusOr<std::unique_ptr<SurfaceTarget>> FromFile(const std::string& file,
                                                    const std::string& unit = "mm") {
    const nlohmann::json definition = {{"format", "robocal.target.cad_mesh/1"},
                                       {"plugin", "cad_frustum"},
                                       {"mesh_file", file},
                                       {"unit", unit}};
    return BuiltPlugins().CreateSurfaceTarget("cad_frustum", definition.dump(), dir_);
  }
  std::vector<Eigen::Vector3d> VerticesMm() const {
    std::vector<Eigen::Vector3d> vertices;
    for (const auto& v : json_["vertices_mm"]) vertices.emplace_back(v[0], v[1], v[2]);
    return vertices;
  }
  std::vector<Eigen::Vector3i> Triangles() const {
    std::vector<Eigen::Vector3i> triangles;
    for (const auto& t : json_["triangles"]) triangles.emplace_back(t[0], t[1], t[2]);
    return triangles;
  }
  std::string BinaryStl() const {
    std::string bytes(80, ' ');
    const std::uint32_t count = static_cast<std::uint32_t>(Triangles().size());
    bytes.append(reinterpret_cast<const char*>(&count), 4);
    const auto vertices = VerticesMm();
    for (const Eigen::Vector3i& t : Triangles()) {
      float record[12] = {0.0f};
      for (int k = 0; k < 3; ++k) {
        for (int j = 0; j < 3; ++j) record[3 + 3 * k + j] = static_cast<float>(vertices[t[k]][j]);
      }
      bytes.append(reinterpret_cast<const char*>(record), sizeof(record));
      bytes.append(2, '\0');
    }
    return bytes;
  }
  std::string Obj() const {
    std::ostringstream obj;
    obj.precision(17);  // the definition's vertices to the last digit
    obj << "# frustum wedge\no wedge\n";
    for (const auto& v : VerticesMm()) obj << "v " << v.x() << " " << v.y() << " " << v.z() << "\n";
    for (const auto& t : Triangles()) {
      obj << "f " << t[0] + 1 << "//1 " << t[1] + 1 << "//1 " << t[2] + 1 << "//1\n";
    }
    return obj.str();
  }
  std::string Ply(bool binary) const {
    std::ostringstream ply;
    const auto vertices = VerticesMm();
    const auto triangles = Triangles();
    ply << "ply\nformat " << (binary ? "binary_little_endian" : "ascii")
        << " 1.0\ncomment frustum wedge\nelement vertex " << vertices.size()
        << "\nproperty double x\nproperty double y\nproperty double z\nelement face "
        << triangles.size() << "\nproperty list uchar int vertex_indices\nend_header\n";
    std::string text = ply.str();
    for (const auto& v : vertices) {
      if (binary) {
        text.append(reinterpret_cast<const char*>(v.data()), 24);
      } else {
        std::ostringstream line;
        line.precision(17);
        line << v.x() << " " << v.y() << " " << v.z() << "\n";
        text += line.str();
      }
    }
    for (const auto& t : triangles) {
      if (binary) {
        text.push_back(3);
        const std::int32_t k[3] = {t[0], t[1], t[2]};
        text.append(reinterpret_cast<const char*>(k), 12);
      } else {
        text += "3 " + std::to_string(t[0]) + " " + std::to_string(t[1]) + " " +
                std::to_string(t[2]) + "\n";
      }
    }
    return text;
  }
  void ExpectError(const std::string& file, const std::string& what) {
    const auto target = FromFile(file);
    ASSERT_FALSE(target.ok()) << file;
    EXPECT_NE(target.message().find(file), std::string::npos) << target.message();
    EXPECT_NE(target.message().find(what), std::string::npos) << target.message();
    EXPECT_EQ(target.message().find('\n'), std::string::npos) << target.message();
  }

  std::string dir_;
  nlohmann::json json_;
};

// Same faces: names, triangles, planes (to the float rounding of STL).
void ExpectSameFaces(const SurfaceTarget& expected, const SurfaceTarget& actual, double tolerance) {
  ASSERT_EQ(actual.Faces().size(), expected.Faces().size());
  ASSERT_EQ(actual.Triangles().size(), expected.Triangles().size());
  for (size_t f = 0; f < expected.Faces().size(); ++f) {
    const SurfaceFace& a = expected.Faces()[f];
    const SurfaceFace& b = actual.Faces()[f];
    EXPECT_EQ(a.triangles, b.triangles) << a.name;
    EXPECT_EQ(a.used_for_calibration, b.used_for_calibration) << a.name;
    EXPECT_NEAR((a.normal_w - b.normal_w).norm(), 0.0, tolerance) << a.name;
    EXPECT_NEAR(a.offset_m, b.offset_m, tolerance) << a.name;
  }
}

TEST_F(CadMeshFileTest, ShippedStlDefinitionGivesTheFacesOfTheJson) {
  const std::string json_file = FindShareFile("targets/frustum_wedge.json").value();
  const std::string stl_file = FindShareFile("targets/frustum_wedge_stl.json").value();
  const std::string folder = json_file.substr(0, json_file.find_last_of('/'));
  auto from_json = BuiltPlugins().CreateSurfaceTarget("cad_frustum", ReadText(json_file), folder);
  auto from_stl = BuiltPlugins().CreateSurfaceTarget("cad_frustum", ReadText(stl_file), folder);
  ASSERT_TRUE(from_json.ok()) << from_json.message();
  ASSERT_TRUE(from_stl.ok()) << from_stl.message();
  EXPECT_EQ((*from_stl)->Vertices().size(), 12u);  // STL corners merged
  ExpectSameFaces(**from_json, **from_stl, 1e-12);
  for (size_t f = 0; f < (*from_json)->Faces().size(); ++f) {
    EXPECT_EQ((*from_json)->Faces()[f].name, (*from_stl)->Faces()[f].name);
  }
}

TEST_F(CadMeshFileTest, BinaryStlObjAndPlyInMillimetresGiveTheSameFaces) {
  const std::string json_file = FindShareFile("targets/frustum_wedge.json").value();
  auto reference = BuiltPlugins().CreateSurfaceTarget("cad_frustum", ReadText(json_file), "");
  ASSERT_TRUE(reference.ok()) << reference.message();
  Write("wedge.stl", BinaryStl());
  Write("wedge.obj", Obj());
  Write("wedge_ascii.ply", Ply(false));
  Write("wedge_binary.ply", Ply(true));
  for (const std::string file : {"wedge.stl", "wedge.obj", "wedge_ascii.ply", "wedge_binary.ply"}) {
    SCOPED_TRACE(file);
    auto target = FromFile(file);
    ASSERT_TRUE(target.ok()) << target.message();
    EXPECT_EQ((*target)->Vertices().size(), 12u);
    // float32 in binary STL: 29.4643 mm is stored to ~1e-9 m.
    ExpectSameFaces(**reference, **target, file == "wedge.stl" ? 1e-6 : 1e-12);
  }
  // The same file read as metres is 1000 times larger.
  auto in_metres = FromFile("wedge.obj", "m");
  ASSERT_TRUE(in_metres.ok());
  EXPECT_NEAR((*in_metres)->Vertices()[8].x(), 75.0, 1e-12);
}

TEST_F(CadMeshFileTest, MalformedFilesAreRefusedWithTheFileAndWhat) {
  ExpectError("missing.stl", "cannot open");
  Write("empty.obj", "");
  ExpectError("empty.obj", "empty file");
  std::string stl = BinaryStl();
  Write("truncated.stl", stl.substr(0, stl.size() - 30) + std::string(3, '\0'));
  ExpectError("truncated.stl", "truncated binary STL");
  Write("ascii_bad.stl", "solid x\n facet normal 0 0 1\n outer loop\n vertex 0 0\n");
  ExpectError("ascii_bad.stl", "line 4: expected \"vertex x y z\"");
  Write("ascii_cut.stl", "solid x\n facet normal 0 0 1\n outer loop\n vertex 0 0 0\n");
  ExpectError("ascii_cut.stl", "truncated ASCII STL");
  Write("bad_index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n");
  ExpectError("bad_index.obj", "line 4: expected vertex indices in 1..3");
  Write("degenerate.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n");
  ExpectError("degenerate.obj", "triangle 0: expected three distinct corners");
  Write("unknown.obj", "v 0 0 0\nbogus 1\n");
  ExpectError("unknown.obj", "line 2: expected an OBJ statement");
  Write("no_faces.obj", "v 0 0 0\n");
  ExpectError("no_faces.obj", "no triangles");
  std::string ply = Ply(true);
  Write("truncated.ply", ply.substr(0, ply.size() - 7));
  ExpectError("truncated.ply", "truncated or unparseable data in element face");
  Write("no_end.ply", "ply\nformat ascii 1.0\nelement vertex 3\n");
  ExpectError("no_end.ply", "without end_header");
  Write("bad_type.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty quad x\nend_header\n");
  ExpectError("bad_type.ply", "header line 4: expected \"property TYPE NAME\"");
  Write("wedge.step", "ISO-10303-21;");
  ExpectError("wedge.step", "expected a mesh file ending in .stl, .obj or .ply");
  // Both forms at once.
  const nlohmann::json both = {{"mesh_file", "wedge.stl"},
                               {"vertices_mm", json_["vertices_mm"]},
                               {"triangles", json_["triangles"]}};
  const auto target = BuiltPlugins().CreateSurfaceTarget("cad_frustum", both.dump(), dir_);
  ASSERT_FALSE(target.ok());
  EXPECT_NE(target.message().find("mesh_file"), std::string::npos) << target.message();
  const nlohmann::json bad_unit = {{"mesh_file", "wedge.stl"}, {"unit", "inch"}};
  const auto inches = BuiltPlugins().CreateSurfaceTarget("cad_frustum", bad_unit.dump(), dir_);
  ASSERT_FALSE(inches.ok());
  EXPECT_NE(inches.message().find("unit"), std::string::npos) << inches.message();
}

}  // namespace
}  // namespace robocal
