// robocal bench detect, AprilTag part (docs/targets-apriltag.md "Bench").
//
// Images: share/targets/aprilgrid_6x6.yaml rendered with RenderTargetImage
// through the camera plugin (the paper's camera: division model, kappa =
// 2000 1/m^2, 1280 x 1024 px), 5 x 5 jittered samples per pixel, no noise.
// Per tilt (0-60 deg) and tag size (black square edge in pixels at the aim
// point) over all corners found, error = corner - projected true corner:
//   robocal:  apriltag_board plugin (libapriltag + edge-fit refinement)
//   opencv:   cv::cornerSubPix on the same image, started from the true
//             corner rounded to the nearest 0.5 px (the start any tag
//             detector gives; libapriltag is not linked into the app), window
//             half-size = round(0.8 cell) clamped to 2..10 px (the tag's black
//             border is one cell wide, so the window sees the clean X-junction
//             of tag and Kalibr corner square), 40 iterations / eps 0.001 px.
// Bias correction: corners are points, their image is the projected point
// (no perspective bias as for circle centres), so raw = corrected.
// Speed: thread CPU time of Detect at 1280 x 1024 and 2448 x 2440.
#include "bench_detect_apriltag.h"
#include "bench_detect_apriltag_range.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "bench_detect_common.h"
#include "cli_common.h"
#include "robocal/file_io.h"
#include "robocal/image_renderer.h"
#include "robocal/plugin_context.h"
#include "robocal/share_files.h"

namespace robocal::cli {
namespace {

struct TagRow {
  double tilt_deg = 0.0;
  double tag_px = 0.0;
  int images = 0, found = 0;
  PointErrors robocal, opencv;
};

std::unique_ptr<PointTarget> LoadAprilGrid() { return LoadShareTarget("apriltag_board", "aprilgrid_6x6.yaml"); }

GrayImage Render(const PointTarget& board, const ProjectiveSensor& sensor, const BenchCamera& camera,
                 const Rigid3d& T_s_w, int supersampling, PixelRayCache* cache) {
  RenderOptions options;
  options.width = camera.width;
  options.height = camera.height;
  options.supersampling = supersampling;
  StatusOr<GrayImage> image = RenderTargetImage(board, sensor, camera.k, T_s_w, options, cache);
  if (!image.ok()) throw CommandError(kExitFailure, "rendering the AprilGrid: " + image.message());
  return std::move(image).value();
}

// Projected true corners by control-point id (4 tag id + corner).
std::map<int, Eigen::Vector2d> ProjectCorners(const PointTarget& board, const ProjectiveSensor& sensor,
                                              const BenchCamera& camera, const Rigid3d& T_s_w) {
  std::map<int, Eigen::Vector2d> truth;
  for (const ControlPoint& cp : board.ControlPoints()) {
    Eigen::Vector2d p;
    if (sensor.Project(camera.k.data(), T_s_w * cp.p_w, &p, nullptr, nullptr)) truth[cp.id] = p;
  }
  return truth;
}

// cv::cornerSubPix per tag (one window size per tag, from its projected cell
// size), started from the truth rounded to 0.5 px; corners whose window
// would leave the image are skipped.
void AddOpenCv(const GrayImage& image, const std::map<int, Eigen::Vector2d>& truth, int tags, TagRow* row) {
  const cv::Mat gray(image.height, image.width, CV_8UC1, const_cast<std::uint8_t*>(image.pixels.data()));
  for (int tag = 0; tag < tags; ++tag) {
    std::array<Eigen::Vector2d, 4> corners;
    bool complete = true;
    for (int c = 0; c < 4; ++c) {
      const auto it = truth.find(4 * tag + c);
      if (it == truth.end()) complete = false;
      else corners[c] = it->second;
    }
    if (!complete) continue;
    double edge_px = 1e300;
    for (int c = 0; c < 4; ++c) edge_px = std::min(edge_px, (corners[c] - corners[(c + 1) % 4]).norm());
    const int half = std::clamp(static_cast<int>(std::lround(0.8 * edge_px / 8.0)), 2, 10);
    std::vector<cv::Point2f> start;
    std::vector<Eigen::Vector2d> kept;
    for (const Eigen::Vector2d& t : corners) {
      if (t.x() < half + 2 || t.y() < half + 2 || t.x() > image.width - half - 3 || t.y() > image.height - half - 3)
        continue;
      start.emplace_back(static_cast<float>(std::round(2.0 * t.x()) / 2.0),
                         static_cast<float>(std::round(2.0 * t.y()) / 2.0));
      kept.push_back(t);
    }
    if (start.empty()) continue;
    cv::cornerSubPix(gray, start, cv::Size(half, half), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 40, 0.001));
    for (size_t i = 0; i < start.size(); ++i) row->opencv.Add(Eigen::Vector2d(start[i].x, start[i].y) - kept[i]);
  }
}

std::vector<TagRow> AccuracySweep(bool quick) {
  const BenchCamera camera;
  const auto sensor = CreateCamera(camera);
  const auto board = LoadAprilGrid();
  const Eigen::Vector4d extent = board->PlateExtent();
  const Eigen::Vector3d centre(0.5 * (extent[0] + extent[1]), 0.5 * (extent[2] + extent[3]), 0.0);
  const double tag_size = (board->ControlPoints()[1].p_w - board->ControlPoints()[0].p_w).norm();
  const int tags = static_cast<int>(board->ControlPoints().size()) / 4;
  const std::vector<double> tilts = quick ? std::vector<double>{0, 45} : std::vector<double>{0, 15, 30, 45, 60};
  const std::vector<double> sizes = quick ? std::vector<double>{60} : std::vector<double>{30, 60, 120};
  const std::vector<double> rolls = quick ? std::vector<double>{0.3} : std::vector<double>{0.1, 0.6, 1.3};
  PixelRayCache cache;
  std::vector<TagRow> rows;
  for (const double tilt_deg : tilts) {
    for (const double tag_px : sizes) {
      TagRow row;
      row.tilt_deg = tilt_deg;
      row.tag_px = tag_px;
      const double distance = camera.FocalPx() * tag_size / tag_px;
      for (const double roll : rolls) {
        const Rigid3d T_s_w = BenchLookAt(centre, distance, tilt_deg * M_PI / 180.0, roll, 1.0);
        const GrayImage image = Render(*board, *sensor, camera, T_s_w, 5, &cache);
        ++row.images;
        const std::map<int, Eigen::Vector2d> truth = ProjectCorners(*board, *sensor, camera, T_s_w);
        AddOpenCv(image, truth, tags, &row);
        const Detection d = board->Detect(image);
        if (!d.found) continue;
        ++row.found;
        for (const ImagePoint& p : d.points) {
          const auto it = truth.find(p.id);
          if (it != truth.end()) row.robocal.Add(p.p_i - it->second);
        }
      }
      const Eigen::Vector2d m = row.robocal.Mean(), o = row.opencv.Mean();
      std::printf("%5.0f %6.0f %3d/%-3d %5d %8.4f %8.4f %8.4f %8.4f %7.3f   %5d %8.4f %8.4f %8.4f %8.4f %7.3f\n",
                  row.tilt_deg, row.tag_px, row.found, row.images, row.robocal.n, row.robocal.Rms(),
                  row.robocal.Bias(), m.x(), m.y(), row.robocal.Max(), row.opencv.n, row.opencv.Rms(),
                  row.opencv.Bias(), o.x(), o.y(), row.opencv.Max());
      std::fflush(stdout);
      rows.push_back(row);
    }
  }
  return rows;
}

struct TagSpeedRow {
  int width = 0, height = 0;
  int corners = 0;
  double seconds_per_image = 0.0;
};

// The whole board filling most of the image height, tilted by 20 deg.
TagSpeedRow Speed(const BenchCamera& camera, int runs) {
  const auto sensor = CreateCamera(camera);
  const auto board = LoadAprilGrid();
  const Eigen::Vector4d extent = board->PlateExtent();
  const Eigen::Vector3d centre(0.5 * (extent[0] + extent[1]), 0.5 * (extent[2] + extent[3]), 0.0);
  const double distance = camera.FocalPx() * (extent[3] - extent[2]) / (0.9 * camera.height);
  const GrayImage image =
      Render(*board, *sensor, camera, BenchLookAt(centre, distance, 20.0 * M_PI / 180.0, 0.2, 1.0), 3, nullptr);
  int corners = 0;
  const double seconds = MedianDetectSeconds(runs, [&] { return board->Detect(image); }, &corners);
  return {camera.width, camera.height, corners, seconds};
}

}  // namespace

void RunAprilTagBench(const std::string& out_dir, bool quick) {
  ThrowIfError(EnsureDirectory(out_dir));
  std::printf(
      "AprilTag board (aprilgrid_6x6) corners on noise-free rendered images (camera plugin, paper camera,\n"
      "5x5 jittered samples); errors in px vs projected truth. Bias correction: none needed (corners are\n"
      "points), so raw = corrected. OpenCV: cornerSubPix from the truth rounded to 0.5 px, window\n"
      "half-size round(0.8 cell) in 2..10 px.\n");
  std::printf("%5s %6s %7s %5s %8s %8s %8s %8s %7s   %5s %8s %8s %8s %8s %7s\n", "tilt", "tag_px", "found", "pts",
              "rms", "bias", "mean_x", "mean_y", "max", "cv_n", "cv_rms", "cv_bias", "cv_mx", "cv_my", "cv_max");
  const std::vector<TagRow> rows = AccuracySweep(quick);

  const int runs = quick ? 3 : 7;
  std::printf("\nAprilTag speed (CPU time of one thread, OpenCV on one thread, median of %d runs):\n", runs);
  BenchCamera small;
  BenchCamera large;
  large.width = 2448;
  large.height = 2440;
  large.k = {0.016, 0.0, 3.45e-6, 3.45e-6, 1223.5, 1219.5};  // pinhole, 3.45 um pixels
  const std::vector<TagSpeedRow> speeds = {Speed(small, runs), Speed(large, runs)};
  for (const TagSpeedRow& s : speeds) {
    std::printf("  %4d x %4d: %4d corners, %.3f s CPU per image, %.1f images/s\n", s.width, s.height, s.corners,
                s.seconds_per_image, 1.0 / s.seconds_per_image);
  }

  const auto number = JsonNumberOrNull;
  std::ostringstream csv;
  csv << "target,tilt_deg,tag_px,images,found,points,rms_px,bias_px,mean_x_px,mean_y_px,max_px,"
         "opencv_points,opencv_rms_px,opencv_bias_px,opencv_mean_x_px,opencv_mean_y_px,opencv_max_px\n";
  nlohmann::json json_rows = nlohmann::json::array();
  for (const TagRow& r : rows) {
    const Eigen::Vector2d m = r.robocal.Mean(), o = r.opencv.Mean();
    csv << "aprilgrid_6x6," << r.tilt_deg << "," << r.tag_px << "," << r.images << "," << r.found << ","
        << r.robocal.n << "," << r.robocal.Rms() << "," << r.robocal.Bias() << "," << m.x() << "," << m.y() << ","
        << r.robocal.Max() << "," << r.opencv.n << "," << r.opencv.Rms() << "," << r.opencv.Bias() << "," << o.x()
        << "," << o.y() << "," << r.opencv.Max() << "\n";
    json_rows.push_back({{"target", "aprilgrid_6x6"}, {"tilt_deg", r.tilt_deg}, {"tag_px", r.tag_px},
                         {"images", r.images}, {"found", r.found}, {"points", r.robocal.n},
                         {"rms_px", number(r.robocal.Rms())}, {"bias_px", number(r.robocal.Bias())},
                         {"mean_px", {number(m.x()), number(m.y())}}, {"max_px", number(r.robocal.Max())},
                         {"opencv_points", r.opencv.n},
                         {"opencv_rms_px", number(r.opencv.Rms())}, {"opencv_bias_px", number(r.opencv.Bias())},
                         {"opencv_mean_px", {number(o.x()), number(o.y())}}, {"opencv_max_px", number(r.opencv.Max())}});
  }
  nlohmann::json json_speed = nlohmann::json::array();
  for (const TagSpeedRow& s : speeds) {
    json_speed.push_back({{"width_px", s.width}, {"height_px", s.height}, {"corners", s.corners},
                          {"seconds_per_image", s.seconds_per_image},
                          {"images_per_second", 1.0 / s.seconds_per_image}});
  }
  const nlohmann::json json = {
      {"opencv_method", "cornerSubPix from truth rounded to 0.5 px, half-window round(0.8 cell) in 2..10 px"},
      {"bias_correction", "none (corners are points)"},
      {"accuracy", json_rows},
      {"speed", json_speed}};
  WriteBenchFiles(out_dir, "bench_detect_apriltag", csv.str(), json);

  RunAprilTagRangeBench(out_dir, quick);
}

}  // namespace robocal::cli
