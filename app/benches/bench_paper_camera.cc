// robocal bench paper-camera (docs/evaluation.md "Benchmark"): the paper's
// camera experiments 1-5 (Section 7.3, Table 2) on the default scenario, and
// the speed case of the paper's real size. Prints a table, writes CSV.
#include <chrono>
#include <map>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>

#include <opencv2/calib3d.hpp>

#include "bench_commands.h"
#include "cli_common.h"
#include "progress.h"
#include "curve_charts.h"
#include "offscreen_display.h"
#include "paper_bench_table.h"
#include "robocal/camera_calibration.h"
#include "robocal/evaluation.h"
#include "robocal/nominal_model.h"
#include "robocal/plugin_context.h"
#include "robocal/share_files.h"
#include "robocal/simulator.h"

namespace robocal::cli {
namespace {

constexpr double kDeg = M_PI / 180.0;

struct BenchArguments {
  int repeats = 20;
  std::string experiments = "1,2,3,4,5,speed";
  std::string out = "bench-paper-camera";
  int evaluation_poses = 10;
  double evaluation_noise_px = 0.0;
  bool quiet = false;  // no progress bar or progress lines
};

// One setting of the simulation (a point on an experiment's x axis).
struct Level {
  int experiment = 0;
  FixedAt fixed_at = FixedAt::kTruth;
  double noise_px = 1.0;
  double error_factor = 1.0;
  int poses = 15;
};

// Means over the repeats of one level.
struct LevelResult {
  Level level;
  int runs = 0;
  int failed = 0;
  // Mean |Delta^ - Delta| over the estimated offsets (comparable with the
  // sigmas) and over the fixed ones (non-zero only with fixed_at = nominal).
  double joint_length_error = 0, joint_angle_error = 0;
  double fixed_length_error = 0, fixed_angle_error = 0;
  double hand_eye_translation_error = 0, hand_eye_rotation_error = 0;
  double joint_length_sigma = 0, joint_angle_sigma = 0;  // mean reported sigma (estimated ones)
  double hand_eye_translation_sigma = 0, hand_eye_rotation_sigma = 0;  // |(s_x, s_y, s_z)|
  double sigma0 = 0;
  double nominal_E_RMS = 0, nominal_E_T = 0, nominal_E_R = 0;
  double calibrated_E_RMS = 0, calibrated_E_T = 0, calibrated_E_R = 0;
  double seconds = 0;
};

std::vector<Level> LevelsOf(int experiment) {
  std::vector<Level> levels;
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

bool IsLength(const std::string& name) {
  const std::string suffix = name.substr(name.find('.') + 1);
  return suffix == "d" || suffix == "a";
}

// Runs one repeat; false (with a message) when a step failed.
bool RunOnce(const Scenario& scenario, const Level& level, std::uint64_t seed,
             const BenchArguments& arguments, LevelResult* sums, std::string* message) {
  SimulationOptions options;
  options.seed = seed;
  options.noise_px = level.noise_px;
  options.error_factor = level.error_factor;
  options.poses = level.poses;
  options.fixed_at = level.fixed_at;
  StatusOr<Simulation> simulation = Simulate(scenario, options);
  if (!simulation.ok()) { *message = simulation.message(); return false; }
  StatusOr<CameraCalibrationRun> run =
      RunCameraCalibration(&simulation->dataset, CameraCalibrationJob());
  if (!run.ok()) { *message = run.message(); return false; }
  const CalibrationResult* result = &run->result;
  StatusOr<CalibrationResult> nominal_fit =
      CalibrateNominalModel(simulation->dataset, *run->sensor, scenario.control_points, result->state);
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
      "calibrated", truth, result->state, *run->sensor, scenario.control_points, *poses, evaluation);
  if (!nominal.ok() || !calibrated.ok()) {
    *message = nominal.ok() ? calibrated.message() : nominal.message();
    return false;
  }

  // Parameter errors against the truth (all offsets, estimated or fixed).
  // Index 0: estimated, 1: fixed.
  double length_error[2] = {0, 0}, angle_error[2] = {0, 0}, length_sigma = 0, angle_sigma = 0;
  int lengths[2] = {0, 0}, angles[2] = {0, 0};
  Eigen::Vector3d hand_eye_sigma = Eigen::Vector3d::Zero(), hand_eye_angle_sigma = Eigen::Vector3d::Zero();
  for (const ParameterEstimate& estimate : result->parameters) {
    if (estimate.name.rfind("joint", 0) == 0) {
      SystemState copy = truth;
      const double error = std::abs(estimate.value - *FindNamedValue(estimate.name, &copy));
      const int kind = estimate.estimated ? 0 : 1;
      if (IsLength(estimate.name)) {
        length_error[kind] += error;
        ++lengths[kind];
        if (estimate.estimated) length_sigma += estimate.std;
      } else {
        angle_error[kind] += error;
        ++angles[kind];
        if (estimate.estimated) angle_sigma += estimate.std;
      }
    } else if (estimate.name.rfind("hand_eye.", 0) == 0) {
      static const std::vector<std::string> kComponents = {"tx", "ty", "tz", "alpha", "beta", "gamma"};
      for (int k = 0; k < 6; ++k) {
        if (estimate.name == "hand_eye." + kComponents[k]) {
          (k < 3 ? hand_eye_sigma : hand_eye_angle_sigma)(k % 3) = estimate.std;
        }
      }
    }
  }
  const Rigid3d estimated_T_s_t = result->state.T_s_t(), true_T_s_t = truth.T_s_t();
  sums->joint_length_error += length_error[0] / std::max(1, lengths[0]);
  sums->joint_angle_error += angle_error[0] / std::max(1, angles[0]);
  sums->fixed_length_error += length_error[1] / std::max(1, lengths[1]);
  sums->fixed_angle_error += angle_error[1] / std::max(1, angles[1]);
  sums->joint_length_sigma += length_sigma / std::max(1, lengths[0]);
  sums->joint_angle_sigma += angle_sigma / std::max(1, angles[0]);
  sums->hand_eye_translation_error +=
      (estimated_T_s_t.translation - true_T_s_t.translation).norm();
  sums->hand_eye_rotation_error +=
      RotationAngleBetween(estimated_T_s_t.rotation, true_T_s_t.rotation);
  sums->hand_eye_translation_sigma += hand_eye_sigma.norm();
  sums->hand_eye_rotation_sigma += hand_eye_angle_sigma.norm();
  sums->sigma0 += result->sigma0;
  sums->nominal_E_RMS += nominal->mean_E_RMS_px;
  sums->nominal_E_T += nominal->mean_E_T_m;
  sums->nominal_E_R += nominal->mean_E_R_rad;
  sums->calibrated_E_RMS += calibrated->mean_E_RMS_px;
  sums->calibrated_E_T += calibrated->mean_E_T_m;
  sums->calibrated_E_R += calibrated->mean_E_R_rad;
  return true;
}

void Average(LevelResult* result) {
  const double n = std::max(1, result->runs);
  for (double* value :
       {&result->joint_length_error, &result->joint_angle_error, &result->fixed_length_error,
        &result->fixed_angle_error, &result->hand_eye_translation_error,
        &result->hand_eye_rotation_error, &result->joint_length_sigma, &result->joint_angle_sigma,
        &result->hand_eye_translation_sigma, &result->hand_eye_rotation_sigma, &result->sigma0,
        &result->nominal_E_RMS, &result->nominal_E_T, &result->nominal_E_R,
        &result->calibrated_E_RMS, &result->calibrated_E_T, &result->calibrated_E_R}) {
    *value /= n;
  }
}

std::string CsvHeader() {
  return "experiment,fixed_at,noise_px,error_factor,poses,runs,failed,"
         "joint_length_mae_m,joint_angle_mae_rad,fixed_length_mae_m,fixed_angle_mae_rad,"
         "hand_eye_translation_error_m,"
         "hand_eye_rotation_error_rad,joint_length_sigma_m,joint_angle_sigma_rad,"
         "hand_eye_translation_sigma_m,hand_eye_rotation_sigma_rad,sigma0_px,"
         "nominal_E_RMS_px,nominal_E_T_m,nominal_E_R_rad,calibrated_E_RMS_px,"
         "calibrated_E_T_m,calibrated_E_R_rad,seconds\n";
}

std::string CsvRow(const LevelResult& r) {
  char line[1024];
  std::snprintf(line, sizeof(line),
                "%d,%s,%g,%g,%d,%d,%d,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,"
                "%.6g,%.6g,%.6g,%.6g,%.6g,%.3f\n",
                r.level.experiment, FixedAtName(r.level.fixed_at), r.level.noise_px,
                r.level.error_factor, r.level.poses, r.runs, r.failed, r.joint_length_error,
                r.joint_angle_error, r.fixed_length_error, r.fixed_angle_error,
                r.hand_eye_translation_error, r.hand_eye_rotation_error,
                r.joint_length_sigma, r.joint_angle_sigma, r.hand_eye_translation_sigma,
                r.hand_eye_rotation_sigma, r.sigma0, r.nominal_E_RMS, r.nominal_E_T,
                r.nominal_E_R, r.calibrated_E_RMS, r.calibrated_E_T, r.calibrated_E_R, r.seconds);
  return line;
}

std::string RowText(const LevelResult& r) {
  char row[512];
  std::snprintf(row, sizeof(row), "%3d %-7s %5.1f %5.1f %4d %4d | %7.4f %7.4f %7.4f %7.4f | %7.4f %7.4f | %7.3f %6.3f %6.4f"
              " | %7.3f %6.3f %6.4f",
              r.level.experiment, FixedAtName(r.level.fixed_at), r.level.noise_px,
              r.level.error_factor, r.level.poses, r.runs, r.joint_length_error * 1e3,
              r.joint_angle_error / kDeg, r.hand_eye_translation_error * 1e3,
              r.hand_eye_rotation_error / kDeg, r.joint_length_sigma * 1e3,
              r.joint_angle_sigma / kDeg, r.nominal_E_RMS, r.nominal_E_T * 1e3,
              r.nominal_E_R / kDeg, r.calibrated_E_RMS, r.calibrated_E_T * 1e3,
              r.calibrated_E_R / kDeg);
  return row;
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

// experiment<N>.png beside experiments.csv: the paper-style curves of one
// experiment (Figs. 9-12): mean parameter error and mean reported sigma of
// the estimated joint lengths and angles, and mean E_RMS of the nominal and
// the calibrated model, against the experiment's variable.
void WriteExperimentCurves(const std::vector<LevelResult>& results, const std::string& out_dir) {
  report::OffscreenDisplay display;
  const Status acquired = display.Acquire();
  if (!acquired.ok()) {
    std::fprintf(stderr, "bench paper-camera: no curves drawn: %s\n", acquired.message().c_str());
    return;
  }
  std::map<int, std::vector<const LevelResult*>> by_experiment;
  for (const LevelResult& result : results) by_experiment[result.level.experiment].push_back(&result);
  for (const auto& [experiment, levels] : by_experiment) {
    const Level& first = levels.front()->level;
    const bool noise = experiment == 1 || experiment == 3;
    const bool factor = experiment == 2 || experiment == 4;
    const std::string x_title = noise ? "noise [px]" : factor ? "error factor" : "number of poses";
    auto x_of = [&](const LevelResult& r) {
      return noise ? r.level.noise_px : factor ? r.level.error_factor : static_cast<double>(r.level.poses);
    };
    const std::vector<report::CurvePanel> panels =
        ExperimentCurvePanels(levels, x_of, x_title, "mean E_RMS [px]");
    const std::string title = "experiment " + std::to_string(experiment) +
                              " (parameters not estimated fixed at " + FixedAtName(first.fixed_at) +
                              "), " + std::to_string(levels.front()->runs + levels.front()->failed) +
                              " repeats per point";
    const std::string path = out_dir + "/experiment" + std::to_string(experiment) + ".png";
    const Status drawn = report::RenderCurvePanels(title, panels, path);
    if (drawn.ok()) {
      std::printf("wrote %s\n", path.c_str());
    } else {
      std::fprintf(stderr, "bench paper-camera: %s\n", drawn.message().c_str());
    }
  }
}

void RunBench(const BenchArguments& arguments) {
  const Scenario scenario = ValueOrThrow(LoadDefaultScenario(), kExitBadInput);
  CheckOutput(arguments.out, {}, OutputKind::kFolder);
  ThrowIfError(EnsureDirectory(arguments.out));
  std::vector<int> experiments;
  bool speed = false;
  std::stringstream list(arguments.experiments);
  for (std::string item; std::getline(list, item, ',');) {
    if (item == "speed") { speed = true; continue; }
    if (item.empty() || item.find_first_not_of("0123456789") != std::string::npos ||
        LevelsOf(std::stoi(item)).empty()) {
      throw CommandError(kExitBadInput, "bench paper-camera: --experiments: expected a list of "
                                        "1..5 and \"speed\", got \"" + item + "\"");
    }
    experiments.push_back(std::stoi(item));
  }
  if (!experiments.empty()) {
    std::printf("paper camera experiments, %d repeats (seeds 1..%d), evaluation: %d poses, d = "
                "%.2f m, %.1f px noise on the evaluation images\n",
                arguments.repeats, arguments.repeats, arguments.evaluation_poses,
                scenario.evaluation_distance, arguments.evaluation_noise_px);
    std::printf("exp fixed   noise factor poses runs | mean abs error (estimated): len[mm] ang[deg] HEt[mm] "
                "HEr[deg] | sigma: len[mm] ang[deg] | nominal E_RMS[px] E_T[mm] E_R[deg] | "
                "calibrated E_RMS E_T E_R\n");
  }
  std::string csv = CsvHeader();
  int runs = 0;
  for (int experiment : experiments) runs += static_cast<int>(LevelsOf(experiment).size()) * arguments.repeats;
  Progress progress("bench paper-camera", runs, arguments.quiet);
  std::vector<LevelResult> results;
  for (int experiment : experiments) {
    for (const Level& level : LevelsOf(experiment)) {
      LevelResult result;
      result.level = level;
      const auto start = std::chrono::steady_clock::now();
      for (int repeat = 0; repeat < arguments.repeats; ++repeat) {
        std::string message;
        if (RunOnce(scenario, level, static_cast<std::uint64_t>(repeat + 1), arguments, &result,
                    &message)) {
          progress.Step();
          ++result.runs;
        } else {
          progress.Step();
          ++result.failed;
          std::fprintf(stderr, "  experiment %d seed %d failed: %s\n", experiment, repeat + 1,
                       message.c_str());
        }
      }
      result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      Average(&result);
      progress.Line(RowText(result));
      csv += CsvRow(result);
      results.push_back(result);
    }
  }
  if (!experiments.empty()) {
    ThrowIfError(WriteFileAtomically(arguments.out + "/experiments.csv", csv), kExitFailure);
    std::printf("wrote %s/experiments.csv\n", arguments.out.c_str());
    WriteExperimentCurves(results, arguments.out);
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
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  command->add_option("--experiments", arguments->experiments,
                      "comma-separated list of 1..5 and \"speed\"")
      ->capture_default_str();
  command->add_option("--out", arguments->out, "output folder for the CSV files")
      ->capture_default_str();
  command->add_option("--evaluation-poses", arguments->evaluation_poses,
                      "evaluation poses per run")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  command->add_flag("--quiet", arguments->quiet, "no progress bar or progress lines");
  command->add_option("--evaluation-noise-px", arguments->evaluation_noise_px,
                      "pixel noise on the simulated evaluation images")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  command->callback([arguments] { RunBench(*arguments); });
}

}  // namespace robocal::cli
