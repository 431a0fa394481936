// Helpers shared by the parts of `robocal bench detect` (docs/targets.md
// "Bench"): the bench camera and share targets, error statistics, camera
// poses of the sweep, thread CPU clock, speed runs and the CSV/JSON output.
#pragma once

#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "cli_common.h"
#include "robocal/file_io.h"
#include "robocal/plugin_context.h"
#include "robocal/rigid3.h"
#include "robocal/share_files.h"

namespace robocal::cli {

// Running sums of 2D point errors (detected - true): RMS, mean vector and its
// length (the bias), largest error; NaN while empty.
struct PointErrors {
  int n = 0;
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  double sum_sq = 0.0;
  double max = 0.0;
  void Add(const Eigen::Vector2d& e) {
    ++n;
    sum += e;
    sum_sq += e.squaredNorm();
    max = std::max(max, e.norm());
  }
  double Rms() const { return n ? std::sqrt(sum_sq / n) : NAN; }
  Eigen::Vector2d Mean() const { return n ? Eigen::Vector2d(sum / n) : Eigen::Vector2d(NAN, NAN); }
  double Bias() const { return Mean().norm(); }
  double Max() const { return n ? max : NAN; }
};

// A camera of the camera plugin: division model, intrinsics
// (c [m], kappa [1/m^2], sx [m], sy [m], cx [px], cy [px]).
struct BenchCamera {
  int width = 1280, height = 1024;
  std::vector<double> k = {0.00843, 2000.0, 5.21e-6, 5.2e-6, 645.0, 502.0};  // the paper's camera
  double FocalPx() const { return k[0] / k[2]; }
};

inline std::unique_ptr<ProjectiveSensor> CreateCamera(const BenchCamera& camera) {
  const std::string config = R"({"plugin": "camera", "distortion": "division", "image_size_px": [)" +
                             std::to_string(camera.width) + ", " + std::to_string(camera.height) + "]}";
  StatusOr<std::unique_ptr<ProjectiveSensor>> sensor = GlobalPluginRegistry().CreateCamera("camera", config);
  if (!sensor.ok()) throw CommandError(kExitFailure, "camera plugin: " + sensor.message());
  return std::move(sensor).value();
}

// The target `plugin` defined by share/targets/<file>.
inline std::unique_ptr<PointTarget> LoadShareTarget(const std::string& plugin, const std::string& file) {
  const std::string path = ValueOrThrow(FindShareFile("targets/" + file));
  const std::string text = ValueOrThrow(ReadTextFile(path));
  StatusOr<std::unique_ptr<PointTarget>> target =
      GlobalPluginRegistry().CreatePointTarget(plugin, text, std::filesystem::path(path).parent_path());
  if (!target.ok()) throw CommandError(kExitFailure, path + ": " + target.message());
  return std::move(target).value();
}

// T_s_w of a camera on the side z_w * side > 0 looking at target_w from
// `distance`, tilted by `tilt` about the plate's x axis, rolled by `roll`
// [rad] about its optical axis.
inline Rigid3d BenchLookAt(const Eigen::Vector3d& target_w, double distance, double tilt, double roll,
                           double side) {
  const Eigen::Vector3d z_s(0.0, std::sin(tilt), -side * std::cos(tilt));
  const Eigen::Vector3d x_s(1.0, 0.0, 0.0);
  Eigen::Matrix3d r_w_s;
  r_w_s << x_s, z_s.cross(x_s), z_s;
  r_w_s = r_w_s * Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return Rigid3d(r_w_s, target_w - distance * z_s).Inverse();
}

// CPU time of this thread [s] (the machine may be busy with other work).
inline double ThreadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

// Median thread CPU time [s] of `runs` calls of `detect()` (which returns a
// Detection), with OpenCV held to one thread meanwhile; *points gets the
// number of points of the last detection.
template <typename Detect>
double MedianDetectSeconds(int runs, const Detect& detect, int* points) {
  std::vector<double> times;
  const int opencv_threads = cv::getNumThreads();
  cv::setNumThreads(1);  // one core
  for (int r = 0; r < runs; ++r) {
    const double start = ThreadCpuSeconds();
    const auto d = detect();
    times.push_back(ThreadCpuSeconds() - start);
    *points = static_cast<int>(d.points.size());
  }
  cv::setNumThreads(opencv_threads);
  std::sort(times.begin(), times.end());
  return times[times.size() / 2];
}

// A statistic for the JSON output: NaN (nothing measured) becomes null.
inline nlohmann::json JsonNumberOrNull(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

// Writes <out_dir>/<stem>.csv and <out_dir>/<stem>.json and says so on stdout.
inline void WriteBenchFiles(const std::string& out_dir, const std::string& stem, const std::string& csv,
                            const nlohmann::json& json) {
  const std::string csv_file = (std::filesystem::path(out_dir) / (stem + ".csv")).string();
  const std::string json_file = (std::filesystem::path(out_dir) / (stem + ".json")).string();
  ThrowIfError(WriteFileAtomically(csv_file, csv), kExitFailure);
  ThrowIfError(WriteFileAtomically(json_file, json.dump(1) + "\n"), kExitFailure);
  std::printf("\nwrote %s and %s\n", csv_file.c_str(), json_file.c_str());
}

}  // namespace robocal::cli
