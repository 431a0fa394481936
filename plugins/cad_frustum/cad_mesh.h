// A triangulated CAD model of a 3D calibration object, as stored in a target
// definition file (format "robocal.target.cad_mesh/1", docs/plugins.md):
//   "vertices_mm": [[x, y, z], ...]   points in w, millimetres
//   "triangles":   [[i, j, k], ...]   vertex indices, counter-clockwise seen
//                                     from outside (normal = (p_j - p_i) x (p_k - p_i))
//   "faces" (optional): [{"name": "...", "triangles": [indices]}, ...]
// or, instead of "vertices_mm" and "triangles", a CAD file:
//   "mesh_file": "frustum_wedge.stl"  .stl (ASCII/binary), .obj or .ply, relative
//                                     to the definition's folder
//   "unit": "m" | "mm"                the file's length unit (default "m")
//   "scale" (optional): factor        further multiplies the coordinates
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json_fwd.hpp>

namespace robocal {

struct CadMesh {
  std::string name;
  std::vector<Eigen::Vector3d> vertices_w;  // metres
  std::vector<Eigen::Vector3i> triangles;
  // The name of the face each triangle belongs to ("faces" of the
  // definition; "" where none is given).
  std::vector<std::string> triangle_names;
  std::string mesh_file;  // the CAD file read, when "mesh_file" was given

  // [x0, x1, y0, y1] of the vertices in w.
  Eigen::Vector4d FootprintXY() const;
};

// Parses and validates a definition; on failure returns nullopt and sets
// *error to the JSON path and what was expected.
// Relative "mesh_file" paths resolve against `folder` (the definition's).
std::optional<CadMesh> ParseCadMesh(const nlohmann::json& definition, const std::string& folder,
                                    std::string* error);

}  // namespace robocal
