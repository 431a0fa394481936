// Ray-casting renderer of planar targets (formulas in image_renderer.h,
// docs/rendering.md).
#include "robocal/image_renderer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>
#include <thread>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "robocal/file_io.h"

namespace robocal {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

int ResolveThreads(int requested) {
  if (requested > 0) return requested;
  const unsigned hw = std::thread::hardware_concurrency();
  return hw == 0 ? 1 : static_cast<int>(hw);
}

// Deterministic 64-bit hash (splitmix64 finaliser): the per-sample jitter
// depends on the pixel only, so images are reproducible and thread-safe.
std::uint64_t SplitMix64(std::uint64_t z) {
  z += 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// Runs body(row) for row in [0, rows) on `threads` threads, interleaved.
template <typename Body>
void ParallelRows(int rows, int threads, const Body& body) {
  threads = std::max(1, std::min(threads, rows));
  if (threads == 1) {
    for (int r = 0; r < rows; ++r) body(r);
    return;
  }
  std::vector<std::thread> workers;
  workers.reserve(static_cast<size_t>(threads));
  for (int t = 0; t < threads; ++t) {
    workers.emplace_back([t, threads, rows, &body]() {
      for (int r = t; r < rows; r += threads) body(r);
    });
  }
  for (auto& w : workers) w.join();
}

}  // namespace

bool RenderOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& message) {
    if (error) *error = message;
    return false;
  };
  if (width < 0 || height < 0) return fail("width/height: expected >= 0");
  if (supersampling < 1 || supersampling > 16) return fail("supersampling: expected 1..16");
  if (!(vignetting >= 0.0 && vignetting <= 1.0)) return fail("vignetting: expected 0..1");
  if (!(blur_sigma_px >= 0.0 && blur_sigma_px <= 50.0)) return fail("blur_sigma_px: expected 0..50");
  if (!(noise_sigma_grey >= 0.0)) return fail("noise_sigma_grey: expected >= 0");
  if (!lighting_gradient.allFinite() || lighting_gradient.cwiseAbs().maxCoeff() >= 2.0)
    return fail("lighting_gradient: expected |g| < 2 (the factor must stay positive)");
  for (double g : {dark_grey, light_grey, background_grey}) {
    if (!(g >= 0.0 && g <= 255.0)) return fail("dark_grey/light_grey/background_grey: expected 0..255");
  }
  if (num_threads < 0) return fail("num_threads: expected >= 0");
  return true;
}

bool PixelRayGrid::RayAt(double x, double y, Eigen::Vector3d* ray_s) const {
  // Corner (i, j) sits at image position (i - 1/2, j - 1/2).
  const double u = x + 0.5, v = y + 0.5;
  if (!(u >= 0.0 && v >= 0.0 && u <= width && v <= height)) return false;
  const int i = std::min(static_cast<int>(u), width - 1);
  const int j = std::min(static_cast<int>(v), height - 1);
  const double fu = u - i, fv = v - j;
  const size_t stride = static_cast<size_t>(width) + 1;
  const size_t k = static_cast<size_t>(j) * stride + static_cast<size_t>(i);
  const Eigen::Vector2d r = (1.0 - fv) * ((1.0 - fu) * rays[k] + fu * rays[k + 1]) +
                            fv * ((1.0 - fu) * rays[k + stride] + fu * rays[k + stride + 1]);
  if (!r.allFinite()) return false;
  *ray_s << r.x(), r.y(), 1.0;
  return true;
}

StatusOr<std::shared_ptr<const PixelRayGrid>> ComputePixelRayGrid(
    const ProjectiveSensor& sensor, const std::vector<double>& intrinsics, int width, int height,
    int num_threads) {
  if (!sensor.IsProjective())
    return Status::Error("render: sensor '" + sensor.Name() + "' is not projective");
  if (static_cast<int>(intrinsics.size()) != sensor.NumParameters()) {
    std::ostringstream m;
    m << "render: intrinsics: expected " << sensor.NumParameters() << " values for sensor '"
      << sensor.Name() << "', got " << intrinsics.size();
    return Status::Error(m.str());
  }
  if (width <= 0 || height <= 0)
    return Status::Error("render: image size: expected width and height > 0 (from the options "
                         "or the sensor model)");
  auto grid = std::make_shared<PixelRayGrid>();
  grid->width = width;
  grid->height = height;
  grid->intrinsics = intrinsics;
  grid->sensor_name = sensor.Name() + "/" + sensor.DistortionModel();
  const size_t stride = static_cast<size_t>(width) + 1;
  grid->rays.assign(stride * (static_cast<size_t>(height) + 1), Eigen::Vector2d(kNaN, kNaN));
  ParallelRows(height + 1, ResolveThreads(num_threads), [&](int j) {
    Eigen::Vector3d ray;
    for (int i = 0; i <= width; ++i) {
      if (sensor.Unproject(intrinsics.data(), Eigen::Vector2d(i - 0.5, j - 0.5), &ray) &&
          ray.allFinite() && std::abs(ray.z()) > 0.0) {
        grid->rays[static_cast<size_t>(j) * stride + static_cast<size_t>(i)] =
            Eigen::Vector2d(ray.x() / ray.z(), ray.y() / ray.z());
      }
    }
  });
  return std::shared_ptr<const PixelRayGrid>(std::move(grid));
}

StatusOr<std::shared_ptr<const PixelRayGrid>> PixelRayCache::Get(
    const ProjectiveSensor& sensor, const std::vector<double>& intrinsics, int width, int height,
    int num_threads) {
  const std::string name = sensor.Name() + "/" + sensor.DistortionModel();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& g : grids_) {
      if (g->width == width && g->height == height && g->sensor_name == name &&
          g->intrinsics == intrinsics)
        return g;
    }
  }
  auto grid = ComputePixelRayGrid(sensor, intrinsics, width, height, num_threads);
  if (!grid.ok()) return grid;
  std::lock_guard<std::mutex> lock(mutex_);
  grids_.push_back(*grid);
  if (static_cast<int>(grids_.size()) > std::max(1, capacity_)) grids_.erase(grids_.begin());
  return grid;
}

StatusOr<GrayImage> RenderTargetImage(const PointTarget& target, const ProjectiveSensor& sensor,
                                      const std::vector<double>& intrinsics, const Rigid3d& T_s_w,
                                      const RenderOptions& options, PixelRayCache* cache) {
  std::string error;
  if (!options.IsValid(&error)) return Status::Error("render options: " + error);
  if (!target.IsPlanar())
    return Status::Error("render: target '" + target.Name() + "' is not planar");
  const int width = options.width > 0 ? options.width : sensor.ImageWidth();
  const int height = options.height > 0 ? options.height : sensor.ImageHeight();
  const int threads = ResolveThreads(options.num_threads);
  auto grid_or = cache ? cache->Get(sensor, intrinsics, width, height, threads)
                       : ComputePixelRayGrid(sensor, intrinsics, width, height, threads);
  if (!grid_or.ok()) return grid_or.status();
  const PixelRayGrid& grid = **grid_or;

  // Plate plane in s: n_s . p_s = d_s; a plate point p_w = R^T (lambda r - t),
  // so x_w = lambda (R^T r).x - (R^T t).x, and likewise y_w.
  const Eigen::Matrix3d R_w_s = T_s_w.rotation.transpose();
  const Eigen::Vector3d n_s = T_s_w.rotation.col(2);
  const double d_s = n_s.dot(T_s_w.translation);
  const Eigen::Vector3d t_w = R_w_s * T_s_w.translation;

  const int n = options.supersampling;
  const double inv_n2 = 1.0 / (n * n);
  const double x_c = 0.5 * (width - 1), y_c = 0.5 * (height - 1);
  cv::Mat radiance(height, width, CV_32F);
  const size_t stride = static_cast<size_t>(width) + 1;
  ParallelRows(height, threads, [&](int y) {
    float* row = radiance.ptr<float>(y);
    Eigen::Vector3d ray;
    for (int x = 0; x < width; ++x) {
      // The pixel's cell of the corner grid; sample (i, j) at the cell
      // fractions of image_renderer.h, rays interpolated as in
      // PixelRayGrid::RayAt.
      const size_t k = static_cast<size_t>(y) * stride + static_cast<size_t>(x);
      const Eigen::Vector2d& r00 = grid.rays[k];
      const Eigen::Vector2d& r10 = grid.rays[k + 1];
      const Eigen::Vector2d& r01 = grid.rays[k + stride];
      const Eigen::Vector2d& r11 = grid.rays[k + stride + 1];
      const bool valid = r00.allFinite() && r10.allFinite() && r01.allFinite() && r11.allFinite();
      // (R_w_s r, n_s . r) is linear in r, so it is interpolated directly
      // from its values at the four corners: one 4-vector per corner.
      Eigen::Vector4d c00, c10, c01, c11;
      if (valid) {
        auto corner = [&](const Eigen::Vector2d& r) {
          const Eigen::Vector3d ray3(r.x(), r.y(), 1.0);
          Eigen::Vector4d c;
          c << R_w_s * ray3, n_s.dot(ray3);
          return c;
        };
        c00 = corner(r00);
        c10 = corner(r10);
        c01 = corner(r01);
        c11 = corner(r11);
      }
      double sum = 0.0;
      for (int j = 0; j < n; ++j) {
        for (int i = 0; i < n; ++i) {
          double fu = (i + 0.5) / n, fv = (j + 0.5) / n;
          if (options.jitter) {
            const std::uint64_t h = SplitMix64((static_cast<std::uint64_t>(y) << 40) ^
                                               (static_cast<std::uint64_t>(x) << 16) ^
                                               static_cast<std::uint64_t>(j * n + i));
            fu = (i + static_cast<double>(h >> 40) * 0x1p-24) / n;
            fv = (j + static_cast<double>((h >> 16) & 0xFFFFFF) * 0x1p-24) / n;
          }
          double rho = -1.0;  // off the plate unless the ray hits it
          if (valid) {
            const Eigen::Vector4d q = (1.0 - fv) * ((1.0 - fu) * c00 + fu * c10) +
                                      fv * ((1.0 - fu) * c01 + fu * c11);
            const double lambda = q[3] != 0.0 ? d_s / q[3] : -1.0;
            if (lambda > 0.0) {
              rho = target.Reflectance(lambda * q[0] - t_w.x(), lambda * q[1] - t_w.y());
            }
          }
          sum += GreyOfSample(rho, options.dark_grey, options.light_grey, options.background_grey);
        }
      }
      double factor = 1.0 + options.lighting_gradient.x() * (x - x_c) / width +
                      options.lighting_gradient.y() * (y - y_c) / height;
      if (options.vignetting > 0.0 && grid.RayAt(x, y, &ray)) {
        const double cos2 = 1.0 / ray.squaredNorm();
        factor *= (1.0 - options.vignetting) + options.vignetting * cos2 * cos2;
      }
      row[x] = static_cast<float>(sum * inv_n2 * factor);
    }
  });

  if (options.blur_sigma_px > 0.0) {
    cv::GaussianBlur(radiance, radiance, cv::Size(0, 0), options.blur_sigma_px,
                     options.blur_sigma_px, cv::BORDER_REPLICATE);
  }
  GrayImage image;
  image.width = width;
  image.height = height;
  image.pixels.resize(static_cast<size_t>(width) * height);
  std::mt19937_64 rng(options.noise_seed);
  std::normal_distribution<double> noise(0.0, options.noise_sigma_grey > 0.0 ? options.noise_sigma_grey : 1.0);
  for (int y = 0; y < height; ++y) {
    const float* row = radiance.ptr<float>(y);
    for (int x = 0; x < width; ++x) {
      double g = row[x];
      if (options.noise_sigma_grey > 0.0) g += noise(rng);
      image.pixels[static_cast<size_t>(y) * width + x] = QuantiseGrey(g);
    }
  }
  return image;
}

Status WritePng(const GrayImage& image, const std::string& path) {
  if (image.width <= 0 || image.height <= 0 ||
      image.pixels.size() != static_cast<size_t>(image.width) * image.height)
    return Status::Error(path + ": cannot write PNG: image is empty or inconsistent");
  const cv::Mat mat(image.height, image.width, CV_8U,
                    const_cast<std::uint8_t*>(image.pixels.data()));
  return WriteFileAtomically(path, [&mat](std::string* bytes) {
    std::vector<std::uint8_t> png;
    try {
      if (!cv::imencode(".png", mat, png)) return Status::Error("PNG encoding failed");
    } catch (const cv::Exception& e) {
      return Status::Error(std::string("PNG encoding failed: ") + e.what());
    }
    bytes->assign(png.begin(), png.end());
    return Status::Ok();
  });
}

StatusOr<GrayImage> ReadGrayImage(const std::string& path) {
  cv::Mat mat;
  try {
    mat = cv::imread(path, cv::IMREAD_GRAYSCALE);
  } catch (const cv::Exception& e) {
    return Status::Error(path + ": cannot read image: " + e.what());
  }
  if (mat.empty()) return Status::Error(path + ": cannot read image (missing or not an image)");
  if (mat.depth() != CV_8U) mat.convertTo(mat, CV_8U);
  GrayImage image;
  image.width = mat.cols;
  image.height = mat.rows;
  image.pixels.resize(static_cast<size_t>(mat.cols) * mat.rows);
  for (int y = 0; y < mat.rows; ++y)
    std::copy(mat.ptr<std::uint8_t>(y), mat.ptr<std::uint8_t>(y) + mat.cols,
              image.pixels.begin() + static_cast<std::ptrdiff_t>(y) * mat.cols);
  return image;
}

}  // namespace robocal
