// Triangle meshes from CAD files for the cad_frustum target (docs/plugins.md
// "The cad_frustum target"): STL (ASCII and binary), OBJ (v / f lines,
// polygons fan-triangulated) and PLY (ASCII, binary little- and big-endian;
// element "vertex" with x, y, z and element "face" with a vertex_indices
// list). Coordinates are multiplied by `metres_per_unit`. Identical vertices
// (STL stores each triangle's corners) are merged.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace robocal {

struct MeshFileContent {
  std::vector<Eigen::Vector3d> vertices;  // metres
  std::vector<Eigen::Vector3i> triangles;
};

// Reads `path` by its extension (.stl, .obj, .ply; case insensitive). On
// failure returns nullopt and sets *error to one line naming the file and,
// where it applies, the line or element and what was expected.
std::optional<MeshFileContent> ReadMeshFile(const std::string& path, double metres_per_unit,
                                            std::string* error);

}  // namespace robocal
