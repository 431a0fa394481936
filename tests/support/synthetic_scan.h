// A quick stand-in scan generator for the matching tests and `robocal bench
// scan-matching` (not the sensor simulator: that is the ray-casting scan
// simulator of the 3D path, which replaces this helper once merged).
//
// A pinhole grid of rays (width x height, field of view fov_x x fov_y, the
// sensor looking along +z_s) is cast against the target's triangles, the
// walls under the mesh's open boundary (extruded down to the table, not part
// of the model: the wedge's sides) and the table plane z_w = table_z_w. The
// nearest hit of each ray becomes a point, with isotropic Gaussian noise;
// a share of the points are outliers in the air along their ray. Partial
// visibility: only the rays inside `window` (fractions of the image,
// [u0, v0, u1, v1]) are kept. Deterministic for a seed.
#pragma once

#include <random>
#include <vector>

#include <Eigen/Core>

#include "robocal/rigid3.h"
#include "robocal/target_model.h"

namespace robocal::testing {

// Labels of the generated points besides the face index (>= 0).
constexpr int kTableLabel = -1;
constexpr int kWallLabel = -2;
constexpr int kOutlierLabel = -3;

struct SyntheticScanOptions {
  int width = 280;
  int height = 175;
  double fov_x_deg = 30.0;
  double fov_y_deg = 20.0;
  double table_z_w = -0.040;
  double table_half_size_m = 1.0;   // the table is the square |x|, |y| <= this in w
  double noise_m = 0.0003;
  double outlier_share = 0.01;
  Eigen::Vector4d window = Eigen::Vector4d(0.0, 0.0, 1.0, 1.0);
  bool with_object = true;
  // A second, unmodelled box on the table (clutter), centre and size in w.
  bool with_clutter_box = false;
  Eigen::Vector3d clutter_centre_w = Eigen::Vector3d(0.0, 0.0, -0.02);
  Eigen::Vector3d clutter_size_m = Eigen::Vector3d(0.06, 0.04, 0.04);
  unsigned seed = 1;
};

struct SyntheticScan {
  std::vector<Eigen::Vector3d> points_s;
  std::vector<int> labels;        // face index, kTableLabel, kWallLabel or kOutlierLabel
  int object_points_in_view = 0;  // object hits of the whole field of view
  int object_points_kept = 0;     // ... of them inside the window
  double VisibleShare() const {
    return object_points_in_view > 0 ? double(object_points_kept) / object_points_in_view : 0.0;
  }
};

SyntheticScan CastScan(const SurfaceTarget& target, const Rigid3d& T_s_w,
                       const SyntheticScanOptions& options);

// A sensor pose looking at the object from `distance_m` with the viewing
// direction at most max_tilt_deg from -z_w, a random roll about the
// viewing direction, and the aim point up to aim_jitter_m from (0, 0, -0.018).
Rigid3d RandomViewOfObject(std::mt19937* random, double min_distance_m, double max_distance_m,
                           double max_tilt_deg, double aim_jitter_m);

}  // namespace robocal::testing
