// Tests of the apriltag_board target plugin: AprilGrid definition, rendered
// boards through the camera plugin, detection and corner accuracy.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>

#include "plugin_test_util.h"
#include "render_test_util.h"
#include "robocal/image_renderer.h"
#include "test_paths.h"

namespace robocal {
namespace {

// The source tree's share/targets (tests/data/../../share/targets).
const std::string kShareTargets = std::string(robocal::test_paths::DataDir()) + "/../../share/targets";

std::string ReadShareTarget(const std::string& name) {
  std::ifstream file(std::string(kShareTargets) + "/" + name);
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

// A target from the built apriltag_board plugin, or null with *error.
std::unique_ptr<PointTarget> CreateBoard(const std::string& definition, std::string* error) {
  const PluginInfo* info = testing::LoadBuiltPlugin("apriltag_board", error);
  if (info == nullptr) return nullptr;
  EXPECT_EQ(info->kind, PluginKind::kTarget);
  std::unique_ptr<TargetModel> created(info->create_target(definition, kShareTargets, error));
  return TakePointTarget(&created);
}

// The paper's camera (NOTES.md): c = 8.43 mm, kappa = 2000 1/m^2,
// sx = 5.21 um, sy = 5.2 um, (cx, cy) = (645, 502) px, 1280 x 1024 px.
const std::vector<double> kPaperCamera = {0.00843, 2000.0, 5.21e-6, 5.2e-6, 645.0, 502.0};

std::unique_ptr<ProjectiveSensor> PaperCamera() {
  std::string error;
  auto camera = testing::CreateBuiltSensor(
      "camera", R"({"plugin": "camera", "distortion": "division", "image_size_px": [1280, 1024]})", &error);
  EXPECT_TRUE(camera) << error;
  return camera;
}

// Camera at `distance` in front of the board point `centre_w`, looking at it
// along -z_w, then tilted by `tilt_x`, `tilt_y` and turned by `roll` [rad].
Rigid3d LookAt(const Eigen::Vector3d& centre_w, double distance, double tilt_x, double tilt_y, double roll) {
  Rigid3d R = RotationZ(roll) * RotationX(M_PI + tilt_x) * RotationY(tilt_y);
  R.translation = Eigen::Vector3d(0.0, 0.0, distance) - R.rotation * centre_w;
  return R;
}

Eigen::Vector3d BoardCentre(const PointTarget& board) {
  const Eigen::Vector4d e = board.PlateExtent();
  return Eigen::Vector3d(0.5 * (e[0] + e[1]), 0.5 * (e[2] + e[3]), 0.0);
}

struct CornerErrors {
  int matched = 0;
  int fully_visible_tags = 0;  // all four corners >= 20 px inside the image
  int detected_tags = 0;
  int wrong_ids = 0;           // detected ids whose truth is not in the image
  double rms = 0.0;
  double max = 0.0;
};

CornerErrors CompareWithTruth(const PointTarget& board, const ProjectiveSensor& camera,
                              const std::vector<double>& k, const Rigid3d& T_s_w,
                              const Detection& detection) {
  std::map<int, Eigen::Vector2d> truth;
  std::map<int, int> inside_corners;  // tag -> corners well inside
  for (const ControlPoint& p : board.ControlPoints()) {
    Eigen::Vector2d pixel;
    if (!camera.Project(k.data(), T_s_w * p.p_w, &pixel, nullptr, nullptr)) continue;
    truth[p.id] = pixel;
    if (pixel.x() >= 20 && pixel.y() >= 20 && pixel.x() <= camera.ImageWidth() - 21 &&
        pixel.y() <= camera.ImageHeight() - 21)
      ++inside_corners[p.id / 4];
  }
  CornerErrors e;
  for (const auto& [tag, n] : inside_corners) e.fully_visible_tags += n == 4;
  e.detected_tags = static_cast<int>(detection.outline_ids.size());
  double sq = 0.0;
  for (const ImagePoint& p : detection.points) {
    const auto it = truth.find(p.id);
    // A corner may lie a few pixels outside the image (extrapolated from its
    // edges); a wrong id shows as a large error.
    if (it == truth.end() || (p.p_i - it->second).norm() > 2.0) {
      ++e.wrong_ids;
      std::printf("  point %d detected at (%.2f, %.2f) does not match its truth\n", p.id, p.p_i.x(), p.p_i.y());
      continue;
    }
    const double d = (p.p_i - it->second).norm();
    if (d > 0.2)
      std::printf("  point %d: detected (%.2f, %.2f), truth (%.2f, %.2f), error %.3f px\n", p.id, p.p_i.x(),
                  p.p_i.y(), it->second.x(), it->second.y(), d);
    sq += d * d;
    e.max = std::max(e.max, d);
    ++e.matched;
  }
  e.rms = e.matched ? std::sqrt(sq / e.matched) : 0.0;
  return e;
}

TEST(AprilTagBoard, ControlPointsFollowKalibrLayout) {
  std::string error;
  auto board = CreateBoard(ReadShareTarget("aprilgrid_6x6.yaml"), &error);
  ASSERT_TRUE(board) << error;
  EXPECT_EQ(board->Name(), "apriltag_board");
  const auto& points = board->ControlPoints();
  ASSERT_EQ(points.size(), 144u);
  const double S = 0.088, P = 0.088 * 1.3;
  // Tag 0 at the origin, corners counter-clockwise seen from +z.
  EXPECT_EQ(points[0].id, 0);
  EXPECT_TRUE(points[0].p_w.isApprox(Eigen::Vector3d(0, 0, 0)));
  EXPECT_TRUE(points[1].p_w.isApprox(Eigen::Vector3d(S, 0, 0)));
  EXPECT_TRUE(points[2].p_w.isApprox(Eigen::Vector3d(S, S, 0)));
  EXPECT_TRUE(points[3].p_w.isApprox(Eigen::Vector3d(0, S, 0)));
  // Tag 7 = column 1, row 1; id = 4 * 7 + corner.
  EXPECT_EQ(points[4 * 7 + 2].id, 30);
  EXPECT_TRUE(points[4 * 7 + 2].p_w.isApprox(Eigen::Vector3d(P + S, P + S, 0)));
  // Appearance: black tag border, white gap, black corner squares in the gap crossings.
  EXPECT_EQ(board->Reflectance(0.005, 0.044), 0.0);          // border of tag 0
  EXPECT_EQ(board->Reflectance(S + 0.013, 0.044), 1.0);      // gap between tags 0 and 1
  EXPECT_EQ(board->Reflectance(S + 0.013, S + 0.013), 0.0);  // corner square
  EXPECT_EQ(board->Reflectance(-0.013, -0.013), 0.0);        // outer corner square
  EXPECT_EQ(board->Reflectance(-0.03, 0.044), 1.0);          // margin
  EXPECT_LT(board->Reflectance(-0.3, 0.044), 0.0);           // off the plate
  const Eigen::Vector4d extent = board->PlateExtent();
  EXPECT_NEAR(extent[0], -0.3 * S - 0.5 * S, 1e-12);
  EXPECT_NEAR(extent[1], 6 * P + 0.5 * S, 1e-12);
}

TEST(AprilTagBoard, YamlAndJsonDefinitionsAgree) {
  std::string error;
  auto yaml = CreateBoard(ReadShareTarget("aprilgrid_6x6.yaml"), &error);
  ASSERT_TRUE(yaml) << error;
  auto json = CreateBoard(
      R"({"plugin": "apriltag_board", "name": "6 x 6", "target_type": "aprilgrid", "tagCols": 6, "tagRows": 6,
          "tagSize": 0.088, "tagSpacing": 0.3})", &error);
  ASSERT_TRUE(json) << error;
  auto by_file = CreateBoard(R"({"definition_file": "aprilgrid_6x6.yaml"})", &error);
  ASSERT_TRUE(by_file) << error;
  ASSERT_EQ(yaml->ControlPoints().size(), json->ControlPoints().size());
  ASSERT_EQ(yaml->ControlPoints().size(), by_file->ControlPoints().size());
  for (size_t i = 0; i < yaml->ControlPoints().size(); ++i) {
    EXPECT_EQ(yaml->ControlPoints()[i].id, json->ControlPoints()[i].id);
    EXPECT_EQ(yaml->ControlPoints()[i].p_w, json->ControlPoints()[i].p_w);
    EXPECT_EQ(yaml->ControlPoints()[i].p_w, by_file->ControlPoints()[i].p_w);
  }
  EXPECT_EQ(yaml->PlateExtent(), json->PlateExtent());
  auto small = CreateBoard(ReadShareTarget("aprilgrid_4x3_small.yaml"), &error);
  ASSERT_TRUE(small) << error;
  EXPECT_EQ(small->ControlPoints().size(), 48u);
}

TEST(AprilTagBoard, MalformedDefinitionsNameTheKey) {
  const std::string good = "target_type: 'aprilgrid'\ntagCols: 6\ntagRows: 6\ntagSize: 0.088\ntagSpacing: 0.3\n";
  struct Case { std::string text; std::string expected; };
  const std::vector<Case> cases = {
      {"target_type: 'aprilgrid'\ntagCols: 6\ntagRows: 6\ntagSpacing: 0.3\n", "tagSize: missing"},
      {good + "tagSpaceing: 0.3\n", "tagSpaceing: unknown key"},
      {"target_type: 'checkerboard'\ntagCols: 6\ntagRows: 6\ntagSize: 0.088\ntagSpacing: 0.3\n", "target_type: expected 'aprilgrid'"},
      {"target_type: aprilgrid\ntagCols: 6.5\ntagRows: 6\ntagSize: 0.088\ntagSpacing: 0.3\n", "tagCols: expected an integer"},
      {"target_type: aprilgrid\ntagCols: 6\ntagRows: 6\ntagSize: -1\ntagSpacing: 0.3\n", "tagSize: expected a number > 0"},
      {"target_type: aprilgrid\ntagCols: 6\ntagRows: 6\ntagSize: 0.088\ntagSpacing: abc\n", "tagSpacing: expected a ratio"},
      {"target_type: aprilgrid\ntagCols: 30\ntagRows: 30\ntagSize: 0.088\ntagSpacing: 0.3\n", "exceed the 587 codes"},
      {good + "  nested: 1\n", "line 6: expected a flat 'key: value' line"},
      {R"({"target_type": "aprilgrid", "tagCols": 6, "tagRows": 6, "tagSize": "big", "tagSpacing": 0.3})", "tagSize: expected a number > 0"},
      {R"({"target_type": "aprilgrid", "tagCols": [6], "tagRows": 6})", "tagCols: expected a number or a string"},
      {R"({"target_type": "aprilgrid",)", "not valid JSON"},
      {R"({"definition_file": "no_such_grid.yaml"})", "no_such_grid.yaml: cannot open"},
      {R"({"plugin": "halcon_circles", "target_type": "aprilgrid"})", "plugin: expected 'apriltag_board'"},
  };
  for (const Case& c : cases) {
    std::string error;
    auto board = CreateBoard(c.text, &error);
    EXPECT_FALSE(board) << c.text;
    EXPECT_NE(error.find(c.expected), std::string::npos) << "expected '" << c.expected << "' in: " << error;
    EXPECT_NE(error.find("definition"), std::string::npos) << error;  // names the source
  }
}

// Noise-free boards at several poses through the paper's (distorted) camera.
TEST(AprilTagBoard, NoiseFreeCornersWithinATenthOfAPixel) {
  std::string error;
  auto board = CreateBoard(ReadShareTarget("aprilgrid_6x6.yaml"), &error);
  ASSERT_TRUE(board) << error;
  auto camera = PaperCamera();
  ASSERT_TRUE(camera);
  PixelRayCache cache;
  const Eigen::Vector3d centre = BoardCentre(*board);
  struct Pose { double distance, tilt_x_deg, tilt_y_deg, roll_deg; };
  double sq = 0.0;
  int total = 0;
  for (const Pose& pose : {Pose{1.1, 0, 0, 0}, Pose{1.2, 20, -10, 15}, Pose{1.4, -35, 25, -40}, Pose{1.3, 10, 40, 100}}) {
    const Rigid3d T_s_w = LookAt(centre, pose.distance, pose.tilt_x_deg * M_PI / 180, pose.tilt_y_deg * M_PI / 180,
                                 pose.roll_deg * M_PI / 180);
    auto image = RenderTargetImage(*board, *camera, kPaperCamera, T_s_w, RenderOptions(), &cache);
    ASSERT_TRUE(image.ok()) << image.message();
    const auto start = std::chrono::steady_clock::now();
    const Detection detection = board->Detect(*image);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    ASSERT_TRUE(detection.found) << detection.message;
    const CornerErrors e = CompareWithTruth(*board, *camera, kPaperCamera, T_s_w, detection);
    std::printf("pose d=%.1f tilt=(%g, %g) roll=%g: %d/%d tags, corner RMS %.4f px, max %.4f px, %.0f ms (%s)\n",
                pose.distance, pose.tilt_x_deg, pose.tilt_y_deg, pose.roll_deg, e.detected_tags,
                e.fully_visible_tags, e.rms, e.max, ms, detection.message.c_str());
    EXPECT_EQ(e.wrong_ids, 0);
    EXPECT_GE(e.detected_tags, e.fully_visible_tags);
    EXPECT_LE(e.rms, 0.1);
    EXPECT_LE(e.max, 0.3);
    EXPECT_EQ(detection.outlines.size(), detection.outline_ids.size());
    sq += e.rms * e.rms * e.matched;
    total += e.matched;
  }
  std::printf("all poses: %d corners, RMS %.4f px\n", total, std::sqrt(sq / total));
}

// Tags cut by the image border (120 px tags, the board larger than the
// image): their corners outside the image would be extrapolated from short
// pieces of edge, so those tags are dropped and the rest stay accurate.
TEST(AprilTagBoard, BoardCutByTheImageBorderKeepsCornersAccurate) {
  std::string error;
  auto board = CreateBoard(ReadShareTarget("aprilgrid_6x6.yaml"), &error);
  ASSERT_TRUE(board) << error;
  auto camera = PaperCamera();
  ASSERT_TRUE(camera);
  PixelRayCache cache;
  const double focal_px = kPaperCamera[0] / kPaperCamera[3];
  const double tag_size = (board->ControlPoints()[1].p_w - board->ControlPoints()[0].p_w).norm();
  struct Pose { double tilt_deg, roll_rad; };
  for (const Pose& pose : {Pose{0, 1.3}, Pose{15, 0.1}}) {
    const Rigid3d T_s_w =
        LookAt(BoardCentre(*board), focal_px * tag_size / 120.0, pose.tilt_deg * M_PI / 180, 0.0, pose.roll_rad);
    auto image = RenderTargetImage(*board, *camera, kPaperCamera, T_s_w, RenderOptions(), &cache);
    ASSERT_TRUE(image.ok()) << image.message();
    const Detection detection = board->Detect(*image);
    ASSERT_TRUE(detection.found) << detection.message;
    const CornerErrors e = CompareWithTruth(*board, *camera, kPaperCamera, T_s_w, detection);
    std::printf("tilt %g deg, roll %g rad: %d tags (%d fully visible), RMS %.4f px, max %.4f px (%s)\n",
                pose.tilt_deg, pose.roll_rad, e.detected_tags, e.fully_visible_tags, e.rms, e.max,
                detection.message.c_str());
    EXPECT_EQ(e.wrong_ids, 0);
    EXPECT_GE(e.detected_tags, e.fully_visible_tags);
    for (const ImagePoint& p : detection.points) {
      EXPECT_GE(p.p_i.minCoeff(), 0.0) << p.id;
      EXPECT_LE(p.p_i.x(), camera->ImageWidth() - 1.0) << p.id;
      EXPECT_LE(p.p_i.y(), camera->ImageHeight() - 1.0) << p.id;
    }
    EXPECT_LE(e.rms, 0.1);
    EXPECT_LE(e.max, 0.2);
  }
}

// Steep views (50-60 deg about the board's x axis, as in `robocal bench
// detect --part apriltag`), noise-free, tags >= 60 px at the board centre:
// the far side is foreshortened by ~2x, and the Kalibr corner squares touch
// each tag corner. A corner is either accurate or not reported.
TEST(AprilTagBoard, SteepViewCornersWithinATenthOfAPixel) {
  std::string error;
  auto board = CreateBoard(ReadShareTarget("aprilgrid_6x6.yaml"), &error);
  ASSERT_TRUE(board) << error;
  auto camera = PaperCamera();
  ASSERT_TRUE(camera);
  PixelRayCache cache;
  const Eigen::Vector3d centre = BoardCentre(*board);
  const double focal_px = kPaperCamera[0] / kPaperCamera[3];
  const double tag_size = (board->ControlPoints()[1].p_w - board->ControlPoints()[0].p_w).norm();
  struct Pose { double tag_px, tilt_deg, roll_rad; };
  double sq = 0.0, max = 0.0;
  int total = 0;
  for (const Pose& pose : {Pose{60, 50, 0.3}, Pose{60, 60, 1.3}, Pose{90, 55, 0.6}, Pose{120, 60, 0.1}}) {
    const Rigid3d T_s_w =
        LookAt(centre, focal_px * tag_size / pose.tag_px, pose.tilt_deg * M_PI / 180, 0.0, pose.roll_rad);
    auto image = RenderTargetImage(*board, *camera, kPaperCamera, T_s_w, RenderOptions(), &cache);
    ASSERT_TRUE(image.ok()) << image.message();
    const Detection detection = board->Detect(*image);
    ASSERT_TRUE(detection.found) << detection.message;
    const CornerErrors e = CompareWithTruth(*board, *camera, kPaperCamera, T_s_w, detection);
    std::printf("tag %g px, tilt %g deg, roll %g rad: %d tags, %d corners, RMS %.4f px, max %.4f px (%s)\n",
                pose.tag_px, pose.tilt_deg, pose.roll_rad, e.detected_tags, e.matched, e.rms, e.max,
                detection.message.c_str());
    EXPECT_EQ(e.wrong_ids, 0);
    EXPECT_GE(e.detected_tags, 12);  // at least a third of the board survives the gates
    EXPECT_LE(e.rms, 0.1);
    EXPECT_LE(e.max, 0.5);
    sq += e.rms * e.rms * e.matched;
    max = std::max(max, e.max);
    total += e.matched;
  }
  std::printf("all steep poses: %d corners, RMS %.4f px, max %.4f px\n", total, std::sqrt(sq / total), max);
}

TEST(AprilTagBoard, NoisyBlurredCornersStayAccurate) {
  std::string error;
  auto board = CreateBoard(ReadShareTarget("aprilgrid_6x6.yaml"), &error);
  ASSERT_TRUE(board) << error;
  auto camera = PaperCamera();
  ASSERT_TRUE(camera);
  RenderOptions options;
  options.blur_sigma_px = 1.0;
  options.noise_sigma_grey = 3.0;
  options.vignetting = 0.5;
  options.lighting_gradient = Eigen::Vector2d(0.3, -0.2);
  const Rigid3d T_s_w = LookAt(BoardCentre(*board), 1.25, 25 * M_PI / 180, -15 * M_PI / 180, 0.3);
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    options.noise_seed = seed;
    auto image = RenderTargetImage(*board, *camera, kPaperCamera, T_s_w, options);
    ASSERT_TRUE(image.ok());
    const Detection detection = board->Detect(*image);
    ASSERT_TRUE(detection.found) << detection.message;
    const CornerErrors e = CompareWithTruth(*board, *camera, kPaperCamera, T_s_w, detection);
    std::printf("seed %llu, blur 1 px, noise 3 grey: %d/%d tags, corner RMS %.4f px, max %.4f px\n",
                static_cast<unsigned long long>(seed), e.detected_tags, e.fully_visible_tags, e.rms, e.max);
    EXPECT_EQ(e.wrong_ids, 0);
    EXPECT_GE(e.detected_tags, e.fully_visible_tags);
    EXPECT_LE(e.rms, 0.15);
  }
}

TEST(AprilTagBoard, PartialBoardDetectsTheVisibleTags) {
  std::string error;
  auto board = CreateBoard(ReadShareTarget("aprilgrid_6x6.yaml"), &error);
  ASSERT_TRUE(board) << error;
  auto camera = PaperCamera();
  ASSERT_TRUE(camera);
  // Aim at the right edge of the board: its left half is outside the image.
  const Eigen::Vector4d extent = board->PlateExtent();
  const Eigen::Vector3d aim(extent[1] - 0.05, 0.5 * (extent[2] + extent[3]), 0.0);
  const Rigid3d T_s_w = LookAt(aim, 1.1, 0.15, -0.2, 0.1);
  auto image = RenderTargetImage(*board, *camera, kPaperCamera, T_s_w, RenderOptions());
  ASSERT_TRUE(image.ok());
  const Detection detection = board->Detect(*image);
  ASSERT_TRUE(detection.found) << detection.message;
  const CornerErrors e = CompareWithTruth(*board, *camera, kPaperCamera, T_s_w, detection);
  std::printf("partial board: %d tags detected, %d fully visible of 36, RMS %.4f px\n", e.detected_tags,
              e.fully_visible_tags, e.rms);
  EXPECT_LT(e.fully_visible_tags, 24);
  EXPECT_GE(e.fully_visible_tags, 6);
  EXPECT_GE(e.detected_tags, e.fully_visible_tags);
  EXPECT_EQ(e.wrong_ids, 0);
  EXPECT_LE(e.rms, 0.1);
}

TEST(AprilTagBoard, NoBoardAndForeignTagsAreReported) {
  std::string error;
  auto board = CreateBoard(ReadShareTarget("aprilgrid_6x6.yaml"), &error);
  ASSERT_TRUE(board) << error;
  auto camera = PaperCamera();
  ASSERT_TRUE(camera);
  // A plain plate with an edge, no tags.
  const testing::HalfPlaneTestTarget plain(1.0, 2.0, Eigen::Vector3d(1.0, 0.2, 0.0));
  auto empty = RenderTargetImage(plain, *camera, kPaperCamera, LookAt(Eigen::Vector3d::Zero(), 1.0, 0, 0, 0),
                                 RenderOptions());
  ASSERT_TRUE(empty.ok());
  Detection detection = board->Detect(*empty);
  EXPECT_FALSE(detection.found);
  EXPECT_TRUE(detection.points.empty());
  EXPECT_NE(detection.message.find("no tag of the AprilGrid found"), std::string::npos) << detection.message;

  // Another board (ids 36..71) in view: its tags are not ours.
  auto other = CreateBoard("target_type: aprilgrid\ntagCols: 6\ntagRows: 6\ntagSize: 0.088\n"
                           "tagSpacing: 0.3\ncodeOffset: 36\n", &error);
  ASSERT_TRUE(other) << error;
  EXPECT_EQ(other->ControlPoints().front().id, 4 * 36);
  const Rigid3d T_s_w = LookAt(BoardCentre(*other), 1.2, 0.1, 0.1, 0.2);
  auto image = RenderTargetImage(*other, *camera, kPaperCamera, T_s_w, RenderOptions());
  ASSERT_TRUE(image.ok());
  const Detection theirs = other->Detect(*image);
  ASSERT_TRUE(theirs.found) << theirs.message;
  const CornerErrors e = CompareWithTruth(*other, *camera, kPaperCamera, T_s_w, theirs);
  EXPECT_GE(e.detected_tags, e.fully_visible_tags);
  EXPECT_EQ(e.wrong_ids, 0);
  detection = board->Detect(*image);
  EXPECT_FALSE(detection.found);
  EXPECT_TRUE(detection.points.empty());
  // Every tag it detected was seen and named as foreign (some more may be
  // decoded but not refined, e.g. at the image border).
  const auto at = detection.message.find("; ");
  ASSERT_NE(at, std::string::npos) << detection.message;
  int foreign = 0;
  ASSERT_EQ(std::sscanf(detection.message.c_str() + at, "; %d tag(s) with ids not on this board ignored", &foreign), 1)
      << detection.message;
  EXPECT_GE(foreign, e.detected_tags) << detection.message;
  EXPECT_LE(foreign, 36) << detection.message;

  GrayImage tiny;
  detection = board->Detect(tiny);
  EXPECT_FALSE(detection.found);
  EXPECT_FALSE(detection.message.empty());
}

// The small board at close range through a distortion-free pinhole, detected
// from two threads at once (robocal detect runs images in parallel).
TEST(AprilTagBoard, SmallBoardDetectsConcurrently) {
  std::string error;
  auto board = CreateBoard(ReadShareTarget("aprilgrid_4x3_small.yaml"), &error);
  ASSERT_TRUE(board) << error;
  const testing::PinholeTestCamera camera(800, 600);
  const std::vector<double> k = {1200.0, 399.5, 299.5};
  const Rigid3d T_s_w = LookAt(BoardCentre(*board), 0.25, 0.3, -0.2, 0.4);
  auto image = RenderTargetImage(*board, camera, k, T_s_w, RenderOptions());
  ASSERT_TRUE(image.ok());
  Detection results[2];
  std::thread first([&] { results[0] = board->Detect(*image); });
  std::thread second([&] { results[1] = board->Detect(*image); });
  first.join();
  second.join();
  for (const Detection& detection : results) {
    ASSERT_TRUE(detection.found) << detection.message;
    const CornerErrors e = CompareWithTruth(*board, camera, k, T_s_w, detection);
    EXPECT_EQ(e.detected_tags, 12) << detection.message;
    EXPECT_EQ(e.wrong_ids, 0);
    EXPECT_LE(e.rms, 0.1);
  }
  ASSERT_EQ(results[0].points.size(), results[1].points.size());
  for (size_t i = 0; i < results[0].points.size(); ++i) {
    EXPECT_EQ(results[0].points[i].id, results[1].points[i].id);
    EXPECT_EQ(results[0].points[i].p_i, results[1].points[i].p_i);
  }
  std::printf("small board: %zu corners, RMS %.4f px\n", results[0].points.size(),
              CompareWithTruth(*board, camera, k, T_s_w, results[0]).rms);
}

}  // namespace
}  // namespace robocal
