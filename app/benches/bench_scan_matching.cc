// robocal bench scan-matching (docs/matching.md "Bench"): success rate, speed
// and accuracy of the surface matching (robocal/scan_matching.h) on scans of
// the paper-3d kind.
//
// Each scan is cast by the scan simulator (scan_simulator.h: 1944 x 1200
// rays of a Zivid-Two-like projector-camera sensor, shadows, grazing faces,
// the table) at the CAD frustum wedge from a random sensor pose drawn as the
// paper-3d scenario draws them (object tilt <= 60 deg, 0.35-0.5 m, at least
// 30 % of the used faces measured; tests/support/synthetic_scan_views.h),
// with the scenario's noise model at --noise-mm and --outlier-share
// outliers. For each scan it times
//   global:    Match(points) without a prediction (voxel grid, table removal,
//              FPFH, SampleConsensusPrerejective, ICP, acceptance, Section 6.5);
//   predicted: Match(points, prediction) with the true pose moved by
//              --prediction-error-mm and --prediction-error-deg;
// and counts right poses (<= 1 mm, <= 0.1 deg), rejected scans and wrong
// poses accepted.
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
#include "robocal/surface_target_index.h"
#include "support/synthetic_scan_views.h"

namespace robocal::cli {
namespace {

struct BenchArguments {
  int scans = 5;
  int seed = 1;
  double noise_mm = 0.5;
  double outlier_share = 0.01;
  int pixel_stride = 1;
  double prediction_error_mm = 5.0;
  double prediction_error_deg = 2.0;
  bool verbose = false;
  std::string csv;
};

double Seconds(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::string StageList(const ScanMatch& match) {
  std::ostringstream out;
  out.precision(3);
  for (const StageTime& time : match.stage_times) out << " " << time.stage << "=" << time.seconds;
  return out.str();
}

// Right: <= 1 mm and <= 0.1 deg from the truth (issue 8). A rejected scan
// is "unobservable" when its true pose fails the acceptance too (judged
// without ICP): the visible faces do not fix the pose, e.g. only one side of
// the frustum in view.
// "off": accepted, within 1 mm and 1 deg but not right; WRONG: beyond.
enum class Outcome { kRight, kRejected, kWrong, kUnobservable, kOff };

const char* OutcomeName(Outcome outcome) {
  switch (outcome) {
    case Outcome::kRight: return "right";
    case Outcome::kRejected: return "rejected";
    case Outcome::kWrong: return "WRONG";
    case Outcome::kUnobservable: return "unobs.";
    case Outcome::kOff: return "off";
  }
  return "";
}

void RunBench(const BenchArguments& arguments) {
  if (!arguments.csv.empty()) ThrowIfError(CheckOutputPath(arguments.csv, {}), kExitBadInput);
  const std::string file = ValueOrThrow(FindShareFile("scenarios/paper_3d.json"), kExitBadInput);
  const Scenario scenario = ValueOrThrow(LoadScenario(file), kExitBadInput);
  const std::string definition =
      ValueOrThrow(FindShareFile("targets/frustum_wedge.json"), kExitBadInput);
  const std::unique_ptr<SurfaceTarget> target = ValueOrThrow(
      GlobalPluginRegistry().CreateSurfaceTarget("cad_frustum", ValueOrThrow(ReadTextFile(definition)),
                                                 std::filesystem::path(definition).parent_path()),
      kExitFailure);
  const std::string sensor_config =
      "{\"plugin\": \"structured_light\", \"precision\": {\"model\": \"isotropic\", \"sigma_mm\": " +
      std::to_string(arguments.noise_mm) + "}, \"working_range_m\": [0.3, 1.2]}";
  const std::unique_ptr<PointSensor> sensor = ValueOrThrow(
      GlobalPluginRegistry().CreatePointSensor("structured_light", sensor_config), kExitFailure);
  const SurfaceIndex object = MakeSurfaceIndex(*target);
  testing::ScanViewGenerator views(scenario, object, *sensor);
  views.scan_options().geometry.pixel_stride = arguments.pixel_stride;
  views.scan_options().outlier_fraction = arguments.outlier_share;
  views.scan_options().add_noise = arguments.noise_mm > 0.0;

  auto start = std::chrono::steady_clock::now();
  SurfaceMatcherOptions options;
  options.point_sigma_m = arguments.noise_mm * 1e-3;  // the sensor's stated sigma
  const SurfaceMatcher matcher(*target, options);
  SurfaceMatcherOptions judge_options = options;
  judge_options.icp_max_iterations = 0;
  const SurfaceMatcher judge(*target, judge_options);
  std::printf("scan matching: model prepared in %.3f s; %d paper-3d scans (seeds %d..%d), every %d. ray "
              "of 1944 x 1200, noise %.2f mm, %.1f %% outliers, prediction off by %.1f mm / %.1f deg\n",
              Seconds(start), arguments.scans, arguments.seed, arguments.seed + arguments.scans - 1,
              arguments.pixel_stride, arguments.noise_mm, 100 * arguments.outlier_share,
              arguments.prediction_error_mm, arguments.prediction_error_deg);
  std::printf("scan  points  object visible | global: s    result  dT[mm] dR[deg] | predicted: s  "
              "result  dT[mm] dR[deg]\n");
  std::string csv =
      "scan,seed,points,object_points,visible_fraction,global_s,global_outcome,global_dt_mm,global_dr_deg,"
      "predicted_s,predicted_outcome,predicted_dt_mm,predicted_dr_deg,kept_points\n";
  std::vector<double> global_times, predicted_times;
  int counts[2][5] = {{0, 0, 0, 0, 0}, {0, 0, 0, 0, 0}};
  double worst_dt = 0.0, worst_dr = 0.0;
  for (int k = 0; k < arguments.scans; ++k) {
    const unsigned seed = static_cast<unsigned>(arguments.seed + k);
    const testing::ScanView view = views.Draw(seed);
    const Rigid3d& T_s_w = view.T_s_w;

    start = std::chrono::steady_clock::now();
    const ScanMatch global = matcher.Match(view.scan.points_s);
    const double global_s = Seconds(start);
    std::mt19937 random(seed);
    std::normal_distribution<double> gauss(0.0, 1.0);
    const Eigen::Vector3d axis = Eigen::Vector3d(gauss(random), gauss(random), gauss(random)).normalized();
    const Eigen::Vector3d shift = Eigen::Vector3d(gauss(random), gauss(random), gauss(random)).normalized();
    const Rigid3d predicted_T_s_w =
        T_s_w * Rigid3d(Eigen::AngleAxisd(arguments.prediction_error_deg * M_PI / 180.0, axis).toRotationMatrix(),
                        arguments.prediction_error_mm * 1e-3 * shift);
    start = std::chrono::steady_clock::now();
    const ScanMatch predicted = matcher.Match(view.scan.points_s, predicted_T_s_w);
    const double predicted_s = Seconds(start);

    const auto outcome = [&](const ScanMatch& m, double* dt_mm, double* dr_deg) {
      *dt_mm = m.found ? 1e3 * (m.T_s_w.translation - T_s_w.translation).norm() : NAN;
      *dr_deg = m.found ? RotationAngleBetween(m.T_s_w.rotation, T_s_w.rotation) * 180.0 / M_PI : NAN;
      if (!m.found) return Outcome::kRejected;
      worst_dt = std::max(worst_dt, *dt_mm);
      worst_dr = std::max(worst_dr, *dr_deg);
      if (*dt_mm <= 1.0 && *dr_deg <= 0.1) return Outcome::kRight;
      return *dt_mm <= 1.0 && *dr_deg <= 1.0 ? Outcome::kOff : Outcome::kWrong;
    };
    double g_dt, g_dr, p_dt, p_dr;
    Outcome g = outcome(global, &g_dt, &g_dr);
    Outcome p = outcome(predicted, &p_dt, &p_dr);
    if (g == Outcome::kRejected || p == Outcome::kRejected) {
      const ScanMatch truth = judge.Match(view.scan.points_s, T_s_w);
      if (!truth.found) {
        if (g == Outcome::kRejected) g = Outcome::kUnobservable;
        if (p == Outcome::kRejected) p = Outcome::kUnobservable;
        std::printf("      the true pose is refused as well: %s\n", truth.message.c_str());
      }
    }
    ++counts[0][static_cast<int>(g)];
    ++counts[1][static_cast<int>(p)];
    global_times.push_back(global_s);
    predicted_times.push_back(predicted_s);
    const int object_points = view.ObjectPoints();
    std::printf("%4d %8zu %7d %6.0f%% | %8.3f %8s %6.3f %7.4f | %11.3f %8s %6.3f %7.4f\n", k + 1,
                view.scan.points_s.size(), object_points, 100 * view.visible_fraction, global_s,
                OutcomeName(g), g_dt, g_dr, predicted_s, OutcomeName(p), p_dt, p_dr);
    if (arguments.verbose) {
      std::printf("      global stages:%s\n", StageList(global).c_str());
      std::printf("      predicted stages:%s\n", StageList(predicted).c_str());
    }
    if (!global.found) std::printf("      global: %s\n", global.message.c_str());
    if (!predicted.found) std::printf("      predicted: %s\n", predicted.message.c_str());
    char row[512];
    std::snprintf(row, sizeof(row), "%d,%u,%zu,%d,%.4f,%.4f,%s,%.4f,%.5f,%.4f,%s,%.4f,%.5f,%zu\n", k + 1, seed,
                  view.scan.points_s.size(), object_points, view.visible_fraction, global_s,
                  OutcomeName(g), g_dt, g_dr, predicted_s, OutcomeName(p), p_dt, p_dr,
                  predicted.points_s.size());
    csv += row;
  }
  const auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v[v.size() / 2];
  };
  const auto max = [](const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); };
  const int n = arguments.scans;
  std::printf("summary (%d scans):\n", n);
  for (int path = 0; path < 2; ++path) {
    const int* c = counts[path];
    const std::vector<double>& times = path == 0 ? global_times : predicted_times;
    std::printf("  %s right %d (%.1f %% of all, %.1f %% of the %d observable), rejected %d, "
                "unobservable %d (true pose refused too), off %d (accepted, <= 1 mm and 1 deg but not right), "
                "WRONG accepted %d; median %.3f s, max %.3f s (budget %s s at full resolution)\n",
                path == 0 ? "global:   " : "predicted:", c[0], 100.0 * c[0] / n,
                100.0 * c[0] / std::max(1, n - c[3]), n - c[3], c[1], c[3], c[4], c[2], median(times), max(times),
                path == 0 ? "2" : "0.5");
  }
  std::printf("  worst accepted pose error %.4f mm, %.5f deg\n", worst_dt, worst_dr);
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
      "Surface matching of simulated paper-3d scans (1944 x 1200 rays) of the CAD frustum: success "
      "rate, time and pose error without and with a prediction (docs/matching.md)");
  command->add_option("--scans", arguments->scans, "scans (seeds --seed ..)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  command->add_option("--seed", arguments->seed, "first seed")->capture_default_str();
  command->add_option("--noise-mm", arguments->noise_mm,
                      "isotropic point noise (mm), also the sigma the matcher is told")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  command->add_option("--outlier-share", arguments->outlier_share, "share of outliers (0..1)")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  command->add_option("--pixel-stride", arguments->pixel_stride,
                      "cast every k-th row and column (1: all 2.3 M rays; paper-3d simulates with 4)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  command->add_option("--prediction-error-mm", arguments->prediction_error_mm,
                      "shift of the prediction from the truth (mm)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  command->add_option("--prediction-error-deg", arguments->prediction_error_deg,
                      "rotation of the prediction from the truth (deg)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  command->add_flag("--verbose", arguments->verbose, "print the stage times of every match");
  command->add_option("--csv", arguments->csv, "write the rows as CSV to this file");
  command->callback([arguments] { RunBench(*arguments); });
}

}  // namespace robocal::cli
