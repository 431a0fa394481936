// robocal bench paper-3d (docs/evaluation.md "Benchmark"): the paper's 3D
// experiments 1-4 (Section 7.3) on the built-in 3D cell (share/scenarios/
// paper_3d.json): simulate -> the scan pipeline (matching, preprocessing,
// initialisation, Gauss-Helmert; scan_pipeline.h) -> evaluation of the
// nominal and the calibrated model (E_RMS eq. 42, E_T, E_R; evaluate_scans).
// The table and CSV are those of paper-camera (paper_bench_table.h) in mm,
// plus the matching time per scan.
//
// robocal bench scan-statistics (docs/scan-pipeline.md "Point selection"):
// the statistical claims of the whole 3D pipeline (simulate -> matching ->
// point selection -> Gauss-Helmert) over many seeds of the paper-3d cell:
// per estimated parameter RMS(actual error) / RMS(reported sigma), and per
// seed sigma0 / sigma_ref (sigma_ref^2 = mean trace(C_k) / 3 of the sensor).
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "bench_commands.h"
#include "cli_common.h"
#include "paper_bench_curves.h"
#include "paper_bench_table.h"
#include "robocal/file_io.h"
#include "robocal/plugin_context.h"
#include "robocal/scan_pipeline.h"
#include "robocal/share_files.h"
#include "robocal/simulated_scan_evaluation.h"
#include "robocal/simulator.h"

namespace robocal::cli {
namespace {

struct Bench3dArguments {
  int repeats = 20;
  std::string experiments = "1,2,3,4";
  std::string out = "bench-paper-3d";
  int evaluation_poses = 10;
  int poses = 0;         // 0: the scenario's (15)
  int cloud_stride = 0;  // 0: the scenario's scan.pixel_stride
};

// Experiments 1, 3: noise 0-2 mm at error factor 1; 2, 4: error factor 0-4
// at 0.5 mm; 1, 2 with the fixed parameters at the truth, 3, 4 at nominal.
std::vector<BenchLevel> LevelsOf3d(int experiment, int poses) {
  std::vector<BenchLevel> levels;
  const FixedAt fixed = (experiment == 3 || experiment == 4) ? FixedAt::kNominal : FixedAt::kTruth;
  if (experiment == 1 || experiment == 3) {
    for (double noise : {0.0, 0.5, 1.0, 1.5, 2.0}) levels.push_back({experiment, fixed, noise, 1.0, poses});
  } else if (experiment == 2 || experiment == 4) {
    for (double factor : {0.0, 1.0, 2.0, 3.0, 4.0}) levels.push_back({experiment, fixed, 0.5, factor, poses});
  }
  return levels;
}

// Where a run of the scan pipeline failed, for the failure reasons.
const char* StageOfFailure(PipelineStage stage) {
  switch (stage) {
    case PipelineStage::kInput: return "matching";
    case PipelineStage::kDetection: return "matching";
    case PipelineStage::kInitialization: return "initialisation";
    case PipelineStage::kAdjustment: return "adjustment";
    case PipelineStage::kDone: break;
  }
  return "calibration";
}

// A CSV field: quoted, inner quotes doubled.
std::string CsvText(const std::string& text) {
  std::string quoted = "\"";
  for (const char c : text) {
    if (c == '"') quoted += '"';
    quoted += (c == '\n' || c == '\r') ? ' ' : c;
  }
  return quoted + "\"";
}

bool RunOnce3d(const Scenario& scenario, const BenchLevel& level, std::uint64_t seed,
               const Bench3dArguments& arguments, BenchLevelResult* sums, std::string* message) {
  SimulationOptions options;
  options.seed = seed;
  options.noise_m = level.noise * 1e-3;
  options.error_factor = level.error_factor;
  options.poses = level.poses;
  options.fixed_at = level.fixed_at;
  if (arguments.cloud_stride > 0) options.pixel_stride = arguments.cloud_stride;
  StatusOr<Simulation> simulation = Simulate(scenario, options);
  if (!simulation.ok()) { *message = "simulation: " + simulation.message(); return false; }
  std::vector<std::vector<Eigen::Vector3d>> clouds;
  for (const SimulatedCapture& capture : simulation->captures) clouds.push_back(capture.cloud_s);

  ScanCalibrationJob job;
  job.clouds_s = &clouds;
  PipelineStage stage = PipelineStage::kInput;
  StatusOr<ScanCalibrationRun> run = RunScanCalibration(simulation->dataset, job, &stage);
  if (!run.ok()) {
    *message = std::string(StageOfFailure(stage)) + ": " + run.message();
    return false;
  }
  StatusOr<CalibrationResult> nominal = CalibrateNominalScanModel(*run, job);
  if (!nominal.ok()) { *message = "nominal model: " + nominal.message(); return false; }

  SimulatedScanEvaluationOptions evaluation;
  evaluation.evaluation.poses = arguments.evaluation_poses;
  evaluation.evaluation.distance = scenario.evaluation_distance;
  evaluation.evaluation.seed = seed;
  const SystemState& truth = simulation->truth;
  StatusOr<SimulatedScanEvaluation> scored = EvaluateSimulatedScanCell(
      truth, {{"nominal", nominal->state}, {"calibrated", run->result.state}}, *run->sensor,
      *run->target, evaluation);
  if (!scored.ok()) { *message = "evaluation: " + scored.message(); return false; }

  AddParameterErrors(run->result, truth, 1e3, sums);  // sigma0 in mm
  const ScanModelEvaluation& before = scored->models[0];
  const ScanModelEvaluation& after = scored->models[1];
  sums->nominal_E_RMS += before.mean_E_RMS_m * 1e3;
  sums->nominal_E_T += before.mean_E_T_m;
  sums->nominal_E_R += before.mean_E_R_rad;
  sums->calibrated_E_RMS += after.mean_E_RMS_m * 1e3;
  sums->calibrated_E_T += after.mean_E_T_m;
  sums->calibrated_E_R += after.mean_E_R_rad;
  double match_seconds = 0.0;
  for (const ScanCaptureReport& capture : run->captures) match_seconds += capture.match_seconds;
  sums->matching_seconds_per_scan += match_seconds / std::max<size_t>(1, run->captures.size());
  return true;
}

void RunBench3d(const Bench3dArguments& arguments) {
  const std::string file = ValueOrThrow(FindShareFile("scenarios/paper_3d.json"), kExitBadInput);
  const Scenario scenario = ValueOrThrow(LoadScenario(file), kExitBadInput);
  CheckOutput(arguments.out, {}, OutputKind::kFolder);
  const int poses = arguments.poses > 0 ? arguments.poses : scenario.poses.per_station;
  std::vector<BenchLevel> levels;
  std::stringstream list(arguments.experiments);
  for (std::string item; std::getline(list, item, ',');) {
    if (item.empty() || item.find_first_not_of("0123456789") != std::string::npos ||
        item.size() > 2 || LevelsOf3d(std::stoi(item), poses).empty()) {
      throw CommandError(kExitBadInput, "bench paper-3d: --experiments: expected a list of "
                                        "1..4, got \"" + item + "\"");
    }
    for (const BenchLevel& level : LevelsOf3d(std::stoi(item), poses)) levels.push_back(level);
  }
  ThrowIfError(EnsureDirectory(arguments.out));
  char title[256];
  std::snprintf(title, sizeof(title),
                "paper 3D experiments (%s), %d repeats (seeds 1..%d), %d scans per run, "
                "evaluation: %d poses, d = %.2f m, noise-free evaluation scans",
                scenario.name.c_str(), arguments.repeats, arguments.repeats, poses,
                arguments.evaluation_poses, scenario.evaluation_distance);
  BenchUnits units;
  units.observation = "mm";
  units.matching_time = true;
  std::vector<BenchLevelResult> results;
  BenchRunOptions run_options;
  run_options.label = "bench paper-3d";
  run_options.results = &results;
  const auto bench_start = std::chrono::steady_clock::now();
  // Every failed run with its reason (RunBenchLevels prints it on stderr,
  // "experiment E seed S failed: <stage>: <reason>"), into failures.csv.
  std::string failures = "experiment,fixed_at,noise_mm,error_factor,poses,seed,failure\n";
  int num_failures = 0;
  const std::string csv = RunBenchLevels(
      title, levels, arguments.repeats, units,
      [&](const BenchLevel& level, std::uint64_t seed, BenchLevelResult* sums, std::string* message) {
        if (RunOnce3d(scenario, level, seed, arguments, sums, message)) return true;
        if (message->empty()) *message = "failed without a message";
        char row[160];
        std::snprintf(row, sizeof(row), "%d,%s,%g,%g,%d,%llu,", level.experiment,
                      level.fixed_at == FixedAt::kTruth ? "truth" : "nominal", level.noise,
                      level.error_factor, level.poses, static_cast<unsigned long long>(seed));
        failures += row + CsvText(*message) + "\n";
        ++num_failures;
        return false;
      },
      run_options);
  ThrowIfError(WriteFileAtomically(arguments.out + "/experiments.csv", csv), kExitFailure);
  ThrowIfError(WriteFileAtomically(arguments.out + "/failures.csv", failures), kExitFailure);
  std::printf("wrote %s/experiments.csv, %s/failures.csv (%d failed run(s)) (%.0f s)\n",
              arguments.out.c_str(), arguments.out.c_str(), num_failures,
              std::chrono::duration<double>(std::chrono::steady_clock::now() - bench_start).count());
  WriteBenchCurves("bench paper-3d", results, units, arguments.out);
}

// CPU seconds of the whole process, every thread (the figure to compare on
// a shared machine).
double ProcessCpuSeconds() {
  timespec now{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &now);
  return static_cast<double>(now.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec);
}

struct StatisticsArguments {
  int seeds = 100;
  double noise_mm = 0.5;
  int poses = 0;         // 0: the scenario's (15)
  int cloud_stride = 8;
  std::string selection = "gaussian";
  double sigma_factor = 3.0;
  double edge_margin_mm = -1.0;  // < 0: the pipeline's default (ScanCalibrationJob)
  // When set: this depth scale injected into the true sensor and
  // camera.depth_scale estimated (docs/scan-pipeline.md "Depth scale").
  std::optional<double> depth_scale;
  // The sensor's precision left out of the dataset (the plugin's default
  // 0.1 mm stands), so that the pipeline must take the noise from the data
  // (docs/scan-pipeline.md "Noise from the data"); sigma0 is then judged
  // against the simulated noise.
  bool hide_precision = false;
  int jobs = 1;
  std::string out = "bench-scan-statistics";
};

// One seed of the statistics bench: the run, or why it failed.
struct StatisticsSeed {
  bool ok = false;
  std::string message;
  std::vector<std::pair<std::string, double>> errors, sigmas;  // per estimated parameter
  std::string row;  // seeds.csv
  double ratio = 0.0;         // sigma0 / sigma_ref (--hide-precision: / the simulated noise)
  double gate_sigma_m = 0.0;  // the matcher's sigma as used
  double stated_m = 0.0;      // the sensor's
};

StatisticsSeed RunStatisticsSeed(const Scenario& scenario, const StatisticsArguments& arguments,
                                 const ScanCalibrationJob& base_job, int seed) {
  StatisticsSeed out;
  const auto start = std::chrono::steady_clock::now();
  SimulationOptions options;
  options.seed = static_cast<std::uint64_t>(seed);
  options.noise_m = arguments.noise_mm * 1e-3;
  if (arguments.poses > 0) options.poses = arguments.poses;
  options.pixel_stride = arguments.cloud_stride;
  StatusOr<Simulation> simulation = Simulate(scenario, options);
  if (!simulation.ok()) {
    out.message = simulation.message();
    return out;
  }
  std::vector<std::vector<Eigen::Vector3d>> clouds;
  for (const SimulatedCapture& capture : simulation->captures) clouds.push_back(capture.cloud_s);
  if (arguments.hide_precision) {
    nlohmann::json sensor = nlohmann::json::parse(simulation->dataset.sensor.config_json);
    sensor.erase("precision");
    simulation->dataset.sensor.config_json = sensor.dump();
  }
  ScanCalibrationJob job = base_job;
  job.clouds_s = &clouds;
  StatusOr<ScanCalibrationRun> run = RunScanCalibration(simulation->dataset, job);
  if (!run.ok()) {
    out.message = run.message();
    return out;
  }
  const CalibrationResult& result = run->result;
  for (const ParameterEstimate& p : result.parameters) {
    if (!p.estimated) continue;
    double error = p.value - GetNamedValue(p.name, simulation->truth).value();
    if (p.unit == "rad") error = std::remainder(error, 2.0 * M_PI);  // 355 deg = -5 deg
    out.errors.emplace_back(p.name, error);
    out.sigmas.emplace_back(p.name, p.std);
  }
  const double sigma_ref = std::sqrt(ReferenceVariance(run->input, true));
  const double reference = arguments.hide_precision ? arguments.noise_mm * 1e-3 : sigma_ref;
  out.ratio = result.sigma0 / reference;
  out.gate_sigma_m = run->gate_sigma_m;
  out.stated_m = run->noise.stated_m;
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::ostringstream row;
  row << seed << "," << run->input.scans.size() << "," << result.num_observations << ","
      << result.sigma0 * 1e3 << "," << sigma_ref * 1e3 << "," << out.ratio << ","
      << run->noise.data_m * 1e3 << "," << run->gate_sigma_m * 1e3 << ","
      << result.outer_iterations << "," << seconds << "\n";
  out.row = row.str();
  out.ok = true;
  return out;
}

void RunScanStatistics(const StatisticsArguments& arguments) {
  const std::string file = ValueOrThrow(FindShareFile("scenarios/paper_3d.json"), kExitBadInput);
  Scenario scenario = ValueOrThrow(LoadScenario(file), kExitBadInput);
  CheckOutput(arguments.out, {}, OutputKind::kFolder);
  ScanCalibrationJob job;
  if (arguments.depth_scale) {
    scenario.camera_truth["depth_scale"] += *arguments.depth_scale;
    job.free.push_back("camera.depth_scale");
  }
  if (!ParseScanPointRule(arguments.selection, &job.options.selection.rule)) {
    throw CommandError(kExitBadInput, "bench scan-statistics: --selection: expected paper or "
                                      "gaussian, got \"" + arguments.selection + "\"");
  }
  job.options.selection.sigma_factor = arguments.sigma_factor;
  job.edge_margin_m = arguments.edge_margin_mm < 0.0 ? -1.0 : arguments.edge_margin_mm * 1e-3;
  // The seeds' threads share the machine: one thread per adjustment each.
  if (arguments.jobs > 1) job.options.adjustment.num_threads = 1;
  ThrowIfError(EnsureDirectory(arguments.out));
  std::printf("scan pipeline statistics (%s): %d seeds, %.2f mm noise, %s point selection "
              "(k = %g), edge margin %s, every %d-th ray, %d job(s)\n",
              scenario.name.c_str(), arguments.seeds, arguments.noise_mm,
              arguments.selection.c_str(), arguments.sigma_factor,
              arguments.edge_margin_mm < 0.0 ? "default" : (std::to_string(arguments.edge_margin_mm) + " mm").c_str(),
              arguments.cloud_stride, arguments.jobs);
  const auto bench_start = std::chrono::steady_clock::now();
  const double cpu_start = ProcessCpuSeconds();
  std::vector<StatisticsSeed> seeds(static_cast<size_t>(arguments.seeds));
  std::atomic<int> next{0};
  const auto work = [&] {
    for (int i = next++; i < arguments.seeds; i = next++) {
      seeds[static_cast<size_t>(i)] = RunStatisticsSeed(scenario, arguments, job, i + 1);
    }
  };
  std::vector<std::thread> threads;
  for (int t = 1; t < arguments.jobs; ++t) threads.emplace_back(work);
  work();
  for (std::thread& thread : threads) thread.join();

  std::map<std::string, double> error_square, variance;
  std::string csv =
      "seed,scans,points,sigma0_mm,sigma_ref_mm,ratio,scan_noise_mm,gate_sigma_mm,outer_iterations,"
      "seconds\n";
  double lowest = 1e9, highest = 0.0;
  int failed = 0, runs = 0;
  for (size_t i = 0; i < seeds.size(); ++i) {
    const StatisticsSeed& seed = seeds[i];
    if (!seed.ok) {
      ++failed;
      // std::cerr, not stderr: robocal captures fd 2 (library output) unless --verbose.
      std::cerr << "  seed " << i + 1 << " failed: " << seed.message << std::endl;
      continue;
    }
    ++runs;
    for (const auto& [name, error] : seed.errors) error_square[name] += error * error;
    for (const auto& [name, sigma] : seed.sigmas) variance[name] += sigma * sigma;
    lowest = std::min(lowest, seed.ratio);
    highest = std::max(highest, seed.ratio);
    csv += seed.row;
  }
  if (runs == 0) {
    throw CommandError(kExitFailure, "bench scan-statistics: every one of the " +
                                         std::to_string(failed) + " seeds failed (see above)");
  }
  std::printf("runs %d, failed %d; sigma0 / %s over the seeds: %.4f .. %.4f "
              "(acceptance: within 0.95 .. 1.05 in every seed)\n",
              runs, failed, arguments.hide_precision ? "simulated noise" : "sigma_ref", lowest,
              highest);
  if (arguments.hide_precision) {
    double gate_low = 1e9, gate_high = 0.0, stated = 0.0;
    for (const StatisticsSeed& seed : seeds) {
      if (!seed.ok) continue;
      gate_low = std::min(gate_low, seed.gate_sigma_m);
      gate_high = std::max(gate_high, seed.gate_sigma_m);
      stated = seed.stated_m;
    }
    std::printf("precision hidden (the sensor states %.4g mm): the matcher's sigma from the "
                "scans %.4f .. %.4f mm\n", stated * 1e3, gate_low * 1e3, gate_high * 1e3);
  }
  std::printf("%-24s %s\n", "parameter", "RMS error / RMS sigma (acceptance 0.8 .. 1.25)");
  std::string parameter_csv = "parameter,rms_error,rms_sigma,ratio\n";
  double worst_low = 1e9, worst_high = 0.0;
  for (const auto& [name, sum] : error_square) {
    const double ratio = std::sqrt(sum / variance[name]);
    worst_low = std::min(worst_low, ratio);
    worst_high = std::max(worst_high, ratio);
    std::printf("%-24s %.3f\n", name.c_str(), ratio);
    std::ostringstream row;
    row << name << "," << std::sqrt(sum / std::max(runs, 1)) << ","
        << std::sqrt(variance[name] / std::max(runs, 1)) << "," << ratio << "\n";
    parameter_csv += row.str();
  }
  if (arguments.depth_scale) {
    // The bias test of the depth scale: mean estimate against the truth, in
    // units of the standard error of the mean, RMS sigma / sqrt(runs).
    double sum = 0.0, sum_variance = 0.0;
    int count = 0;
    for (const StatisticsSeed& seed : seeds) {
      for (size_t p = 0; seed.ok && p < seed.errors.size(); ++p) {
        if (seed.errors[p].first != "camera.depth_scale") continue;
        sum += seed.errors[p].second;
        sum_variance += seed.sigmas[p].second * seed.sigmas[p].second;
        ++count;
      }
    }
    if (count > 0) {
      const double mean_error = sum / count, rms_sigma = std::sqrt(sum_variance / count);
      std::printf("camera.depth_scale: injected %.4g, mean estimate %.4g (mean error %.3g = %.2f "
                  "standard errors of the mean, RMS sigma %.3g, %d seeds)\n",
                  *arguments.depth_scale, *arguments.depth_scale + mean_error, mean_error,
                  mean_error / (rms_sigma / std::sqrt(double(count))), rms_sigma, count);
    }
  }
  std::printf("RMS error / RMS sigma over %zu parameters: %.3f .. %.3f; %.0f s wall, %.0f s CPU\n",
              error_square.size(), worst_low, worst_high,
              std::chrono::duration<double>(std::chrono::steady_clock::now() - bench_start).count(),
              ProcessCpuSeconds() - cpu_start);
  ThrowIfError(WriteFileAtomically(arguments.out + "/seeds.csv", csv), kExitFailure);
  ThrowIfError(WriteFileAtomically(arguments.out + "/parameters.csv", parameter_csv), kExitFailure);
  std::printf("wrote %s/seeds.csv, %s/parameters.csv\n", arguments.out.c_str(),
              arguments.out.c_str());
}

}  // namespace

void AddBenchScanStatisticsCommand(CLI::App& bench) {
  auto arguments = std::make_shared<StatisticsArguments>();
  CLI::App* command = bench.add_subcommand(
      "scan-statistics",
      "Statistics of the whole 3D pipeline over many seeds of the paper-3d cell: RMS error / RMS "
      "sigma per parameter, sigma0 / sigma_ref per seed");
  command->add_option("--seeds", arguments->seeds, "seeds 1..N")
      ->check(CLI::Range(1, 10000))
      ->capture_default_str();
  command->add_option("--noise-mm", arguments->noise_mm, "isotropic point noise, mm")
      ->check(kFinitePositiveNumber)
      ->capture_default_str();
  command->add_option("--poses", arguments->poses, "scans per run (default: the scenario's, 15)")
      ->check(CLI::Range(3, 200));
  command->add_option("--cloud-stride", arguments->cloud_stride,
                      "cast every n-th sensor row and column")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  command->add_option("--selection", arguments->selection,
                      "point selection: gaussian (k sigma, default) or paper (2 x median)")
      ->capture_default_str();
  command->add_option("--sigma-factor", arguments->sigma_factor, "k of the gaussian selection")
      ->check(kFinitePositiveNumber)
      ->capture_default_str();
  command->add_option("--edge-margin-mm", arguments->edge_margin_mm,
                      "edge margin of the face assignment, mm (default: from sigma and the "
                      "faces' angles for gaussian, 0 for paper)");
  command->add_option_function<double>(
      "--depth-scale", [arguments](double value) { arguments->depth_scale = value; },
      "inject this depth scale into the true sensor and estimate camera.depth_scale (the bias "
      "test of the interior parameter)");
  command->add_flag("--hide-precision", arguments->hide_precision,
                    "leave the sensor's precision out of the dataset (the plugin's default "
                    "0.1 mm stands): the noise must come from the data; sigma0 is judged "
                    "against --noise-mm");
  command->add_option("--jobs", arguments->jobs, "seeds run in parallel threads")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  command->add_option("--out", arguments->out, "output folder for seeds.csv, parameters.csv")
      ->capture_default_str();
  command->callback([arguments] { RunScanStatistics(*arguments); });
}

void AddBenchPaper3dCommand(CLI::App& bench) {
  auto arguments = std::make_shared<Bench3dArguments>();
  CLI::App* command = bench.add_subcommand(
      "paper-3d",
      "The paper's 3D experiments 1-4 (Section 7.3) on the paper-3d cell: noise 0-2 mm, error "
      "factor 0-4, fixed parameters at truth or nominal; with the matching time per scan");
  command->add_option("--repeats", arguments->repeats, "repeats per level (seeds 1..N)")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  command->add_option("--experiments", arguments->experiments, "comma-separated list of 1..4")
      ->capture_default_str();
  command->add_option("--out", arguments->out, "output folder for experiments.csv")
      ->capture_default_str();
  command->add_option("--evaluation-poses", arguments->evaluation_poses,
                      "evaluation poses per run")
      ->check(CLI::Range(1, 100))
      ->capture_default_str();
  command->add_option("--poses", arguments->poses,
                      "scans per run (default: the scenario's, 15); fewer for a quick run")
      ->check(CLI::Range(3, 200));
  command->add_option("--cloud-stride", arguments->cloud_stride,
                      "cast every n-th sensor row and column (default: the scenario's, 4)")
      ->check(CLI::Range(1, 64));
  command->callback([arguments] { RunBench3d(*arguments); });
}

}  // namespace robocal::cli
