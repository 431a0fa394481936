// Circle grids at the image border (docs/targets.md "Origin dot at the image
// border", issue 11 item 9): crops of the real ROS-Industrial image with the
// origin dot cut by each border, rendered grids and hexagonal plates cut by
// the border, and crops where the origin dot is entirely outside.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>

#include "halcon_circles_test_util.h"
#include "robocal/pinhole_sensor.h"
#include "test_paths.h"

namespace robocal {
namespace {

using circle_test::Compare;
using circle_test::kHexSide;
using circle_test::kRosSide;
using circle_test::LoadTarget;
using circle_test::LookAt;
using circle_test::ProjectedOutline;
using circle_test::Render;
using circle_test::Scene;

GrayImage ToGrayImage(const cv::Mat& gray) {
  const cv::Mat copy = gray.clone();  // continuous
  GrayImage image;
  image.width = copy.cols;
  image.height = copy.rows;
  image.pixels.assign(copy.data, copy.data + copy.total());
  return image;
}

// The real image (640 x 480 px, origin dot at the lower left of the grid),
// turned by 180 deg when `turned` (the origin dot at the upper right).
cv::Mat RealImage(bool turned) {
  const std::string file =
      std::string(robocal::test_paths::DataDir()) + "/ros-industrial-10x10/0.png";
  cv::Mat gray = cv::imread(file, cv::IMREAD_GRAYSCALE);
  EXPECT_FALSE(gray.empty()) << file;
  if (turned && !gray.empty()) cv::rotate(gray, gray, cv::ROTATE_180);
  return gray;
}

// A detection of the uncropped image: points and ellipse outlines by id.
struct Reference {
  std::map<int, Eigen::Vector2d> points;
  std::map<int, std::vector<Eigen::Vector2d>> outlines;
  Eigen::Vector2d Low(int id) const {
    Eigen::Vector2d low = outlines.at(id).front();
    for (const Eigen::Vector2d& q : outlines.at(id)) low = low.cwiseMin(q);
    return low;
  }
  Eigen::Vector2d High(int id) const {
    Eigen::Vector2d high = outlines.at(id).front();
    for (const Eigen::Vector2d& q : outlines.at(id)) high = high.cwiseMax(q);
    return high;
  }
};

Reference Detect(const PointTarget& target, const cv::Mat& gray) {
  const Detection d = target.Detect(ToGrayImage(gray));
  EXPECT_TRUE(d.found) << d.message;
  Reference ref;
  for (const ImagePoint& p : d.points) ref.points[p.id] = p.p_i;
  for (size_t i = 0; i < d.outlines.size(); ++i) ref.outlines[d.outline_ids[i]] = d.outlines[i];
  return ref;
}

// OpenCV's findCirclesGrid (symmetric 10 x 10 grid, its default blob
// detector) on the same image, for comparison only: "found" or "not found"
// and the wall time (informative; the bench measures speed).
std::string OpenCvCirclesGrid(const cv::Mat& gray) {
  std::vector<cv::Point2f> centres;
  const auto start = std::chrono::steady_clock::now();
  const bool found = cv::findCirclesGrid(gray, cv::Size(10, 10), centres, cv::CALIB_CB_SYMMETRIC_GRID);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  char text[64];
  std::snprintf(text, sizeof(text), "%s in %.1f ms", found ? "found" : "not found", ms);
  return text;
}

enum class Border { kLeft, kTop, kRight, kBottom };
const char* Name(Border b) {
  switch (b) {
    case Border::kLeft: return "left";
    case Border::kTop: return "top";
    case Border::kRight: return "right";
    case Border::kBottom: return "bottom";
  }
  return "?";
}

// The crop of a w x h image whose `border` cuts the ellipse between low and
// high (its bounding box) at `fraction` of its diameter: that part of the
// diameter lies outside.
cv::Rect CutCrop(Border border, double fraction, const Eigen::Vector2d& low, const Eigen::Vector2d& high, int w,
                 int h) {
  const Eigen::Vector2d at = low + fraction * (high - low);        // from the left / top
  const Eigen::Vector2d back = high - fraction * (high - low);     // from the right / bottom
  switch (border) {
    case Border::kLeft: {
      const int x0 = static_cast<int>(std::ceil(at.x()));
      return cv::Rect(x0, 0, w - x0, h);
    }
    case Border::kTop: {
      const int y0 = static_cast<int>(std::ceil(at.y()));
      return cv::Rect(0, y0, w, h - y0);
    }
    case Border::kRight: return cv::Rect(0, 0, static_cast<int>(std::floor(back.x())) + 1, h);
    case Border::kBottom: return cv::Rect(0, 0, w, static_cast<int>(std::floor(back.y())) + 1);
  }
  return cv::Rect();
}

// The area fraction of a circle outside a chord that cuts `fraction` of its
// diameter: cap of height h = 2 r f, A = r^2 acos(1 - h/r) - (r - h) sqrt(2 r h - h^2).
double CapAreaFraction(double fraction) {
  const double h = 2.0 * fraction;  // r = 1
  return (std::acos(1.0 - h) - (1.0 - h) * std::sqrt(2.0 * h - h * h)) / M_PI;
}

// Crops of the real image with the origin dot (id 0) cut at 25, 50 and 75 %
// of its diameter by each border: the grid is found, every dot keeps the id
// of the uncropped detection and its centre agrees with it; dots cut by the
// crop border are not reported, every dot well inside it is.
TEST(HalconCirclesBorder, RealImageOriginDotCutByEachBorder) {
  const auto target = LoadTarget("ros_circle_grid_10x10.json");
  ASSERT_TRUE(target);
  double worst_rms = 0.0, worst_max = 0.0, worst_far = 0.0;
  for (const bool turned : {false, true}) {
    const cv::Mat full = RealImage(turned);
    ASSERT_FALSE(full.empty());
    const Reference ref = Detect(*target, full);
    ASSERT_EQ(ref.points.size(), 100u);
    const std::vector<Border> borders =
        turned ? std::vector<Border>{Border::kTop, Border::kRight} : std::vector<Border>{Border::kLeft, Border::kBottom};
    for (const Border border : borders) {
      for (const double fraction : {0.25, 0.5, 0.75}) {
        const std::string label = std::string(Name(border)) + " " + std::to_string(static_cast<int>(100 * fraction)) + " %";
        SCOPED_TRACE(label);
        const cv::Rect box = CutCrop(border, fraction, ref.Low(0), ref.High(0), full.cols, full.rows);
        const Eigen::Vector2d offset(box.x, box.y);
        const Detection d = target->Detect(ToGrayImage(full(box)));
        std::printf("real crop %-6s %2.0f %% of the origin dot's diameter (%2.0f %% of its area) outside, %d x %d px: %s\n",
                    Name(border), 100 * fraction, 100 * CapAreaFraction(fraction), box.width, box.height,
                    d.found ? "found" : "NOT found");
        std::printf("  %s\n  OpenCV findCirclesGrid: %s\n", d.message.c_str(), OpenCvCirclesGrid(full(box)).c_str());
        ASSERT_TRUE(d.found) << d.message;
        // Every reported dot: the uncropped id, the uncropped centre. Dots
        // 9 px or more inside the crop (the extraction's smoothing and
        // profile margin) see the same pixels as uncropped; nearer ones lose
        // some of their surroundings to the crop.
        double sum = 0.0, max = 0.0, max_far = 0.0;
        for (const ImagePoint& p : d.points) {
          ASSERT_TRUE(ref.points.count(p.id)) << "id " << p.id;
          const double e = (p.p_i + offset - ref.points.at(p.id)).norm();
          sum += e * e;
          max = std::max(max, e);
          const Eigen::Vector2d low = ref.Low(p.id) - offset, high = ref.High(p.id) - offset;
          const double margin = std::min({low.x(), low.y(), box.width - 1 - high.x(), box.height - 1 - high.y()});
          if (margin >= 9.0) max_far = std::max(max_far, e);
          EXPECT_GT(margin, 0.0) << "id " << p.id << " is cut by the border but reported";
        }
        // Every dot 4 px or more inside the crop is reported.
        int inside = 0;
        for (const auto& [id, p] : ref.points) {
          const Eigen::Vector2d low = ref.Low(id) - offset, high = ref.High(id) - offset;
          inside += (low.x() >= 4 && low.y() >= 4 && high.x() <= box.width - 5 && high.y() <= box.height - 5) ? 1 : 0;
        }
        const double rms = std::sqrt(sum / std::max<size_t>(1, d.points.size()));
        std::printf("  %zu dots (%d at least 4 px inside), centres vs uncropped: RMS %.4f px, max %.4f px "
                    "(%.4f px for dots >= 9 px inside)\n",
                    d.points.size(), inside, rms, max, max_far);
        EXPECT_GE(static_cast<int>(d.points.size()), inside);
        EXPECT_LE(rms, 0.05);
        EXPECT_LE(max_far, 0.05);
        EXPECT_LE(max, 0.1);
        worst_far = std::max(worst_far, max_far);
        worst_rms = std::max(worst_rms, rms);
        worst_max = std::max(worst_max, max);
      }
    }
  }
  std::printf("real crops: worst RMS %.4f px, worst max %.4f px (%.4f px for dots >= 9 px inside)\n", worst_rms,
              worst_max, worst_far);
}


// The origin dot entirely outside: a crop without the grid's left column
// leaves two corners of the 10 x 10 grid outside (two placements fit), a
// crop without both outer columns is symmetric under 180 deg (several fit).
// Neither may be identified: "origin dot not visible", never wrong ids.
TEST(HalconCirclesBorder, RealImageOriginDotOutsideIsNotGuessed) {
  const auto target = LoadTarget("ros_circle_grid_10x10.json");
  ASSERT_TRUE(target);
  const cv::Mat full = RealImage(false);
  ASSERT_FALSE(full.empty());
  const Reference ref = Detect(*target, full);
  ASSERT_EQ(ref.points.size(), 100u);
  double left_column_right = -1e9, right_column_left = 1e9;
  for (int row = 0; row < 10; ++row) {
    left_column_right = std::max(left_column_right, ref.High(10 * row).x());
    right_column_left = std::min(right_column_left, ref.Low(10 * row + 9).x());
  }
  const int x0 = static_cast<int>(std::ceil(left_column_right)) + 2;
  const int x1 = static_cast<int>(std::floor(right_column_left)) - 2;
  struct Case {
    const char* name;
    cv::Rect box;
    int placements;
  };
  for (const Case& c : {Case{"without the left column", cv::Rect(x0, 0, full.cols - x0, full.rows), 2},
                        Case{"without both outer columns (180 deg symmetric)", cv::Rect(x0, 0, x1 - x0 + 1, full.rows), -1}}) {
    SCOPED_TRACE(c.name);
    const Detection d = target->Detect(ToGrayImage(full(c.box)));
    std::printf("real crop %s: %s\n  OpenCV findCirclesGrid: %s\n", c.name, d.found ? "FOUND" : d.message.c_str(),
                OpenCvCirclesGrid(full(c.box)).c_str());
    EXPECT_FALSE(d.found);
    EXPECT_TRUE(d.points.empty());
    // Symmetric: each of the shifts by up to two columns fits as well.
    const std::string expected =
        "origin dot not visible: " + (c.placements > 0 ? std::to_string(c.placements) + " placements" : "");
    EXPECT_NE(d.message.find(expected), std::string::npos) << d.message;
  }
}

// The turned image is identified with the same ids (a proper rotation):
// its centres are the uncropped ones turned, p' = (w - 1, h - 1) - p.
TEST(HalconCirclesBorder, RealImageTurnedKeepsTheIds) {
  const auto target = LoadTarget("ros_circle_grid_10x10.json");
  ASSERT_TRUE(target);
  const cv::Mat upright = RealImage(false), turned = RealImage(true);
  ASSERT_FALSE(upright.empty());
  const Reference a = Detect(*target, upright), b = Detect(*target, turned);
  ASSERT_EQ(a.points.size(), 100u);
  ASSERT_EQ(b.points.size(), 100u);
  const Eigen::Vector2d corner(upright.cols - 1, upright.rows - 1);
  double max = 0.0;
  for (const auto& [id, p] : a.points) max = std::max(max, (corner - p - b.points.at(id)).norm());
  std::printf("real image turned by 180 deg: max centre difference %.4f px\n", max);
  EXPECT_LE(max, 0.05);
}

// Whether the outline lies inside the w x h image with `margin` px to spare.
bool Inside(const std::vector<Eigen::Vector2d>& outline, int w, int h, double margin) {
  for (const Eigen::Vector2d& q : outline) {
    if (q.x() < margin || q.y() < margin || q.x() > w - 1 - margin || q.y() > h - 1 - margin) return false;
  }
  return true;
}

// The detected points of the scene: right ids (corrected centres within
// 0.1 px of the truth; a wrong id is a spacing off), none whose mark is cut
// by the image border, every mark 4 px or more inside the image reported.
void ExpectRightAndComplete(const PointTarget& target, const Scene& scene, const Detection& d) {
  std::map<int, const ControlPoint*> by_id;
  for (const ControlPoint& cp : target.ControlPoints()) by_id[cp.id] = &cp;
  for (const ImagePoint& p : d.points) {
    EXPECT_TRUE(Inside(ProjectedOutline(scene, *by_id.at(p.id)), scene.width, scene.height, 0.0))
        << "id " << p.id << " is cut by the border but reported";
  }
  int inside = 0;
  for (const ControlPoint& cp : target.ControlPoints()) {
    inside += Inside(ProjectedOutline(scene, cp), scene.width, scene.height, 4.0) ? 1 : 0;
  }
  const circle_test::Errors e = Compare(target, scene, d);
  std::printf("  %zu points (%d marks 4 px inside), corrected max %.4f px\n", d.points.size(), inside,
              e.max_corrected);
  EXPECT_GE(static_cast<int>(d.points.size()), inside);
  EXPECT_LT(e.max_corrected, 0.1);
}

// Shifts the principal point so that `border` cuts the outline at `fraction`
// of its extent across that border (fraction > 1: outside by that much
// more, in units of the extent).
void CutBy(Border border, double fraction, const std::vector<Eigen::Vector2d>& outline, Scene* scene) {
  Eigen::Vector2d low = outline.front(), high = low;
  for (const Eigen::Vector2d& q : outline) low = low.cwiseMin(q), high = high.cwiseMax(q);
  const std::vector<double> k = scene->Intrinsics();
  scene->cx = k[1];
  scene->cy = k[2];
  const Eigen::Vector2d extent = high - low;
  switch (border) {
    case Border::kLeft: scene->cx -= low.x() + fraction * extent.x(); break;
    case Border::kTop: scene->cy -= low.y() + fraction * extent.y(); break;
    case Border::kRight: scene->cx += scene->width - 1 - high.x() + fraction * extent.x(); break;
    case Border::kBottom: scene->cy += scene->height - 1 - high.y() + fraction * extent.y(); break;
  }
}

// Rendered: the grid tilted and rolled, the origin dot cut at 25, 50 and
// 75 % of its diameter by the border nearest to it.
TEST(HalconCirclesBorder, RenderedOriginDotCutByTheBorder) {
  const auto target = LoadTarget("ros_circle_grid_10x10.json");
  ASSERT_TRUE(target);
  const auto& cps = target->ControlPoints();
  const Eigen::Vector3d centre_w = 0.5 * (cps.front().p_w + cps.back().p_w);
  for (const double roll_deg : {10.0, 100.0, 190.0, 280.0}) {
    for (const double fraction : {0.25, 0.5, 0.75}) {
      Scene scene;
      scene.focal_px = 800.0;
      scene.T_s_w = LookAt(centre_w, 0.6, 0.4, roll_deg * M_PI / 180.0, kRosSide);
      // The border nearest to the origin dot, seen from the grid's centre.
      const std::vector<double> k = scene.Intrinsics();
      Eigen::Vector2d origin_px, centre_px;
      const PinholeSensor sensor;
      sensor.Project(k.data(), scene.T_s_w * cps.front().p_w, &origin_px, nullptr, nullptr);
      sensor.Project(k.data(), scene.T_s_w * centre_w, &centre_px, nullptr, nullptr);
      const Eigen::Vector2d away = origin_px - centre_px;
      const Border border = std::abs(away.x()) > std::abs(away.y()) ? (away.x() < 0 ? Border::kLeft : Border::kRight)
                                                                      : (away.y() < 0 ? Border::kTop : Border::kBottom);
      CutBy(border, fraction, ProjectedOutline(scene, cps.front()), &scene);
      const Detection d = target->Detect(Render(*target, scene, 4));
      std::printf("rendered roll %3.0f deg, origin dot %2.0f %% cut by the %s border: %s\n", roll_deg,
                  100 * fraction, Name(border), d.message.c_str());
      SCOPED_TRACE("roll " + std::to_string(roll_deg) + ", " + std::to_string(fraction));
      ASSERT_TRUE(d.found) << d.message;
      ExpectRightAndComplete(*target, scene, d);
    }
  }
}

// Rendered: the grid rolled by 45 deg (a diamond), the origin dot entirely
// outside the image, the three other corners inside: only one placement of
// the grid has its three other corners on small dots, so it is identified
// from the geometry alone.
TEST(HalconCirclesBorder, RenderedOriginOutsideOtherCornersDecide) {
  const auto target = LoadTarget("ros_circle_grid_10x10.json");
  ASSERT_TRUE(target);
  const auto& cps = target->ControlPoints();
  const Eigen::Vector3d centre_w = 0.5 * (cps.front().p_w + cps.back().p_w);
  for (const double roll_deg : {45.0, 135.0, 225.0, 315.0}) {
    Scene scene;
    scene.focal_px = 650.0;
    scene.T_s_w = LookAt(centre_w, 0.6, 0.25, roll_deg * M_PI / 180.0, kRosSide);
    const std::vector<double> k = scene.Intrinsics();
    Eigen::Vector2d origin_px, centre_px;
    const PinholeSensor sensor;
    sensor.Project(k.data(), scene.T_s_w * cps.front().p_w, &origin_px, nullptr, nullptr);
    sensor.Project(k.data(), scene.T_s_w * centre_w, &centre_px, nullptr, nullptr);
    const Eigen::Vector2d away = origin_px - centre_px;
    const Border border = std::abs(away.x()) > std::abs(away.y()) ? (away.x() < 0 ? Border::kLeft : Border::kRight)
                                                                    : (away.y() < 0 ? Border::kTop : Border::kBottom);
    CutBy(border, 1.3, ProjectedOutline(scene, cps.front()), &scene);
    SCOPED_TRACE("roll " + std::to_string(roll_deg));
    for (const int corner : {9, 90, 99}) {
      ASSERT_TRUE(Inside(ProjectedOutline(scene, cps[corner]), scene.width, scene.height, 4.0))
          << "corner " << corner << " is not in view: the test's view is wrong";
    }
    for (const Eigen::Vector2d& q : ProjectedOutline(scene, cps.front())) {
      ASSERT_FALSE(q.x() >= 0 && q.y() >= 0 && q.x() <= scene.width - 1 && q.y() <= scene.height - 1)
          << "the origin dot is partly in view: the test's view is wrong";
    }
    const Detection d = target->Detect(Render(*target, scene, 4));
    std::printf("rendered roll %3.0f deg, origin dot outside the %s border: %s\n", roll_deg, Name(border),
                d.message.c_str());
    ASSERT_TRUE(d.found) << d.message;
    EXPECT_NE(d.message.find("the only placement"), std::string::npos) << d.message;
    ExpectRightAndComplete(*target, scene, d);
  }
}

// Hexagonal plate (halcon_640x500, printed on -z: row 0 at the top of the
// image): finder 1 (col 25, row 4) cut by the top border at its ring's upper
// row, at its centre and at its lower row; finder 3 (col 25, row 22) and the
// centre finder are in view. The plate is identified through them, and the
// visible holes of the cut finder agree with it.
TEST(HalconCirclesBorder, HexagonalFinderCutByTheBorder) {
  const auto target = LoadTarget("halcon_640x500.json");
  ASSERT_TRUE(target);
  const auto& cps = target->ControlPoints();
  const Eigen::Vector3d finder1 = cps[4 * 31 + 25].p_w, finder3 = cps[22 * 31 + 25].p_w;
  const double row_step_m = 0.02 * std::sqrt(3.0) / 2.0;
  for (const double rows_out : {-1.0, 0.0, 1.0}) {
    Scene scene;
    scene.focal_px = 800.0;
    scene.T_s_w = LookAt(0.5 * (finder1 + finder3) + Eigen::Vector3d(-0.08, 0.0, 0.0), 0.85, 0.0, 0.0, kHexSide);
    // The border through the finder's centre mark shifted by rows_out rows
    // (> 0: further out of the image, i.e. more of the finder cut).
    ControlPoint line = cps[4 * 31 + 25];
    line.p_w.y() += rows_out * row_step_m;  // +y_w is down in the image
    line.radius = 1e-6;
    CutBy(Border::kTop, 0.5, ProjectedOutline(scene, line), &scene);
    const Detection d = target->Detect(Render(*target, scene, 4));
    std::printf("hexagonal, finder 1 cut by the top border %+.0f rows from its centre: %s\n", rows_out,
                d.message.c_str());
    SCOPED_TRACE("rows out " + std::to_string(rows_out));
    ASSERT_TRUE(d.found) << d.message;
    ExpectRightAndComplete(*target, scene, d);
  }
}
}  // namespace
}  // namespace robocal
