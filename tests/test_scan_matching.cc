// SurfaceMatcher (robocal/scan_matching.h) on scans of the CAD frustum wedge
// from the test scan generator (support/synthetic_scan.h): refinement from a
// prediction, global matching, rejection of wrong and flipped poses, scans
// without the object, millimetre clouds, and the Section 6.5 preprocessing.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <random>
#include <sstream>
#include <string>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "robocal/plugin_registry.h"
#include "robocal/scan_matching.h"
#include "robocal/share_files.h"
#include "robocal/scenario_io.h"
#include "robocal/surface_target_index.h"
#include "support/build_flavour.h"
#include "support/synthetic_scan.h"
#include "support/synthetic_scan_views.h"
#include "test_paths.h"

namespace robocal {
namespace {

using testing::CastScan;
using testing::RandomViewOfObject;
using testing::SyntheticScan;
using testing::SyntheticScanOptions;

const SurfaceTarget& Frustum() {
  static const std::unique_ptr<SurfaceTarget> target = [] {
    static const PluginRegistry registry({std::string(robocal::test_paths::BinaryDir()) + "/plugins"});
    const StatusOr<std::string> file = FindShareFile("targets/frustum_wedge.json");
    if (!file.ok()) throw std::runtime_error(file.message());
    std::ifstream in(*file);
    std::stringstream text;
    text << in.rdbuf();
    auto created = registry.CreateSurfaceTarget("cad_frustum", text.str(), "");
    if (!created.ok()) throw std::runtime_error(created.message());
    return std::move(created).value();
  }();
  return *target;
}

const PluginRegistry& Plugins() {
  static const PluginRegistry registry({std::string(robocal::test_paths::BinaryDir()) + "/plugins"});
  return registry;
}

std::unique_ptr<PointSensor> Sensor(double sigma_mm) {
  const std::string config = "{\"plugin\": \"structured_light\", \"precision\": {\"model\": "
                             "\"isotropic\", \"sigma_mm\": " + std::to_string(sigma_mm) + "}}";
  return Plugins().CreatePointSensor("structured_light", config).value();
}

const SurfaceMatcher& DefaultMatcher() {
  static const SurfaceMatcher matcher(Frustum());
  return matcher;
}

struct PoseError {
  double translation_m = 0.0;
  double rotation_deg = 0.0;
};

PoseError ErrorOf(const Rigid3d& estimate, const Rigid3d& truth) {
  // Compared where it matters: the object's points in the sensor frame.
  PoseError e;
  e.translation_m = (estimate.translation - truth.translation).norm();
  e.rotation_deg = RotationAngleBetween(estimate.rotation, truth.rotation) * 180.0 / M_PI;
  return e;
}

bool IsRight(const PoseError& e) { return e.translation_m <= 0.001 && e.rotation_deg <= 0.1; }

Rigid3d Perturbed(const Rigid3d& T_s_w, double shift_m, double angle_deg, std::mt19937* random) {
  std::normal_distribution<double> gauss(0.0, 1.0);
  const Eigen::Vector3d axis = Eigen::Vector3d(gauss(*random), gauss(*random), gauss(*random)).normalized();
  const Eigen::Vector3d direction = Eigen::Vector3d(gauss(*random), gauss(*random), gauss(*random)).normalized();
  Rigid3d delta(Eigen::AngleAxisd(angle_deg * M_PI / 180.0, axis).toRotationMatrix(), shift_m * direction);
  return T_s_w * delta;  // moves the object in w, about its origin
}

// A scan of the object seen from a random view, 0.3-0.6 m away.
struct Case {
  Rigid3d T_s_w;
  SyntheticScan scan;
};

Case RandomCase(unsigned seed, double noise_m = 0.0003, bool crop = false, int width = 280, int height = 175) {
  std::mt19937 random(seed);
  Case c;
  c.T_s_w = RandomViewOfObject(&random, 0.3, 0.6, 60.0, 0.02);
  SyntheticScanOptions options;
  options.width = width;
  options.height = height;
  options.seed = seed;
  options.noise_m = noise_m;
  if (crop) {
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    // Windows of random size and place until at least 30 % of the object
    // is in view.
    for (int tries = 0; tries < 50; ++tries) {
      const double w = 0.3 + 0.7 * unit(random), h = 0.3 + 0.7 * unit(random);
      const double u0 = (1.0 - w) * unit(random), v0 = (1.0 - h) * unit(random);
      options.window = Eigen::Vector4d(u0, v0, u0 + w, v0 + h);
      c.scan = CastScan(Frustum(), c.T_s_w, options);
      if (c.scan.VisibleShare() >= 0.3) return c;
    }
    options.window = Eigen::Vector4d(0, 0, 1, 1);
  }
  c.scan = CastScan(Frustum(), c.T_s_w, options);
  return c;
}

TEST(ScanMatchingTest, TheGeneratorSeesTheObjectAndTheTable) {
  const Case c = RandomCase(3);
  int object = 0, table = 0;
  for (const int label : c.scan.labels) {
    object += label >= 0 ? 1 : 0;
    table += label == testing::kTableLabel ? 1 : 0;
  }
  EXPECT_GT(object, 2000);
  EXPECT_GT(table, object);
  // Points on a face lie on its plane (to the noise).
  for (size_t i = 0; i < c.scan.points_s.size(); ++i) {
    if (c.scan.labels[i] < 0) continue;
    const SurfaceFace& face = Frustum().Faces()[c.scan.labels[i]];
    const Eigen::Vector3d p_w = c.T_s_w.Inverse() * c.scan.points_s[i];
    ASSERT_LT(std::abs(face.normal_w.dot(p_w) - face.offset_m), 0.003);
  }
}

TEST(ScanMatchingTest, RefinesAPredictionToTheTruePose) {
  for (unsigned seed = 1; seed <= 10; ++seed) {
    const Case c = RandomCase(seed);
    std::mt19937 random(100 + seed);
    const Rigid3d predicted = Perturbed(c.T_s_w, 0.005, 2.0, &random);
    const ScanMatch match = DefaultMatcher().Match(c.scan.points_s, predicted);
    ASSERT_TRUE(match.found) << "seed " << seed << ": " << match.message;
    EXPECT_FALSE(match.used_global_matching);
    const PoseError e = ErrorOf(match.T_s_w, c.T_s_w);
    EXPECT_LT(e.translation_m, 0.0002) << "seed " << seed;
    EXPECT_LT(e.rotation_deg, 0.1) << "seed " << seed;
    EXPECT_LT(match.rms_m, 0.0006) << "seed " << seed;
    EXPECT_GT(match.inlier_share, 0.9) << "seed " << seed;
  }
}

TEST(ScanMatchingTest, NoiseFreeScanGivesTheExactPose) {
  const Case c = RandomCase(5, 0.0);
  std::mt19937 random(7);
  const ScanMatch match = DefaultMatcher().Match(c.scan.points_s, Perturbed(c.T_s_w, 0.003, 1.0, &random));
  ASSERT_TRUE(match.found) << match.message;
  const PoseError e = ErrorOf(match.T_s_w, c.T_s_w);
  EXPECT_LT(e.translation_m, 1e-6);
  EXPECT_LT(e.rotation_deg, 1e-4);
}

TEST(ScanMatchingTest, FindsThePoseWithoutAPrediction) {
  for (unsigned seed = 20; seed < 25; ++seed) {
    const Case c = RandomCase(seed);
    const ScanMatch match = DefaultMatcher().Match(c.scan.points_s);
    ASSERT_TRUE(match.found) << "seed " << seed << ": " << match.message;
    EXPECT_TRUE(match.used_global_matching);
    const PoseError e = ErrorOf(match.T_s_w, c.T_s_w);
    EXPECT_TRUE(IsRight(e)) << "seed " << seed << ": " << e.translation_m * 1e3 << " mm, "
                            << e.rotation_deg << " deg";
  }
}

// Paper-3d scans (the scan simulator, random sensor poses as the scenario
// draws them, at least 30 % of the used faces in view), every 4th ray as the
// scenario simulates (about 100 000 points a scan).
struct Paper3dViews {
  Paper3dViews(double sigma_mm, int pixel_stride)
      : scenario(LoadScenario("paper_3d", Plugins()).value()),
        object(MakeSurfaceIndex(Frustum())),
        sensor(Sensor(sigma_mm)),
        views(scenario, object, *sensor) {
    views.scan_options().geometry.pixel_stride = pixel_stride;
    views.scan_options().outlier_fraction = 0.01;
  }
  Scenario scenario;
  SurfaceIndex object;
  std::unique_ptr<PointSensor> sensor;
  testing::ScanViewGenerator views;
};

// The mean n n^T of the normals of the faces the scan's object points lie
// on (labels from the simulator), in w.
Eigen::Matrix3d NormalMoment(const testing::ScanView& view) {
  Eigen::Matrix3d moment = Eigen::Matrix3d::Zero();
  int count = 0;
  for (const int face : view.scan.surface) {
    if (face < 0) continue;
    const Eigen::Vector3d& n = Frustum().Faces()[face].normal_w;
    moment += n * n.transpose();
    ++count;
  }
  return moment / std::max(1, count);
}

// Issue 8, deliverable 2: views whose faces' normals all lie in one plane
// (the tilted plane, the top and one side of the frustum) leave the pose
// free along the normal of that plane for point-to-plane ICP; the
// point-to-surface stage uses where the faces end (the top's edges to the
// unseen sides) and fixes it. Seeds 17 and 19 are such views (checked
// first). The earlier normal-spread test (min_normal_spread 0.01) refuses
// them; the default matcher finds them, from a prediction moved 1.5 mm along
// the free direction, within 0.5 mm, with points past an edge taking part,
// and nearer the truth than the stages without the final one
// (icp_final_iterations = 0).
TEST(ScanMatchingTest, FaceEdgesFixAPoseTheNormalsLeaveFree) {
  Paper3dViews paper(0.5, 4);
  SurfaceMatcherOptions options;
  options.point_sigma_m = 0.0005;
  const SurfaceMatcher matcher(Frustum(), options);
  SurfaceMatcherOptions planes_only = options;
  planes_only.icp_final_iterations = 0;
  const SurfaceMatcher plane_matcher(Frustum(), planes_only);
  SurfaceMatcherOptions normal_spread = options;
  normal_spread.min_normal_spread = 0.01;
  const SurfaceMatcher spread_matcher(Frustum(), normal_spread);
  for (const unsigned seed : {17u, 19u}) {
    const testing::ScanView view = paper.views.Draw(seed);
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> normals(NormalMoment(view));
    ASSERT_LT(normals.eigenvalues()(0), 0.01) << "seed " << seed << ": the view's normals are expected to "
                                              << "leave a direction free";
    const Eigen::Vector3d free_w = normals.eigenvectors().col(0);
    const Rigid3d predicted = view.T_s_w * Rigid3d(Eigen::Matrix3d::Identity(), 0.0015 * free_w);
    EXPECT_FALSE(spread_matcher.Match(view.scan.points_s, predicted).found) << "seed " << seed;
    const ScanMatch planes = plane_matcher.Match(view.scan.points_s, predicted);
    const ScanMatch match = matcher.Match(view.scan.points_s, predicted);
    ASSERT_TRUE(match.found) << "seed " << seed << ": " << match.message;
    const PoseError e = ErrorOf(match.T_s_w, view.T_s_w);
    const double planes_error_m = ErrorOf(planes.T_s_w, view.T_s_w).translation_m;
    EXPECT_LT(e.translation_m, 0.0005) << "seed " << seed;
    EXPECT_LT(e.translation_m, 0.5 * planes_error_m) << "seed " << seed;
    EXPECT_LT(e.rotation_deg, 0.2) << "seed " << seed;
    EXPECT_GT(match.edge_points, 0) << "seed " << seed;
    std::printf("seed %u: normal spread %.4f; planes only: %s %.3f mm; with the edges %.3f mm, %.4f deg "
                "(sigma %.4f deg, %d edge points)\n",
                seed, normals.eigenvalues()(0), planes.found ? "found" : "rejected", planes_error_m * 1e3,
                e.translation_m * 1e3, e.rotation_deg, match.rotation_sigma_rad * 180 / M_PI, match.edge_points);
  }
}

// A patch of the tilted plane away from every edge of the model: the
// pose slides in the plane and turns about its normal; the scan does not
// fix it and the matcher says so (the covariance test, not a guess).
TEST(ScanMatchingTest, APatchOfOneFaceDoesNotFixThePose) {
  Paper3dViews paper(0.5, 4);
  const testing::ScanView view = paper.views.Draw(3);
  int tilted = -1;
  for (size_t f = 0; f < Frustum().Faces().size(); ++f) {
    if (Frustum().Faces()[f].name == "tilted_plane") tilted = static_cast<int>(f);
  }
  ASSERT_GE(tilted, 0);
  std::vector<Eigen::Vector3d> patch_s;
  const Rigid3d T_w_s = view.T_s_w.Inverse();
  for (size_t i = 0; i < view.scan.points_s.size(); ++i) {
    const Eigen::Vector3d p_w = T_w_s * view.scan.points_s[i];
    // 45 mm from the frustum's base (37.5 mm half width), 10 mm inside the
    // plane's outer border.
    if (view.scan.surface[i] == tilted && std::abs(p_w.x()) > 0.045 && std::abs(p_w.x()) < 0.065 &&
        std::abs(p_w.y()) < 0.04) {
      patch_s.push_back(view.scan.points_s[i]);
    }
  }
  ASSERT_GT(patch_s.size(), 500u);
  SurfaceMatcherOptions options;
  options.point_sigma_m = 0.0005;
  const ScanMatch match = SurfaceMatcher(Frustum(), options).Match(patch_s, view.T_s_w);
  EXPECT_FALSE(match.found);
  EXPECT_NE(match.message.find("does not fix the pose"), std::string::npos) << match.message;
}

// Deliverable 1: the same scan matched from two starts (no prediction, and
// a prediction 5 mm / 2 deg off) ends at the same pose, within a small part
// of the 0.1 deg of the issue: the final stage converges on every point near
// the surface, not on a subsample that settles differently from different
// starts. Every 2nd ray (a quarter of the full 2.3 M).
TEST(ScanMatchingTest, TwoStartsEndAtTheSamePose) {
  Paper3dViews paper(0.5, 2);
  SurfaceMatcherOptions options;
  options.point_sigma_m = 0.0005;
  const SurfaceMatcher matcher(Frustum(), options);
  for (const unsigned seed : {1u, 3u}) {
    const testing::ScanView view = paper.views.Draw(seed);
    std::mt19937 random(seed);
    const ScanMatch global = matcher.Match(view.scan.points_s);
    const ScanMatch predicted = matcher.Match(view.scan.points_s, Perturbed(view.T_s_w, 0.005, 2.0, &random));
    ASSERT_TRUE(global.found) << "seed " << seed << ": " << global.message;
    ASSERT_TRUE(predicted.found) << "seed " << seed << ": " << predicted.message;
    const PoseError apart = ErrorOf(global.T_s_w, predicted.T_s_w);
    EXPECT_LT(apart.rotation_deg, 0.005) << "seed " << seed;
    EXPECT_LT(apart.translation_m, 5e-6) << "seed " << seed;
    const PoseError e = ErrorOf(predicted.T_s_w, view.T_s_w);
    EXPECT_TRUE(IsRight(e)) << "seed " << seed << ": " << e.translation_m * 1e3 << " mm, " << e.rotation_deg
                            << " deg";
    EXPECT_LT(predicted.rotation_sigma_rad * 180 / M_PI, 0.03) << "seed " << seed;
  }
}

// The statistical claim of issue 8 on a test-sized sample (the 200-scan
// figure is `robocal bench scan-matching`, docs/matching.md "Status"): 25
// seeded paper-3d scans, 0.5 mm noise, 1 % outliers, every 4th ray as the
// scenario simulates. Every scan is found (with the face edges, also the
// views whose normals share a plane; none has a true pose the acceptance
// refuses), none is wrong: within 1 mm and 0.2 deg (at every 4th ray the
// scan fixes the rotation to about 0.04 deg, 1 sigma; the 0.1 deg of the
// issue needs the full resolution, see the bench), and the reported
// rotation sigma is honest: RMS(error / sigma) <= 1.8 (sqrt(3) when the
// three axes are as uncertain as the worst; about 1.1 measured).
TEST(ScanMatchingTest, ManyPaper3dScansGiveTheRightPoseOrNone) {
  // 5 scans in the sanitized tree, and no RMS over them (support/build_flavour.h).
  const int scans = testing::SeedsForThisBuild(25, 5);
  Paper3dViews paper(0.5, 4);
  SurfaceMatcherOptions options;
  options.point_sigma_m = 0.0005;
  const SurfaceMatcher matcher(Frustum(), options);
  options.icp_max_iterations = 0;  // judges the true pose as it is
  const SurfaceMatcher judge(Frustum(), options);
  int right = 0, unobservable = 0, missed = 0, wrong_accepted = 0;
  double sum_ratio2 = 0.0;
  for (int k = 0; k < scans; ++k) {
    const unsigned seed = 1 + k;
    const testing::ScanView view = paper.views.Draw(seed);
    ASSERT_GE(view.visible_fraction, 0.3) << "seed " << seed;
    const bool observable = judge.Match(view.scan.points_s, view.T_s_w).found;
    unobservable += observable ? 0 : 1;
    const ScanMatch match = matcher.Match(view.scan.points_s);
    if (!match.found) {
      missed += observable ? 1 : 0;
      std::printf("seed %u: rejected (%.0f %% visible, true pose %s): %s\n", seed,
                  100 * view.visible_fraction, observable ? "accepted" : "rejected too",
                  match.message.c_str());
      continue;
    }
    const PoseError e = ErrorOf(match.T_s_w, view.T_s_w);
    const double ratio = e.rotation_deg / (match.rotation_sigma_rad * 180.0 / M_PI);
    sum_ratio2 += ratio * ratio;
    if (e.translation_m <= 0.001 && e.rotation_deg <= 0.2) {
      ++right;
      continue;
    }
    ++wrong_accepted;
    std::printf("seed %u: WRONG pose accepted (%.0f %% visible): %.3f mm, %.3f deg, rms %.3f mm, share %.3f\n",
                seed, 100 * view.visible_fraction, e.translation_m * 1e3, e.rotation_deg, match.rms_m * 1e3,
                match.inlier_share);
  }
  const double rms_ratio = std::sqrt(sum_ratio2 / std::max(1, right + wrong_accepted));
  std::printf("%d scans: %d right, %d with a true pose the acceptance refuses, %d others missed, "
              "%d wrong accepted; RMS(rotation error / sigma) %.2f\n",
              scans, right, unobservable, missed, wrong_accepted, rms_ratio);
  EXPECT_EQ(wrong_accepted, 0);
  EXPECT_EQ(missed, 0);
  EXPECT_EQ(unobservable, 0);
  if (!testing::ChecksStatisticsOverSeeds()) return;
  EXPECT_LT(rms_ratio, 1.8);
  EXPECT_GT(rms_ratio, 0.3);
}

// Issue 8, acceptance scaled with the sensor: at 1.5 and 2 mm noise the
// fixed thresholds (3 mm, 2 mm RMS) refuse the right pose; told the
// sensor's sigma, the matcher accepts it, and still refuses flipped and
// shifted poses.
TEST(ScanMatchingTest, AcceptanceScalesWithTheSensorSigma) {
  for (const double sigma_mm : {1.5, 2.0}) {
    Paper3dViews paper(sigma_mm, 4);
    for (const unsigned seed : {3u, 5u}) {
      const testing::ScanView view = paper.views.Draw(seed);
      std::mt19937 random(seed);
      const Rigid3d predicted = Perturbed(view.T_s_w, 0.005, 2.0, &random);
      SurfaceMatcherOptions fixed;
      const ScanMatch with_fixed = SurfaceMatcher(Frustum(), fixed).Match(view.scan.points_s, predicted);
      EXPECT_FALSE(with_fixed.found) << sigma_mm << " mm, seed " << seed << ": the fixed thresholds "
                                     << "were expected to refuse this noise";
      SurfaceMatcherOptions scaled;
      scaled.point_sigma_m = sigma_mm * 1e-3;
      const ScanMatch match = SurfaceMatcher(Frustum(), scaled).Match(view.scan.points_s, predicted);
      ASSERT_TRUE(match.found) << sigma_mm << " mm, seed " << seed << ": " << match.message;
      const PoseError e = ErrorOf(match.T_s_w, view.T_s_w);
      EXPECT_LT(e.translation_m, 0.001) << sigma_mm << " mm, seed " << seed;
      EXPECT_LT(e.rotation_deg, 0.5) << sigma_mm << " mm, seed " << seed;
      EXPECT_LT(match.rms_m, scaled.MaxRms());
      scaled.icp_max_iterations = 0;
      const SurfaceMatcher judge(Frustum(), scaled);
      EXPECT_TRUE(judge.Match(view.scan.points_s, view.T_s_w).found) << sigma_mm << " mm, seed " << seed;
      const Rigid3d wrongs[] = {
          view.T_s_w * Rigid3d(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix(),
                               Eigen::Vector3d::Zero()),
          view.T_s_w * Rigid3d(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix(),
                               Eigen::Vector3d::Zero()),
          view.T_s_w * Rigid3d(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix(),
                               Eigen::Vector3d(0, 0, -0.02)),
          view.T_s_w * Rigid3d(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.02, 0.0, 0.0))};
      for (const Rigid3d& wrong : wrongs) {
        const ScanMatch judged = judge.Match(view.scan.points_s, wrong);
        EXPECT_FALSE(judged.found) << sigma_mm << " mm, seed " << seed << ": rms " << judged.rms_m
                                   << " share " << judged.inlier_share;
      }
    }
  }
  SurfaceMatcherOptions options;
  options.point_sigma_m = 0.002;
  EXPECT_DOUBLE_EQ(options.InlierDistance(), 0.006);
  EXPECT_DOUBLE_EQ(options.MaxRms(), 0.003);
  options.point_sigma_m = 1e-5;  // the floors
  EXPECT_DOUBLE_EQ(options.InlierDistance(), options.min_inlier_distance_m);
  EXPECT_DOUBLE_EQ(options.MaxRms(), options.min_rms_threshold_m);
}

// Issue 25, item 2: the matcher measures the noise at the pose it refined
// (ScanMatch::noise_sigma_m, the windowed robust scatter about the faces),
// whatever sigma it was told: within 5 % of the sensor's 0.5 mm noise told
// right and told the plugin's default 0.1 mm; the poses the understated
// sigma refuses say so with both figures rather than only "a wrong or
// flipped pose". A noise-free scan measures (almost) nothing.
TEST(ScanMatchingTest, MeasuresTheNoiseAtThePose) {
  Paper3dViews paper(0.5, 4);
  for (const unsigned seed : {3u, 5u, 7u}) {
    const testing::ScanView view = paper.views.Draw(seed);
    std::mt19937 random(seed);
    const Rigid3d predicted = Perturbed(view.T_s_w, 0.005, 2.0, &random);
    SurfaceMatcherOptions stated;
    stated.point_sigma_m = 0.0005;
    const ScanMatch right = SurfaceMatcher(Frustum(), stated).Match(view.scan.points_s, predicted);
    ASSERT_TRUE(right.found) << "seed " << seed << ": " << right.message;
    EXPECT_NEAR(right.noise_sigma_m, 0.0005, 0.025e-3) << "seed " << seed;
    SurfaceMatcherOptions understated;
    understated.point_sigma_m = 0.0001;
    const ScanMatch refused =
        SurfaceMatcher(Frustum(), understated).Match(view.scan.points_s, predicted);
    EXPECT_NEAR(refused.noise_sigma_m, 0.0005, 0.025e-3) << "seed " << seed;
    EXPECT_FALSE(refused.found) << "seed " << seed;
    EXPECT_NE(refused.message.find("times the stated sensor precision 0.1 mm"), std::string::npos)
        << "seed " << seed << ": " << refused.message;
  }
  Paper3dViews noise_free(0.5, 4);
  noise_free.views.scan_options().add_noise = false;
  const testing::ScanView view = noise_free.views.Draw(3);
  SurfaceMatcherOptions options;
  options.point_sigma_m = 0.0001;
  const ScanMatch match = SurfaceMatcher(Frustum(), options).Match(view.scan.points_s, view.T_s_w);
  ASSERT_TRUE(match.found) << match.message;
  EXPECT_LT(match.noise_sigma_m, 1e-6);
}

TEST(ScanMatchingTest, RejectsFlippedAndWrongPoses) {
  const Case c = RandomCase(31);
  SurfaceMatcherOptions options;
  options.icp_max_iterations = 0;  // judge the given pose as it is
  const SurfaceMatcher judge(Frustum(), options);
  // The right pose passes ...
  const ScanMatch right = judge.Match(c.scan.points_s, c.T_s_w);
  EXPECT_TRUE(right.found) << right.message;
  // ... flipped by 180 deg about the object's z (the tilted plane then falls
  // the other way) or x (upside down), or shifted by 20 mm, does not.
  const Rigid3d flips[] = {
      c.T_s_w * Rigid3d(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix(), Eigen::Vector3d::Zero()),
      c.T_s_w * Rigid3d(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix(), Eigen::Vector3d(0, 0, -0.02)),
      c.T_s_w * Rigid3d(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.02, 0.0, 0.0))};
  for (const Rigid3d& wrong : flips) {
    const ScanMatch match = judge.Match(c.scan.points_s, wrong);
    EXPECT_FALSE(match.found);
    EXPECT_NE(match.message.find("rejected"), std::string::npos) << match.message;
  }
  // With ICP from the flipped poses: the right pose, or a rejection.
  for (const Rigid3d& wrong : flips) {
    const ScanMatch match = DefaultMatcher().Match(c.scan.points_s, wrong);
    if (match.found) {
      const PoseError e = ErrorOf(match.T_s_w, c.T_s_w);
      EXPECT_TRUE(IsRight(e)) << e.translation_m * 1e3 << " mm " << e.rotation_deg << " deg, rms "
                              << match.rms_m * 1e3 << " mm, share " << match.inlier_share << ", "
                              << match.inlier_count << " inliers";
    }
  }
}

TEST(ScanMatchingTest, ThresholdsOfTheAcceptanceAreHonoured) {
  const Case c = RandomCase(32, 0.0005);
  // The same right pose fails when the thresholds are set beyond it.
  SurfaceMatcherOptions strict;
  strict.max_rms_m = 0.0001;
  EXPECT_NE(SurfaceMatcher(Frustum(), strict).Match(c.scan.points_s, c.T_s_w).message.find("max_rms_m"),
            std::string::npos);
  strict = SurfaceMatcherOptions();
  strict.min_inlier_share = 1.0;
  strict.inlier_distance_m = 0.0002;
  EXPECT_NE(SurfaceMatcher(Frustum(), strict).Match(c.scan.points_s, c.T_s_w).message.find("min_inlier_share"),
            std::string::npos);
  strict = SurfaceMatcherOptions();
  strict.min_inlier_points = 1000000;
  EXPECT_FALSE(SurfaceMatcher(Frustum(), strict).Match(c.scan.points_s, c.T_s_w).found);
  std::string error;
  SurfaceMatcherOptions invalid;
  invalid.median_factor = 0.0;
  EXPECT_FALSE(invalid.IsValid(&error));
  EXPECT_NE(error.find("median_factor"), std::string::npos);
  EXPECT_THROW(SurfaceMatcher(Frustum(), invalid), std::invalid_argument);
}

TEST(ScanMatchingTest, ReportsScansWithoutTheObject) {
  std::mt19937 random(41);
  const Rigid3d T_s_w = RandomViewOfObject(&random, 0.4, 0.5, 30.0, 0.0);
  SyntheticScanOptions options;
  options.with_object = false;
  const SyntheticScan table = CastScan(Frustum(), T_s_w, options);
  const ScanMatch without = DefaultMatcher().Match(table.points_s);
  EXPECT_FALSE(without.found);
  EXPECT_FALSE(without.message.empty());
  // Predicted where the object should be, but only table there.
  EXPECT_FALSE(DefaultMatcher().Match(table.points_s, T_s_w).found);
  // Another object (a box) on the table.
  options.with_clutter_box = true;
  const SyntheticScan box = CastScan(Frustum(), T_s_w, options);
  const ScanMatch other = DefaultMatcher().Match(box.points_s);
  EXPECT_FALSE(other.found) << "rms " << other.rms_m << " share " << other.inlier_share;
  // An empty scan and one of NaNs.
  EXPECT_FALSE(DefaultMatcher().Match({}).found);
  const std::vector<Eigen::Vector3d> nans(1000, Eigen::Vector3d::Constant(std::nan("")));
  const ScanMatch invalid = DefaultMatcher().Match(nans);
  EXPECT_FALSE(invalid.found);
  EXPECT_NE(invalid.message.find("valid points"), std::string::npos) << invalid.message;
}

TEST(ScanMatchingTest, DetectsAMillimetreCloud) {
  Case c = RandomCase(51);
  for (Eigen::Vector3d& p : c.scan.points_s) p *= 1000.0;
  for (const bool predicted : {false, true}) {
    const ScanMatch match = predicted ? DefaultMatcher().Match(c.scan.points_s, c.T_s_w)
                                      : DefaultMatcher().Match(c.scan.points_s);
    EXPECT_FALSE(match.found);
    EXPECT_NE(match.message.find("millimetres"), std::string::npos) << match.message;
  }
}

// Section 6.5: 10 mm, twice the median, about 500 points spread over the
// faces, each with the face it lies on.
TEST(ScanMatchingTest, PreprocessingKeepsAbout500PointsNearTheFaces) {
  const Case c = RandomCase(61, 0.0005);
  const ScanMatch match = DefaultMatcher().Match(c.scan.points_s, c.T_s_w);
  ASSERT_TRUE(match.found) << match.message;
  EXPECT_LE(match.points_s.size(), 500u);
  EXPECT_GE(match.points_s.size(), 450u);
  ASSERT_EQ(match.points_s.size(), match.face_ids.size());
  EXPECT_GE(match.points_near_surface, match.points_after_median);
  EXPECT_LT(match.points_after_median, 0.95 * match.points_near_surface);  // the median cut bites
  const Rigid3d T_w_s = match.T_s_w.Inverse();
  std::vector<int> per_face(Frustum().Faces().size(), 0);
  for (size_t i = 0; i < match.points_s.size(); ++i) {
    const SurfaceFace& face = Frustum().Faces()[match.face_ids[i]];
    const Eigen::Vector3d p_w = T_w_s * match.points_s[i];
    EXPECT_LT(std::abs(face.normal_w.dot(p_w) - face.offset_m), 2.0 * 0.0005 * 2.0);
    ++per_face[match.face_ids[i]];
  }
  // Spread: every face that carries at least 3 % of the scan's object
  // points keeps points, and every object point of the scan has a kept
  // point within 12 mm (the object is 150 x 100 mm; 500 points leave
  // about 6 mm between neighbours).
  std::vector<int> scan_per_face(per_face.size(), 0);
  int object_points = 0;
  for (const int label : c.scan.labels) {
    if (label >= 0) ++scan_per_face[label], ++object_points;
  }
  for (size_t f = 0; f < per_face.size(); ++f) {
    if (scan_per_face[f] >= 0.03 * object_points) {
      EXPECT_GT(per_face[f], 0) << Frustum().Faces()[f].name;
    }
  }
  double worst_gap = 0.0;
  for (size_t i = 0; i < c.scan.points_s.size(); i += 7) {
    if (c.scan.labels[i] < 0) continue;
    double gap = 1e9;
    for (const Eigen::Vector3d& q : match.points_s) gap = std::min(gap, (q - c.scan.points_s[i]).norm());
    worst_gap = std::max(worst_gap, gap);
  }
  EXPECT_LT(worst_gap, 0.012);
  // Stricter thresholds are honoured.
  SurfaceMatcherOptions options;
  options.max_surface_distance_m = 0.0005;
  options.target_point_count = 200;
  const ScanMatch strict = SurfaceMatcher(Frustum(), options).Match(c.scan.points_s, c.T_s_w);
  ASSERT_TRUE(strict.found) << strict.message;
  EXPECT_LE(strict.points_s.size(), 200u);
  EXPECT_GE(strict.points_s.size(), 180u);
  for (size_t i = 0; i < strict.points_s.size(); ++i) {
    const SurfaceFace& face = Frustum().Faces()[strict.face_ids[i]];
    const Eigen::Vector3d p_w = strict.T_s_w.Inverse() * strict.points_s[i];
    EXPECT_LE(std::abs(face.normal_w.dot(p_w) - face.offset_m), 0.0005 + 1e-12);
  }
}

}  // namespace
}  // namespace robocal
