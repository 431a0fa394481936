// The scan simulator: what a projector-camera 3D sensor (e.g. a Zivid Two)
// measures of a SurfaceTarget standing on a table, from a sensor pose T_s_w
// (docs/simulation.md "Scans").
//
// Geometry (frame s of the sensor = its camera; z along the optical axis):
//   camera ray of pixel (u, v):  r_s = ((u - c_u) / f, (v - c_v) / f, 1),
//   the nearest hit q of C_w + t R_w_s r_s with the object (SurfaceIndex::
//   Raycast, all faces, used or not) or the finite table plane z_w = table_z,
//   depth z_s = t. A point exists only when
//     - z_s lies in the working range [min_range, max_range];
//     - the surface faces the camera and the projector at incidence angles
//       (between the face normal and the direction to the camera / projector
//       centre) of at most max_incidence: no points on grazing faces;
//     - the projector centre P_w = T_w_s * projector_s sees q unoccluded:
//       the segment q -> P_w hits no triangle (shadows).
//   Noise: p_s + L e, e ~ N(0, I), L L^T = PointSensor::PointCovariance(p_s)
//   (isotropic or along the ray: the sensor plugin's model). Outliers: a
//   share of the points moved along their ray by a uniform offset in
//   +-outlier_range.
// Each image row draws from its own random stream (seed, row), so a scan is
// the same for a given seed whatever the number of threads.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "robocal/rigid3.h"
#include "robocal/sensor_model.h"
#include "robocal/surface_index.h"

namespace robocal {

// A Zivid Two (data sheet: 1944 x 1200 px, working range 0.3-1.2 m, field
// of view about 750 x 470 mm at 700 mm). Focal length and baseline are
// assumptions that reproduce that field of view and the sensor's size:
// f = 1820 px (56 x 36 degrees), projector 135 mm beside the camera along x_s.
struct ProjectorCameraGeometry {
  int width_px = 1944;
  int height_px = 1200;
  double focal_px = 1820.0;
  double principal_u_px = 971.5;  // image centre of 1944 x 1200
  double principal_v_px = 599.5;
  Eigen::Vector3d projector_s = Eigen::Vector3d(0.135, 0.0, 0.0);  // projector centre in s, m
  double min_range_m = 0.3;
  double max_range_m = 1.2;
  double max_incidence_rad = 75.0 * M_PI / 180.0;
  // Every pixel_stride-th row and column is cast (1 = full resolution).
  int pixel_stride = 1;
};

// The finite table the object stands on: the rectangle |x_w - centre_x| <=
// half_x, |y_w - centre_y| <= half_y of the plane z_w = z. Disabled when
// half_x or half_y is 0.
struct TablePlane {
  double z_w = 0.0;
  double centre_x_w = 0.0;
  double centre_y_w = 0.0;
  double half_x = 0.0;
  double half_y = 0.0;
  bool Enabled() const { return half_x > 0.0 && half_y > 0.0; }
};

struct ScanOptions {
  ProjectorCameraGeometry geometry;
  TablePlane table;
  bool add_noise = true;          // with the sensor's PointCovariance
  double outlier_fraction = 0.0;  // share of the points made outliers, [0, 1]
  double outlier_range_m = 0.05;
  std::uint64_t seed = 1;
  int threads = 2;
};

// Labels of SimulatedScan::surface besides face indices (>= 0).
constexpr int kTableSurface = -1;
constexpr int kOutlierSurface = -2;

struct SimulatedScan {
  std::vector<Eigen::Vector3d> points_s;  // sensor frame, metres
  std::vector<int> surface;               // face index, kTableSurface or kOutlierSurface
  // Why rays gave no point (counts over all cast rays).
  long long rays = 0;
  long long missed = 0;        // hit neither object nor table
  long long out_of_range = 0;  // depth outside the working range
  long long grazing = 0;       // incidence beyond max_incidence (camera or projector)
  long long shadowed = 0;      // the projector does not see the point
};

// Casts all rays of `options.geometry` from T_s_w. `sensor` supplies the
// noise covariance (ignored when add_noise is false).
SimulatedScan SimulateScan(const SurfaceIndex& object, const Rigid3d& T_s_w,
                           const PointSensor& sensor, const ScanOptions& options);

// Whether the surface point q_w with outward normal n_w would be measured
// from T_s_w (the tests above except noise): in the image, in range, not
// grazing, unoccluded from camera and projector.
bool SurfacePointVisible(const SurfaceIndex& object, const Rigid3d& T_s_w,
                         const ProjectorCameraGeometry& geometry, const Eigen::Vector3d& q_w,
                         const Eigen::Vector3d& n_w);

// Points spread over the used faces of `object` (a triangular lattice of
// about `count` points, proportional to area), with their face normals: the
// samples of VisibleFraction.
struct SurfaceSamples {
  std::vector<Eigen::Vector3d> points_w;
  std::vector<Eigen::Vector3d> normals_w;
};
// Deterministic (a fixed internal seed).
SurfaceSamples SampleUsedFaces(const SurfaceIndex& object, int count);

// The share of `samples` that SurfacePointVisible from T_s_w: how much of
// the calibration faces a scan would see.
double VisibleFraction(const SurfaceIndex& object, const Rigid3d& T_s_w,
                       const ProjectorCameraGeometry& geometry, const SurfaceSamples& samples);

}  // namespace robocal
