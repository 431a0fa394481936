// robocal bench paper-3d-real (docs/evaluation.md "The real 3D cell,
// replicated"): the paper's real 3D experiment (Section 7.4, Tables 3 and 4)
// replayed on its replica, share/scenarios/paper_3d_real.json: a UR3e whose
// true joint offsets are the ones the paper estimated for its robot, 2 x 15
// scans at 0.13 mm noise. Per seed: simulate -> the scan pipeline -> the
// nominal model (hand-eye and world-base poses with the offsets at 0) and
// the calibrated one, both scored with E_RMS (eq. 42), E_T, E_R on
// evaluation scans without noise (the models alone) and with the sensor's
// noise (as a real evaluation scan is). The paper's figures are printed
// beside the mean, and the E_RMS reduction per seed.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <thread>

#include "bench_commands.h"
#include "cli_common.h"
#include "robocal/file_io.h"
#include "robocal/plugin_context.h"
#include "robocal/scan_pipeline.h"
#include "robocal/share_files.h"
#include "robocal/simulated_scan_evaluation.h"
#include "robocal/simulator.h"

namespace robocal::cli {
namespace {

// Paper Section 7.4, Table 4 (3D sensor, real UR3e): nominal -> calibrated.
constexpr double kPaperNominalERmsMm = 1.90, kPaperCalibratedERmsMm = 0.28;
constexpr double kPaperNominalETMm = 1.82, kPaperCalibratedETMm = 0.45;
constexpr double kPaperNominalERDeg = 0.21, kPaperCalibratedERDeg = 0.06;
constexpr double kPaperSigma0Mm = 0.1297;

struct ReplicaArguments {
  int repeats = 10;
  int evaluation_poses = 10;
  int jobs = 1;
  std::string scenario = "paper_3d_real";
  std::string out = "bench-paper-3d-real";
};

// E_RMS (mm), E_T (mm), E_R (deg) of one model on one set of evaluation scans.
struct Metrics {
  double E_RMS_mm = 0.0, E_T_mm = 0.0, E_R_deg = 0.0;
};

Metrics MetricsOf(const ScanModelEvaluation& model) {
  return {model.mean_E_RMS_m * 1e3, model.mean_E_T_m * 1e3, model.mean_E_R_rad * 180.0 / M_PI};
}

struct ReplicaSeed {
  bool ok = false;
  std::string message;
  int scans = 0;
  double sigma0_mm = 0.0;
  // [0] noise-free evaluation scans, [1] with the sensor's noise.
  Metrics nominal[2], calibrated[2];
  double seconds = 0.0;
};

double ReductionPercent(double nominal, double calibrated) {
  return nominal > 0.0 ? 100.0 * (1.0 - calibrated / nominal) : 0.0;
}

ReplicaSeed RunReplicaSeed(const Scenario& scenario, const ReplicaArguments& arguments,
                           int seed) {
  ReplicaSeed out;
  const auto start = std::chrono::steady_clock::now();
  SimulationOptions options;
  options.seed = static_cast<std::uint64_t>(seed);
  StatusOr<Simulation> simulation = Simulate(scenario, options);
  if (!simulation.ok()) {
    out.message = "simulation: " + simulation.message();
    return out;
  }
  std::vector<std::vector<Eigen::Vector3d>> clouds;
  for (const SimulatedCapture& capture : simulation->captures) clouds.push_back(capture.cloud_s);
  ScanCalibrationJob job;
  job.clouds_s = &clouds;
  if (arguments.jobs > 1) job.options.adjustment.num_threads = 1;
  StatusOr<ScanCalibrationRun> run = RunScanCalibration(simulation->dataset, job);
  if (!run.ok()) {
    out.message = "calibration: " + run.message();
    return out;
  }
  StatusOr<CalibrationResult> nominal = CalibrateNominalScanModel(*run, job);
  if (!nominal.ok()) {
    out.message = "nominal model: " + nominal.message();
    return out;
  }
  for (int noisy = 0; noisy < 2; ++noisy) {
    SimulatedScanEvaluationOptions evaluation;
    evaluation.evaluation.poses = arguments.evaluation_poses;
    evaluation.evaluation.distance = scenario.evaluation_distance;
    evaluation.evaluation.seed = static_cast<std::uint64_t>(seed);
    evaluation.add_noise = noisy == 1;
    StatusOr<SimulatedScanEvaluation> scored = EvaluateSimulatedScanCell(
        simulation->truth, {{"nominal", nominal->state}, {"calibrated", run->result.state}},
        *run->sensor, *run->target, evaluation);
    if (!scored.ok()) {
      out.message = "evaluation: " + scored.message();
      return out;
    }
    out.nominal[noisy] = MetricsOf(scored->models[0]);
    out.calibrated[noisy] = MetricsOf(scored->models[1]);
  }
  out.scans = static_cast<int>(run->input.scans.size());
  out.sigma0_mm = run->result.sigma0 * 1e3;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  out.ok = true;
  return out;
}

void PrintRow(const char* label, const Metrics& nominal, const Metrics& calibrated) {
  std::printf("  %-26s %7.3f %7.3f %7.3f | %7.3f %7.3f %7.3f | %6.1f %%\n", label,
              nominal.E_RMS_mm, nominal.E_T_mm, nominal.E_R_deg, calibrated.E_RMS_mm,
              calibrated.E_T_mm, calibrated.E_R_deg,
              ReductionPercent(nominal.E_RMS_mm, calibrated.E_RMS_mm));
}

void RunReplicaBench(const ReplicaArguments& arguments) {
  const Scenario scenario = ValueOrThrow(LoadScenario(ScenarioFileName(arguments.scenario)), kExitBadInput);
  if (!scenario.surface_target) {
    throw CommandError(kExitBadInput, "bench paper-3d-real: --scenario " + arguments.scenario +
                                          ": expected a 3D scenario (a surface target)");
  }
  CheckOutput(arguments.out, {}, OutputKind::kFolder);
  ThrowIfError(EnsureDirectory(arguments.out));
  std::printf("the paper's real 3D cell, replicated (%s): %d seeds, %zu placements x %d scans, "
              "%.2f mm noise, evaluation: %d poses at d = %.2f m, %d job(s)\n",
              scenario.name.c_str(), arguments.repeats, scenario.stations.size(),
              scenario.poses.per_station, scenario.noise_m * 1e3, arguments.evaluation_poses,
              scenario.evaluation_distance, arguments.jobs);
  const auto bench_start = std::chrono::steady_clock::now();
  std::vector<ReplicaSeed> seeds(static_cast<size_t>(arguments.repeats));
  std::atomic<int> next{0};
  const auto work = [&] {
    for (int i = next++; i < arguments.repeats; i = next++) {
      seeds[static_cast<size_t>(i)] = RunReplicaSeed(scenario, arguments, i + 1);
    }
  };
  std::vector<std::thread> threads;
  for (int t = 1; t < arguments.jobs; ++t) threads.emplace_back(work);
  work();
  for (std::thread& thread : threads) thread.join();

  std::printf("  %-26s %-23s | %-23s | E_RMS\n", "", "nominal", "calibrated");
  std::printf("  %-26s %7s %7s %7s | %7s %7s %7s | reduction\n", "evaluation scans, seed",
              "E_RMS", "E_T", "E_R", "E_RMS", "E_T", "E_R");
  std::printf("  %-26s %7s %7s %7s | %7s %7s %7s |\n", "", "[mm]", "[mm]", "[deg]", "[mm]",
              "[mm]", "[deg]");
  std::string csv =
      "seed,scans,sigma0_mm,evaluation_noise,nominal_E_RMS_mm,nominal_E_T_mm,nominal_E_R_deg,"
      "calibrated_E_RMS_mm,calibrated_E_T_mm,calibrated_E_R_deg,E_RMS_reduction_percent,seconds\n";
  Metrics sum_nominal[2], sum_calibrated[2];
  double lowest_reduction[2] = {100.0, 100.0}, sum_sigma0 = 0.0;
  int runs = 0, failed = 0;
  for (size_t i = 0; i < seeds.size(); ++i) {
    const ReplicaSeed& seed = seeds[i];
    if (!seed.ok) {
      ++failed;
      std::fprintf(stderr, "  seed %zu failed: %s\n", i + 1, seed.message.c_str());
      continue;
    }
    ++runs;
    sum_sigma0 += seed.sigma0_mm;
    for (int noisy = 0; noisy < 2; ++noisy) {
      const Metrics& n = seed.nominal[noisy];
      const Metrics& c = seed.calibrated[noisy];
      const std::string label =
          std::string(noisy ? "with noise" : "noise-free") + ", seed " + std::to_string(i + 1);
      PrintRow(label.c_str(), n, c);
      const double reduction = ReductionPercent(n.E_RMS_mm, c.E_RMS_mm);
      lowest_reduction[noisy] = std::min(lowest_reduction[noisy], reduction);
      sum_nominal[noisy].E_RMS_mm += n.E_RMS_mm;
      sum_nominal[noisy].E_T_mm += n.E_T_mm;
      sum_nominal[noisy].E_R_deg += n.E_R_deg;
      sum_calibrated[noisy].E_RMS_mm += c.E_RMS_mm;
      sum_calibrated[noisy].E_T_mm += c.E_T_mm;
      sum_calibrated[noisy].E_R_deg += c.E_R_deg;
      std::ostringstream row;
      row << i + 1 << "," << seed.scans << "," << seed.sigma0_mm << ","
          << (noisy ? "sensor" : "none") << "," << n.E_RMS_mm << "," << n.E_T_mm << ","
          << n.E_R_deg << "," << c.E_RMS_mm << "," << c.E_T_mm << "," << c.E_R_deg << ","
          << reduction << "," << seed.seconds << "\n";
      csv += row.str();
    }
  }
  if (runs == 0) {
    throw CommandError(kExitFailure, "bench paper-3d-real: every one of the " +
                                         std::to_string(failed) + " seeds failed (see above)");
  }
  std::printf("  %s\n", std::string(96, '-').c_str());
  for (int noisy = 0; noisy < 2; ++noisy) {
    Metrics n = sum_nominal[noisy], c = sum_calibrated[noisy];
    for (Metrics* m : {&n, &c}) {
      m->E_RMS_mm /= runs;
      m->E_T_mm /= runs;
      m->E_R_deg /= runs;
    }
    PrintRow(noisy ? "mean, with noise" : "mean, noise-free", n, c);
  }
  PrintRow("paper, real UR3e (Table 4)",
           {kPaperNominalERmsMm, kPaperNominalETMm, kPaperNominalERDeg},
           {kPaperCalibratedERmsMm, kPaperCalibratedETMm, kPaperCalibratedERDeg});
  std::printf("runs %d, failed %d; mean sigma0 %.4f mm (paper %.4f mm); smallest E_RMS reduction "
              "of a seed: %.1f %% noise-free, %.1f %% with noise; %.0f s\n",
              runs, failed, sum_sigma0 / runs, kPaperSigma0Mm, lowest_reduction[0],
              lowest_reduction[1],
              std::chrono::duration<double>(std::chrono::steady_clock::now() - bench_start).count());
  ThrowIfError(WriteFileAtomically(arguments.out + "/replica.csv", csv), kExitFailure);
  std::printf("wrote %s/replica.csv\n", arguments.out.c_str());
}

}  // namespace

void AddBenchPaper3dRealCommand(CLI::App& bench) {
  auto arguments = std::make_shared<ReplicaArguments>();
  CLI::App* command = bench.add_subcommand(
      "paper-3d-real",
      "The paper's real 3D experiment (Section 7.4) on its replica paper-3d-real (the UR3e of "
      "Table 3, 2 x 15 scans, 0.13 mm): nominal vs calibrated E_RMS, E_T, E_R beside the paper's");
  command->add_option("--repeats", arguments->repeats, "seeds 1..N")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  command->add_option("--evaluation-poses", arguments->evaluation_poses,
                      "evaluation poses per seed")
      ->check(CLI::Range(1, 100))
      ->capture_default_str();
  command->add_option("--scenario", arguments->scenario,
                      "a 3D scenario (name under share/scenarios/ or file)")
      ->capture_default_str();
  command->add_option("--jobs", arguments->jobs, "seeds run in parallel threads")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  command->add_option("--out", arguments->out, "output folder for replica.csv")
      ->capture_default_str();
  command->callback([arguments] { RunReplicaBench(*arguments); });
}

}  // namespace robocal::cli
