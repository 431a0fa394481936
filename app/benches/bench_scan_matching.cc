// robocal bench scan-matching (docs/matching.md "Bench"): speed and accuracy
// of the surface matching (robocal/scan_matching.h) on full-size scans.
//
// Each scan is a 1944 x 1200 grid of rays (a Zivid-Two-sized sensor) cast
// at the CAD frustum wedge on a table (tests/support/synthetic_scan.h, the
// test scan generator, until the 3D path's scan simulator replaces it), the
// sensor 0.5-0.7 m away with a 60 x 40 deg field of view, so that most
// points are table. For each scan it times
//   global:    Match(points) without a prediction (voxel grid, table removal,
//              FPFH, SampleConsensusPrerejective, ICP, acceptance, Section 6.5);
//   predicted: Match(points, prediction) with the true pose moved by
//              --prediction-error-mm and --prediction-error-deg;
// and prints the pose errors, the kept points and the stage times.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <random>
#include <sstream>
#include <string>

#include <Eigen/Geometry>

#include "bench_commands.h"
#include "cli_common.h"
#include "robocal/file_io.h"
#include "robocal/plugin_context.h"
#include "robocal/scan_matching.h"
#include "robocal/share_files.h"
#include "support/synthetic_scan.h"

namespace robocal::cli {
namespace {

struct BenchArguments {
  int scans = 5;
  int seed = 1;
  double noise_mm = 0.3;
  double outlier_share = 0.01;
  double prediction_error_mm = 5.0;
  double prediction_error_deg = 2.0;
  std::string csv;
};

std::unique_ptr<SurfaceTarget> LoadFrustum() {
  const std::string path = ValueOrThrow(FindShareFile("targets/frustum_wedge.json"));
  const std::string text = ValueOrThrow(ReadTextFile(path));
  StatusOr<std::unique_ptr<SurfaceTarget>> target = GlobalPluginRegistry().CreateSurfaceTarget(
      "cad_frustum", text, std::filesystem::path(path).parent_path());
  if (!target.ok()) throw CommandError(kExitFailure, path + ": " + target.message());
  return std::move(target).value();
}

double Seconds(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::string StageList(const ScanMatch& match) {
  std::ostringstream out;
  out.precision(3);
  for (const StageTime& time : match.stage_times) out << " " << time.stage << "=" << time.seconds;
  return out.str();
}

void RunBench(const BenchArguments& arguments) {
  if (!arguments.csv.empty()) ThrowIfError(CheckOutputPath(arguments.csv, {}), kExitBadInput);
  const std::unique_ptr<SurfaceTarget> target = LoadFrustum();
  auto start = std::chrono::steady_clock::now();
  const SurfaceMatcher matcher(*target);
  std::printf("scan matching: model prepared in %.3f s; %d scans of 1944 x 1200 rays, noise %.2f mm, "
              "%.1f %% outliers, prediction off by %.1f mm / %.1f deg\n",
              Seconds(start), arguments.scans, arguments.noise_mm, 100 * arguments.outlier_share,
              arguments.prediction_error_mm, arguments.prediction_error_deg);
  std::printf("scan  points   object | global: s    found dT[mm] dR[deg] kept | predicted: s  found "
              "dT[mm] dR[deg] kept\n");
  std::string csv =
      "scan,points,object_points,global_s,global_found,global_dt_mm,global_dr_deg,predicted_s,"
      "predicted_found,predicted_dt_mm,predicted_dr_deg,kept_points\n";
  std::vector<double> global_times, predicted_times;
  double worst_dt = 0.0, worst_dr = 0.0;
  int global_found = 0, predicted_found = 0;
  for (int k = 0; k < arguments.scans; ++k) {
    const unsigned seed = static_cast<unsigned>(arguments.seed + k);
    std::mt19937 random(seed);
    const Rigid3d T_s_w = testing::RandomViewOfObject(&random, 0.5, 0.7, 45.0, 0.05);
    testing::SyntheticScanOptions options;
    options.width = 1944;
    options.height = 1200;
    options.fov_x_deg = 60.0;
    options.fov_y_deg = 40.0;
    options.noise_m = arguments.noise_mm * 1e-3;
    options.outlier_share = arguments.outlier_share;
    options.seed = seed;
    const testing::SyntheticScan scan = testing::CastScan(*target, T_s_w, options);
    int object = 0;
    for (const int label : scan.labels) object += label >= 0 ? 1 : 0;

    start = std::chrono::steady_clock::now();
    const ScanMatch global = matcher.Match(scan.points_s);
    const double global_s = Seconds(start);
    std::normal_distribution<double> gauss(0.0, 1.0);
    const Eigen::Vector3d axis = Eigen::Vector3d(gauss(random), gauss(random), gauss(random)).normalized();
    const Eigen::Vector3d shift = Eigen::Vector3d(gauss(random), gauss(random), gauss(random)).normalized();
    const Rigid3d predicted_T_s_w =
        T_s_w * Rigid3d(Eigen::AngleAxisd(arguments.prediction_error_deg * M_PI / 180.0, axis).toRotationMatrix(),
                        arguments.prediction_error_mm * 1e-3 * shift);
    start = std::chrono::steady_clock::now();
    const ScanMatch predicted = matcher.Match(scan.points_s, predicted_T_s_w);
    const double predicted_s = Seconds(start);

    const auto errors = [&](const ScanMatch& m, double* dt_mm, double* dr_deg) {
      *dt_mm = m.found ? 1e3 * (m.T_s_w.translation - T_s_w.translation).norm() : NAN;
      *dr_deg = m.found ? RotationAngleBetween(m.T_s_w.rotation, T_s_w.rotation) * 180.0 / M_PI : NAN;
      if (m.found) {
        worst_dt = std::max(worst_dt, *dt_mm);
        worst_dr = std::max(worst_dr, *dr_deg);
      }
    };
    double g_dt, g_dr, p_dt, p_dr;
    errors(global, &g_dt, &g_dr);
    errors(predicted, &p_dt, &p_dr);
    global_found += global.found ? 1 : 0;
    predicted_found += predicted.found ? 1 : 0;
    global_times.push_back(global_s);
    predicted_times.push_back(predicted_s);
    std::printf("%4d %8zu %8d | %8.3f %5s %6.3f %7.4f %4zu | %11.3f %5s %6.3f %7.4f %4zu\n", k + 1,
                scan.points_s.size(), object, global_s, global.found ? "yes" : "no", g_dt, g_dr,
                global.points_s.size(), predicted_s, predicted.found ? "yes" : "no", p_dt, p_dr,
                predicted.points_s.size());
    std::printf("      global stages:%s\n", StageList(global).c_str());
    std::printf("      predicted stages:%s\n", StageList(predicted).c_str());
    if (!global.found) std::printf("      global: %s\n", global.message.c_str());
    if (!predicted.found) std::printf("      predicted: %s\n", predicted.message.c_str());
    char row[512];
    std::snprintf(row, sizeof(row), "%d,%zu,%d,%.4f,%d,%.4f,%.5f,%.4f,%d,%.4f,%.5f,%zu\n", k + 1,
                  scan.points_s.size(), object, global_s, global.found ? 1 : 0, g_dt, g_dr, predicted_s,
                  predicted.found ? 1 : 0, p_dt, p_dr, predicted.points_s.size());
    csv += row;
  }
  const auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v[v.size() / 2];
  };
  std::printf("summary: global %d/%d found, median %.3f s, max %.3f s (budget 2 s); predicted %d/%d found, "
              "median %.3f s, max %.3f s (budget 0.5 s); worst pose error %.4f mm, %.5f deg\n",
              global_found, arguments.scans, median(global_times),
              *std::max_element(global_times.begin(), global_times.end()), predicted_found,
              arguments.scans, median(predicted_times),
              *std::max_element(predicted_times.begin(), predicted_times.end()), worst_dt, worst_dr);
  if (!arguments.csv.empty()) {
    ThrowIfError(WriteFileAtomically(arguments.csv, csv), kExitFailure);
    std::printf("wrote %s\n", arguments.csv.c_str());
  }
}

}  // namespace

void AddBenchScanMatchingCommand(CLI::App& bench) {
  auto arguments = std::make_shared<BenchArguments>();
  CLI::App* command = bench.add_subcommand(
      "scan-matching",
      "Surface matching of 1944 x 1200 scans of the CAD frustum: time and pose error without and "
      "with a prediction (docs/matching.md)");
  command->add_option("--scans", arguments->scans, "scans (seeds --seed ..)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  command->add_option("--seed", arguments->seed, "first seed")->capture_default_str();
  command->add_option("--noise-mm", arguments->noise_mm, "isotropic point noise (mm)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  command->add_option("--outlier-share", arguments->outlier_share, "share of outliers (0..1)")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  command->add_option("--prediction-error-mm", arguments->prediction_error_mm,
                      "shift of the prediction from the truth (mm)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  command->add_option("--prediction-error-deg", arguments->prediction_error_deg,
                      "rotation of the prediction from the truth (deg)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  command->add_option("--csv", arguments->csv, "write the rows as CSV to this file");
  command->callback([arguments] { RunBench(*arguments); });
}

}  // namespace robocal::cli
