// Tests of the halcon_circles target plugin and of the circle-centre bias
// correction (docs/targets.md), on images rendered with exact truth by
// robocal/homography_renderer.h and on the real ROS-Industrial image.
#include <time.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <random>
#include <set>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <Eigen/Dense>

#include "halcon_circles_test_util.h"
#include "plugin_test_util.h"
#include "robocal/circle_bias.h"
#include "robocal/ellipse_fit.h"
#include "robocal/evaluation.h"
#include "robocal/file_io.h"
#include "robocal/homography_renderer.h"
#include "robocal/image_renderer.h"
#include "robocal/pinhole_sensor.h"
#include "robocal/rigid3.h"
#include "test_paths.h"

namespace robocal {
namespace {

using circle_test::Compare;
using circle_test::Errors;
using circle_test::kHexSide;
using circle_test::kRosSide;
using circle_test::LoadTarget;
using circle_test::LookAt;
using circle_test::Render;
using circle_test::Scene;


// CPU time of this thread: "one core", whatever else runs on the machine.
double ThreadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

TEST(HalconCirclesTarget, DefinitionsInShareParse) {
  for (const char* file : {"halcon_640x500.json", "halcon_160x120.json", "ros_circle_grid_10x10.json"}) {
    SCOPED_TRACE(file);
    const auto target = LoadTarget(file);
    ASSERT_TRUE(target);
    EXPECT_EQ(target->Name(), "halcon_circles");
    const auto& cps = target->ControlPoints();
    ASSERT_FALSE(cps.empty());
    std::set<int> ids;
    for (const ControlPoint& cp : cps) {
      ids.insert(cp.id);
      EXPECT_GT(cp.radius, 0.0);
      EXPECT_EQ(cp.p_w.z(), 0.0);
      // Mark centres are dark, or light when they carry a hole.
      const double r = target->Reflectance(cp.p_w.x(), cp.p_w.y());
      EXPECT_TRUE(r == 0.1 || r == 0.9) << r;
      EXPECT_EQ(target->Reflectance(cp.p_w.x() + 0.8 * cp.radius, cp.p_w.y()), 0.1);
    }
    EXPECT_EQ(ids.size(), cps.size());
    const Eigen::Vector4d e = target->PlateExtent();
    EXPECT_LT(target->Reflectance(e(1) + 1e-3, 0.5 * (e(2) + e(3))), 0.0);
  }
  const auto hex = LoadTarget("halcon_640x500.json");
  ASSERT_TRUE(hex);
  EXPECT_EQ(hex->ControlPoints().size(), 31u * 27u);
  EXPECT_NEAR(hex->PlateExtent()(1) - hex->PlateExtent()(0), 0.640, 1e-12);
  // Hexagonal lattice: neighbours in a row and across rows are 20 mm apart.
  const auto& cps = hex->ControlPoints();
  EXPECT_NEAR((cps[1].p_w - cps[0].p_w).norm(), 0.020, 1e-12);
  EXPECT_NEAR((cps[31].p_w - cps[0].p_w).norm(), 0.020, 1e-12);
  EXPECT_NEAR((cps[31].p_w - cps[1].p_w).norm(), 0.020, 1e-12);
}

TEST(EllipseFit, RecoversEllipsesExactly) {
  std::mt19937 rng(11);
  std::printf("EllipseFit seed 11\n");
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    Ellipse truth;
    truth.centre = Eigen::Vector2d(1000.0 * u(rng), 1000.0 * u(rng));
    truth.a = 3.0 + 50.0 * u(rng);
    truth.b = truth.a * (0.2 + 0.8 * u(rng));
    truth.phi = M_PI * (u(rng) - 0.5);
    const std::optional<Ellipse> fit = FitEllipse(truth.Sample(7 + trial));
    ASSERT_TRUE(fit);
    EXPECT_NEAR((fit->centre - truth.centre).norm(), 0.0, 1e-7);
    EXPECT_NEAR(fit->a, truth.a, 1e-7);
    EXPECT_NEAR(fit->b, truth.b, 1e-7);
    EXPECT_GE(fit->a, fit->b);
    if (truth.a > 1.01 * truth.b) {
      EXPECT_NEAR(std::remainder(fit->phi - truth.phi, M_PI), 0.0, 1e-6);
    }
    EXPECT_NEAR(EllipseFitRms(*fit, truth.Sample(40)), 0.0, 1e-7);
  }
  EXPECT_FALSE(FitEllipse({{0, 0}, {1, 1}, {2, 2}, {3, 3}, {4, 4}, {5, 5}}));  // collinear
}

TEST(HalconCirclesTarget, BadDefinitionNamesTheField) {
  std::string error;
  const PluginInfo* info = testing::LoadBuiltPlugin("halcon_circles", &error);
  ASSERT_NE(info, nullptr) << error;
  const std::string bad =
      R"({"layout": "hexagonal", "marks_per_row": 31, "rows": 27, "spacing_mm": 20,
          "mark_diameter_mm": 10, "hole_diameter_mm": 5, "plate_width_mm": 640, "plate_height_mm": 500,
          "finders": [{"col": 5, "row": 4, "holes_at_deg": [0, 60, 90]}]})";
  EXPECT_EQ(info->create_target(bad, "", &error), nullptr);
  EXPECT_NE(error.find("finders[0].holes_at_deg"), std::string::npos) << error;
  const std::string twins =
      R"({"layout": "hexagonal", "marks_per_row": 31, "rows": 27, "spacing_mm": 20,
          "mark_diameter_mm": 10, "hole_diameter_mm": 5, "plate_width_mm": 640, "plate_height_mm": 500,
          "finders": [{"col": 5, "row": 4, "holes_at_deg": [0, 60, 120, 180]},
                      {"col": 20, "row": 4, "holes_at_deg": [60, 120, 180, 240]}]})";
  EXPECT_EQ(info->create_target(twins, "", &error), nullptr);
  EXPECT_NE(error.find("differs from every rotation"), std::string::npos) << error;
}

// The bias of the circle-centre correction against the analytic centre of
// the conic image of the circle, C_i = H^-T C_w H^-1 (pinhole camera).
TEST(CircleBias, MatchesAnalyticConicCentre) {
  const PinholeSensor sensor;
  const std::vector<double> k = {1600.0, 640.0, 512.0};
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(0.0, 1.1), pos(-0.1, 0.1);
  std::printf("CircleBias seed 7\n");
  for (int trial = 0; trial < 20; ++trial) {
    const Rigid3d T_s_w = LookAt(Eigen::Vector3d(pos(rng), pos(rng), 0.0), 0.6, angle(rng), angle(rng), kHexSide);
    ControlPoint cp;
    cp.p_w = Eigen::Vector3d(pos(rng), pos(rng), 0.0);
    cp.radius = 0.01;
    const Eigen::Matrix3d h = PinholeHomography(k[0], k[1], k[2], T_s_w);
    Eigen::Matrix3d c_w = Eigen::Matrix3d::Identity();  // (x - x0)^2 + (y - y0)^2 - r^2
    c_w(0, 2) = c_w(2, 0) = -cp.p_w.x();
    c_w(1, 2) = c_w(2, 1) = -cp.p_w.y();
    c_w(2, 2) = cp.p_w.head<2>().squaredNorm() - cp.radius * cp.radius;
    const Eigen::Matrix3d h_inv = h.inverse();
    const Eigen::Matrix3d c_i = h_inv.transpose() * c_w * h_inv;
    // Centre of the conic: the pole of the line at infinity, C^-1 (0, 0, 1).
    const Eigen::Vector3d pole = c_i.inverse() * Eigen::Vector3d(0, 0, 1);
    const Eigen::Vector2d ellipse_centre = pole.head<2>() / pole.z();
    Eigen::Vector2d projected;
    sensor.Project(k.data(), T_s_w * cp.p_w, &projected, nullptr, nullptr);
    const StatusOr<Eigen::Vector2d> bias = CircleCentreBias(sensor, k.data(), T_s_w, cp);
    ASSERT_TRUE(bias.ok()) << bias.message();
    EXPECT_NEAR((*bias - (ellipse_centre - projected)).norm(), 0.0, 1e-6) << "trial " << trial;
  }
}

TEST(HalconCirclesDetect, NoiseFreeCentresAndBiasCorrection) {
  const auto target = LoadTarget("halcon_640x500.json");
  ASSERT_TRUE(target);
  // Marks of 10 mm at 0.8 m with f = 1600 px: 20 px. The view centres on
  // finder 0 (col 5, row 4).
  const Eigen::Vector3d finder_w = target->ControlPoints()[4 * 31 + 5].p_w;
  for (const double tilt_deg : {0.0, 30.0, 45.0}) {
    SCOPED_TRACE("tilt " + std::to_string(tilt_deg));
    Scene scene;
    // Along the tilt the minor axis shrinks by cos(tilt); the major axis stays >= 20 px.
    scene.T_s_w = LookAt(finder_w, 0.8, -tilt_deg * M_PI / 180.0, 0.3, kHexSide);
    const Detection d = target->Detect(Render(*target, scene));
    ASSERT_TRUE(d.found) << d.message;
    EXPECT_GT(d.points.size(), 150u) << d.message;
    const Errors e = Compare(*target, scene, d);
    std::printf("tilt %4.0f deg: %d marks, extraction RMS %.4f px, after bias correction mean (%.4f, %.4f) "
                "RMS %.4f max %.4f px\n",
                tilt_deg, e.matched, e.rms_raw, e.mean_corrected.x(), e.mean_corrected.y(),
                e.rms_corrected, e.max_corrected);
    EXPECT_LE(e.rms_raw, 0.03);
    EXPECT_LE(e.rms_corrected, 0.03);
    if (tilt_deg == 45.0) {
      EXPECT_LE(e.mean_corrected.norm(), 0.005);
    }
    EXPECT_LT(e.max_corrected, 0.15);  // every id is right (a wrong id is off by a spacing)
  }
}

TEST(HalconCirclesDetect, HalfThePlateOutsideTheImage) {
  const auto target = LoadTarget("halcon_640x500.json");
  ASSERT_TRUE(target);
  // Camera aimed near the plate corner (+x_w, -y_w): the image shows that
  // part with finder 1 (col 25, row 4); the rest of the image is off the
  // plate, the rest of the plate outside the image.
  const auto& cps = target->ControlPoints();
  Scene scene;
  scene.focal_px = 1000.0;  // marks ~ 12 px; the view covers about 0.5 x 0.4 m of the plate plane
  scene.T_s_w = LookAt(Eigen::Vector3d(0.2, -0.15, 0.0), 0.8, 0.35, -0.2, kHexSide);
  const Detection d = target->Detect(Render(*target, scene));
  ASSERT_TRUE(d.found) << d.message;
  // Count the marks that are fully in the image.
  const PinholeSensor sensor;
  const std::vector<double> k = scene.Intrinsics();
  int visible = 0;
  for (const ControlPoint& cp : cps) {
    Eigen::Vector2d p = Eigen::Vector2d::Constant(-1.0);
    if (!sensor.Project(k.data(), scene.T_s_w * cp.p_w, &p, nullptr, nullptr)) continue;
    if (p.x() > 10 && p.y() > 10 && p.x() < scene.width - 10 && p.y() < scene.height - 10) ++visible;
  }
  std::printf("partial view: %d of %zu marks in the image, %zu identified\n", visible, cps.size(),
              d.points.size());
  EXPECT_LT(visible, static_cast<int>(cps.size()) / 2);
  EXPECT_GE(static_cast<int>(d.points.size()), visible * 9 / 10);
  const Errors e = Compare(*target, scene, d);
  EXPECT_LT(e.max_corrected, 0.2);
}

// Only the 6-fold symmetric centre finder (col 15, row 13) in view, far from
// the other finders and the plate border: six rotations fit equally, so the
// detection must refuse rather than guess.
TEST(HalconCirclesDetect, SymmetricFinderAloneIsAmbiguous) {
  const auto target = LoadTarget("halcon_640x500.json");
  ASSERT_TRUE(target);
  Scene scene;
  scene.T_s_w = LookAt(target->ControlPoints()[13 * 31 + 15].p_w, 0.8, 0.2, 0.7, kHexSide);
  const Detection d = target->Detect(Render(*target, scene, 4));
  EXPECT_FALSE(d.found);
  EXPECT_NE(d.message.find("ambiguous"), std::string::npos) << d.message;
}

// The symmetric finder together with an orientable one: the orientable one
// decides, the wrong rotations of the symmetric one are refused by their
// hole mismatches.
TEST(HalconCirclesDetect, SymmetricFinderWithAnotherIsIdentified) {
  const auto target = LoadTarget("halcon_640x500.json");
  ASSERT_TRUE(target);
  const auto& cps = target->ControlPoints();
  Scene scene;
  scene.focal_px = 1000.0;
  scene.T_s_w = LookAt(0.5 * (cps[13 * 31 + 15].p_w + cps[4 * 31 + 5].p_w), 0.8, 0.4, 2.0, kHexSide);
  const Detection d = target->Detect(Render(*target, scene, 4));
  ASSERT_TRUE(d.found) << d.message;
  EXPECT_GT(d.points.size(), 300u);
  EXPECT_LT(Compare(*target, scene, d).max_corrected, 0.2);
}

// Regression: an image of `robocal simulate --images` (tests/data/circles)
// with the symmetric finder and finder 3 in view was once refused as
// ambiguous (wrong rotations of the symmetric finder passed with 4 hole
// mismatches). The ids must agree with the simulator's points (1 px noise).
TEST(HalconCirclesDetect, SimulatorImageWithTwoFinders) {
  const auto target = LoadTarget("halcon_640x500.json");
  ASSERT_TRUE(target);
  const std::string folder = std::string(robocal::test_paths::DataDir()) + "/circles/";
  const cv::Mat gray = cv::imread(folder + "sim_two_finders.png", cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(gray.empty());
  GrayImage image;
  image.width = gray.cols;
  image.height = gray.rows;
  image.pixels.assign(gray.data, gray.data + gray.total());
  const Detection d = target->Detect(image);
  ASSERT_TRUE(d.found) << d.message;
  const StatusOr<std::string> text = ReadTextFile(folder + "sim_two_finders.points.json");
  ASSERT_TRUE(text.ok()) << text.message();
  const nlohmann::json expected = nlohmann::json::parse(*text);
  std::map<int, Eigen::Vector2d> truth;
  for (const auto& p : expected["points"]) truth[p[0].get<int>()] = Eigen::Vector2d(p[1].get<double>(), p[2].get<double>());
  double worst = 0.0;
  for (const ImagePoint& p : d.points) {
    ASSERT_TRUE(truth.count(p.id)) << "id " << p.id << " is not in view";
    worst = std::max(worst, (p.p_i - truth[p.id]).norm());
  }
  EXPECT_GT(d.points.size(), truth.size() * 9 / 10);
  EXPECT_LT(worst, 6.0);  // 6 sigma of the points' noise; a wrong id is >= 20 px off
}

TEST(HalconCirclesDetect, NoTargetIsReportedNotThrown) {
  const auto target = LoadTarget("halcon_640x500.json");
  ASSERT_TRUE(target);
  GrayImage image;
  image.width = 320;
  image.height = 240;
  image.pixels.assign(320 * 240, 200);
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> grey(0, 255);
  for (int i = 0; i < 40; ++i) {  // a few dark blobs without finders
    const int cx = 20 + grey(rng) % 280, cy = 20 + grey(rng) % 200;
    for (int y = -5; y <= 5; ++y)
      for (int x = -5; x <= 5; ++x)
        if (x * x + y * y <= 25) image.pixels[(cy + y) * 320 + cx + x] = 20;
  }
  const Detection d = target->Detect(image);
  EXPECT_FALSE(d.found);
  EXPECT_FALSE(d.message.empty());
  EXPECT_TRUE(d.points.empty());
  GrayImage empty;
  EXPECT_FALSE(target->Detect(empty).found);
}

TEST(HalconCirclesDetect, RealRosIndustrialImage) {
  const auto target = LoadTarget("ros_circle_grid_10x10.json");
  ASSERT_TRUE(target);
  const std::string file =
      std::string(robocal::test_paths::DataDir()) + "/ros-industrial-10x10/0.png";
  const cv::Mat gray = cv::imread(file, cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(gray.empty()) << file;
  GrayImage image;
  image.width = gray.cols;
  image.height = gray.rows;
  image.pixels.assign(gray.data, gray.data + gray.total());
  const Detection d = target->Detect(image);
  ASSERT_TRUE(d.found) << d.message;
  ASSERT_EQ(d.points.size(), 100u) << d.message;
  std::map<int, Eigen::Vector2d> by_id;
  for (const ImagePoint& p : d.points) by_id[p.id] = p.p_i;
  ASSERT_EQ(by_id.size(), 100u);
  EXPECT_EQ(by_id.begin()->first, 0);
  EXPECT_EQ(by_id.rbegin()->first, 99);
  // The origin dot is at the lower left of the image; +x runs right, +y up.
  EXPECT_GT(by_id[9].x(), by_id[0].x() + 100.0);
  EXPECT_LT(by_id[90].y(), by_id[0].y() - 100.0);
  // A homography through all 100 dots (the peer project's own check).
  cv::Mat h;
  std::vector<cv::Point2d> plane, pixels;
  for (const ControlPoint& cp : target->ControlPoints()) {
    plane.emplace_back(cp.p_w.x(), cp.p_w.y());
    pixels.emplace_back(by_id[cp.id].x(), by_id[cp.id].y());
  }
  Eigen::Matrix3d hm;
  {
    std::vector<Eigen::Vector2d> from, to;
    for (size_t i = 0; i < plane.size(); ++i) {
      from.emplace_back(plane[i].x, plane[i].y);
      to.emplace_back(pixels[i].x, pixels[i].y);
    }
    // Least squares DLT through OpenCV-free Eigen: solve with all points.
    Eigen::MatrixXd a(2 * from.size(), 9);
    for (size_t i = 0; i < from.size(); ++i) {
      const Eigen::Vector3d x(from[i].x(), from[i].y(), 1.0);
      a.row(2 * i) << x.transpose(), 0, 0, 0, -to[i].x() * x.transpose();
      a.row(2 * i + 1) << 0, 0, 0, x.transpose(), -to[i].y() * x.transpose();
    }
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(a, Eigen::ComputeFullV);
    const Eigen::VectorXd v = svd.matrixV().col(8);
    hm << v(0), v(1), v(2), v(3), v(4), v(5), v(6), v(7), v(8);
  }
  double sum = 0.0;
  for (size_t i = 0; i < plane.size(); ++i) {
    const Eigen::Vector3d q = hm * Eigen::Vector3d(plane[i].x, plane[i].y, 1.0);
    sum += (q.head<2>() / q.z() - Eigen::Vector2d(pixels[i].x, pixels[i].y)).norm();
  }
  const double mean = sum / plane.size();
  std::printf("ROS image: 100 dots, homography mean error %.3f px\n", mean);
  EXPECT_LT(mean, 1.0);
}

TEST(HalconCirclesDetect, RenderedRectGridInEveryRoll) {
  const auto target = LoadTarget("ros_circle_grid_10x10.json");
  ASSERT_TRUE(target);
  const Eigen::Vector3d centre_w = 0.5 * (target->ControlPoints().front().p_w + target->ControlPoints().back().p_w);
  for (const double roll_deg : {0.0, 100.0, 200.0, 300.0}) {
    SCOPED_TRACE("roll " + std::to_string(roll_deg));
    Scene scene;
    scene.focal_px = 900.0;
    scene.T_s_w = LookAt(centre_w, 0.6, 0.5, roll_deg * M_PI / 180.0, kRosSide);
    const Detection d = target->Detect(Render(*target, scene, 4));
    ASSERT_TRUE(d.found) << d.message;
    EXPECT_EQ(d.points.size(), 100u) << d.message;
    const Errors e = Compare(*target, scene, d);
    EXPECT_LT(e.max_corrected, 0.1);
  }
}

// Through the paper's camera with division distortion (kappa = 2000 m^-2),
// rendered by the generic ray-casting renderer, with sensor noise: the marks
// are identified despite the distortion and the corrected centres are unbiased.
TEST(HalconCirclesDetect, DistortedNoisyImageThroughCameraPlugin) {
  const auto target = LoadTarget("halcon_640x500.json");
  ASSERT_TRUE(target);
  std::string error;
  // The paper's camera (NOTES.md) at half resolution: 640 x 512 px of 10.42 um.
  const std::unique_ptr<ProjectiveSensor> camera = testing::CreateBuiltSensor(
      "camera", R"({"plugin": "camera", "distortion": "division", "image_size_px": [640, 512]})", &error);
  ASSERT_NE(camera, nullptr) << error;
  std::map<std::string, double> values = {{"c", 0.00843}, {"kappa", 2000.0}, {"sx", 10.42e-6},
                                          {"sy", 10.4e-6},  {"cx", 322.5},    {"cy", 251.0}};
  std::vector<double> intrinsics;
  for (const ParameterInfo& p : camera->Parameters()) intrinsics.push_back(values.at(p.name));
  const Rigid3d T_s_w = LookAt(target->ControlPoints()[4 * 31 + 5].p_w + Eigen::Vector3d(0.1, 0.05, 0.0), 0.42,
                               0.5, 0.4, kHexSide);
  RenderOptions options;
  options.supersampling = 5;
  options.noise_sigma_grey = 2.0;
  options.noise_seed = 5;
  options.blur_sigma_px = 0.5;
  std::printf("distorted view: noise seed 5\n");
  const StatusOr<GrayImage> image = RenderTargetImage(*target, *camera, intrinsics, T_s_w, options);
  ASSERT_TRUE(image.ok()) << image.message();
  const Detection d = target->Detect(*image);
  ASSERT_TRUE(d.found) << d.message;
  const StatusOr<std::vector<ImagePoint>> corrected =
      CorrectCircleCentres(*camera, intrinsics.data(), T_s_w, target->ControlPoints(), d.points);
  ASSERT_TRUE(corrected.ok()) << corrected.message();
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  double sum = 0.0, worst = 0.0;
  for (const ImagePoint& p : *corrected) {
    Eigen::Vector2d truth;
    ASSERT_TRUE(camera->Project(intrinsics.data(), T_s_w * target->ControlPoints()[p.id].p_w, &truth, nullptr,
                                nullptr));
    mean += p.p_i - truth;
    sum += (p.p_i - truth).squaredNorm();
    worst = std::max(worst, (p.p_i - truth).norm());
  }
  const double n = static_cast<double>(corrected->size());
  mean /= n;
  std::printf("distorted view: %zu marks, corrected RMS %.4f px, mean (%.4f, %.4f), max %.3f px\n",
              corrected->size(), std::sqrt(sum / n), mean.x(), mean.y(), worst);
  EXPECT_GT(corrected->size(), 200u);
  EXPECT_LT(std::sqrt(sum / n), 0.08);
  EXPECT_LT(mean.norm(), 0.02);
  EXPECT_LT(worst, 0.4);  // no wrong ids
}

TEST(HalconCirclesDetect, LargeImageSpeedSanity) {
  const auto target = LoadTarget("halcon_160x120.json");
  ASSERT_TRUE(target);
  Scene scene;
  scene.width = 2448;
  scene.height = 2440;
  scene.focal_px = 3500.0;  // 12 mm / 3.45 um
  scene.T_s_w = LookAt(Eigen::Vector3d::Zero(), 0.27, 0.3, 0.2, kHexSide);
  const GrayImage image = Render(*target, scene, 3);
  cv::setNumThreads(1);
  const double start = ThreadCpuSeconds();
  const Detection d = target->Detect(image);
  const double seconds = ThreadCpuSeconds() - start;
  cv::setNumThreads(-1);
  ASSERT_TRUE(d.found) << d.message;
  std::printf("2448 x 2440: %zu marks in %.3f s CPU (bench: robocal bench detect)\n", d.points.size(), seconds);
  EXPECT_GT(d.points.size(), 700u);
  EXPECT_LT(seconds, 2.0);  // generous sanity bound; the 0.2 s target is measured in the bench
}

// Small dots (12 px, minor axis 6 px) at 60 deg tilt: a regression test for
// a wrong identification that once stalled after a few dots. Every dot must
// get its right id (a wrong id is off by a spacing, >= 20 px).
TEST(HalconCirclesDetect, SteepSmallRectGridHasRightIds) {
  const auto target = LoadTarget("ros_circle_grid_10x10.json");
  ASSERT_TRUE(target);
  const Eigen::Vector3d centre_w = 0.5 * (target->ControlPoints().front().p_w + target->ControlPoints().back().p_w);
  for (const double roll : {0.1, 0.6, 1.3}) {
    SCOPED_TRACE("roll " + std::to_string(roll));
    Scene scene;
    scene.width = scene.height = 1600;
    scene.T_s_w = LookAt(centre_w, 1600.0 * 0.0125 / 12.0, -60.0 * M_PI / 180.0, roll, kRosSide);
    const Detection d = target->Detect(Render(*target, scene, 4));
    ASSERT_TRUE(d.found) << d.message;
    EXPECT_EQ(d.points.size(), 100u) << d.message;
    EXPECT_LT(Compare(*target, scene, d).max_corrected, 0.3);
  }
}

// The evaluation's reference pose (evaluation.h ReferencePose): the paper's
// camera (division model, 1280 x 1024 px) parallel to the default plate at d
// from its centre, rolled about the optical axis. At d = 0.6 m orientable
// finders are in view and every view must be identified: every detected mark
// lies on the projection of the control point of its id, and every mark well
// inside the image is detected. At d = 0.4 and 0.5 m only the 6-fold
// symmetric centre finder is in view, no other hole and no plate border:
// a 60 deg rotation about it maps the visible lattice onto itself, so the
// detection must refuse as ambiguous (or, if it identifies, be right).
// Regression: the centre finder's ring was read in a wrong lattice basis (two
// holes 120 deg apart taken as 60 deg apart, which still gives four holes) and
// the view refused as "no identification is consistent" (here: d = 0.4 m roll
// 0 and 90 deg, 0.5 m roll 90 deg, 0.6 m roll 60 deg).
TEST(HalconCirclesDetect, ReferencePoseStraightOnIsIdentifiedOrAmbiguous) {
  const auto target = LoadTarget("halcon_640x500.json");
  ASSERT_TRUE(target);
  std::string error;
  const std::unique_ptr<ProjectiveSensor> camera = testing::CreateBuiltSensor(
      "camera", R"({"plugin": "camera", "distortion": "division", "image_size_px": [1280, 1024]})", &error);
  ASSERT_NE(camera, nullptr) << error;
  std::map<std::string, double> values = {{"c", 0.00843}, {"kappa", 2000.0}, {"sx", 5.21e-6},
                                          {"sy", 5.2e-6},   {"cx", 645.0},    {"cy", 502.0}};
  std::vector<double> intrinsics;
  for (const ParameterInfo& p : camera->Parameters()) intrinsics.push_back(values.at(p.name));
  const std::vector<ControlPoint>& cps = target->ControlPoints();
  for (const double distance : {0.4, 0.5, 0.6}) {
    for (const double roll_deg : {0.0, 60.0, 90.0}) {
      const Rigid3d T_s_w = Rigid3d(Eigen::AngleAxisd(roll_deg * M_PI / 180.0, Eigen::Vector3d::UnitZ())
                                        .toRotationMatrix(),
                                    Eigen::Vector3d::Zero()) *
                            ReferencePose(cps, distance, target->PrintedSide());
      RenderOptions options;
      options.supersampling = 1;  // keeps the test fast; marks of 20+ px need no anti-aliasing here
      const StatusOr<GrayImage> image = RenderTargetImage(*target, *camera, intrinsics, T_s_w, options);
      ASSERT_TRUE(image.ok()) << image.message();
      const Detection d = target->Detect(*image);
      // Marks whose centre projects at least 2 mark radii inside the image.
      int inside = 0;
      std::map<int, Eigen::Vector2d> projected;
      for (const ControlPoint& cp : cps) {
        Eigen::Vector2d pixel;
        if (!camera->Project(intrinsics.data(), T_s_w * cp.p_w, &pixel, nullptr, nullptr)) continue;
        projected[cp.id] = pixel;
        const double margin = 2.0 * 0.005 * 0.00843 / (distance * 5.2e-6);
        inside += (pixel.x() > margin && pixel.y() > margin && pixel.x() < 1280 - margin &&
                   pixel.y() < 1024 - margin)
                      ? 1
                      : 0;
      }
      std::printf("reference pose d = %.1f m, roll %.0f deg: %s; %zu identified, %d inside\n", distance,
                  roll_deg, d.found ? "found" : d.message.c_str(), d.points.size(), inside);
      if (distance < 0.55 && !d.found) {
        EXPECT_NE(d.message.find("ambiguous identification: finder 4"), std::string::npos)
            << "d = " << distance << " roll " << roll_deg << ": " << d.message;
        continue;
      }
      EXPECT_TRUE(d.found) << "d = " << distance << " roll " << roll_deg << ": " << d.message;
      if (!d.found) continue;
      int wrong = 0;
      for (const ImagePoint& p : d.points) {
        const auto it = projected.find(p.id);
        wrong += (it == projected.end() || (it->second - p.p_i).norm() > 1.0) ? 1 : 0;
      }
      EXPECT_EQ(wrong, 0) << "d = " << distance << " roll " << roll_deg;
      EXPECT_GE(static_cast<int>(d.points.size()), inside) << "d = " << distance << " roll " << roll_deg;
    }
  }
}

// The symmetric centre finder plus a single hole of finder 1 (col 24, row 4,
// its hole at 180 deg) at the right image border, the rest of finder 1 cut
// off: each wrong rotation of the centre finder disagrees with the plate at
// that one hole and is refuted by it; only the true one agrees everywhere.
TEST(HalconCirclesDetect, OneForeignHoleDecidesTheSymmetricFinder) {
  const auto target = LoadTarget("halcon_640x500.json");
  ASSERT_TRUE(target);
  const auto& cps = target->ControlPoints();
  const Eigen::Vector3d centre_finder = cps[13 * 31 + 15].p_w;
  const Eigen::Vector3d foreign_hole = cps[4 * 31 + 24].p_w;
  Scene scene;
  const double distance = 0.7;
  const double half_width = 0.5 * scene.width / scene.focal_px * distance;
  // The image's right edge 6 mm beyond the foreign hole's centre (its mark
  // radius is 5 mm), vertically centred between it and the centre finder.
  const Eigen::Vector3d look_at(foreign_hole.x() + 0.006 - half_width,
                                0.5 * (foreign_hole.y() + centre_finder.y()), 0.0);
  scene.T_s_w = LookAt(look_at, distance, 0.0, 0.0, kHexSide);
  const Detection d = target->Detect(Render(*target, scene, 4));
  std::printf("one foreign hole: %s\n", d.message.c_str());
  ASSERT_TRUE(d.found) << d.message;
  bool foreign_hole_identified = false;
  for (const ImagePoint& p : d.points) foreign_hole_identified |= p.id == 4 * 31 + 24;
  EXPECT_TRUE(foreign_hole_identified);
  EXPECT_GT(d.points.size(), 150u);
  EXPECT_LT(Compare(*target, scene, d).max_corrected, 0.2);  // no wrong ids
}
}  // namespace
}  // namespace robocal
