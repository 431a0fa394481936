// The cad_frustum target plugin: a 3D (non-planar) calibration object
// described by a triangulated CAD model, e.g. share/targets/frustum_wedge.json
// (the paper's sheet-of-light object, Section 5.2 and Fig. 2b). It is a
// SurfaceTarget: the triangles grouped into planar faces, handed to the host
// for the point-to-plane conditions of the 3D path; it has no control points
// and no image detection.
#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "cad_mesh.h"
#include "json_node.h"
#include "robocal/plugin_abi.h"

namespace robocal {
namespace {

// Coplanar triangles: normals within this angle and planes within this
// distance of each other form one face. CAD vertices are rounded (to about
// 1e-8 m in frustum_wedge.json); these are far above that and far below any
// real difference between faces.
constexpr double kCoplanarAngle_rad = 1e-5;
constexpr double kCoplanarDistance_m = 1e-6;
// Faces whose outward normal has z_w above this are seen from above and used
// for calibration; the vertical sides and the underside (if modelled) are not.
constexpr double kMinUpwardNormal = 0.1;

// The least-squares plane through the vertices of a face's triangles: n is
// the eigenvector of the smallest eigenvalue of their scatter matrix (its
// sign kept along the triangles' outward normal), offset = n . centroid.
void FitPlane(const CadMesh& mesh, SurfaceFace* face) {
  std::vector<int> vertices;
  for (int t : face->triangles) {
    for (int k = 0; k < 3; ++k) vertices.push_back(mesh.triangles[static_cast<size_t>(t)][k]);
  }
  std::sort(vertices.begin(), vertices.end());
  vertices.erase(std::unique(vertices.begin(), vertices.end()), vertices.end());
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (int v : vertices) centroid += mesh.vertices_w[static_cast<size_t>(v)];
  centroid /= static_cast<double>(vertices.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (int v : vertices) {
    const Eigen::Vector3d d = mesh.vertices_w[static_cast<size_t>(v)] - centroid;
    scatter += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(scatter);
  Eigen::Vector3d normal = eigen.eigenvectors().col(0);
  if (normal.dot(face->normal_w) < 0.0) normal = -normal;
  face->normal_w = normal;
  face->offset_m = normal.dot(centroid);
}

// Groups coplanar triangles into faces; names from the definition's "faces"
// list where given (the name of the listed face holding the first triangle).
std::vector<SurfaceFace> GroupPlanarFaces(const CadMesh& mesh,
                                          const std::vector<std::string>& triangle_names) {
  std::vector<SurfaceFace> faces;
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Eigen::Vector3i& triangle = mesh.triangles[t];
    const Eigen::Vector3d& a = mesh.vertices_w[static_cast<size_t>(triangle[0])];
    const Eigen::Vector3d normal =
        (mesh.vertices_w[static_cast<size_t>(triangle[1])] - a)
            .cross(mesh.vertices_w[static_cast<size_t>(triangle[2])] - a)
            .normalized();
    const double offset = normal.dot(a);
    SurfaceFace* face = nullptr;
    for (SurfaceFace& candidate : faces) {
      if (candidate.normal_w.dot(normal) > std::cos(kCoplanarAngle_rad) &&
          std::abs(candidate.offset_m - offset) < kCoplanarDistance_m) {
        face = &candidate;
        break;
      }
    }
    if (face == nullptr) {
      faces.emplace_back();
      face = &faces.back();
      face->normal_w = normal;
      face->offset_m = offset;
      face->name = t < triangle_names.size() && !triangle_names[t].empty()
                       ? triangle_names[t]
                       : "face" + std::to_string(faces.size() - 1);
      face->used_for_calibration = normal.z() > kMinUpwardNormal;
    }
    face->triangles.push_back(static_cast<int>(t));
  }
  for (SurfaceFace& face : faces) FitPlane(mesh, &face);
  return faces;
}

// The object as a triangulated surface grouped into planar faces: what the
// point-to-plane conditions of the 3D path use (paper Section 6).
class CadFrustumTarget : public SurfaceTarget {
 public:
  CadFrustumTarget(CadMesh mesh, const std::vector<std::string>& triangle_names)
      : mesh_(std::move(mesh)), faces_(GroupPlanarFaces(mesh_, triangle_names)) {}

  std::string Name() const override { return "cad_frustum"; }
  const std::vector<Eigen::Vector3d>& Vertices() const override { return mesh_.vertices_w; }
  const std::vector<Eigen::Vector3i>& Triangles() const override { return mesh_.triangles; }
  const std::vector<SurfaceFace>& Faces() const override { return faces_; }

 private:
  CadMesh mesh_;
  std::vector<SurfaceFace> faces_;
};

TargetModel* Create(const std::string& config_json, const std::string& folder,
                    std::string* error) {
  const StatusOr<nlohmann::json> definition = internal::ParseJson(config_json, "definition");
  if (!definition.ok()) {
    *error = "cad_frustum: " + definition.message();
    return nullptr;
  }
  std::string mesh_error;
  std::optional<CadMesh> mesh = ParseCadMesh(*definition, folder, &mesh_error);
  if (!mesh) {
    *error = "cad_frustum: " + mesh_error;
    return nullptr;
  }
  const std::vector<std::string> names = mesh->triangle_names;
  return new CadFrustumTarget(std::move(*mesh), names);
}

}  // namespace
}  // namespace robocal

ROBOCAL_DEFINE_TARGET_PLUGIN("cad_frustum", "0.3.0",
                             "3D object from a triangulated CAD model (frustum on a wedge), "
                             "planar faces for point-to-plane matching",
                             &robocal::Create)
