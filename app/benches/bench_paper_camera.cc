// robocal bench paper-camera (docs/evaluation.md "Benchmark"): the paper's
// camera experiments 1-5 (Section 7.3, Table 2) on the default scenario, and
// the speed case of the paper's real size. The table, CSV, progress and
// curves are those of paper-3d (paper_bench_table.h, paper_bench_curves.h),
// in px.
#include <chrono>
#include <cstdio>
#include <iostream>
#include <sstream>

#include <opencv2/calib3d.hpp>

#include "bench_commands.h"
#include "cli_common.h"
#include "paper_bench_curves.h"
#include "paper_bench_table.h"
#include "robocal/camera_calibration.h"
#include "robocal/evaluation.h"
#include "robocal/nominal_model.h"
#include "robocal/plugin_context.h"
#include "robocal/share_files.h"
#include "robocal/simulator.h"

namespace robocal::cli {
namespace {

struct BenchArguments {
  int repeats = 20;
  std::string experiments = "1,2,3,4,5,speed";
  std::string out = "bench-paper-camera";
  int evaluation_poses = 10;
  double evaluation_noise_px = 0.0;
  bool quiet = false;  // no progress bar or progress lines
};

// Experiments 1, 3: noise 0-4 px at error factor 1; 2, 4: error factor 0-4
// at 1 px; 1, 2, 5 with the fixed parameters at the truth, 3, 4 at nominal;
// 5: 6-30 poses.
std::vector<BenchLevel> LevelsOf(int experiment) {
  std::vector<BenchLevel> levels;
  const FixedAt fixed = (experiment == 3 || experiment == 4) ? FixedAt::kNominal : FixedAt::kTruth;
  if (experiment == 1 || experiment == 3) {
    for (double noise : {0.0, 1.0, 2.0, 3.0, 4.0}) levels.push_back({experiment, fixed, noise, 1.0, 15});
  } else if (experiment == 2 || experiment == 4) {
    for (double factor : {0.0, 1.0, 2.0, 3.0, 4.0}) levels.push_back({experiment, fixed, 1.0, factor, 15});
  } else if (experiment == 5) {
    for (int poses : {6, 10, 15, 20, 25, 30}) levels.push_back({experiment, fixed, 1.0, 1.0, poses});
  }
  return levels;
}

// One repeat: simulate -> calibrate -> nominal model -> evaluation; false
// (with a message) when a step failed.
bool RunOnce(const Scenario& scenario, const BenchLevel& level, std::uint64_t seed,
             const BenchArguments& arguments, BenchLevelResult* sums, std::string* message) {
  SimulationOptions options;
  options.seed = seed;
  options.noise_px = level.noise;
  options.error_factor = level.error_factor;
  options.poses = level.poses;
  options.fixed_at = level.fixed_at;
  StatusOr<Simulation> simulation = Simulate(scenario, options);
  if (!simulation.ok()) { *message = simulation.message(); return false; }
  StatusOr<CameraCalibrationRun> run =
      RunCameraCalibration(&simulation->dataset, CameraCalibrationJob());
  if (!run.ok()) { *message = run.message(); return false; }
  const CalibrationResult& result = run->result;
  StatusOr<CalibrationResult> nominal_fit =
      CalibrateNominalModel(simulation->dataset, *run->sensor, scenario.control_points, result.state);
  if (!nominal_fit.ok()) { *message = nominal_fit.message(); return false; }

  EvaluationOptions evaluation;
  evaluation.poses = arguments.evaluation_poses;
  evaluation.distance = scenario.evaluation_distance;
  evaluation.seed = seed;
  evaluation.noise_px = arguments.evaluation_noise_px;
  evaluation.sampling = scenario.poses;
  const SystemState& truth = simulation->truth;
  StatusOr<std::vector<Rigid3d>> poses =
      DrawEvaluationPoses(truth, *run->sensor, scenario.control_points, evaluation);
  if (!poses.ok()) { *message = poses.message(); return false; }
  StatusOr<ModelEvaluation> nominal = EvaluateModel("nominal", truth, nominal_fit->state, *run->sensor,
                                                    scenario.control_points, *poses, evaluation);
  StatusOr<ModelEvaluation> calibrated = EvaluateModel(
      "calibrated", truth, result.state, *run->sensor, scenario.control_points, *poses, evaluation);
  if (!nominal.ok() || !calibrated.ok()) {
    *message = nominal.ok() ? calibrated.message() : nominal.message();
    return false;
  }

  AddParameterErrors(result, truth, 1.0, sums);  // sigma0 in px
  sums->nominal_E_RMS += nominal->mean_E_RMS_px;
  sums->nominal_E_T += nominal->mean_E_T_m;
  sums->nominal_E_R += nominal->mean_E_R_rad;
  sums->calibrated_E_RMS += calibrated->mean_E_RMS_px;
  sums->calibrated_E_T += calibrated->mean_E_T_m;
  sums->calibrated_E_R += calibrated->mean_E_R_rad;
  return true;
}

// The paper's real size (Section 7.4 camera robot): 3 stations x 30 images,
// about 700 points per image, polynomial distortion, 0.3 px noise
// (share/scenarios/paper_camera_speed.json).
void RunSpeedCase(const std::string& out_dir) {
  const std::string file =
      ValueOrThrow(FindShareFile("scenarios/paper_camera_speed.json"), kExitBadInput);
  const Scenario scenario = ValueOrThrow(LoadScenario(file), kExitBadInput);
  SimulationOptions options;
  options.seed = 1;
  Simulation simulation = ValueOrThrow(Simulate(scenario, options), kExitFailure);
  CameraCalibrationRun run =
      ValueOrThrow(RunCameraCalibration(&simulation.dataset, CameraCalibrationJob()), kExitFailure);
  const CalibrationProblemInput& input = run.input;
  const CalibrationResult& result = run.result;
  size_t points = 0;
  for (const CaptureObservations& capture : input.captures) points += capture.points.size();

  // OpenCV's calibrateCamera on the same points (its own model: k1 k2 p1 p2 k3).
  std::vector<std::vector<cv::Point3f>> object_points;
  std::vector<std::vector<cv::Point2f>> image_points;
  for (const CaptureObservations& capture : input.captures) {
    std::vector<cv::Point3f> object;
    std::vector<cv::Point2f> image;
    for (const ImagePoint& point : capture.points) {
      const Eigen::Vector3d& p_w = scenario.control_points[point.id].p_w;
      object.emplace_back(static_cast<float>(p_w.x()), static_cast<float>(p_w.y()), 0.0f);
      image.emplace_back(static_cast<float>(point.p_i.x()), static_cast<float>(point.p_i.y()));
    }
    object_points.push_back(object);
    image_points.push_back(image);
  }
  cv::Mat camera_matrix, distortion;
  std::vector<cv::Mat> rvecs, tvecs;
  const auto start = std::chrono::steady_clock::now();
  const double opencv_rms = cv::calibrateCamera(
      object_points, image_points, cv::Size(scenario.image_width, scenario.image_height),
      camera_matrix, distortion, rvecs, tvecs);
  const double opencv_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  std::ostringstream text;
  text << "speed case: " << scenario.stations.size() << " stations x "
       << scenario.poses.per_station << " images, " << points << " points ("
       << points / input.captures.size() << " per image), polynomial model, "
       << result.num_unknowns << " unknowns, " << result.iterations << " iterations ("
       << result.linear_solver << ")\n"
       << "  robocal Calibrate: total " << result.timings.total_s << " s = jacobian "
       << result.timings.jacobian_s << " s + solve " << result.timings.solve_s
       << " s + covariance " << result.timings.covariance_s << " s (rest: setup), rms "
       << result.rms_px << " px\n"
       << "  OpenCV calibrateCamera (camera only, same points): " << opencv_s << " s, rms "
       << opencv_rms << " px\n";
  std::cout << text.str();
  const std::string csv =
      "case,stations,images,points,unknowns,iterations,total_s,jacobian_s,solve_s,covariance_s,"
      "opencv_calibrate_camera_s\nspeed," +
      std::to_string(scenario.stations.size()) + "," + std::to_string(input.captures.size()) + "," +
      std::to_string(points) + "," + std::to_string(result.num_unknowns) + "," +
      std::to_string(result.iterations) + "," + std::to_string(result.timings.total_s) + "," +
      std::to_string(result.timings.jacobian_s) + "," + std::to_string(result.timings.solve_s) +
      "," + std::to_string(result.timings.covariance_s) + "," + std::to_string(opencv_s) + "\n";
  ThrowIfError(WriteFileAtomically(out_dir + "/speed.csv", csv), kExitFailure);
}

void RunBench(const BenchArguments& arguments) {
  const Scenario scenario = ValueOrThrow(LoadDefaultScenario(), kExitBadInput);
  CheckOutput(arguments.out, {}, OutputKind::kFolder);
  ThrowIfError(EnsureDirectory(arguments.out));
  std::vector<BenchLevel> levels;
  bool speed = false;
  std::stringstream list(arguments.experiments);
  for (std::string item; std::getline(list, item, ',');) {
    if (item == "speed") { speed = true; continue; }
    if (item.empty() || item.find_first_not_of("0123456789") != std::string::npos ||
        item.size() > 2 || LevelsOf(std::stoi(item)).empty()) {
      throw CommandError(kExitBadInput, "bench paper-camera: --experiments: expected a list of "
                                        "1..5 and \"speed\", got \"" + item + "\"");
    }
    for (const BenchLevel& level : LevelsOf(std::stoi(item))) levels.push_back(level);
  }
  if (!levels.empty()) {
    char title[256];
    std::snprintf(title, sizeof(title),
                  "paper camera experiments, %d repeats (seeds 1..%d), evaluation: %d poses, d = "
                  "%.2f m, %.1f px noise on the evaluation images",
                  arguments.repeats, arguments.repeats, arguments.evaluation_poses,
                  scenario.evaluation_distance, arguments.evaluation_noise_px);
    const BenchUnits units;  // px
    BenchRunOptions run_options;
    run_options.label = "bench paper-camera";
    run_options.quiet = arguments.quiet;
    std::vector<BenchLevelResult> results;
    run_options.results = &results;
    const std::string csv = RunBenchLevels(
        title, levels, arguments.repeats, units,
        [&](const BenchLevel& level, std::uint64_t seed, BenchLevelResult* sums,
            std::string* message) { return RunOnce(scenario, level, seed, arguments, sums, message); },
        run_options);
    ThrowIfError(WriteFileAtomically(arguments.out + "/experiments.csv", csv), kExitFailure);
    std::printf("wrote %s/experiments.csv\n", arguments.out.c_str());
    WriteBenchCurves("bench paper-camera", results, units, arguments.out);
  }
  if (speed) RunSpeedCase(arguments.out);
}

}  // namespace

void AddBenchPaperCameraCommand(CLI::App& bench) {
  auto arguments = std::make_shared<BenchArguments>();
  CLI::App* command = bench.add_subcommand(
      "paper-camera",
      "The paper's camera experiments 1-5 (Section 7.3) and the real-size speed case");
  command->add_option("--repeats", arguments->repeats, "repeats per level (seeds 1..N)")
      ->check(kFinitePositiveNumber)
      ->capture_default_str();
  command->add_option("--experiments", arguments->experiments,
                      "comma-separated list of 1..5 and \"speed\"")
      ->capture_default_str();
  command->add_option("--out", arguments->out, "output folder for the CSV files")
      ->capture_default_str();
  command->add_option("--evaluation-poses", arguments->evaluation_poses,
                      "evaluation poses per run")
      ->check(kFinitePositiveNumber)
      ->capture_default_str();
  command->add_flag("--quiet", arguments->quiet, "no progress bar or progress lines");
  command->add_option("--evaluation-noise-px", arguments->evaluation_noise_px,
                      "pixel noise on the simulated evaluation images")
      ->check(kFiniteNonNegativeNumber)
      ->capture_default_str();
  command->callback([arguments] { RunBench(*arguments); });
}

}  // namespace robocal::cli
