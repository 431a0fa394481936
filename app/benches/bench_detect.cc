// robocal bench detect (docs/targets.md "Bench"): accuracy and speed of the
// circle-mark detection on rendered images with exact truth.
//
// Images come from robocal/homography_renderer.h (distortion-free pinhole,
// 8 x 8 supersampling at edges, noise-free 8-bit). For each target type
// (hexagonal plate, rect grid with origin dot), tilt 0-60 deg and mark size
// (diameter in pixels) it reports over all identified marks
//   raw:       ellipse centre - projected circle centre   (RMS, |mean| = bias)
//   corrected: raw - CircleCentreBias(...)                (robocal/circle_bias.h)
//   opencv:    cv::findCirclesGrid (rect grid only; it needs the whole grid in view)
// and the images per second at 1280 x 1024 and 2448 x 2440 on one thread.
// The AprilTag board part is in bench_detect_apriltag.cc (its range part,
// beside OpenCV's ArUco detector, in bench_detect_apriltag_range.cc), the
// chessboard / ChArUco / circle-grid part in bench_detect_boards.cc.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>

#include "bench_commands.h"
#include "bench_detect_apriltag.h"
#include "bench_detect_boards.h"
#include "bench_detect_common.h"
#include "cli_common.h"
#include "robocal/circle_bias.h"
#include "robocal/file_io.h"
#include "robocal/homography_renderer.h"
#include "robocal/pinhole_sensor.h"
#include "robocal/plugin_context.h"
#include "robocal/share_files.h"

namespace robocal::cli {
namespace {

std::unique_ptr<PointTarget> LoadTarget(const std::string& name) { return LoadShareTarget("halcon_circles", name); }

struct Row {
  std::string target;
  double tilt_deg = 0.0;
  double mark_px = 0.0;
  int images = 0, found = 0;
  PointErrors raw, corrected, opencv;
  int opencv_found = 0;
};

struct Camera {
  int width = 1280, height = 1024;
  double focal_px = 1600.0;
  std::vector<double> Intrinsics() const { return {focal_px, (width - 1) / 2.0, (height - 1) / 2.0}; }
};

GrayImage Render(const PointTarget& target, const Camera& camera, const Rigid3d& T_s_w) {
  HomographyRenderOptions options;
  options.width = camera.width;
  options.height = camera.height;
  options.supersampling = 8;
  const std::vector<double> k = camera.Intrinsics();
  return RenderThroughHomography(target, PinholeHomography(k[0], k[1], k[2], T_s_w), options);
}

// OpenCV's symmetric-grid detector on the same image; its centres are
// matched to the nearest projected truth.
void AddOpenCv(const GrayImage& image, const PointTarget& target, const std::vector<Eigen::Vector2d>& truth,
               int cols, int rows, double spacing_px, Row* row) {
  const cv::Mat gray(image.height, image.width, CV_8UC1, const_cast<std::uint8_t*>(image.pixels.data()));
  std::vector<cv::Point2f> centres;
  // The default blob detector drops blobs above 5000 px^2 (the origin dot of
  // large marks): allow any size, keep the rest of OpenCV's defaults.
  cv::SimpleBlobDetector::Params params;
  params.minArea = 10.0f;
  params.maxArea = 1e6f;
  const cv::Ptr<cv::FeatureDetector> blobs = cv::SimpleBlobDetector::create(params);
  if (!cv::findCirclesGrid(gray, cv::Size(cols, rows), centres, cv::CALIB_CB_SYMMETRIC_GRID, blobs)) return;
  ++row->opencv_found;
  (void)target;
  for (const cv::Point2f& c : centres) {
    const Eigen::Vector2d p(c.x, c.y);
    double best = 1e300;
    Eigen::Vector2d best_error = Eigen::Vector2d::Zero();
    for (const Eigen::Vector2d& t : truth) {
      if ((p - t).norm() < best) best = (p - t).norm(), best_error = p - t;
    }
    if (best < 0.3 * spacing_px) row->opencv.Add(best_error);
  }
}

struct BenchOptions {
  std::string out_dir = "bench_detect";
  bool quick = false;
  bool save_images = false;
  std::string part = "all";  // all | circles | apriltag | boards
};

// <out>/images/<target>_tilt<deg>_mark<px>.png, the first view of a row.
void SaveImage(const GrayImage& image, const std::string& out_dir, const Row& row) {
  const std::filesystem::path folder = std::filesystem::path(out_dir) / "images";
  ThrowIfError(EnsureDirectory(folder.string()), kExitFailure);
  const cv::Mat gray(image.height, image.width, CV_8UC1, const_cast<std::uint8_t*>(image.pixels.data()));
  std::vector<std::uint8_t> png;
  cv::imencode(".png", gray, png);
  const std::string name = row.target + "_tilt" + std::to_string(static_cast<int>(row.tilt_deg)) + "_mark" +
                           std::to_string(static_cast<int>(row.mark_px)) + ".png";
  ThrowIfError(WriteFileAtomically((folder / name).string(), std::string(png.begin(), png.end())), kExitFailure);
}

std::vector<Row> AccuracySweep(const BenchOptions& options) {
  const PinholeSensor sensor;
  std::vector<Row> rows;
  const std::vector<double> tilts = options.quick ? std::vector<double>{0, 45} : std::vector<double>{0, 15, 30, 45, 60};
  const std::vector<double> sizes = options.quick ? std::vector<double>{20} : std::vector<double>{12, 20, 40};
  const std::vector<double> rolls = options.quick ? std::vector<double>{0.3} : std::vector<double>{0.1, 0.6, 1.3};
  for (const std::string name : {"halcon_640x500.json", "ros_circle_grid_10x10.json"}) {
    const auto target = LoadTarget(name);
    const bool rect = name.rfind("ros", 0) == 0;
    const std::vector<ControlPoint>& cps = target->ControlPoints();
    // Hex: aim at finder 0 (col 5, row 4); rect: at the grid centre.
    const Eigen::Vector3d aim = rect ? 0.5 * (cps.front().p_w + cps.back().p_w) : cps[4 * 31 + 5].p_w;
    const double diameter = 2.0 * cps[rect ? 1 : 0].radius;
    const double spacing = (cps[1].p_w - cps[0].p_w).norm();
    const double side = rect ? 1.0 : -1.0;  // the printed side: "front" of the definitions
    for (const double tilt_deg : tilts) {
      for (const double mark_px : sizes) {
        Row row;
        row.target = rect ? "rect_grid_origin_dot" : "hexagonal";
        row.tilt_deg = tilt_deg;
        row.mark_px = mark_px;
        Camera camera;
        if (rect) camera.width = camera.height = 1600;  // the whole grid in view, for OpenCV
        const double distance = camera.focal_px * diameter / mark_px;
        for (const double roll : rolls) {
          // Hexagonal: tilted towards the plate centre, so that the far side of the
          // view is off the plate and the marks in view stay near mark_px.
          const Rigid3d T_s_w = BenchLookAt(aim, distance, side * tilt_deg * M_PI / 180.0, roll, side);
          const GrayImage image = Render(*target, camera, T_s_w);
          if (options.save_images && row.images == 0) SaveImage(image, options.out_dir, row);
          ++row.images;
          const std::vector<double> k = camera.Intrinsics();
          std::vector<Eigen::Vector2d> truth;
          for (const ControlPoint& cp : cps) {
            Eigen::Vector2d p;
            if (sensor.Project(k.data(), T_s_w * cp.p_w, &p, nullptr, nullptr)) truth.push_back(p);
          }
          if (rect) AddOpenCv(image, *target, truth, 10, 10, camera.focal_px * spacing / distance, &row);
          const Detection d = target->Detect(image);
          if (!d.found) continue;
          ++row.found;
          for (const ImagePoint& p : d.points) {
            const ControlPoint& cp = cps[p.id];
            Eigen::Vector2d projected;
            sensor.Project(k.data(), T_s_w * cp.p_w, &projected, nullptr, nullptr);
            const StatusOr<Eigen::Vector2d> bias = CircleCentreBias(sensor, k.data(), T_s_w, cp);
            if (!bias.ok()) continue;
            row.raw.Add(p.p_i - projected);
            row.corrected.Add(p.p_i - *bias - projected);
          }
        }
        std::printf("%-21s %5.0f %7.0f %4d/%-4d %9.4f %9.4f %9.4f %9.4f   %s\n", row.target.c_str(), row.tilt_deg,
                    row.mark_px, row.found, row.images, row.raw.Rms(), row.raw.Bias(), row.corrected.Rms(),
                    row.corrected.Bias(),
                    rect ? (std::to_string(row.opencv_found) + "/" + std::to_string(row.images) + "  " +
                            std::to_string(row.opencv.Rms()).substr(0, 6) + "  " +
                            std::to_string(row.opencv.Bias()).substr(0, 6))
                               .c_str()
                         : "n/a (no hexagonal grid in OpenCV)");
        std::fflush(stdout);
        rows.push_back(row);
      }
    }
  }
  return rows;
}

struct SpeedRow {
  int width, height;
  int marks;
  double seconds_per_image;
};

SpeedRow Speed(const std::string& target_name, int width, int height, double focal_px, double distance, int runs) {
  const auto target = LoadTarget(target_name);
  Camera camera;
  camera.width = width;
  camera.height = height;
  camera.focal_px = focal_px;
  const GrayImage image = Render(*target, camera, BenchLookAt(Eigen::Vector3d::Zero(), distance, 0.4, 0.2, -1.0));  // hexagonal: front -z
  int marks = 0;
  const double seconds = MedianDetectSeconds(runs, [&] { return target->Detect(image); }, &marks);
  return {width, height, marks, seconds};
}

void RunCircleBench(const BenchOptions& options) {
  std::printf("Circle detection on noise-free rendered images (pinhole, 8x8 supersampling); errors in px.\n");
  std::printf("%-21s %5s %7s %9s %9s %9s %9s %9s   %s\n", "target", "tilt", "mark_px", "found", "raw_rms",
              "raw_bias", "corr_rms", "corr_bias", "opencv found / rms / bias");
  const std::vector<Row> rows = AccuracySweep(options);
  std::printf("\nSpeed (CPU time of one thread, OpenCV on one thread, median of %d runs):\n",
              options.quick ? 3 : 7);
  const int runs = options.quick ? 3 : 7;
  std::vector<SpeedRow> speeds = {Speed("halcon_640x500.json", 1280, 1024, 1600.0, 0.9, runs),
                                  Speed("halcon_160x120.json", 2448, 2440, 3500.0, 0.27, runs)};
  for (const SpeedRow& s : speeds) {
    std::printf("  %4d x %4d: %4d marks, %.3f s CPU per image, %.1f images/s\n", s.width, s.height, s.marks,
                s.seconds_per_image, 1.0 / s.seconds_per_image);
  }

  std::ostringstream csv;
  csv << "target,tilt_deg,mark_px,images,found,raw_rms_px,raw_bias_px,corrected_rms_px,corrected_bias_px,"
         "opencv_found,opencv_rms_px,opencv_bias_px\n";
  nlohmann::json json_rows = nlohmann::json::array();
  for (const Row& r : rows) {
    csv << r.target << "," << r.tilt_deg << "," << r.mark_px << "," << r.images << "," << r.found << ","
        << r.raw.Rms() << "," << r.raw.Bias() << "," << r.corrected.Rms() << "," << r.corrected.Bias()
        << "," << r.opencv_found << "," << r.opencv.Rms() << "," << r.opencv.Bias() << "\n";
    const auto number = JsonNumberOrNull;
    json_rows.push_back({{"target", r.target}, {"tilt_deg", r.tilt_deg}, {"mark_px", r.mark_px},
                         {"images", r.images}, {"found", r.found}, {"raw_rms_px", number(r.raw.Rms())},
                         {"raw_bias_px", number(r.raw.Bias())}, {"corrected_rms_px", number(r.corrected.Rms())},
                         {"corrected_bias_px", number(r.corrected.Bias())},
                         {"opencv_found", r.opencv_found}, {"opencv_rms_px", number(r.opencv.Rms())},
                         {"opencv_bias_px", number(r.opencv.Bias())}});
  }
  nlohmann::json json_speed = nlohmann::json::array();
  for (const SpeedRow& s : speeds) {
    json_speed.push_back({{"width_px", s.width}, {"height_px", s.height}, {"marks", s.marks},
                          {"seconds_per_image", s.seconds_per_image}, {"images_per_second", 1.0 / s.seconds_per_image}});
  }
  WriteBenchFiles(options.out_dir, "bench_detect", csv.str(),
                  nlohmann::json({{"accuracy", json_rows}, {"speed", json_speed}}));
}

void RunBench(const BenchOptions& options) {
  CheckOutput(options.out_dir, {}, OutputKind::kFolder);
  ThrowIfError(EnsureDirectory(options.out_dir));
  if (options.part == "all" || options.part == "circles") RunCircleBench(options);
  if (options.part == "all") std::printf("\n");
  if (options.part == "all" || options.part == "apriltag") RunAprilTagBench(options.out_dir, options.quick);
  if (options.part == "all") std::printf("\n");
  if (options.part == "all" || options.part == "boards") RunBoardBench(options.out_dir, options.quick);
}

}  // namespace

void AddBenchDetectCommand(CLI::App& bench) {
  auto options = std::make_shared<BenchOptions>();
  CLI::App* command = bench.add_subcommand(
      "detect", "circle, AprilTag, chessboard, ChArUco and circle-grid detection accuracy (tilt 0-60 deg, mark/tag sizes, vs OpenCV incl. its ArUco detector) and speed");
  command->add_option("--out", options->out_dir, "folder for bench_detect[_apriltag[_range]|_boards].csv / .json (default: bench_detect)");
  command->add_flag("--quick", options->quick, "a small sweep (2 tilts, 1 size, 1 view)");
  command->add_option("--part", options->part, "which targets: all (default), circles, apriltag, boards")
      ->check(CLI::IsMember({"all", "circles", "apriltag", "boards"}));
  command->add_flag("--save-images", options->save_images,
                    "also write the first rendered view of each row to <out>/images/");
  command->callback([options] { RunBench(*options); });
}

}  // namespace robocal::cli
