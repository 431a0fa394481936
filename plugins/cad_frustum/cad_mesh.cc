#include "cad_mesh.h"

#include <algorithm>

#include <nlohmann/json.hpp>

#include "json_node.h"
#include "mesh_file.h"

namespace robocal {
namespace {

constexpr double kMetresPerMillimetre = 1e-3;

using internal::JsonNode;

// The message of a failed read, for the std::string error of ParseCadMesh.
std::optional<CadMesh> Fail(const Status& status, std::string* error) {
  *error = status.message();
  return std::nullopt;
}

}  // namespace

Eigen::Vector4d CadMesh::FootprintXY() const {
  Eigen::Vector4d extent(0.0, 0.0, 0.0, 0.0);
  if (vertices_w.empty()) return extent;
  extent << vertices_w[0].x(), vertices_w[0].x(), vertices_w[0].y(), vertices_w[0].y();
  for (const Eigen::Vector3d& p_w : vertices_w) {
    extent[0] = std::min(extent[0], p_w.x());
    extent[1] = std::max(extent[1], p_w.x());
    extent[2] = std::min(extent[2], p_w.y());
    extent[3] = std::max(extent[3], p_w.y());
  }
  return extent;
}

std::optional<CadMesh> ParseCadMesh(const nlohmann::json& json, const std::string& folder,
                                    std::string* error) {
  static const std::string kNoFile;  // the caller names the plugin; messages start at the field
  const JsonNode definition = JsonNode::At(json, "", kNoFile);
  if (!definition.IsObject()) {
    return Fail(internal::JsonError(kNoFile, "definition", "expected a JSON object"), error);
  }
  CadMesh mesh;
  if (definition.Field("name").IsString()) mesh.name = definition.Field("name").Value().get<std::string>();
  const JsonNode mesh_file = definition.Field("mesh_file");
  if (mesh_file.Exists()) {
    if (definition.Has("vertices_mm") || definition.Has("triangles")) {
      return Fail(mesh_file.Error("expected either \"mesh_file\" or \"vertices_mm\" and "
                                  "\"triangles\", not both"),
                  error);
    }
    std::string file;
    const Status read = mesh_file.ReadString(&file);
    if (!read.ok() || file.empty()) {
      return Fail(mesh_file.Error("expected the path of a .stl, .obj or .ply file"), error);
    }
    if (file[0] != '/') file = folder + "/" + file;
    double metres_per_unit = 1.0;
    const JsonNode unit = definition.Field("unit");
    if (unit.Exists()) {
      std::string name;
      const Status status = unit.ReadChoice({"m", "mm"}, &name);
      if (!status.ok()) return Fail(status, error);
      if (name == "mm") metres_per_unit = kMetresPerMillimetre;
    }
    const JsonNode scale = definition.Field("scale");
    if (scale.Exists()) {
      double factor = 0.0;
      const Status status = scale.ReadPositiveNumber(&factor);
      if (!status.ok()) return Fail(status, error);
      metres_per_unit *= factor;
    }
    std::optional<MeshFileContent> content = ReadMeshFile(file, metres_per_unit, error);
    if (!content) return std::nullopt;
    mesh.vertices_w = std::move(content->vertices);
    mesh.triangles = std::move(content->triangles);
    mesh.mesh_file = file;
  } else {
    const JsonNode vertices = definition.Field("vertices_mm");
    if (!vertices.IsArray() || vertices.Size() < 4) {
      return Fail(vertices.Error("expected an array of at least 4 points [x, y, z] in mm"), error);
    }
    for (size_t i = 0; i < vertices.Size(); ++i) {
      std::vector<double> p_mm;
      if (!vertices.Element(i).ReadNumberArray(3, &p_mm).ok()) {
        return Fail(vertices.Element(i).Error("expected an array of 3 numbers (mm)"), error);
      }
      mesh.vertices_w.emplace_back(p_mm[0] * kMetresPerMillimetre, p_mm[1] * kMetresPerMillimetre,
                                   p_mm[2] * kMetresPerMillimetre);
    }
    const JsonNode triangles = definition.Field("triangles");
    if (!triangles.IsArray() || triangles.Size() == 0) {
      return Fail(triangles.Error("expected a non-empty array of vertex index triples"), error);
    }
    const int num_vertices = static_cast<int>(mesh.vertices_w.size());
    for (size_t i = 0; i < triangles.Size(); ++i) {
      const std::string what =
          "3 distinct vertex indices in [0, " + std::to_string(num_vertices - 1) + "]";
      std::vector<int> k;
      if (!triangles.Element(i).ReadIntArray(3, 0, num_vertices - 1, what, &k).ok() ||
          k[0] == k[1] || k[1] == k[2] || k[0] == k[2]) {
        return Fail(triangles.Element(i).Error("expected " + what), error);
      }
      mesh.triangles.emplace_back(k[0], k[1], k[2]);
    }
  }
  // Optional names of faces: [{"name": "...", "triangles": [indices]}].
  mesh.triangle_names.assign(mesh.triangles.size(), "");
  const JsonNode faces = definition.Field("faces");
  if (faces.Exists()) {
    const int max_triangle = static_cast<int>(mesh.triangles.size()) - 1;
    const Status status = faces.ReadObjectArray(
        "an array of faces {\"name\", \"triangles\"}", "a face {\"name\", \"triangles\"}",
        [&](const JsonNode& face) {
          std::string name;
          ROBOCAL_RETURN_IF_ERROR(face.Field("name").ReadString(&name));
          const JsonNode indices = face.Field("triangles");
          if (!indices.IsArray() || indices.Size() == 0) {
            return indices.Expected("a non-empty array of triangle indices");
          }
          const std::string what = "triangle indices in [0, " + std::to_string(max_triangle) + "]";
          std::vector<int> list;
          ROBOCAL_RETURN_IF_ERROR(indices.ReadIntArray(static_cast<int>(indices.Size()), 0,
                                                       max_triangle, what, &list));
          for (int t : list) mesh.triangle_names[static_cast<size_t>(t)] = name;
          return Status::Ok();
        });
    if (!status.ok()) return Fail(status, error);
  }
  return mesh;
}

}  // namespace robocal
