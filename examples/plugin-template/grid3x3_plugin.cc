// Template of an out-of-tree target plugin: a planar 3 x 3 grid of dark
// circular marks on a light plate. Copy this folder, rename the plugin in
// CMakeLists.txt and in ROBOCAL_DEFINE_TARGET_PLUGIN (the name must match the
// file name librobocal_<name>.so), and fill in your geometry and detector.
#include <string>
#include <vector>

#include "robocal/plugin_abi.h"

namespace {

constexpr double kSpacing = 0.030;     // m between neighbouring marks
constexpr double kMarkRadius = 0.006;  // m
constexpr double kBorder = 0.015;      // m of plate around the outer marks

class Grid3x3Target : public robocal::PointTarget {
 public:
  Grid3x3Target() {
    // Control points in w (z = 0), ids row by row, the centre mark at the origin.
    for (int row = 0; row < 3; ++row) {
      for (int column = 0; column < 3; ++column) {
        robocal::ControlPoint point;
        point.id = row * 3 + column;
        point.p_w = Eigen::Vector3d((column - 1) * kSpacing, (row - 1) * kSpacing, 0.0);
        point.radius = kMarkRadius;
        points_.push_back(point);
      }
    }
  }

  std::string Name() const override { return "grid3x3"; }
  const std::vector<robocal::ControlPoint>& ControlPoints() const override { return points_; }

  Eigen::Vector4d PlateExtent() const override {
    const double half = kSpacing + kBorder;
    return Eigen::Vector4d(-half, half, -half, half);
  }

  // Dark marks (0.1) on a light plate (0.9); negative outside the plate.
  double Reflectance(double x, double y) const override {
    const Eigen::Vector4d extent = PlateExtent();
    if (x < extent[0] || x > extent[1] || y < extent[2] || y > extent[3]) return -1.0;
    for (const robocal::ControlPoint& point : points_) {
      if ((Eigen::Vector2d(x, y) - point.p_w.head<2>()).norm() <= kMarkRadius) return 0.1;
    }
    return 0.9;
  }

  // A real plugin finds and identifies its marks here.
  robocal::Detection Detect(const robocal::GrayImage&) const override {
    robocal::Detection detection;
    detection.found = false;
    detection.message = "grid3x3: the template plugin has no detector";
    return detection;
  }

 private:
  std::vector<robocal::ControlPoint> points_;
};

robocal::TargetModel* Create(const std::string&, const std::string&, std::string*) {
  return new Grid3x3Target();
}

}  // namespace

ROBOCAL_DEFINE_TARGET_PLUGIN("grid3x3", "1.0.0", "template: 3 x 3 grid of circular marks",
                             &Create)
