// Tests of the ray-casting image renderer (libcal/include/robocal/image_renderer.h).
#include "robocal/image_renderer.h"

#include <chrono>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <gtest/gtest.h>

#include "render_test_util.h"

namespace robocal {
namespace {

using testing::HalfPlaneTestTarget;
using testing::PinholeTestCamera;

Rigid3d FrontalAt(double distance) {
  Rigid3d T_s_w;
  T_s_w.translation = Eigen::Vector3d(0.0, 0.0, distance);
  return T_s_w;
}

double MeanGrey(const GrayImage& image) {
  double sum = 0.0;
  for (auto p : image.pixels) sum += p;
  return sum / image.pixels.size();
}

TEST(ImageRenderer, PlateFillingTheViewHasItsGreyLevel) {
  const PinholeTestCamera camera(64, 48);
  const std::vector<double> k = {100.0, 31.5, 23.5};
  RenderOptions options;  // dark 30, light 220
  for (double reflectance : {1.0, 0.5, 0.0}) {
    const HalfPlaneTestTarget plate(reflectance, 10.0);
    auto image = RenderTargetImage(plate, camera, k, FrontalAt(1.0), options);
    ASSERT_TRUE(image.ok()) << image.message();
    EXPECT_EQ(image->width, 64);
    EXPECT_EQ(image->height, 48);
    const double expected = 30.0 + 190.0 * reflectance;
    EXPECT_NEAR(MeanGrey(*image), expected, 0.5) << "reflectance " << reflectance;
    for (auto p : image->pixels) ASSERT_NEAR(p, expected, 0.5);
  }
}

TEST(ImageRenderer, RaysMissingThePlateGetTheBackground) {
  const PinholeTestCamera camera(32, 32);
  const std::vector<double> k = {50.0, 15.5, 15.5};
  RenderOptions options;
  options.background_grey = 77.0;
  const HalfPlaneTestTarget plate(1.0, 10.0);
  // Plate behind the camera: no ray hits it.
  auto behind = RenderTargetImage(plate, camera, k, FrontalAt(-1.0), options);
  ASSERT_TRUE(behind.ok());
  for (auto p : behind->pixels) ASSERT_EQ(p, 77);
  // A small plate in the middle: the corners see the background, the centre the plate.
  const HalfPlaneTestTarget small(1.0, 0.05);
  auto partial = RenderTargetImage(small, camera, k, FrontalAt(1.0), options);
  ASSERT_TRUE(partial.ok());
  EXPECT_EQ(partial->at(0, 0), 77);
  EXPECT_EQ(partial->at(16, 16), 220);
}

// Edge position of a straight, roughly vertical edge in row y by the area
// rule: for pixel-area sampling, sum_k u_k over a row window [a, b] equals
// the light length b + 1/2 - x_e exactly (u = normalised grey).
double RowEdge(const GrayImage& image, int y, int a, int b, double dark, double light) {
  double sum = 0.0;
  for (int x = a; x <= b; ++x) sum += (image.at(x, y) - dark) / (light - dark);
  return b + 0.5 - sum;
}

struct EdgeErrors {
  double line_max = 0.0;  // max |fitted line - truth| over the rows [px]
  double row_rms = 0.0;   // RMS of the per-row edge positions [px]
};

// Renders a half plane on a tilted plate and compares the fitted image edge
// with the projection of the true edge line.
EdgeErrors MeasureEdge(int supersampling) {
  const int width = 160, height = 120;
  const PinholeTestCamera camera(width, height);
  const std::vector<double> k = {400.0, 79.5, 59.5};
  // Edge line in w: x cos(a) + y sin(a) = 0.01, a = 12 deg; dark on the left.
  const double a = 12.0 * M_PI / 180.0;
  const Eigen::Vector3d line(std::cos(a), std::sin(a), 0.01);
  const HalfPlaneTestTarget target(1.0, 5.0, line);
  Rigid3d T_s_w = RotationY(25.0 * M_PI / 180.0) * RotationX(-10.0 * M_PI / 180.0);
  T_s_w.translation = Eigen::Vector3d(0.0, 0.0, 1.0);
  RenderOptions options;
  options.supersampling = supersampling;
  auto image = RenderTargetImage(target, camera, k, T_s_w, options);
  EXPECT_TRUE(image.ok());

  // Truth: the image of the line through two of its points (a pinhole maps lines to lines).
  auto project = [&](const Eigen::Vector3d& p_w) {
    Eigen::Vector2d pixel;
    camera.Project(k.data(), T_s_w * p_w, &pixel, nullptr, nullptr);
    return pixel;
  };
  const Eigen::Vector3d dir(-std::sin(a), std::cos(a), 0.0);
  const Eigen::Vector3d base = 0.01 * Eigen::Vector3d(std::cos(a), std::sin(a), 0.0);
  const Eigen::Vector2d p0 = project(base - 0.2 * dir), p1 = project(base + 0.2 * dir);
  auto truth_x = [&](double y) { return p0.x() + (p1.x() - p0.x()) * (y - p0.y()) / (p1.y() - p0.y()); };

  std::vector<double> ys, xs;
  double sq = 0.0;
  for (int y = 5; y < height - 5; ++y) {
    const int centre = static_cast<int>(std::lround(truth_x(y)));
    if (centre < 10 || centre > width - 11) continue;
    const double x_e = RowEdge(*image, y, centre - 8, centre + 8, 30.0, 220.0);
    ys.push_back(y);
    xs.push_back(x_e);
    sq += (x_e - truth_x(y)) * (x_e - truth_x(y));
  }
  EXPECT_GT(ys.size(), 80u);
  // Least-squares line x = c0 + c1 y.
  Eigen::MatrixXd A(ys.size(), 2);
  Eigen::VectorXd b(ys.size());
  for (size_t i = 0; i < ys.size(); ++i) {
    A(i, 0) = 1.0;
    A(i, 1) = ys[i];
    b(i) = xs[i];
  }
  const Eigen::Vector2d c = A.colPivHouseholderQr().solve(b);
  EdgeErrors errors;
  for (double y : ys) errors.line_max = std::max(errors.line_max, std::abs(c[0] + c[1] * y - truth_x(y)));
  errors.row_rms = std::sqrt(sq / ys.size());
  return errors;
}

TEST(ImageRenderer, SupersampledEdgeMatchesTheProjectedTruth) {
  const EdgeErrors n1 = MeasureEdge(1), n3 = MeasureEdge(3), n5 = MeasureEdge(5);
  std::printf("edge error [px]: n=1 line %.4f rows %.4f; n=3 line %.4f rows %.4f; n=5 line %.4f rows %.4f\n",
              n1.line_max, n1.row_rms, n3.line_max, n3.row_rms, n5.line_max, n5.row_rms);
  EXPECT_LT(n3.line_max, 0.05);
  EXPECT_LT(n5.line_max, 0.05);
  // Supersampling is what removes the aliasing of single rows.
  EXPECT_LT(n3.row_rms, 0.5 * n1.row_rms);
  EXPECT_LT(n5.row_rms, n3.row_rms);
}

// An image-axis edge: the plain n x n grid quantises its position (bias up
// to 1/(2n) px in every row alike), the jittered samples do not.
TEST(ImageRenderer, JitterRemovesTheLatticeBiasOfAxisParallelEdges) {
  const PinholeTestCamera camera(80, 200);
  const std::vector<double> k = {100.0, 39.5, 99.5};
  // Edge at x_w = 0.0025 m -> image x = 39.75 px; 3 x 3 grid samples see 2/3 light -> 39.833 px.
  const HalfPlaneTestTarget target(1.0, 10.0, Eigen::Vector3d(1.0, 0.0, 0.0025));
  RenderOptions options;
  double mean_error[2];
  for (int jitter = 0; jitter < 2; ++jitter) {
    options.jitter = jitter == 1;
    auto image = RenderTargetImage(target, camera, k, FrontalAt(1.0), options);
    ASSERT_TRUE(image.ok());
    double sum = 0.0;
    for (int y = 0; y < image->height; ++y) sum += RowEdge(*image, y, 25, 55, 30.0, 220.0) - 39.75;
    mean_error[jitter] = sum / image->height;
  }
  std::printf("axis-parallel edge, 3 x 3 samples: mean error %.4f px grid, %.4f px jittered\n", mean_error[0],
              mean_error[1]);
  EXPECT_NEAR(mean_error[0], 1.0 / 12.0, 0.01);
  EXPECT_LT(std::abs(mean_error[1]), 0.01);
}

TEST(ImageRenderer, VignettingFollowsCos4) {
  const PinholeTestCamera camera(101, 81);
  const std::vector<double> k = {60.0, 50.0, 40.0};
  const HalfPlaneTestTarget plate(1.0, 100.0);
  RenderOptions options;
  options.vignetting = 1.0;
  auto image = RenderTargetImage(plate, camera, k, FrontalAt(1.0), options);
  ASSERT_TRUE(image.ok());
  EXPECT_NEAR(image->at(50, 40), 220.0, 0.5);
  for (const auto& [x, y] : {std::pair<int, int>{0, 0}, {100, 80}, {0, 40}, {75, 10}}) {
    const double tan2 = (std::pow(x - 50.0, 2) + std::pow(y - 40.0, 2)) / (60.0 * 60.0);
    const double cos4 = 1.0 / ((1.0 + tan2) * (1.0 + tan2));
    EXPECT_NEAR(image->at(x, y), 220.0 * cos4, 0.51) << x << "," << y;
  }
  options.vignetting = 0.5;
  auto half = RenderTargetImage(plate, camera, k, FrontalAt(1.0), options);
  ASSERT_TRUE(half.ok());
  const double cos4 = 1.0 / std::pow(1.0 + (50.0 * 50 + 40.0 * 40) / 3600.0, 2);
  EXPECT_NEAR(half->at(0, 0), 220.0 * (0.5 + 0.5 * cos4), 0.51);
}

TEST(ImageRenderer, LightingGradientIsLinearAcrossTheImage) {
  const PinholeTestCamera camera(100, 50);
  const std::vector<double> k = {60.0, 49.5, 24.5};
  const HalfPlaneTestTarget plate(1.0, 100.0);
  RenderOptions options;
  options.light_grey = 200.0;
  options.lighting_gradient = Eigen::Vector2d(0.2, -0.1);
  auto image = RenderTargetImage(plate, camera, k, FrontalAt(1.0), options);
  ASSERT_TRUE(image.ok());
  for (const auto& [x, y] : {std::pair<int, int>{0, 0}, {99, 0}, {0, 49}, {99, 49}, {30, 20}}) {
    const double factor = 1.0 + 0.2 * (x - 49.5) / 100.0 - 0.1 * (y - 24.5) / 50.0;
    EXPECT_NEAR(image->at(x, y), 200.0 * factor, 0.51) << x << "," << y;
  }
}

TEST(ImageRenderer, BlurSpreadsTheEdgeButKeepsItsPosition) {
  const PinholeTestCamera camera(80, 20);
  const std::vector<double> k = {100.0, 39.5, 9.5};
  // Vertical edge at x_w = 0.0025 m -> image x = 39.5 + 0.25 = 39.75 px, a
  // position that 8 x 8 samples represent exactly (elsewhere they are off by
  // up to 1/16 px on an axis-parallel edge).
  const HalfPlaneTestTarget target(1.0, 10.0, Eigen::Vector3d(1.0, 0.0, 0.0025));
  RenderOptions sharp_options;
  sharp_options.supersampling = 8;
  sharp_options.jitter = false;
  RenderOptions blur_options = sharp_options;
  blur_options.blur_sigma_px = 2.0;
  auto sharp = RenderTargetImage(target, camera, k, FrontalAt(1.0), sharp_options);
  auto blurred = RenderTargetImage(target, camera, k, FrontalAt(1.0), blur_options);
  ASSERT_TRUE(sharp.ok() && blurred.ok());
  // Width of the 10 % - 90 % rise between interpolated pixels: under 1.6 px
  // sharp, 2.563 sigma' for the Gaussian convolved with the pixel box,
  // sigma'^2 = sigma^2 + 1/12.
  auto rise_width = [](const GrayImage& image) {
    auto crossing = [&](double level) {
      for (int x = 1; x < image.width; ++x) {
        const double a = image.at(x - 1, 10), b = image.at(x, 10);
        if (a < level && b >= level) return x - 1 + (level - a) / (b - a);
      }
      return -1.0;
    };
    return crossing(30.0 + 0.9 * 190.0) - crossing(30.0 + 0.1 * 190.0);
  };
  EXPECT_LT(rise_width(*sharp), 1.6);
  EXPECT_NEAR(rise_width(*blurred), 2.563 * std::sqrt(4.0 + 1.0 / 12.0), 0.2);
  EXPECT_NEAR(RowEdge(*sharp, 10, 25, 55, 30.0, 220.0), 39.75, 0.02);
  EXPECT_NEAR(RowEdge(*blurred, 10, 25, 55, 30.0, 220.0), 39.75, 0.02);
}

TEST(ImageRenderer, NoiseHasTheRequestedSigmaAndIsSeeded) {
  const PinholeTestCamera camera(200, 100);
  const std::vector<double> k = {100.0, 99.5, 49.5};
  const HalfPlaneTestTarget plate(0.5, 100.0);
  RenderOptions options;
  options.noise_sigma_grey = 4.0;
  options.noise_seed = 17;
  auto a = RenderTargetImage(plate, camera, k, FrontalAt(1.0), options);
  auto b = RenderTargetImage(plate, camera, k, FrontalAt(1.0), options);
  options.noise_seed = 18;
  auto c = RenderTargetImage(plate, camera, k, FrontalAt(1.0), options);
  ASSERT_TRUE(a.ok() && b.ok() && c.ok());
  EXPECT_EQ(a->pixels, b->pixels);
  EXPECT_NE(a->pixels, c->pixels);
  const double mean = MeanGrey(*a);
  double var = 0.0;
  for (auto p : a->pixels) var += (p - mean) * (p - mean);
  const double sigma = std::sqrt(var / a->pixels.size());
  // 20000 pixels: the sample sigma is within 2 % (rounding adds 1/12 grey^2).
  EXPECT_NEAR(mean, 125.0, 0.2);
  EXPECT_NEAR(sigma, std::sqrt(16.0 + 1.0 / 12.0), 0.12);
}

TEST(ImageRenderer, BadInputsAreReportedByName) {
  const PinholeTestCamera camera(32, 32);
  const HalfPlaneTestTarget plate(1.0, 1.0);
  RenderOptions options;
  options.supersampling = 0;
  auto bad = RenderTargetImage(plate, camera, {50, 15.5, 15.5}, FrontalAt(1.0), options);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.message().find("supersampling"), std::string::npos) << bad.message();
  options = RenderOptions();
  options.vignetting = 2.0;
  bad = RenderTargetImage(plate, camera, {50, 15.5, 15.5}, FrontalAt(1.0), options);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.message().find("vignetting"), std::string::npos) << bad.message();
  bad = RenderTargetImage(plate, camera, {50, 15.5}, FrontalAt(1.0), RenderOptions());
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.message().find("intrinsics: expected 3"), std::string::npos) << bad.message();
}

TEST(ImageRenderer, RayCacheReusesEqualIntrinsics) {
  const PinholeTestCamera camera(40, 30);
  PixelRayCache cache(2);
  auto a = cache.Get(camera, {50, 19.5, 14.5}, 40, 30);
  auto b = cache.Get(camera, {50, 19.5, 14.5}, 40, 30);
  auto c = cache.Get(camera, {51, 19.5, 14.5}, 40, 30);
  ASSERT_TRUE(a.ok() && b.ok() && c.ok());
  EXPECT_EQ(a->get(), b->get());
  EXPECT_NE(a->get(), c->get());
  // Interpolated rays equal the exact ones of the (linear) pinhole.
  Eigen::Vector3d ray;
  ASSERT_TRUE((*a)->RayAt(3.3, 7.8, &ray));
  EXPECT_NEAR(ray.x(), (3.3 - 19.5) / 50.0, 1e-12);
  EXPECT_NEAR(ray.y(), (7.8 - 14.5) / 50.0, 1e-12);
  // Rendering with the cache gives the same image as without.
  const HalfPlaneTestTarget target(1.0, 1.0, Eigen::Vector3d(1.0, 0.3, 0.01));
  auto with = RenderTargetImage(target, camera, {50, 19.5, 14.5}, FrontalAt(1.0), RenderOptions(), &cache);
  auto without = RenderTargetImage(target, camera, {50, 19.5, 14.5}, FrontalAt(1.0), RenderOptions());
  ASSERT_TRUE(with.ok() && without.ok());
  EXPECT_EQ(with->pixels, without->pixels);
}

TEST(ImageRenderer, PngRoundTripAndErrors) {
  const PinholeTestCamera camera(40, 30);
  const HalfPlaneTestTarget target(1.0, 1.0, Eigen::Vector3d(1.0, 0.3, 0.01));
  auto image = RenderTargetImage(target, camera, {50, 19.5, 14.5}, FrontalAt(1.0), RenderOptions());
  ASSERT_TRUE(image.ok());
  const auto dir = std::filesystem::temp_directory_path() / "robocal_test_image_renderer";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "edge.png").string();
  ASSERT_TRUE(WritePng(*image, path).ok());
  auto read = ReadGrayImage(path);
  ASSERT_TRUE(read.ok()) << read.message();
  EXPECT_EQ(read->width, 40);
  EXPECT_EQ(read->pixels, image->pixels);
  const Status bad = WritePng(*image, (dir / "no_such_dir" / "x.png").string());
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.message().find("no_such_dir/x.png"), std::string::npos) << bad.message();
  auto missing = ReadGrayImage((dir / "missing.png").string());
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.message().find("missing.png"), std::string::npos);
  std::filesystem::remove_all(dir);
}

// Speed, not a test: run with --gtest_also_run_disabled_tests.
TEST(ImageRenderer, DISABLED_Speed1280x1024) {
  const PinholeTestCamera camera(1280, 1024);
  const std::vector<double> k = {1600.0, 639.5, 511.5};
  const HalfPlaneTestTarget target(1.0, 1.0, Eigen::Vector3d(1.0, 0.3, 0.01));
  PixelRayCache cache;
  RenderOptions options;
  options.num_threads = 1;
  for (int i = 0; i < 3; ++i) {
    // CPU time of one thread: wall time is meaningless on a shared machine.
    const std::clock_t start = std::clock();
    auto image = RenderTargetImage(target, camera, k, FrontalAt(1.0), options, &cache);
    const double ms = 1000.0 * static_cast<double>(std::clock() - start) / CLOCKS_PER_SEC;
    ASSERT_TRUE(image.ok());
    std::printf("render 1280x1024, 3x3 samples, 1 thread: %.1f ms CPU%s\n", ms,
                i == 0 ? " (rays computed)" : " (rays cached)");
  }
}

}  // namespace
}  // namespace robocal
