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
#include <ctime>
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
  bool stage_times = false;
  std::string csv;
};

double Seconds(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// CPU seconds of the process (all threads) since `start`.
double CpuSeconds(std::clock_t start) { return double(std::clock() - start) / CLOCKS_PER_SEC; }

// P(X <= k) for X ~ Binomial(n, p).
double BinomialCdf(int k, int n, double p) {
  if (k < 0) return 0.0;
  if (k >= n) return 1.0;
  if (p <= 0.0) return 1.0;
  if (p >= 1.0) return 0.0;
  double sum = 0.0;
  for (int i = 0; i <= k; ++i) {
    sum += std::exp(std::lgamma(n + 1.0) - std::lgamma(i + 1.0) - std::lgamma(n - i + 1.0) +
                    i * std::log(p) + (n - i) * std::log1p(-p));
  }
  return std::min(1.0, sum);
}

// The exact (Clopper-Pearson) two-sided 95 % interval of a success rate
// from k successes in n trials: P(X >= k; low) = 2.5 %, P(X <= k; high) =
// 2.5 %, each solved by bisection (BinomialCdf falls with p).
std::pair<double, double> ClopperPearson95(int k, int n) {
  const auto solve = [&](auto tail_minus_target) {
    double lo = 0.0, hi = 1.0;
    for (int i = 0; i < 200; ++i) {
      const double mid = 0.5 * (lo + hi);
      (tail_minus_target(mid) < 0.0 ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  };
  // 1 - BinomialCdf(k - 1, n, p) rises with p: below 2.5 % left of low.
  const double low = k == 0 ? 0.0 : solve([&](double p) { return (1.0 - BinomialCdf(k - 1, n, p)) - 0.025; });
  // BinomialCdf(k, n, p) falls with p: above 2.5 % left of high.
  const double high = k == n ? 1.0 : solve([&](double p) { return 0.025 - BinomialCdf(k, n, p); });
  return {low, high};
}

// Quantile q (0..1) of the values, nearest rank; NAN for none.
double Quantile(std::vector<double> values, double q) {
  if (values.empty()) return NAN;
  std::sort(values.begin(), values.end());
  const size_t rank = std::min(values.size() - 1, static_cast<size_t>(std::ceil(q * values.size())) - (q > 0 ? 1 : 0));
  return values[rank];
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
  std::printf("scan   points object visible | global: cpu s  wall s   result dT[mm] dR[deg] sR[deg] | "
              "predicted: cpu s  wall s   result dT[mm] dR[deg] | spread[deg]\n");
  std::string csv =
      "scan,seed,points,object_points,visible_fraction,global_cpu_s,global_s,global_outcome,global_dt_mm,"
      "global_dr_deg,global_rotation_sigma_deg,global_translation_sigma_mm,predicted_cpu_s,predicted_s,"
      "predicted_outcome,predicted_dt_mm,predicted_dr_deg,predicted_rotation_sigma_deg,"
      "predicted_translation_sigma_mm,start_spread_deg,kept_points\n";
  // Per path (0 global, 1 predicted): times, outcomes, errors of the
  // accepted poses.
  std::vector<double> cpu_times[2], wall_times[2], dt_accepted[2], dr_accepted[2], spreads;
  int counts[2][5] = {{0, 0, 0, 0, 0}, {0, 0, 0, 0, 0}};
  for (int k = 0; k < arguments.scans; ++k) {
    const unsigned seed = static_cast<unsigned>(arguments.seed + k);
    const testing::ScanView view = views.Draw(seed);
    const Rigid3d& T_s_w = view.T_s_w;

    start = std::chrono::steady_clock::now();
    std::clock_t cpu_start = std::clock();
    const ScanMatch global = matcher.Match(view.scan.points_s);
    const double global_cpu = CpuSeconds(cpu_start);
    const double global_s = Seconds(start);
    std::mt19937 random(seed);
    std::normal_distribution<double> gauss(0.0, 1.0);
    const Eigen::Vector3d axis = Eigen::Vector3d(gauss(random), gauss(random), gauss(random)).normalized();
    const Eigen::Vector3d shift = Eigen::Vector3d(gauss(random), gauss(random), gauss(random)).normalized();
    const Rigid3d predicted_T_s_w =
        T_s_w * Rigid3d(Eigen::AngleAxisd(arguments.prediction_error_deg * M_PI / 180.0, axis).toRotationMatrix(),
                        arguments.prediction_error_mm * 1e-3 * shift);
    start = std::chrono::steady_clock::now();
    cpu_start = std::clock();
    const ScanMatch predicted = matcher.Match(view.scan.points_s, predicted_T_s_w);
    const double predicted_cpu = CpuSeconds(cpu_start);
    const double predicted_s = Seconds(start);

    const auto outcome = [&](int path, const ScanMatch& m, double* dt_mm, double* dr_deg) {
      *dt_mm = m.found ? 1e3 * (m.T_s_w.translation - T_s_w.translation).norm() : NAN;
      *dr_deg = m.found ? RotationAngleBetween(m.T_s_w.rotation, T_s_w.rotation) * 180.0 / M_PI : NAN;
      if (!m.found) return Outcome::kRejected;
      dt_accepted[path].push_back(*dt_mm);
      dr_accepted[path].push_back(*dr_deg);
      if (*dt_mm <= 1.0 && *dr_deg <= 0.1) return Outcome::kRight;
      return *dt_mm <= 1.0 && *dr_deg <= 1.0 ? Outcome::kOff : Outcome::kWrong;
    };
    double g_dt, g_dr, p_dt, p_dr;
    Outcome g = outcome(0, global, &g_dt, &g_dr);
    Outcome p = outcome(1, predicted, &p_dt, &p_dr);
    if (g == Outcome::kRejected || p == Outcome::kRejected) {
      const ScanMatch truth = judge.Match(view.scan.points_s, T_s_w);
      if (!truth.found) {
        if (g == Outcome::kRejected) g = Outcome::kUnobservable;
        if (p == Outcome::kRejected) p = Outcome::kUnobservable;
        std::printf("      the true pose is refused as well: %s\n", truth.message.c_str());
      }
    }
    // The same scan matched from two starts: how far apart the results are.
    const double spread_deg = global.found && predicted.found
                                  ? RotationAngleBetween(global.T_s_w.rotation, predicted.T_s_w.rotation) * 180.0 / M_PI
                                  : NAN;
    if (global.found && predicted.found) spreads.push_back(spread_deg);
    ++counts[0][static_cast<int>(g)];
    ++counts[1][static_cast<int>(p)];
    cpu_times[0].push_back(global_cpu);
    cpu_times[1].push_back(predicted_cpu);
    wall_times[0].push_back(global_s);
    wall_times[1].push_back(predicted_s);
    const int object_points = view.ObjectPoints();
    const auto sigma_deg = [](const ScanMatch& m) { return m.rotation_sigma_rad * 180.0 / M_PI; };
    std::printf("%4d %8zu %6d %6.0f%% | %12.3f %7.3f %8s %6.3f %7.4f %7.4f | %15.3f %7.3f %8s %6.3f %7.4f | %.4f\n",
                k + 1, view.scan.points_s.size(), object_points, 100 * view.visible_fraction, global_cpu,
                global_s, OutcomeName(g), g_dt, g_dr, sigma_deg(global), predicted_cpu, predicted_s,
                OutcomeName(p), p_dt, p_dr, spread_deg);
    if (arguments.stage_times) {
      std::printf("      global stages:%s\n", StageList(global).c_str());
      std::printf("      predicted stages:%s\n", StageList(predicted).c_str());
    }
    if (!global.found) std::printf("      global: %s\n", global.message.c_str());
    if (!predicted.found) std::printf("      predicted: %s\n", predicted.message.c_str());
    char row[768];
    std::snprintf(row, sizeof(row),
                  "%d,%u,%zu,%d,%.4f,%.4f,%.4f,%s,%.4f,%.5f,%.5f,%.5f,%.4f,%.4f,%s,%.4f,%.5f,%.5f,%.5f,%.5f,%zu\n",
                  k + 1, seed, view.scan.points_s.size(), object_points, view.visible_fraction, global_cpu,
                  global_s, OutcomeName(g), g_dt, g_dr, sigma_deg(global), global.translation_sigma_m * 1e3,
                  predicted_cpu, predicted_s, OutcomeName(p), p_dt, p_dr, sigma_deg(predicted),
                  predicted.translation_sigma_m * 1e3, spread_deg, predicted.points_s.size());
    csv += row;
  }
  const int n = arguments.scans;
  std::printf("summary (%d scans, every one with at least %.0f %% of the used faces' area visible):\n", n,
              100 * views.sampling().min_visible_fraction);
  for (int path = 0; path < 2; ++path) {
    const int* c = counts[path];
    const auto [low, high] = ClopperPearson95(c[0], n);
    std::printf("  %s right %d of %d = %.1f %% (95 %% Clopper-Pearson %.1f-%.1f %%); rejected %d, of them %d "
                "with the true pose refused too; accepted but not right: %d off (<= 1 mm, <= 1 deg), %d WRONG\n",
                path == 0 ? "global:   " : "predicted:", c[0], n, 100.0 * c[0] / n, 100 * low, 100 * high,
                c[1] + c[3], c[3], c[4], c[2]);
    std::printf("             accepted pose error: dT median %.4f, 95 %% %.4f, max %.4f mm; dR median %.4f, "
                "95 %% %.4f, 99 %% %.4f, max %.4f deg\n",
                Quantile(dt_accepted[path], 0.5), Quantile(dt_accepted[path], 0.95),
                Quantile(dt_accepted[path], 1.0), Quantile(dr_accepted[path], 0.5),
                Quantile(dr_accepted[path], 0.95), Quantile(dr_accepted[path], 0.99),
                Quantile(dr_accepted[path], 1.0));
    std::printf("             time per scan: CPU median %.3f s, max %.3f s; wall median %.3f s, max %.3f s "
                "(budget %s s at full resolution)\n",
                Quantile(cpu_times[path], 0.5), Quantile(cpu_times[path], 1.0), Quantile(wall_times[path], 0.5),
                Quantile(wall_times[path], 1.0), path == 0 ? "2" : "0.5");
  }
  std::printf("  global vs predicted result on the same scan (%zu scans): median %.4f deg, max %.4f deg apart\n",
              spreads.size(), Quantile(spreads, 0.5), Quantile(spreads, 1.0));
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
      ->check(kFinitePositiveNumber)
      ->capture_default_str();
  command->add_option("--seed", arguments->seed, "first seed")->capture_default_str();
  command->add_option("--noise-mm", arguments->noise_mm,
                      "isotropic point noise (mm), also the sigma the matcher is told")
      ->check(kFiniteNonNegativeNumber)
      ->capture_default_str();
  command->add_option("--outlier-share", arguments->outlier_share, "share of outliers (0..1)")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  command->add_option("--pixel-stride", arguments->pixel_stride,
                      "cast every k-th row and column (1: all 2.3 M rays; paper-3d simulates with 4)")
      ->check(kFinitePositiveNumber)
      ->capture_default_str();
  command->add_option("--prediction-error-mm", arguments->prediction_error_mm,
                      "shift of the prediction from the truth (mm)")
      ->check(kFiniteNonNegativeNumber)
      ->capture_default_str();
  command->add_option("--prediction-error-deg", arguments->prediction_error_deg,
                      "rotation of the prediction from the truth (deg)")
      ->check(kFiniteNonNegativeNumber)
      ->capture_default_str();
  command->add_flag("--stage-times", arguments->stage_times, "print the stage times of every match");
  command->add_option("--csv", arguments->csv, "write the rows as CSV to this file");
  command->callback([arguments] { RunBench(*arguments); });
}

}  // namespace robocal::cli
