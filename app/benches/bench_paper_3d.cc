// robocal bench paper-3d (docs/evaluation.md "Benchmark"): the paper's 3D
// experiments 1-4 (Section 7.3) on the built-in 3D cell (share/scenarios/
// paper_3d.json): simulate -> the scan pipeline (matching, preprocessing,
// initialisation, Gauss-Helmert; scan_pipeline.h) -> evaluation of the
// nominal and the calibrated model (E_RMS eq. 42, E_T, E_R; evaluate_scans).
// The table and CSV are those of paper-camera (paper_bench_table.h) in mm,
// plus the matching time per scan.
#include <cstdio>
#include <iostream>
#include <sstream>

#include "bench_commands.h"
#include "cli_common.h"
#include "paper_bench_table.h"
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
  if (!simulation.ok()) { *message = simulation.message(); return false; }
  std::vector<std::vector<Eigen::Vector3d>> clouds;
  for (const SimulatedCapture& capture : simulation->captures) clouds.push_back(capture.cloud_s);

  ScanCalibrationJob job;
  job.clouds_s = &clouds;
  StatusOr<ScanCalibrationRun> run = RunScanCalibration(simulation->dataset, job);
  if (!run.ok()) { *message = run.message(); return false; }
  StatusOr<CalibrationResult> nominal = CalibrateNominalScanModel(*run, job);
  if (!nominal.ok()) { *message = nominal.message(); return false; }

  SimulatedScanEvaluationOptions evaluation;
  evaluation.evaluation.poses = arguments.evaluation_poses;
  evaluation.evaluation.distance = scenario.evaluation_distance;
  evaluation.evaluation.seed = seed;
  const SystemState& truth = simulation->truth;
  StatusOr<SimulatedScanEvaluation> scored = EvaluateSimulatedScanCell(
      truth, {{"nominal", nominal->state}, {"calibrated", run->result.state}}, *run->sensor,
      *run->target, evaluation);
  if (!scored.ok()) { *message = scored.message(); return false; }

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
  const std::string csv = RunBenchLevels(
      title, levels, arguments.repeats, units,
      [&](const BenchLevel& level, std::uint64_t seed, BenchLevelResult* sums, std::string* message) {
        return RunOnce3d(scenario, level, seed, arguments, sums, message);
      });
  ThrowIfError(WriteFileAtomically(arguments.out + "/experiments.csv", csv), kExitFailure);
  std::printf("wrote %s/experiments.csv\n", arguments.out.c_str());
}

}  // namespace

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
