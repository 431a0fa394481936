#include "cad_mesh.h"

#include <algorithm>

#include <nlohmann/json.hpp>

namespace robocal {
namespace {

constexpr double kMetresPerMillimetre = 1e-3;

bool IsNumberTriple(const nlohmann::json& value) {
  if (!value.is_array() || value.size() != 3) return false;
  for (const auto& element : value) {
    if (!element.is_number()) return false;
  }
  return true;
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

std::optional<CadMesh> ParseCadMesh(const nlohmann::json& definition, std::string* error) {
  if (!definition.is_object()) {
    *error = "definition: expected a JSON object";
    return std::nullopt;
  }
  CadMesh mesh;
  if (definition.contains("name") && definition["name"].is_string()) {
    mesh.name = definition["name"].get<std::string>();
  }
  const auto vertices = definition.find("vertices_mm");
  if (vertices == definition.end() || !vertices->is_array() || vertices->size() < 4) {
    *error = "vertices_mm: expected an array of at least 4 points [x, y, z] in mm";
    return std::nullopt;
  }
  for (size_t i = 0; i < vertices->size(); ++i) {
    const nlohmann::json& vertex = (*vertices)[i];
    if (!IsNumberTriple(vertex)) {
      *error = "vertices_mm[" + std::to_string(i) + "]: expected an array of 3 numbers (mm)";
      return std::nullopt;
    }
    mesh.vertices_w.emplace_back(vertex[0].get<double>() * kMetresPerMillimetre,
                                 vertex[1].get<double>() * kMetresPerMillimetre,
                                 vertex[2].get<double>() * kMetresPerMillimetre);
  }
  const auto triangles = definition.find("triangles");
  if (triangles == definition.end() || !triangles->is_array() || triangles->empty()) {
    *error = "triangles: expected a non-empty array of vertex index triples";
    return std::nullopt;
  }
  const int num_vertices = static_cast<int>(mesh.vertices_w.size());
  for (size_t i = 0; i < triangles->size(); ++i) {
    const nlohmann::json& triangle = (*triangles)[i];
    bool valid = triangle.is_array() && triangle.size() == 3;
    Eigen::Vector3i indices(0, 0, 0);
    for (int k = 0; valid && k < 3; ++k) {
      valid = triangle[k].is_number_integer() && triangle[k].get<int>() >= 0 &&
              triangle[k].get<int>() < num_vertices;
      if (valid) indices[k] = triangle[k].get<int>();
    }
    valid = valid && indices[0] != indices[1] && indices[1] != indices[2] &&
            indices[0] != indices[2];
    if (!valid) {
      *error = "triangles[" + std::to_string(i) + "]: expected 3 distinct vertex indices in [0, " +
               std::to_string(num_vertices - 1) + "]";
      return std::nullopt;
    }
    mesh.triangles.push_back(indices);
  }
  return mesh;
}

}  // namespace robocal
