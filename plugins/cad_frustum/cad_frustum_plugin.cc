// The cad_frustum target plugin: a 3D (non-planar) calibration object
// described by a triangulated CAD model, e.g. share/targets/frustum_wedge.json
// (the paper's sheet-of-light object, Section 5.2 and Fig. 2b). Its control
// points are the mesh vertices. The object is observed by 3D sensors and is
// matched in point clouds; image detection does not apply to it.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cad_mesh.h"
#include "robocal/plugin_abi.h"

namespace robocal {
namespace {

// Uniform matte surface for the image simulator (the body is light grey).
constexpr double kBodyReflectance = 0.8;

class CadFrustumTarget : public TargetModel {
 public:
  explicit CadFrustumTarget(CadMesh mesh) : mesh_(std::move(mesh)) {
    for (size_t i = 0; i < mesh_.vertices_w.size(); ++i) {
      ControlPoint point;
      point.id = static_cast<int>(i);
      point.p_w = mesh_.vertices_w[i];
      control_points_.push_back(point);
    }
  }

  std::string Name() const override { return "cad_frustum"; }
  const std::vector<ControlPoint>& ControlPoints() const override { return control_points_; }
  bool IsPlanar() const override { return false; }

  // The footprint of the mesh in the x-y plane of w: [x0, x1] x [y0, y1].
  Eigen::Vector4d PlateExtent() const override { return mesh_.FootprintXY(); }

  double Reflectance(double x, double y) const override {
    const Eigen::Vector4d extent = mesh_.FootprintXY();
    const bool inside = x >= extent[0] && x <= extent[1] && y >= extent[2] && y <= extent[3];
    return inside ? kBodyReflectance : -1.0;
  }

  Detection Detect(const GrayImage&) const override {
    Detection detection;
    detection.found = false;
    detection.message =
        "cad_frustum: image detection does not apply; this target is matched in point clouds";
    return detection;
  }

 private:
  CadMesh mesh_;
  std::vector<ControlPoint> control_points_;
};

TargetModel* Create(const std::string& config_json, const std::string&, std::string* error) {
  nlohmann::json definition;
  try {
    definition = nlohmann::json::parse(config_json);
  } catch (const nlohmann::json::parse_error& e) {
    *error = std::string("cad_frustum: definition is not valid JSON: ") + e.what();
    return nullptr;
  }
  std::string mesh_error;
  std::optional<CadMesh> mesh = ParseCadMesh(definition, &mesh_error);
  if (!mesh) {
    *error = "cad_frustum: " + mesh_error;
    return nullptr;
  }
  return new CadFrustumTarget(std::move(*mesh));
}

}  // namespace
}  // namespace robocal

ROBOCAL_DEFINE_TARGET_PLUGIN("cad_frustum", "0.2.0",
                             "3D object from a triangulated CAD model (frustum on a wedge); "
                             "matched in point clouds, not in images",
                             &robocal::Create)
