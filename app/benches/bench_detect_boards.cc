// robocal bench detect, OpenCV-board part (docs/targets-opencv.md "Bench").
//
// Images: each board of share/targets rendered with RenderTargetImage through
// the camera plugin (the paper's camera: division model, kappa = 2000 1/m^2,
// 1280 x 1024 px), 5 x 5 jittered samples per pixel, Gaussian grey-level
// noise sigma (contrast 30..220), tilt 0-60 deg, 3 rolls per row. Per
// method, over all points it returns, error = point - projected truth:
//   robocal          the opencv_boards plugin (circle centres after the
//                    perspective-bias correction of paper Section 5.6,
//                    CircleCentreBias at the true camera and pose: what the
//                    pipeline applies at its estimate)
//   robocal_raw      circle grids: the plugin's centres before the correction
//   opencv ...       plain OpenCV as its tutorials use it:
//     chessboard:  findChessboardCorners (adaptive threshold, normalise) +
//                  cornerSubPix 11 x 11, 30 iterations / 0.001 px  (opencv);
//                  findChessboardCornersSB with no flags           (opencv_sb)
//     charuco:     detectMarkers + interpolateCornersCharuco, defaults
//     circles:     findCirclesGrid with its default blob detector
//   OpenCV's grids have no ids: their order is labelled by the symmetry of
//   the index grid nearest to the truth; an order that is no grid order (RMS
//   > 0.3 pitch under every labelling) counts as not found.
// Detection rate: images with the board found; points / visible control
// points (projected >= 5 px inside the image). Speed: thread CPU time.
#include "bench_detect_boards.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>
#include <opencv2/aruco/charuco.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "bench_detect_common.h"
#include "robocal/circle_bias.h"
#include "robocal/image_renderer.h"

namespace robocal::cli {
namespace {

// What a method returns: points with ids (ChArUco, robocal), or OpenCV's
// grid order: id = index in that order (Case::ordered_grid).
using Method = std::function<std::vector<ImagePoint>(const cv::Mat& gray)>;

struct Case {
  std::string label;        // chessboard, charuco, circles, acircles
  std::string file;         // share/targets/<file>
  double feature_m = 0.0;   // square edge or circle diameter [m]
  double pitch_m = 0.0;     // distance of neighbouring points [m]
  std::vector<std::pair<std::string, Method>> opencv;
  // OpenCV's chessboard and circle-grid calls return cols x rows points in a
  // row-major order that starts at any corner: (0, 0) for ChArUco (ids).
  cv::Size ordered_grid = cv::Size(0, 0);
};

std::vector<ImagePoint> InOrder(const std::vector<cv::Point2f>& points) {
  std::vector<ImagePoint> out;
  for (const cv::Point2f& p : points) out.push_back({static_cast<int>(out.size()), Eigen::Vector2d(p.x, p.y)});
  return out;
}

// The boards of the bench, each with the OpenCV calls a user of plain OpenCV
// would make on it (the parameters of its share/targets definition).
std::vector<Case> Cases() {
  const cv::Size chess(7, 6), circles(7, 6), acircles(4, 11);
  Case chessboard{"chessboard", "checkerboard_7x6.yaml", 0.03, 0.03, {}, chess};
  chessboard.opencv.push_back({"opencv", [chess](const cv::Mat& gray) {
                                 std::vector<cv::Point2f> c;
                                 if (!cv::findChessboardCorners(gray, chess, c,
                                                                cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE))
                                   return std::vector<ImagePoint>();
                                 cv::cornerSubPix(gray, c, cv::Size(11, 11), cv::Size(-1, -1),
                                                  cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 30, 0.001));
                                 return InOrder(c);
                               }});
  chessboard.opencv.push_back({"opencv_sb", [chess](const cv::Mat& gray) {
                                 std::vector<cv::Point2f> c;
                                 if (!cv::findChessboardCornersSB(gray, chess, c, 0)) return std::vector<ImagePoint>();
                                 return InOrder(c);
                               }});
  Case charuco{"charuco", "charuco_5x7.yaml", 0.036195, 0.036195, {}};
  charuco.opencv.push_back({"opencv", [](const cv::Mat& gray) {
                              static const cv::Ptr<cv::aruco::CharucoBoard> board = cv::aruco::CharucoBoard::create(
                                  5, 7, 0.036195f, 0.018256f, cv::aruco::getPredefinedDictionary(cv::aruco::DICT_6X6_250));
                              std::vector<std::vector<cv::Point2f>> markers;
                              std::vector<int> marker_ids, ids;
                              std::vector<cv::Point2f> corners;
                              cv::aruco::detectMarkers(gray, board->dictionary, markers, marker_ids);
                              std::vector<ImagePoint> out;
                              if (marker_ids.empty()) return out;
                              cv::aruco::interpolateCornersCharuco(markers, marker_ids, gray, board, corners, ids);
                              for (size_t k = 0; k < ids.size(); ++k)
                                out.push_back({ids[k], Eigen::Vector2d(corners[k].x, corners[k].y)});
                              return out;
                            }});
  const auto grid = [](cv::Size size, int flags) {
    return [size, flags](const cv::Mat& gray) {
      std::vector<cv::Point2f> c;
      if (!cv::findCirclesGrid(gray, size, c, flags)) return std::vector<ImagePoint>();
      return InOrder(c);
    };
  };
  Case symmetric{"circles", "circlegrid_7x6.yaml", 0.015, 0.03, {{"opencv", grid(circles, cv::CALIB_CB_SYMMETRIC_GRID)}},
                 circles};
  Case asymmetric{"acircles", "acircles_4x11.json", 0.014, 0.02 * std::sqrt(2.0),
                  {{"opencv", grid(acircles, cv::CALIB_CB_ASYMMETRIC_GRID)}}, acircles};
  return {chessboard, charuco, symmetric, asymmetric};
}

struct MethodStats {
  int found = 0;          // images with points
  int points = 0;
  PointErrors errors;
};

struct Row {
  std::string target;
  double tilt_deg = 0.0, feature_px = 0.0, noise_grey = 0.0;
  int images = 0, visible = 0;
  std::map<std::string, MethodStats> methods;  // by method name
};

// Adds the points of one method by id. An OpenCV grid (`grid` not empty)
// is given the labelling of its order by a symmetry of the index grid
// (flips; transposes when square) that is nearest to the truth, as a user
// of plain OpenCV would have to find it; when even that one is off by more
// than `match_px` RMS, OpenCV's order is no grid order: not found.
void AddPoints(std::vector<ImagePoint> points, const std::map<int, Eigen::Vector2d>& truth, cv::Size grid,
               double match_px, MethodStats* stats) {
  if (points.empty()) return;
  if (grid.area() > 0 && static_cast<int>(points.size()) == grid.area()) {
    double best = 1e300;
    std::vector<int> best_ids;
    for (int transpose = 0; transpose < (grid.width == grid.height ? 2 : 1); ++transpose) {
      for (int flip = 0; flip < 4; ++flip) {
        std::vector<int> ids;
        double sum = 0.0;
        for (int r = 0; r < grid.height; ++r) {
          for (int c = 0; c < grid.width; ++c) {
            int bc = (flip & 1) ? grid.width - 1 - c : c, br = (flip & 2) ? grid.height - 1 - r : r;
            if (transpose) std::swap(bc, br);
            ids.push_back(br * grid.width + bc);
            const auto it = truth.find(ids.back());
            sum += it == truth.end() ? 1e12 : (points[ids.size() - 1].p_i - it->second).squaredNorm();
          }
        }
        if (sum < best) best = sum, best_ids = ids;
      }
    }
    if (std::sqrt(best / points.size()) > match_px) return;
    for (size_t k = 0; k < points.size(); ++k) points[k].id = best_ids[k];
  }
  ++stats->found;
  for (const ImagePoint& p : points) {
    const auto it = truth.find(p.id);
    if (it == truth.end()) continue;
    stats->errors.Add(p.p_i - it->second);
    ++stats->points;
  }
}

GrayImage RenderBoard(const PointTarget& board, const ProjectiveSensor& sensor, const BenchCamera& camera,
                      const Rigid3d& T_s_w, double noise_grey, std::uint64_t seed) {
  RenderOptions options;
  options.width = camera.width;
  options.height = camera.height;
  options.supersampling = 5;
  options.noise_sigma_grey = noise_grey;
  options.noise_seed = seed;
  StatusOr<GrayImage> image = RenderTargetImage(board, sensor, camera.k, T_s_w, options);
  if (!image.ok()) throw CommandError(kExitFailure, "rendering " + board.Name() + ": " + image.message());
  return std::move(image).value();
}

cv::Mat AsMat(const GrayImage& image) {
  return cv::Mat(image.height, image.width, CV_8UC1, const_cast<std::uint8_t*>(image.pixels.data()));
}

const std::vector<std::string>& MethodOrder() {
  static const std::vector<std::string> order = {"robocal", "robocal_raw", "opencv", "opencv_sb"};
  return order;
}

std::vector<Row> AccuracySweep(bool quick) {
  const BenchCamera camera;
  const auto sensor = CreateCamera(camera);
  const std::vector<double> tilts = quick ? std::vector<double>{0, 60} : std::vector<double>{0, 20, 40, 60};
  const std::vector<double> scales = quick ? std::vector<double>{1.0} : std::vector<double>{1.0, 2.0};
  const std::vector<double> noises = quick ? std::vector<double>{2.0} : std::vector<double>{2.0, 8.0};
  const std::vector<double> rolls = quick ? std::vector<double>{0.3} : std::vector<double>{0.1, 0.6, 1.3};
  std::vector<Row> rows;
  std::uint64_t seed = 1;
  for (const Case& c : Cases()) {
    const auto board = LoadShareTarget("opencv_boards", c.file);
    const bool circles = board->ControlPoints().front().radius > 0.0;
    const Eigen::Vector4d e = board->PlateExtent();
    const Eigen::Vector3d centre(0.5 * (e[0] + e[1]), 0.5 * (e[2] + e[3]), 0.0);
    for (const double noise : noises) {
      for (const double tilt_deg : tilts) {
        for (const double scale : scales) {
          Row row;
          row.target = c.label;
          row.tilt_deg = tilt_deg;
          row.noise_grey = noise;
          row.feature_px = (circles ? 14.0 : 24.0) * scale;
          const double distance = camera.FocalPx() * c.feature_m / row.feature_px;
          const double match_px = 0.3 * camera.FocalPx() * c.pitch_m / distance;
          for (const double roll : rolls) {
            const Rigid3d T_s_w = BenchLookAt(centre, distance, -tilt_deg * M_PI / 180.0, roll, -1.0);
            const GrayImage image = RenderBoard(*board, *sensor, camera, T_s_w, noise, seed++);
            ++row.images;
            std::map<int, Eigen::Vector2d> truth;
            for (const ControlPoint& cp : board->ControlPoints()) {
              Eigen::Vector2d p;
              if (!sensor->Project(camera.k.data(), T_s_w * cp.p_w, &p, nullptr, nullptr)) continue;
              truth[cp.id] = p;
              if (p.x() >= 5 && p.y() >= 5 && p.x() <= camera.width - 6 && p.y() <= camera.height - 6) ++row.visible;
            }
            const Detection d = board->Detect(image);
            std::vector<ImagePoint> corrected = d.points;
            if (circles) {
              for (ImagePoint& p : corrected) {
                const StatusOr<Eigen::Vector2d> bias =
                    CircleCentreBias(*sensor, camera.k.data(), T_s_w, board->ControlPoints()[p.id]);
                if (bias.ok()) p.p_i -= *bias;
              }
              AddPoints(d.points, truth, cv::Size(), match_px, &row.methods["robocal_raw"]);
            }
            AddPoints(corrected, truth, cv::Size(), match_px, &row.methods["robocal"]);
            for (const auto& [name, method] : c.opencv) {
              AddPoints(method(AsMat(image)), truth, c.ordered_grid, match_px, &row.methods[name]);
            }
          }
          std::printf("%-10s %5.0f %6.0f %5.0f |", row.target.c_str(), row.tilt_deg, row.feature_px, row.noise_grey);
          for (const std::string& name : MethodOrder()) {
            const auto it = row.methods.find(name);
            if (it == row.methods.end()) continue;
            std::printf(" %s %d/%d %4d/%-4d %.4f |", name.c_str(), it->second.found, row.images, it->second.points,
                        row.visible, it->second.errors.Rms());
          }
          std::printf("\n");
          std::fflush(stdout);
          rows.push_back(row);
        }
      }
    }
  }
  return rows;
}

struct SpeedRow {
  std::string target, method;
  double seconds_per_image = 0.0;
  int points = 0;
};

// Tilt 20 deg, the larger feature size, 2 grey levels of noise.
std::vector<SpeedRow> Speed(int runs) {
  const BenchCamera camera;
  const auto sensor = CreateCamera(camera);
  std::vector<SpeedRow> speeds;
  for (const Case& c : Cases()) {
    const auto board = LoadShareTarget("opencv_boards", c.file);
    const bool circles = board->ControlPoints().front().radius > 0.0;
    const Eigen::Vector4d e = board->PlateExtent();
    const Eigen::Vector3d centre(0.5 * (e[0] + e[1]), 0.5 * (e[2] + e[3]), 0.0);
    const double distance = camera.FocalPx() * c.feature_m / (circles ? 28.0 : 48.0);
    const GrayImage image =
        RenderBoard(*board, *sensor, camera, BenchLookAt(centre, distance, -20.0 * M_PI / 180.0, 0.2, -1.0), 2.0, 7);
    SpeedRow ours{c.label, "robocal", 0.0, 0};
    ours.seconds_per_image = MedianDetectSeconds(runs, [&] { return board->Detect(image); }, &ours.points);
    speeds.push_back(ours);
    for (const auto& [name, method] : c.opencv) {
      SpeedRow theirs{c.label, name, 0.0, 0};
      theirs.seconds_per_image = MedianDetectSeconds(
          runs, [&, m = method] { Detection d; d.points = m(AsMat(image)); return d; }, &theirs.points);
      speeds.push_back(theirs);
    }
  }
  return speeds;
}

}  // namespace

void RunBoardBench(const std::string& out_dir, bool quick) {
  ThrowIfError(EnsureDirectory(out_dir));
  std::printf(
      "OpenCV boards (opencv_boards plugin) on rendered images (camera plugin, paper camera, 5x5 jittered samples,\n"
      "Gaussian grey noise); per method: images found / images, points / visible points, RMS error [px] vs truth.\n"
      "robocal circle centres after the bias correction (Section 5.6), robocal_raw before it.\n");
  std::printf("%-10s %5s %6s %5s | methods\n", "target", "tilt", "feat_px", "noise");
  const std::vector<Row> rows = AccuracySweep(quick);
  const int runs = quick ? 3 : 7;
  std::printf("\nSpeed (CPU time of one thread, OpenCV on one thread, median of %d runs, 1280 x 1024, tilt 20 deg):\n",
              runs);
  const std::vector<SpeedRow> speeds = Speed(runs);
  for (const SpeedRow& s : speeds) {
    std::printf("  %-10s %-10s %4d points  %.4f s CPU per image  %.1f images/s\n", s.target.c_str(), s.method.c_str(),
                s.points, s.seconds_per_image, 1.0 / s.seconds_per_image);
  }

  const auto number = JsonNumberOrNull;
  std::ostringstream csv;
  csv << "target,tilt_deg,feature_px,noise_grey,method,images,found,visible_points,points,rms_px,bias_px,max_px\n";
  nlohmann::json json_rows = nlohmann::json::array();
  for (const Row& r : rows) {
    for (const std::string& name : MethodOrder()) {
      const auto it = r.methods.find(name);
      if (it == r.methods.end()) continue;
      const MethodStats& m = it->second;
      csv << r.target << "," << r.tilt_deg << "," << r.feature_px << "," << r.noise_grey << "," << name << ","
          << r.images << "," << m.found << "," << r.visible << "," << m.points << "," << m.errors.Rms() << ","
          << m.errors.Bias() << "," << m.errors.Max() << "\n";
      json_rows.push_back({{"target", r.target}, {"tilt_deg", r.tilt_deg}, {"feature_px", r.feature_px},
                           {"noise_grey", r.noise_grey}, {"method", name}, {"images", r.images}, {"found", m.found},
                           {"visible_points", r.visible}, {"points", m.points}, {"rms_px", number(m.errors.Rms())},
                           {"bias_px", number(m.errors.Bias())}, {"max_px", number(m.errors.Max())}});
    }
  }
  nlohmann::json json_speed = nlohmann::json::array();
  for (const SpeedRow& s : speeds) {
    json_speed.push_back({{"target", s.target}, {"method", s.method}, {"points", s.points},
                          {"seconds_per_image", s.seconds_per_image}, {"images_per_second", 1.0 / s.seconds_per_image}});
  }
  WriteBenchFiles(out_dir, "bench_detect_boards", csv.str(), {{"accuracy", json_rows}, {"speed", json_speed}});
}

}  // namespace robocal::cli
