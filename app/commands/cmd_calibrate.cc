// robocal calibrate DATASET -o result.json (docs/cli.md, docs/adjustment.md):
// the camera-guided robot calibration of paper Section 5.
//
//   1. load and validate the dataset (exit 2 on any error in it);
//   2. the calibration pipeline of libcal for the dataset's sensor kind
//      (run_calibration.h); for a camera (camera_calibration.h):
//      detection of image captures (an image without the target is reported
//      in one line and skipped), start values from the sensor plugin,
//      the estimated set (defaults, the dataset's calibration.fix/free, then
//      --fix/--free), initialisation, the Gauss-Markov adjustment and, for
//      circular marks detected in images, the circle-centre bias correction
//      (Section 5.6; off with --no-bias-correction);
//   3. a summary table and result.json (written atomically).
// For a 3D sensor the scan pipeline
// (scan_pipeline.h: reading, matching, preprocessing, Daniilidis
// initialisation, Gauss-Helmert; docs/scan-pipeline.md). A dataset of a sensor
// kind with a format of its own (sensor_kind_registry.h) goes to that kind's
// entry with the same job; --report then holds its figures.
// A degenerate pose set or a failed adjustment exits with 1 and the message;
// an adjustment that does not converge writes its result ("converged": false)
// and exits with 1. The output is checked before any work (CheckOutput).
#include <cmath>
#include <cstdio>
#include <functional>
#include <iostream>
#include <memory>
#include <set>

#include "cli_common.h"
#include "report_command.h"
#include "robocal/dataset.h"
#include "robocal/fingerprint.h"
#include "robocal/result_io.h"
#include "robocal/run_calibration.h"
#include "robocal/sensor_kind_registry.h"
#include "staged_folder.h"

namespace robocal::cli {
namespace {

struct CalibrateArguments {
  std::string dataset;
  std::string output;
  std::vector<std::string> fix;
  std::vector<std::string> free;
  int max_iterations = 100;
  double sigma_step_tolerance = 1e-3;
  bool no_bias_correction = false;
  bool correct_pre_extracted = false;
  bool no_outlier_rejection = false;
  double outlier_alpha = 0.001;
  double capture_alpha = 0.01;
  double sigma0_warning_alpha = 0.001;
  bool quiet = false;
  std::string report_dir;  // --report DIR: also write the report (docs/report.md)
  std::string point_selection = "gaussian";  // 3D: scan_point_selection.h
};

// Value in display units: m -> mm, rad -> deg, else SI.
std::pair<double, std::string> DisplayScale(const std::string& unit) {
  if (unit == "m") return {1e3, "mm"};
  if (unit == "rad") return {180.0 / M_PI, "deg"};
  if (unit == "m/px") return {1e6, "um/px"};
  return {1.0, unit};
}

void PrintSummary(const CalibrationResult& result, int num_captures) {
  std::printf("%-22s %16s %12s %-6s %12s %s\n", "parameter", "value", "std", "unit", "T",
              "significant");
  for (const ParameterEstimate& p : result.parameters) {
    if (!p.estimated) continue;
    const auto [scale, unit] = DisplayScale(p.unit);
    char T_text[32];
    if (std::isinf(p.T)) {
      std::snprintf(T_text, sizeof(T_text), "inf");
    } else {
      std::snprintf(T_text, sizeof(T_text), "%.4g", p.T);
    }
    std::printf("%-22s %16.6f %12.6f %-6s %12s %s\n", p.name.c_str(), p.value * scale,
                p.std * scale, unit.c_str(), T_text,
                p.highly_significant ? "yes (0.1 %)" : (p.significant ? "yes (1 %)" : "no"));
  }
  if (result.functional_model == "gauss_helmert") {
    std::printf("%d scans, %d points (conditions), %d unknowns, redundancy %d; sigma0 = %.4f mm, "
                "RMS distance = %.4f mm\n",
                num_captures, result.num_observations, result.num_unknowns, result.redundancy,
                result.sigma0 * 1e3, result.rms_distance_m * 1e3);
  } else {
    std::printf("%d images, %d observations, %d unknowns, redundancy %d; sigma0 = %.4f px, "
                "RMS = %.4f px\n",
                num_captures, result.num_observations, result.num_unknowns, result.redundancy,
                result.sigma0, result.rms_px);
  }
  std::printf(
      "%d iterations, %s (%s); F(0.99;1,r) = %.3f, F(0.999;1,r) = %.3f; "
      "lambda_min/lambda_max = %.2g\n"
      "time: jacobian %.3f s, solve %.3f s, covariance %.3f s, total %.3f s\n",
      result.iterations, result.converged ? "converged" : "NOT converged",
      result.linear_solver.c_str(), result.F_threshold_alpha_01, result.F_threshold_alpha_001,
      result.smallest_relative_eigenvalue, result.timings.jacobian_s, result.timings.solve_s, result.timings.covariance_s,
      result.timings.total_s);
}

// What the scan pipeline did before the adjustment: scans without the
// object, the matching summary.
void PrintMatching(const ScanCalibrationRun& run) {
  double match_seconds = 0.0;
  for (const ScanCaptureReport& capture : run.captures) {
    match_seconds += capture.match_seconds;
    if (!capture.used) {
      std::cout << capture.cloud_file << ": object not found ("
                << (capture.message.empty() ? "no match" : capture.message) << "), left out\n";
    }
  }
  std::cout << "matching: object found in " << run.captures.size() - run.NumLeftOut() << " of "
            << run.captures.size() << " scans, ";
  int points = 0;
  for (const ScanObservations& scan : run.input.scans) points += static_cast<int>(scan.points_s.size());
  std::cout << points << " points after preprocessing, " << match_seconds << " s\n";
}

// What the camera pipeline did before the adjustment: the detection summary.
void PrintDetection(const CameraCalibrationRun& run) {
  if (run.detection.images == 0) return;
  for (const std::string& line : run.detection.skipped) std::cout << line << ", skipped\n";
  std::cout << "detection: target found in " << run.detection.detected << " of "
            << run.detection.images << " images, " << run.detection.points << " points\n";
}

CalibrationJob JobOf(const CalibrateArguments& args, const std::string& fingerprint) {
  CalibrationJob job;
  job.fix = args.fix;
  job.free = args.free;
  job.adjustment.max_iterations = args.max_iterations;
  job.adjustment.sigma_step_tolerance = args.sigma_step_tolerance;
  job.dataset_fingerprint = fingerprint;
  job.camera.bias_correction = !args.no_bias_correction;
  job.camera.correct_pre_extracted = args.correct_pre_extracted;
  job.outlier_rejection.enabled = !args.no_outlier_rejection;
  job.outlier_rejection.alpha = args.outlier_alpha;
  job.outlier_rejection.capture_alpha = args.capture_alpha;
  job.outlier_rejection.sigma0_warning_alpha = args.sigma0_warning_alpha;
  ParseScanPointRule(args.point_selection, &job.scan.options.selection.rule);  // checked by CLI11
  return job;
}

// What every kind shares once its pipeline has run: the result written
// (atomically, -o - for standard output), the report, the convergence check.
void WriteCalibration(const CalibrationResult& result, const std::string& dataset_path,
                      const CalibrateArguments& args, const std::function<void()>& write_report) {
  // The writer of WriteCalibrationResult, with -o - for standard output.
  ThrowIfError(WriteFileAtomically(args.output, CalibrationResultJson(result, dataset_path)),
               kExitBadInput);
  const std::string written = IsStandardOutput(args.output) ? "standard output" : args.output;
  if (!args.quiet) std::cout << "wrote " << written << "\n";
  if (!args.report_dir.empty()) write_report();
  if (!result.converged) {
    throw CommandError(kExitFailure, "calibrate: the adjustment did not converge in " +
                                         std::to_string(result.iterations) +
                                         " iterations; wrote " + written +
                                         " marked \"converged\": false");
  }
}

// A dataset of a kind with files of its own (robocal/sensor_kind_registry.h):
// the same job, the kind's summary and report files.
void RunKindCalibrate(const SensorKindEntry& kind, const CalibrateArguments& args) {
  const CalibrationJob job =
      JobOf(args, ValueOrThrow(FingerprintOfFiles({args.dataset}), kExitBadInput));
  PipelineStage stage = PipelineStage::kInput;
  StatusOr<KindCalibration> run = kind.calibrate(args.dataset, job, &stage);
  if (!run.ok()) throw CommandError(ExitCodeOfStage(stage), run.message());
  if (!args.quiet) {
    for (const std::string& line : run->lines) std::cout << line << "\n";
    for (const std::string& note : run->result.notes) std::cout << note << "\n";
  }
  WriteCalibration(run->result, args.dataset, args, [&] {
    WriteReport({args.output, args.report_dir, args.dataset, "", args.quiet, false});
  });
}

void RunCalibrate(const CalibrateArguments& args) {
  if (IsStandardOutput(args.output) && !args.report_dir.empty()) {
    throw CommandError(kExitBadInput,
                       "--report: expected -o to name a result file, which the report reads, got "
                       "-o - (standard output); write result.json to a file, or run robocal "
                       "report on it later");
  }
  CheckOutput(args.output, {args.dataset});
  if (!args.report_dir.empty()) CheckOutput(args.report_dir, {args.dataset}, OutputKind::kFolder);
  if (const SensorKindEntry* kind = FindSensorKindOfDataset(args.dataset)) {
    RunKindCalibrate(*kind, args);
    return;
  }
  Dataset dataset = ValueOrThrow(LoadDataset(args.dataset));
  CheckOutput(args.output, DatasetInputFiles(args.dataset, &dataset));
  const CalibrationJob job = JobOf(args, DatasetFingerprint(dataset));
  PipelineStage stage = PipelineStage::kInput;
  StatusOr<CalibrationRun> run = RunCalibration(&dataset, job, &stage);
  // Bad input (the dataset, its files, start values, names) exits with 2;
  // a calibration that fails on good input (degenerate poses, no
  // convergence to a usable solution) with 1.
  if (!run.ok()) throw CommandError(ExitCodeOfStage(stage), run.message());
  const CalibrationResult& result = run->Result();
  if (!args.quiet) {
    if (run->camera) PrintDetection(*run->camera);
    if (run->scan) PrintMatching(*run->scan);
    for (const std::string& note : run->InitializationNotes()) std::cout << note << "\n";
    for (const std::string& note : result.notes) std::cout << note << "\n";
    PrintSummary(result, run->NumAdjustedCaptures());
    if (run->camera && job.outlier_rejection.enabled) {
      std::cout << "gross errors: " << result.rejected_points.size() << " point(s), "
                << result.rejected_captures.size() << " capture(s) rejected\n";
    }
  }
  WriteCalibration(result, dataset.path, args, [&] {
    WriteReport({args.output, args.report_dir, dataset.path, "", args.quiet, false});
  });
}

}  // namespace

void AddCalibrateCommand(CLI::App& app) {
  auto args = std::make_shared<CalibrateArguments>();
  CLI::App* command = app.add_subcommand(
      "calibrate", "calibrate robot kinematics, hand-eye and world-base poses and the camera "
                   "from a dataset (Gauss-Markov adjustment, paper Section 5; point clouds of a 3D "
                   "sensor: surface matching and the Gauss-Helmert adjustment, Section 6)");
  command->add_option("dataset", args->dataset, "dataset file (docs/dataset-format.md)")
      ->required();
  command->add_option("-o,--output", args->output,
                      "result file to write (result.json; - for standard output)")
      ->required();
  command->add_option("--fix", args->fix,
                      "do not estimate this parameter, e.g. joint2.theta or camera.kappa "
                      "(repeatable)");
  command->add_option("--free", args->free,
                      "estimate this parameter, e.g. camera.sy (repeatable)");
  command->add_option("--max-iterations", args->max_iterations,
                      "iteration limit of the adjustment (3D: of each outer iteration)")
      ->check(kFinitePositiveNumber);
  command->add_option("--point-selection", args->point_selection,
                      "3D: the points of the adjustment: gaussian (points interior to their "
                      "face by an edge margin, spread over the faces, within 3 robust sigma "
                      "after the first outer iteration) or paper (twice the median distance, "
                      "Section 6.5); docs/scan-pipeline.md \"Point selection\"")
      ->check(CLI::IsMember({"gaussian", "paper"}))
      ->capture_default_str();
  command->add_option("--sigma-step-tolerance", args->sigma_step_tolerance,
                      "converged when every parameter's last update is below this fraction of "
                      "its standard deviation (docs/adjustment.md \"Convergence\"); 0: only "
                      "Ceres' own tolerances")
      ->check(CLI::Range(0.0, 0.5))
      ->capture_default_str();
  command->add_flag("--no-bias-correction", args->no_bias_correction,
                    "do not remove the perspective bias of circle centres (paper Section 5.6); "
                    "it is removed by default from the circular marks detected in images");
  command->add_flag("--correct-pre-extracted", args->correct_pre_extracted,
                    "also remove the circle-centre bias from the dataset's pre-extracted points "
                    "(raw ellipse centres, e.g. from another detector); simulated points are "
                    "projected centres already and must not be corrected");
  command->add_flag("--no-outlier-rejection", args->no_outlier_rejection,
                    "do not test the points for gross errors (data snooping, robust start; "
                    "docs/adjustment.md \"Gross errors\")");
  command->add_option("--outlier-alpha", args->outlier_alpha,
                      "family-wise level of the gross-error test over all points")
      ->check(CLI::Range(1e-12, 0.5))
      ->capture_default_str();
  command->add_option("--capture-alpha", args->capture_alpha,
                      "family-wise level of the capture-level test (a whole image shifted, "
                      "rotated or rescaled) over all captures, Holm")
      ->check(CLI::Range(1e-12, 0.5))
      ->capture_default_str();
  command->add_option("--sigma0-warning-alpha", args->sigma0_warning_alpha,
                      "warn when sigma0^2 / sigma^2 exceeds F(1 - alpha; r, inf), sigma the "
                      "stated point precision (1 px), r the redundancy")
      ->check(CLI::Range(1e-12, 0.5))
      ->capture_default_str();
  command->add_flag("--quiet", args->quiet, "print nothing but errors");
  command->add_option("--report", args->report_dir,
                      "also render the report (index.html, figures, report.json) into this "
                      "folder, as `robocal report` does (docs/report.md)");
  command->callback([args] { RunCalibrate(*args); });
}

}  // namespace robocal::cli
