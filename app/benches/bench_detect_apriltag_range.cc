// robocal bench detect, AprilTag range part (docs/targets-apriltag.md
// "Bench: tags at the edge of their range").
//
// Images: a 10 x 8 AprilGrid of 40 mm tag36h11 tags (tagSpacing 0.3)
// rendered with RenderTargetImage through the camera plugin (the paper's
// camera: division model, kappa = 2000 1/m^2, 1280 x 1024 px, f = 1621 px),
// 3 x 3 jittered samples, blur sigma 0.5 px, noise sigma 2 grey levels.
// Poses from a fixed seed: the camera aimed at a point near the board centre
// from 0.8-1.1 m with a tilt of 0-55 deg about a random axis in the board
// plane (tags of ~35-80 px), and from 1.9-2.3 m with 0-40 deg (tags of
// ~25-35 px), random roll about the optical axis.
// Both detectors see the same 8-bit image and nothing else:
//   robocal: the apriltag_board plugin's Detect (as `robocal detect`);
//   opencv:  cv::aruco::detectMarkers, DICT_APRILTAG_36h11, default
//            DetectorParameters with cornerRefinementMethod = SUBPIX, not
//            seeded from the truth.
// Per tag (truth: all four projected corners at least 2 px inside the image)
// the band is the mean projected edge of its black square: "~30" (< 36 px),
// "36-55", ">=55". A detected tag is correct when its id is on the board and
// every corner is within 3 px of the projected true corner of that id
// (OpenCV: for the best of its 8 possible corner orders); otherwise it counts
// as a wrong id. Errors = corner - truth over the correct tags. Time: thread
// CPU time of the detector call per image, OpenCV held to one thread.
#include "bench_detect_apriltag_range.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <random>
#include <sstream>

#include <nlohmann/json.hpp>
#include <opencv2/aruco.hpp>
#include <opencv2/core.hpp>

#include "bench_detect_common.h"
#include "cli_common.h"
#include "robocal/file_io.h"
#include "robocal/image_renderer.h"
#include "robocal/plugin_context.h"

namespace robocal::cli {
namespace {

constexpr int kTagCols = 10, kTagRows = 8;
constexpr double kTagSize = 0.04, kTagSpacing = 0.3;
constexpr int kWidth = 1280, kHeight = 1024;
const std::vector<double> kPaperCamera = {0.00843, 2000.0, 5.21e-6, 5.2e-6, 645.0, 502.0};
constexpr double kCorrectPx = 3.0;   // a detected corner farther from its truth: wrong tag
constexpr double kInsidePx = 2.0;    // a tag counts when its corners are this far inside

const char* const kBandNames[] = {"~30", "36-55", ">=55", "all"};
constexpr int kBands = 3;

int BandOf(double edge_px) { return edge_px < 36.0 ? 0 : edge_px < 55.0 ? 1 : 2; }

struct DetectorStats {
  int tags_found = 0;     // correct tags among the counted ones
  int wrong_ids = 0;      // detected tags with an id not on the board or off their truth
  PointErrors errors;
};

struct BandStats {
  int tags = 0;  // counted tags (fully inside the image)
  DetectorStats robocal, opencv;
};

struct RangeResult {
  int images = 0;
  std::array<BandStats, kBands + 1> bands;  // last = all
  double robocal_seconds = 0.0, opencv_seconds = 0.0;
};

std::unique_ptr<ProjectiveSensor> CreateCamera() {
  const std::string config = R"({"plugin": "camera", "distortion": "division", "image_size_px": [)" +
                             std::to_string(kWidth) + ", " + std::to_string(kHeight) + "]}";
  StatusOr<std::unique_ptr<ProjectiveSensor>> sensor = GlobalPluginRegistry().CreateCamera("camera", config);
  if (!sensor.ok()) throw CommandError(kExitFailure, "camera plugin: " + sensor.message());
  return std::move(sensor).value();
}

std::unique_ptr<PointTarget> CreateBoard() {
  std::ostringstream definition;
  definition << R"({"plugin": "apriltag_board", "target_type": "aprilgrid", "tagCols": )" << kTagCols
             << R"(, "tagRows": )" << kTagRows << R"(, "tagSize": )" << kTagSize << R"(, "tagSpacing": )"
             << kTagSpacing << "}";
  StatusOr<std::unique_ptr<PointTarget>> target =
      GlobalPluginRegistry().CreatePointTarget("apriltag_board", definition.str(), ".");
  if (!target.ok()) throw CommandError(kExitFailure, "apriltag_board 10 x 8: " + target.message());
  return std::move(target).value();
}

// T_s_w of a camera at `distance` from aim_w, its optical axis tilted by
// `tilt` from the board normal towards the in-plane direction `azimuth`,
// rolled by `roll` about the optical axis [rad]; it sees the printed side.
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

struct TruthTag {
  std::array<Eigen::Vector2d, 4> corners;
  int band = 0;
  bool counted = false;  // fully inside the image
};

// Projected true corners of every tag (board index -> tag), tags with a
// corner behind the camera left out.
std::map<int, TruthTag> ProjectTags(const PointTarget& board, const ProjectiveSensor& camera,
                                    const Rigid3d& T_s_w) {
  std::map<int, TruthTag> tags;
  const auto& points = board.ControlPoints();
  for (size_t k = 0; 4 * k + 3 < points.size(); ++k) {
    TruthTag tag;
    bool projected = true, inside = true;
    for (int c = 0; c < 4; ++c) {
      Eigen::Vector2d& p = tag.corners[c];
      projected = projected && camera.Project(kPaperCamera.data(), T_s_w * points[4 * k + c].p_w, &p, nullptr, nullptr);
      inside = inside && p.x() >= kInsidePx && p.y() >= kInsidePx && p.x() <= kWidth - 1 - kInsidePx &&
               p.y() <= kHeight - 1 - kInsidePx;
    }
    if (!projected) continue;
    double edge = 0.0;
    for (int c = 0; c < 4; ++c) edge += 0.25 * (tag.corners[c] - tag.corners[(c + 1) % 4]).norm();
    tag.band = BandOf(edge);
    tag.counted = inside;
    tags[static_cast<int>(points[4 * k].id / 4)] = tag;
  }
  return tags;
}

// Index of the detected corner that order `order` (0..7: 4 cyclic shifts,
// both directions) pairs with board corner c.
int CornerIndex(int order, int c) { return order < 4 ? (c + order) % 4 : (order - c + 8) % 4; }

// Scores one detected tag (corners in the detector's order; `any_order`:
// the best of the 8 corner orders, for OpenCV's, which start at the marker's
// own top-left and run the other way round) against the truth of its id.
void Score(int tag_id, const std::array<Eigen::Vector2d, 4>& corners, bool any_order,
           const std::map<int, TruthTag>& truth, DetectorStats* band_stats, DetectorStats* all_stats){
  const auto it = truth.find(tag_id);
  int best_shift = -1;
  double best_max = 1e300;
  if (it != truth.end()) {
    for (int order = 0; order < (any_order ? 8 : 1); ++order) {
      double max = 0.0;
      for (int c = 0; c < 4; ++c) max = std::max(max, (corners[CornerIndex(order, c)] - it->second.corners[c]).norm());
      if (max < best_max) best_max = max, best_shift = order;
    }
  }
  if (best_shift < 0 || best_max > kCorrectPx) {
    ++band_stats->wrong_ids;
    ++all_stats->wrong_ids;
    return;
  }
  if (!it->second.counted) return;  // correct, but cut by the border: not scored
  for (DetectorStats* s : {band_stats, all_stats}) {
    ++s->tags_found;
    for (int c = 0; c < 4; ++c) s->errors.Add(corners[CornerIndex(best_shift, c)] - it->second.corners[c]);
  }
}

RangeResult Sweep(bool quick) {
  const auto camera = CreateCamera();
  const auto board = CreateBoard();
  const Eigen::Vector4d extent = board->PlateExtent();
  const Eigen::Vector3d centre(0.5 * (extent[0] + extent[1]), 0.5 * (extent[2] + extent[3]), 0.0);
  const cv::Ptr<cv::aruco::Dictionary> dictionary = cv::aruco::getPredefinedDictionary(cv::aruco::DICT_APRILTAG_36h11);
  const cv::Ptr<cv::aruco::DetectorParameters> parameters = cv::aruco::DetectorParameters::create();
  parameters->cornerRefinementMethod = cv::aruco::CORNER_REFINE_SUBPIX;
  RenderOptions render;
  render.width = kWidth;
  render.height = kHeight;
  render.supersampling = 3;
  render.blur_sigma_px = 0.5;
  render.noise_sigma_grey = 2.0;
  PixelRayCache cache;
  std::mt19937 random(20261215);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  struct Range { double d0, d1, tilt_max_deg; int images; };
  const std::vector<Range> ranges = quick ? std::vector<Range>{{0.8, 1.1, 55, 2}, {1.9, 2.3, 40, 1}}
                                          : std::vector<Range>{{0.8, 1.1, 55, 24}, {1.9, 2.3, 40, 12}};
  const int opencv_threads = cv::getNumThreads();
  cv::setNumThreads(1);
  RangeResult result;
  for (const Range& range : ranges) {
    for (int i = 0; i < range.images; ++i) {
      const double distance = range.d0 + (range.d1 - range.d0) * unit(random);
      const double tilt = range.tilt_max_deg * M_PI / 180.0 * unit(random);
      const double azimuth = 2.0 * M_PI * unit(random), roll = 2.0 * M_PI * unit(random);
      const Eigen::Vector3d aim = centre + Eigen::Vector3d(0.04 * (unit(random) - 0.5), 0.04 * (unit(random) - 0.5), 0.0);
      const Rigid3d T_s_w = TiltedView(aim, distance, tilt, azimuth, roll);
      render.noise_seed = static_cast<std::uint64_t>(1000 + result.images);
      StatusOr<GrayImage> image = RenderTargetImage(*board, *camera, kPaperCamera, T_s_w, render, &cache);
      if (!image.ok()) throw CommandError(kExitFailure, "rendering the 10 x 8 AprilGrid: " + image.message());
      ++result.images;
      const std::map<int, TruthTag> truth = ProjectTags(*board, *camera, T_s_w);
      for (const auto& [id, tag] : truth) {
        if (!tag.counted) continue;
        ++result.bands[tag.band].tags;
        ++result.bands[kBands].tags;
      }
      auto band_of = [&](int id) { const auto it = truth.find(id); return it == truth.end() ? 0 : it->second.band; };

      double start = ThreadCpuSeconds();
      const Detection detection = board->Detect(*image);
      result.robocal_seconds += ThreadCpuSeconds() - start;
      std::map<int, std::array<Eigen::Vector2d, 4>> robocal_tags;
      std::map<int, int> robocal_corner_count;
      for (const ImagePoint& p : detection.points) {
        robocal_tags[p.id / 4][p.id % 4] = p.p_i;
        ++robocal_corner_count[p.id / 4];
      }
      for (const auto& [id, corners] : robocal_tags) {
        BandStats& b = result.bands[band_of(id)];
        if (robocal_corner_count[id] != 4) {
          ++b.robocal.wrong_ids;  // a tag is reported with all four corners or not at all
          ++result.bands[kBands].robocal.wrong_ids;
          continue;
        }
        Score(id, corners, false, truth, &b.robocal, &result.bands[kBands].robocal);
      }

      const cv::Mat gray(image->height, image->width, CV_8UC1, image->pixels.data());
      std::vector<std::vector<cv::Point2f>> marker_corners, rejected;
      std::vector<int> marker_ids;
      start = ThreadCpuSeconds();
      cv::aruco::detectMarkers(gray, dictionary, marker_corners, marker_ids, parameters, rejected);
      result.opencv_seconds += ThreadCpuSeconds() - start;
      for (size_t m = 0; m < marker_ids.size(); ++m) {
        std::array<Eigen::Vector2d, 4> corners;
        for (int c = 0; c < 4; ++c) corners[c] = Eigen::Vector2d(marker_corners[m][c].x, marker_corners[m][c].y);
        BandStats& b = result.bands[band_of(marker_ids[m])];
        Score(marker_ids[m], corners, true, truth, &b.opencv, &result.bands[kBands].opencv);
      }
    }
  }
  cv::setNumThreads(opencv_threads);
  return result;
}

double Percent(int part, int whole) { return whole > 0 ? 100.0 * part / whole : NAN; }

}  // namespace

void RunAprilTagRangeBench(const std::string& out_dir, bool quick) {
  ThrowIfError(EnsureDirectory(out_dir));
  std::printf(
      "\nAprilTags at the edge of their range: 10 x 8 AprilGrid, 40 mm tags, paper camera 1280 x 1024,\n"
      "blur 0.5 px, noise 2 grey; 0.8-1.1 m at tilt <= 55 deg and 1.9-2.3 m at tilt <= 40 deg.\n"
      "robocal = apriltag_board plugin; opencv = cv::aruco::detectMarkers (DICT_APRILTAG_36h11,\n"
      "cornerRefinementMethod SUBPIX), same images, not seeded from the truth. Band = tag edge in px.\n");
  const RangeResult r = Sweep(quick);
  std::printf("%d images; CPU s per image (one thread): robocal %.3f, opencv %.3f\n", r.images,
              r.robocal_seconds / r.images, r.opencv_seconds / r.images);
  std::printf("%-6s %5s | %7s %7s %5s %7s %7s | %7s %7s %5s %7s %7s\n", "band", "tags", "found%", "corner%",
              "wrong", "rms", "max", "cv_fnd%", "cv_cor%", "cv_wr", "cv_rms", "cv_max");
  std::ostringstream csv;
  csv << "band,tags,robocal_tags_found,robocal_tags_pct,robocal_corners_pct,robocal_wrong_ids,robocal_rms_px,"
         "robocal_max_px,opencv_tags_found,opencv_tags_pct,opencv_corners_pct,opencv_wrong_ids,opencv_rms_px,"
         "opencv_max_px\n";
  const auto number = JsonNumberOrNull;
  nlohmann::json json_rows = nlohmann::json::array();
  for (int b = 0; b <= kBands; ++b) {
    const BandStats& s = r.bands[b];
    const double rf = Percent(s.robocal.tags_found, s.tags), rc = Percent(s.robocal.errors.n, 4 * s.tags);
    const double of = Percent(s.opencv.tags_found, s.tags), oc = Percent(s.opencv.errors.n, 4 * s.tags);
    std::printf("%-6s %5d | %7.1f %7.1f %5d %7.3f %7.3f | %7.1f %7.1f %5d %7.3f %7.3f\n", kBandNames[b], s.tags, rf,
                rc, s.robocal.wrong_ids, s.robocal.errors.Rms(), s.robocal.errors.Max(), of, oc, s.opencv.wrong_ids,
                s.opencv.errors.Rms(), s.opencv.errors.Max());
    csv << kBandNames[b] << "," << s.tags << "," << s.robocal.tags_found << "," << rf << "," << rc << ","
        << s.robocal.wrong_ids << "," << s.robocal.errors.Rms() << "," << s.robocal.errors.Max() << ","
        << s.opencv.tags_found << "," << of << "," << oc << "," << s.opencv.wrong_ids << ","
        << s.opencv.errors.Rms() << "," << s.opencv.errors.Max() << "\n";
    json_rows.push_back({{"band", kBandNames[b]}, {"tags", s.tags},
                         {"robocal", {{"tags_found", s.robocal.tags_found}, {"tags_pct", number(rf)},
                                      {"corners_pct", number(rc)}, {"wrong_ids", s.robocal.wrong_ids},
                                      {"rms_px", number(s.robocal.errors.Rms())},
                                      {"max_px", number(s.robocal.errors.Max())}}},
                         {"opencv", {{"tags_found", s.opencv.tags_found}, {"tags_pct", number(of)},
                                     {"corners_pct", number(oc)}, {"wrong_ids", s.opencv.wrong_ids},
                                     {"rms_px", number(s.opencv.errors.Rms())},
                                     {"max_px", number(s.opencv.errors.Max())}}}});
  }
  csv << "time,," << r.robocal_seconds / r.images << ",,,,,," << r.opencv_seconds / r.images << ",,,,,\n";
  const nlohmann::json json = {
      {"board", "aprilgrid 10 x 8, tagSize 0.04 m, tagSpacing 0.3"},
      {"images", r.images},
      {"opencv_method", "cv::aruco::detectMarkers, DICT_APRILTAG_36h11, default parameters, CORNER_REFINE_SUBPIX"},
      {"seconds_per_image", {{"robocal", r.robocal_seconds / r.images}, {"opencv", r.opencv_seconds / r.images}}},
      {"bands", json_rows}};
  WriteBenchFiles(out_dir, "bench_detect_apriltag_range", csv.str(), json);
}

}  // namespace robocal::cli
