#include "robocal/homography_renderer.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Dense>

#include "robocal/image_renderer.h"

namespace robocal {

Eigen::Matrix3d PinholeHomography(double focal_px, double cx, double cy, const Rigid3d& T_s_w) {
  Eigen::Matrix3d k;
  k << focal_px, 0.0, cx, 0.0, focal_px, cy, 0.0, 0.0, 1.0;
  Eigen::Matrix3d rt;
  rt.col(0) = T_s_w.rotation.col(0);
  rt.col(1) = T_s_w.rotation.col(1);
  rt.col(2) = T_s_w.translation;
  return k * rt;
}

namespace {

class PlaneSampler {
 public:
  PlaneSampler(const PointTarget& target, const Eigen::Matrix3d& H_i_w,
               const HomographyRenderOptions& options)
      : target_(target), H_w_i_(H_i_w.inverse()), options_(options) {}

  // Grey (GreyOfSample) seen at image point (u, v); the background off the
  // plate or where the ray misses the plate's front half-space.
  double At(double u, double v) const {
    const Eigen::Vector3d q = H_w_i_ * Eigen::Vector3d(u, v, 1.0);
    const double rho =
        std::abs(q.z()) < 1e-300 ? -1.0 : target_.Reflectance(q.x() / q.z(), q.y() / q.z());
    return GreyOfSample(rho, options_.dark_grey, options_.light_grey, options_.background_grey);
  }

 private:
  const PointTarget& target_;
  Eigen::Matrix3d H_w_i_;
  const HomographyRenderOptions& options_;
};

}  // namespace

GrayImage RenderThroughHomography(const PointTarget& target, const Eigen::Matrix3d& H_i_w,
                                  const HomographyRenderOptions& options) {
  const int w = options.width, h = options.height, n = std::max(1, options.supersampling);
  PlaneSampler sampler(target, H_i_w, options);
  // Grey at pixel corners (u - 1/2, v - 1/2), one row ahead.
  std::vector<double> upper(w + 1), lower(w + 1);
  for (int x = 0; x <= w; ++x) upper[x] = sampler.At(x - 0.5, -0.5);
  GrayImage image;
  image.width = w;
  image.height = h;
  image.pixels.resize(static_cast<size_t>(w) * h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x <= w; ++x) lower[x] = sampler.At(x - 0.5, y + 0.5);
    for (int x = 0; x < w; ++x) {
      const double centre = sampler.At(x, y);
      double value = centre;
      const bool uniform = upper[x] == centre && upper[x + 1] == centre && lower[x] == centre &&
                           lower[x + 1] == centre;
      if (!uniform && n > 1) {
        double sum = 0.0;
        for (int j = 0; j < n; ++j) {
          for (int i = 0; i < n; ++i) {
            sum += sampler.At(x - 0.5 + (i + 0.5) / n, y - 0.5 + (j + 0.5) / n);
          }
        }
        value = sum / (n * n);
      }
      image.pixels[static_cast<size_t>(y) * w + x] = QuantiseGrey(value);
    }
    std::swap(upper, lower);
  }
  return image;
}

}  // namespace robocal
