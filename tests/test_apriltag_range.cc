// AprilTags at the edge of their range (docs/targets-apriltag.md "Bench:
// tags at the edge of their range"): the apriltag_board detector beside
// OpenCV's ArUco detector (DICT_APRILTAG_36h11) on the same rendered 10 x 8
// AprilGrids of 40 mm tags, small tags of ~30 px, and the gross-error check
// of decoded tags on a board whose print carries tags in the wrong place.
#include <array>
#include <cmath>
#include <cstdio>
#include <map>

#include <gtest/gtest.h>
#include <opencv2/aruco.hpp>
#include <opencv2/core.hpp>

#include "plugin_test_util.h"
#include "robocal/image_renderer.h"
#include "test_paths.h"

namespace robocal {
namespace {

const std::string kShareTargets = std::string(robocal::test_paths::DataDir()) + "/../../share/targets";
const std::vector<double> kPaperCamera = {0.00843, 2000.0, 5.21e-6, 5.2e-6, 645.0, 502.0};
constexpr double kTagSize = 0.04, kPitch = 0.04 * 1.3;
constexpr int kCols = 10;

std::unique_ptr<PointTarget> CreateBoard(int code_offset, std::string* error) {
  const PluginInfo* info = testing::LoadBuiltPlugin("apriltag_board", error);
  if (info == nullptr) return nullptr;
  const std::string definition =
      R"({"plugin": "apriltag_board", "target_type": "aprilgrid", "tagCols": 10, "tagRows": 8,
          "tagSize": 0.04, "tagSpacing": 0.3, "codeOffset": )" + std::to_string(code_offset) + "}";
  std::unique_ptr<TargetModel> created(info->create_target(definition, kShareTargets, error));
  return TakePointTarget(&created);
}

std::unique_ptr<ProjectiveSensor> PaperCamera() {
  std::string error;
  auto camera = testing::CreateBuiltSensor(
      "camera", R"({"plugin": "camera", "distortion": "division", "image_size_px": [1280, 1024]})", &error);
  EXPECT_TRUE(camera) << error;
  return camera;
}

// Camera at `distance` from aim_w, its axis tilted by `tilt` from the board
// normal towards the in-plane direction `azimuth`, rolled by `roll` [rad].
Rigid3d TiltedView(const Eigen::Vector3d& aim_w, double distance, double tilt, double azimuth, double roll) {
  const Eigen::Vector3d z_s(std::sin(tilt) * std::cos(azimuth), std::sin(tilt) * std::sin(azimuth),
                            -std::cos(tilt));
  Eigen::Vector3d x_s = Eigen::Vector3d::UnitX() - z_s.x() * z_s;
  x_s.normalize();
  Eigen::Matrix3d r_w_s;
  r_w_s << x_s, z_s.cross(x_s), z_s;
  r_w_s = r_w_s * Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return Rigid3d(r_w_s, aim_w - distance * z_s).Inverse();
}

Eigen::Vector3d BoardCentre(const PointTarget& board) {
  const Eigen::Vector4d e = board.PlateExtent();
  return Eigen::Vector3d(0.5 * (e[0] + e[1]), 0.5 * (e[2] + e[3]), 0.0);
}

struct Truth {
  std::map<int, std::array<Eigen::Vector2d, 4>> corners;  // tag id -> projected corners
  std::map<int, double> edge_px;                          // tag id -> mean edge
};

// Tags whose four corners are at least 2 px inside the image.
Truth ProjectTags(const PointTarget& board, const ProjectiveSensor& camera, const Rigid3d& T_s_w) {
  Truth truth;
  const auto& points = board.ControlPoints();
  for (size_t k = 0; 4 * k + 3 < points.size(); ++k) {
    std::array<Eigen::Vector2d, 4> c;
    bool inside = true;
    for (int j = 0; j < 4; ++j) {
      inside = inside && camera.Project(kPaperCamera.data(), T_s_w * points[4 * k + j].p_w, &c[j], nullptr, nullptr) &&
               c[j].x() >= 2 && c[j].y() >= 2 && c[j].x() <= 1277 && c[j].y() <= 1021;
    }
    if (!inside) continue;
    const int id = points[4 * k].id / 4;
    truth.corners[id] = c;
    double edge = 0.0;
    for (int j = 0; j < 4; ++j) edge += 0.25 * (c[j] - c[(j + 1) % 4]).norm();
    truth.edge_px[id] = edge;
  }
  return truth;
}

struct Score {
  int visible = 0, found = 0, wrong = 0, corners = 0;
  double sum_sq = 0.0, max = 0.0;
  void Add(const Score& o) {
    visible += o.visible, found += o.found, wrong += o.wrong, corners += o.corners;
    sum_sq += o.sum_sq, max = std::max(max, o.max);
  }
  double Rms() const { return corners ? std::sqrt(sum_sq / corners) : 0.0; }
};

// A detected tag is correct when every corner is within 3 px of its truth
// (`any_order`: the best of the 8 corner orders, for OpenCV's).
void ScoreTag(int id, const std::array<Eigen::Vector2d, 4>& corners, bool any_order, const Truth& truth, Score* s) {
  const auto it = truth.corners.find(id);
  if (it == truth.corners.end()) {
    return;  // not fully in view: neither counted nor scored (a wrong id shows as a large error elsewhere)
  }
  double best = 1e300;
  int best_shift = 0;
  // Orders 0..7: 4 cyclic shifts in both directions.
  auto index = [](int order, int c) { return order < 4 ? (c + order) % 4 : (order - c + 8) % 4; };
  for (int order = 0; order < (any_order ? 8 : 1); ++order) {
    double max = 0.0;
    for (int c = 0; c < 4; ++c) max = std::max(max, (corners[index(order, c)] - it->second[c]).norm());
    if (max < best) best = max, best_shift = order;
  }
  if (best > 3.0) {
    ++s->wrong;
    return;
  }
  ++s->found;
  for (int c = 0; c < 4; ++c) {
    const double e = (corners[index(best_shift, c)] - it->second[c]).norm();
    s->sum_sq += e * e;
    s->max = std::max(s->max, e);
    ++s->corners;
  }
}

Score ScoreRobocal(const PointTarget& board, const Detection& detection, const Truth& truth) {
  Score s;
  s.visible = static_cast<int>(truth.corners.size());
  std::map<int, std::array<Eigen::Vector2d, 4>> tags;
  for (const ImagePoint& p : detection.points) tags[p.id / 4][p.id % 4] = p.p_i;
  const int first = board.ControlPoints().front().id / 4;
  for (const auto& [id, corners] : tags) {
    if (id < first || id >= first + 80) ++s.wrong;
    else ScoreTag(id, corners, false, truth, &s);
  }
  return s;
}

Score ScoreOpenCv(const GrayImage& image, const Truth& truth) {
  const cv::Mat gray(image.height, image.width, CV_8UC1, const_cast<std::uint8_t*>(image.pixels.data()));
  const auto dictionary = cv::aruco::getPredefinedDictionary(cv::aruco::DICT_APRILTAG_36h11);
  const auto parameters = cv::aruco::DetectorParameters::create();
  parameters->cornerRefinementMethod = cv::aruco::CORNER_REFINE_SUBPIX;
  std::vector<std::vector<cv::Point2f>> corners;
  std::vector<int> ids;
  cv::aruco::detectMarkers(gray, dictionary, corners, ids, parameters);
  Score s;
  s.visible = static_cast<int>(truth.corners.size());
  for (size_t m = 0; m < ids.size(); ++m) {
    std::array<Eigen::Vector2d, 4> c;
    for (int j = 0; j < 4; ++j) c[j] = Eigen::Vector2d(corners[m][j].x, corners[m][j].y);
    ScoreTag(ids[m], c, true, truth, &s);
  }
  return s;
}

RenderOptions BenchRendering(std::uint64_t seed) {
  RenderOptions options;
  options.supersampling = 3;
  options.blur_sigma_px = 0.5;
  options.noise_sigma_grey = 2.0;
  options.noise_seed = seed;
  return options;
}

// The bench's conditions on fewer images: 40-80 px tags at 0.8-1.1 m, tilts
// up to 55 deg; robocal finds at least the tags OpenCV finds, with no wrong
// id and corners within 0.15 px RMS.
TEST(AprilTagRange, FindsAtLeastTheTagsOpenCvFinds) {
  std::string error;
  auto board = CreateBoard(0, &error);
  ASSERT_TRUE(board) << error;
  auto camera = PaperCamera();
  ASSERT_TRUE(camera);
  PixelRayCache cache;
  struct View { double distance, tilt_deg, azimuth, roll; };
  Score robocal_all, opencv_all;
  std::uint64_t seed = 1;
  for (const View& v : {View{1.1, 55, 0.3, 2.0}, View{0.95, 45, 2.2, 0.7}, View{1.05, 30, 4.0, -1.0}}) {
    const Rigid3d T_s_w = TiltedView(BoardCentre(*board), v.distance, v.tilt_deg * M_PI / 180, v.azimuth, v.roll);
    auto image = RenderTargetImage(*board, *camera, kPaperCamera, T_s_w, BenchRendering(seed++), &cache);
    ASSERT_TRUE(image.ok()) << image.message();
    const Truth truth = ProjectTags(*board, *camera, T_s_w);
    const Detection detection = board->Detect(*image);
    const Score robocal = ScoreRobocal(*board, detection, truth), opencv = ScoreOpenCv(*image, truth);
    std::printf("d %.2f m, tilt %g deg: %d tags in view; robocal %d (wrong %d, RMS %.3f px, max %.3f px); "
                "opencv %d (wrong %d, RMS %.3f px)  [%s]\n",
                v.distance, v.tilt_deg, robocal.visible, robocal.found, robocal.wrong, robocal.Rms(), robocal.max,
                opencv.found, opencv.wrong, opencv.Rms(), detection.message.c_str());
    EXPECT_EQ(robocal.wrong, 0);
    EXPECT_GE(robocal.found, opencv.found);
    robocal_all.Add(robocal);
    opencv_all.Add(opencv);
  }
  std::printf("all: %d tags in view; robocal %d, RMS %.3f px; opencv %d, RMS %.3f px\n", robocal_all.visible,
              robocal_all.found, robocal_all.Rms(), opencv_all.found, opencv_all.Rms());
  EXPECT_GE(robocal_all.found, opencv_all.found);
  EXPECT_GE(robocal_all.found, 0.9 * robocal_all.visible);
  EXPECT_LE(robocal_all.Rms(), 0.15);
}

// Tags of about 30 px (1.9-2.2 m): the band libapriltag alone mostly missed.
TEST(AprilTagRange, ThirtyPixelTags) {
  std::string error;
  auto board = CreateBoard(0, &error);
  ASSERT_TRUE(board) << error;
  auto camera = PaperCamera();
  ASSERT_TRUE(camera);
  PixelRayCache cache;
  struct View { double distance, tilt_deg, azimuth, roll; };
  Score robocal_all, opencv_all;
  std::uint64_t seed = 11;
  for (const View& v : {View{2.1, 10, 0.5, 0.4}, View{2.0, 30, 1.9, -2.5}}) {
    const Rigid3d T_s_w = TiltedView(BoardCentre(*board), v.distance, v.tilt_deg * M_PI / 180, v.azimuth, v.roll);
    auto image = RenderTargetImage(*board, *camera, kPaperCamera, T_s_w, BenchRendering(seed++), &cache);
    ASSERT_TRUE(image.ok()) << image.message();
    const Truth truth = ProjectTags(*board, *camera, T_s_w);
    double mean_edge = 0.0;
    for (const auto& [id, e] : truth.edge_px) mean_edge += e / truth.edge_px.size();
    EXPECT_GT(mean_edge, 25.0);
    EXPECT_LT(mean_edge, 36.0);
    const Detection detection = board->Detect(*image);
    const Score robocal = ScoreRobocal(*board, detection, truth), opencv = ScoreOpenCv(*image, truth);
    std::printf("d %.2f m, tilt %g deg, tags %.1f px: %d in view; robocal %d (wrong %d, RMS %.3f px, max %.3f px); "
                "opencv %d (wrong %d, RMS %.3f px)  [%s]\n",
                v.distance, v.tilt_deg, mean_edge, robocal.visible, robocal.found, robocal.wrong, robocal.Rms(),
                robocal.max, opencv.found, opencv.wrong, opencv.Rms(), detection.message.c_str());
    EXPECT_EQ(robocal.wrong, 0);
    robocal_all.Add(robocal);
    opencv_all.Add(opencv);
  }
  EXPECT_GE(robocal_all.found, opencv_all.found);
  EXPECT_GE(robocal_all.found, 0.9 * robocal_all.visible);
  EXPECT_LE(robocal_all.Rms(), 0.15);
}

// The board as printed, except that the squares of some tags show other
// codes: tags `a` and `b` swapped (each id once, both in the wrong place),
// and tag `c` shows a tag of another board (an id not on ours).
class MisprintedBoard : public PointTarget {
 public:
  MisprintedBoard(const PointTarget& board, const PointTarget& other, int a, int b, int c)
      : board_(board), other_(other), a_(a), b_(b), c_(c) {}
  std::string Name() const override { return "misprinted_aprilgrid"; }
  const std::vector<ControlPoint>& ControlPoints() const override { return board_.ControlPoints(); }
  Eigen::Vector4d PlateExtent() const override { return board_.PlateExtent(); }
  int PrintedSide() const override { return board_.PrintedSide(); }
  double Reflectance(double x, double y) const override {
    const int k = TagAt(x, y);
    const Eigen::Vector2d here = Origin(k);
    if (k == a_) return board_.Reflectance(x - here.x() + Origin(b_).x(), y - here.y() + Origin(b_).y());
    if (k == b_) return board_.Reflectance(x - here.x() + Origin(a_).x(), y - here.y() + Origin(a_).y());
    if (k == c_) return other_.Reflectance(x, y);  // same layout, other ids
    return board_.Reflectance(x, y);
  }
  Detection Detect(const GrayImage& image) const override { return board_.Detect(image); }

 private:
  static Eigen::Vector2d Origin(int k) { return Eigen::Vector2d((k % kCols) * kPitch, (k / kCols) * kPitch); }
  // Board index of the tag square containing (x, y), or -1.
  static int TagAt(double x, double y) {
    const int col = static_cast<int>(std::floor(x / kPitch)), row = static_cast<int>(std::floor(y / kPitch));
    if (col < 0 || col >= kCols || row < 0 || row >= 8) return -1;
    if (x - col * kPitch > kTagSize || y - row * kPitch > kTagSize) return -1;
    return row * kCols + col;
  }
  const PointTarget& board_;
  const PointTarget& other_;
  int a_, b_, c_;
};

TEST(AprilTagRange, TagsInTheWrongPlaceAreRejected) {
  std::string error;
  auto board = CreateBoard(0, &error);
  ASSERT_TRUE(board) << error;
  auto other = CreateBoard(100, &error);
  ASSERT_TRUE(other) << error;
  auto camera = PaperCamera();
  ASSERT_TRUE(camera);
  const int a = 23, b = 56, c = 44;  // a, b swapped; c shows id 144 of the other board
  const MisprintedBoard misprinted(*board, *other, a, b, c);
  PixelRayCache cache;
  struct View { double distance, tilt_deg, azimuth, roll; };
  for (const View& v : {View{1.0, 45, 3.5, 1.9}, View{2.0, 15, 1.0, -0.6}}) {
    const Rigid3d T_s_w = TiltedView(BoardCentre(*board), v.distance, v.tilt_deg * M_PI / 180, v.azimuth, v.roll);
    auto image = RenderTargetImage(misprinted, *camera, kPaperCamera, T_s_w, BenchRendering(21), &cache);
    ASSERT_TRUE(image.ok()) << image.message();
    const Truth truth = ProjectTags(*board, *camera, T_s_w);
    const Detection detection = board->Detect(*image);
    std::printf("d %.2f m, tilt %g deg: %s\n", v.distance, v.tilt_deg, detection.message.c_str());
    ASSERT_TRUE(detection.found) << detection.message;
    for (const int id : detection.outline_ids) {
      EXPECT_NE(id, a) << "tag " << a << " is printed where " << b << " belongs";
      EXPECT_NE(id, b) << "tag " << b << " is printed where " << a << " belongs";
      EXPECT_NE(id, c) << "tag " << c << "'s square shows another board's tag";
    }
    const Score s = ScoreRobocal(*board, detection, truth);
    EXPECT_EQ(s.wrong, 0);
    EXPECT_GE(s.found, static_cast<int>(truth.corners.size()) - 6) << "the other tags stay";
    EXPECT_NE(detection.message.find("place contradicts the board"), std::string::npos) << detection.message;
    EXPECT_NE(detection.message.find("with ids not on this board ignored"), std::string::npos) << detection.message;
  }
}

}  // namespace
}  // namespace robocal
