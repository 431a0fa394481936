// A small, fast renderer of planar targets through a plane-to-image
// homography (a distortion-free pinhole camera), with adaptive supersampling
// at edges. Tests and `robocal bench detect` use it to make images with exact
// truth; the general renderer through any camera model is image_renderer.h.
#pragma once

#include <Eigen/Core>

#include "robocal/rigid3.h"
#include "robocal/target_model.h"

namespace robocal {

struct HomographyRenderOptions {
  int width = 640;
  int height = 480;
  // n x n samples per pixel where the reflectance is not constant over the
  // pixel (its four corners and its centre differ); 1 disables it.
  int supersampling = 8;
  // Grey levels of reflectance 0 and 1 and off the plate, with the meaning
  // of RenderOptions (image_renderer.h, GreyOfSample). The defaults give the
  // full-contrast images the detector tests and benchmarks were tuned on.
  double dark_grey = 0.0;
  double light_grey = 250.0;
  double background_grey = 62.5;
};

// H_i_w for a pinhole camera: p_i ~ K [r1 r2 t] (x_w, y_w, 1)^T with
// K = [f 0 cx; 0 f cy] (pixels; (0, 0) = centre of the top-left pixel).
Eigen::Matrix3d PinholeHomography(double focal_px, double cx, double cy, const Rigid3d& T_s_w);

// Renders the target's Reflectance(x_w, y_w) seen through H_i_w. Each pixel
// integrates the grey of GreyOfSample over its square [u - 1/2, u + 1/2] x
// [v - 1/2, v + 1/2], then QuantiseGrey (image_renderer.h).
GrayImage RenderThroughHomography(const PointTarget& target, const Eigen::Matrix3d& H_i_w,
                                  const HomographyRenderOptions& options);

}  // namespace robocal
