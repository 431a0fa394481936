// Helpers shared by the halcon_circles tests (test_halcon_circles.cc,
// test_halcon_circles_border.cc): the built plugin's targets, camera poses
// looking at a plate, images rendered with exact truth through a pinhole
// homography, and detections compared with that truth.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "robocal/rigid3.h"
#include "robocal/target_model.h"

namespace robocal::circle_test {

// T_s_w of a camera on the side z_w * side > 0 of the plate looking at
// `target_w` from `distance`, tilted by `tilt` about the plate's x axis and
// rolled by `roll` about its optical axis. The hexagonal plates are printed
// on their -z side (HALCON convention), the ROS grid on its +z side.
constexpr double kHexSide = -1.0;
constexpr double kRosSide = 1.0;
Rigid3d LookAt(const Eigen::Vector3d& target_w, double distance, double tilt, double roll, double side);

// A target of share/targets/ through the built halcon_circles plugin; null
// (with a test failure) if it does not load.
std::unique_ptr<PointTarget> LoadTarget(const std::string& file);

// A pinhole camera: focal length and principal point in pixels (the image
// centre unless cx, cy are set), image size, pose.
struct Scene {
  double focal_px = 1600.0;
  int width = 640;
  int height = 512;
  double cx = -1.0;  // < 0: (width - 1) / 2
  double cy = -1.0;  // < 0: (height - 1) / 2
  Rigid3d T_s_w;
  std::vector<double> Intrinsics() const {
    return {focal_px, cx < 0.0 ? (width - 1) / 2.0 : cx, cy < 0.0 ? (height - 1) / 2.0 : cy};
  }
};

GrayImage Render(const PointTarget& target, const Scene& scene, int supersampling = 8);

// The projected circle of a control point as a polygon in the image.
std::vector<Eigen::Vector2d> ProjectedOutline(const Scene& scene, const ControlPoint& cp, int vertices = 64);

struct Errors {
  int matched = 0;
  double rms_raw = 0.0;         // ellipse centre vs the true ellipse centre (extraction accuracy)
  Eigen::Vector2d mean_corrected = Eigen::Vector2d::Zero();  // corrected vs projected centre
  double rms_corrected = 0.0;
  double max_corrected = 0.0;
};

Errors Compare(const PointTarget& target, const Scene& scene, const Detection& detection);

}  // namespace robocal::circle_test
