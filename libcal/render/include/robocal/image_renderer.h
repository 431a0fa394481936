// Renders grey images of a planar calibration target seen through any
// projective sensor model (docs/rendering.md). No VTK: a ray caster.
//
// For each pixel, n x n stratified sub-pixel samples
//   (x - 1/2 + (i + u_ij)/n,  y - 1/2 + (j + v_ij)/n),   i, j = 0..n-1
// (pixel (x, y) covers [x - 1/2, x + 1/2] x [y - 1/2, y + 1/2]; (0, 0) is the
// centre of the top-left pixel), with jitter u_ij, v_ij uniform in [0, 1)
// from a hash of (x, y, i, j) (or 1/2 without jitter). Any regular lattice
// quantises edges along its own directions (the plain grid: an image-axis
// edge to 1/n px, a bias of up to 1/(2n) px that never averages out along
// the edge); jitter turns that into zero-mean noise. The samples are
// unprojected to rays r_s (z = 1),
// intersected with the plate plane z_w = 0,
//   p_s = lambda r_s,  lambda = (n_s . t_s_w) / (n_s . r_s),  n_s = R_s_w e_z,
//   p_w = T_s_w^-1 p_s,
// and the target's Reflectance(x_w, y_w) is averaged over the samples (box
// filter = the pixel's area integral). Lens distortion comes with the sensor
// model's Unproject, partial views happen by themselves. Then, in this order:
//   grey  = dark + (light - dark) * reflectance      (background where the ray misses)
//   grey *= lighting(x, y) * vignetting(ray)
//   grey  = Gaussian blur (defocus), + Gaussian noise, rounded and clamped to 0..255.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "robocal/rigid3.h"
#include "robocal/sensor_model.h"
#include "robocal/status.h"
#include "robocal/target_model.h"

namespace robocal {

// The one grey-level convention of both renderers (this one and
// homography_renderer.h, whose options carry the same three levels): a
// sample on the plate with reflectance rho in [0, 1] has
//   grey = dark + (light - dark) * min(rho, 1),
// a sample off the plate (Reflectance < 0) or whose ray misses it has
// `background`. A pixel is the mean grey of its samples, then QuantiseGrey.
inline double GreyOfSample(double reflectance, double dark, double light, double background) {
  return reflectance < 0.0 ? background : dark + (light - dark) * std::min(reflectance, 1.0);
}

// 8-bit grey value: clamped to [0, 255], rounded to the nearest integer.
inline std::uint8_t QuantiseGrey(double grey) {
  return static_cast<std::uint8_t>(std::lround(std::clamp(grey, 0.0, 255.0)));
}

struct RenderOptions {
  // Image size; 0 takes the sensor's ImageWidth() / ImageHeight().
  int width = 0;
  int height = 0;
  // n: n x n samples per pixel (anti-aliasing), jittered within their
  // strata unless `jitter` is false.
  int supersampling = 3;
  bool jitter = true;
  // Grey levels of reflectance 0 and 1, and of rays that miss the plate
  // (GreyOfSample).
  double dark_grey = 30.0;
  double light_grey = 220.0;
  double background_grey = 100.0;
  // Vignetting v in [0, 1]: factor (1 - v) + v cos^4(theta), theta = angle of
  // the pixel's ray to the optical axis (cos theta = 1 / |r_s| for z = 1).
  double vignetting = 0.0;
  // Uneven lighting, a linear gradient across the image: factor
  //   1 + gx (x - x_c) / W + gy (y - y_c) / H,   (x_c, y_c) = image centre,
  // i.e. gx is the relative brightness change from the left to the right edge.
  Eigen::Vector2d lighting_gradient = Eigen::Vector2d::Zero();
  // Defocus blur: Gaussian point spread with this sigma [px]; 0 = none.
  double blur_sigma_px = 0.0;
  // Additive Gaussian noise with this sigma [grey levels]; 0 = none.
  double noise_sigma_grey = 0.0;
  std::uint64_t noise_seed = 1;
  // Worker threads over image rows; 0 = all hardware threads.
  int num_threads = 0;

  // True when every field is in range; otherwise *error names the field.
  bool IsValid(std::string* error) const;
};

// Rays r_s (z = 1) through the pixel corners (x - 1/2, y - 1/2), x = 0..W,
// y = 0..H, of one camera with fixed intrinsics. Sub-pixel rays are
// interpolated bilinearly between them: the unprojection is smooth, so the
// interpolation error is ~ (1/8) |d^2 r / d pixel^2| (below 1e-4 px for the
// paper's camera, docs/rendering.md), while the sensor model is called only
// (W + 1)(H + 1) times instead of W H n^2.
struct PixelRayGrid {
  int width = 0;   // image size in pixels
  int height = 0;
  std::vector<double> intrinsics;
  std::string sensor_name;
  // (width + 1) * (height + 1) entries, row-major; (x, y) of the ray, NaN
  // where the sensor model could not unproject.
  std::vector<Eigen::Vector2d> rays;

  // The ray through an image position (x, y), bilinear between the corners;
  // false outside the grid or next to a corner that failed.
  bool RayAt(double x, double y, Eigen::Vector3d* ray_s) const;
};

// Builds the corner-ray grid (parallel over rows).
StatusOr<std::shared_ptr<const PixelRayGrid>> ComputePixelRayGrid(
    const ProjectiveSensor& sensor, const std::vector<double>& intrinsics, int width, int height,
    int num_threads = 0);

// Keeps the ray grids of the last few cameras, so that a series of captures
// with equal intrinsics unprojects once. Thread-safe.
class PixelRayCache {
 public:
  explicit PixelRayCache(int capacity = 4) : capacity_(capacity) {}
  StatusOr<std::shared_ptr<const PixelRayGrid>> Get(const ProjectiveSensor& sensor,
                                                    const std::vector<double>& intrinsics,
                                                    int width, int height, int num_threads = 0);

 private:
  int capacity_;
  std::mutex mutex_;
  std::vector<std::shared_ptr<const PixelRayGrid>> grids_;  // most recent last
};

// Renders `target` (must be planar) seen by a projective `sensor` with
// `intrinsics` from pose T_s_w (p_s = T_s_w p_w). `cache` may be null.
// Errors: options invalid, sensor not projective, no image size, wrong
// number of intrinsics.
StatusOr<GrayImage> RenderTargetImage(const PointTarget& target, const ProjectiveSensor& sensor,
                                      const std::vector<double>& intrinsics, const Rigid3d& T_s_w,
                                      const RenderOptions& options,
                                      PixelRayCache* cache = nullptr);

// Writes an 8-bit PNG: encodes in memory, then WriteFileAtomically
// (robocal/file_io.h). Errors name the path.
Status WritePng(const GrayImage& image, const std::string& path);

// Reads a PNG/any image OpenCV reads as 8-bit grey. Errors name the path.
StatusOr<GrayImage> ReadGrayImage(const std::string& path);

}  // namespace robocal
