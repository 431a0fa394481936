// robocal calibrate DATASET -o result.json (docs/cli.md, docs/adjustment.md):
// the camera-guided robot calibration of paper Section 5.
//
//   1. load and validate the dataset (exit 2 on any error in it);
//   2. create the sensor and, for image captures, the target through the
//      plugin registry and detect the control points (image_observations.h;
//      an image without the target is reported in one line and skipped);
//   3. start values (Section 5.4): nominal kinematics with zero offsets, the
//      dataset's camera start values, hand-eye and world-base poses from PnP
//      + the linear hand-eye method (initialization.h);
//   4. the Gauss-Markov adjustment (calibration.h) with the default estimated
//      set, changed by the dataset's calibration.fix/free and --fix/--free;
//      then, for circular marks detected in images, the circle-centre bias
//      correction rounds (Section 5.6; off with --no-bias-correction);
//   5. a summary table and result.json (written atomically).
// A degenerate pose set or a failed adjustment exits with 1 and the message.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <set>

#include "cli_common.h"
#include "robocal/calibration.h"
#include "robocal/dataset.h"
#include "robocal/image_observations.h"
#include "robocal/initialization.h"
#include "robocal/nominal_model.h"
#include "robocal/plugin_context.h"
#include "robocal/result_io.h"

namespace robocal::cli {
namespace {

struct CalibrateArguments {
  std::string dataset;
  std::string output;
  std::vector<std::string> fix;
  std::vector<std::string> free;
  int max_iterations = 100;
  bool no_bias_correction = false;
  bool correct_pre_extracted = false;
  bool quiet = false;
};

// Detects the control points of every image capture in place
// (image_observations.h); an image without the target is one line, and its
// capture is skipped. An unreadable image file exits with 2. Returns the
// labels of the captures whose points were detected.
std::set<std::string> DetectImagePoints(Dataset* dataset, bool quiet) {
  if (!dataset->HasUndetectedImages()) return {};
  const std::unique_ptr<PointTarget> target =
      ValueOrThrow(CreateDatasetTarget(*dataset), kExitBadInput);
  const ImageDetectionSummary summary =
      ValueOrThrow(DetectImageCaptures(*target, dataset), kExitBadInput);
  if (!quiet) {
    for (const std::string& line : summary.skipped) std::cout << line << ", skipped\n";
    std::cout << "detection: target found in " << summary.detected << " of " << summary.images
              << " images, " << summary.points << " points\n";
  }
  return {summary.detected_captures.begin(), summary.detected_captures.end()};
}

// Start values of the camera that the dataset must give (a zero focal length
// or pixel size would make every ray undefined); the principal point
// defaults to the image centre (Section 5.4).
void CompleteCameraStart(const Dataset& dataset, const ProjectiveSensor& sensor, SystemState* start) {
  for (size_t k = 0; k < start->intrinsic_names.size(); ++k) {
    const std::string& name = start->intrinsic_names[k];
    if (dataset.sensor.start.count(name) != 0) continue;
    if (name == "cx" && sensor.ImageWidth() > 0) {
      start->intrinsics[k] = 0.5 * sensor.ImageWidth();
    } else if (name == "cy" && sensor.ImageHeight() > 0) {
      start->intrinsics[k] = 0.5 * sensor.ImageHeight();
    } else if (name == "c" || name == "sx" || name == "sy") {
      throw CommandError(kExitBadInput, dataset.path + ": sensor.start." + name +
                                            ": expected a start value (from the data sheet)");
    }
  }
}

// Default set, then the dataset's fix/free, then the command line's.
std::vector<std::string> EstimatedNames(const Dataset& dataset, const ProjectiveSensor& sensor,
                                        const SystemState& start, const CalibrateArguments& args) {
  const std::vector<std::string> defaults =
      DefaultEstimatedNames(start, sensor, /*with_offsets=*/!dataset.HandEyeOnly());
  std::vector<std::string> order;
  std::set<std::string> estimated(defaults.begin(), defaults.end());
  auto apply = [&](const std::vector<std::string>& names, bool free, const std::string& where) {
    SystemState probe = start;
    for (const std::string& name : names) {
      if (FindNamedValue(name, &probe) == nullptr) {
        throw CommandError(kExitBadInput, where + ": unknown parameter \"" + name +
                                              "\" (expected joint<i>.theta|d|a|alpha|beta, "
                                              "hand_eye.<tx..gamma>, world_base[<l>].<tx..gamma> "
                                              "or camera.<name>)");
      }
      if (free) {
        estimated.insert(name);
      } else {
        estimated.erase(name);
      }
    }
  };
  apply(dataset.options.fix, false, dataset.path + ": calibration.fix");
  apply(dataset.options.free, true, dataset.path + ": calibration.free");
  apply(args.fix, false, "--fix");
  apply(args.free, true, "--free");
  // Canonical order (FlattenState) for a stable result.json.
  for (const NamedValue& value : FlattenState(start)) {
    if (estimated.count(value.name) != 0) order.push_back(value.name);
  }
  return order;
}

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
  std::printf(
      "%d images, %d observations, %d unknowns, redundancy %d; sigma0 = %.4f px, RMS = %.4f px\n"
      "%d iterations, %s (%s); F(0.99;1,r) = %.3f, F(0.999;1,r) = %.3f; "
      "lambda_min/lambda_max = %.2g\n"
      "time: jacobian %.3f s, solve %.3f s, covariance %.3f s, total %.3f s\n",
      num_captures, result.num_observations, result.num_unknowns, result.redundancy, result.sigma0,
      result.rms_px, result.iterations, result.converged ? "converged" : "NOT converged",
      result.linear_solver.c_str(), result.F_threshold_alpha_01, result.F_threshold_alpha_001,
      result.smallest_relative_eigenvalue, result.timings.jacobian_s, result.timings.solve_s, result.timings.covariance_s,
      result.timings.total_s);
}

void RunCalibrate(const CalibrateArguments& args) {
  Dataset dataset = ValueOrThrow(LoadDataset(args.dataset));
  std::unique_ptr<SensorModel> any_sensor = ValueOrThrow(DatasetSensor(dataset));
  const std::unique_ptr<ProjectiveSensor> sensor = TakeProjective(&any_sensor);
  if (!sensor) {
    throw CommandError(kExitNotImplemented,
                       "calibrate: sensor \"" + any_sensor->Name() +
                           "\" is a 3D sensor; the Gauss-Helmert adjustment (paper Section 6) "
                           "is not implemented yet");
  }
  for (const Station& station : dataset.stations) {
    for (const Capture& capture : station.captures) {
      if (capture.source == ObservationSource::kCloud) {
        throw CommandError(kExitNotImplemented,
                           "calibrate: point-cloud captures (paper Section 6) are not "
                           "implemented yet");
      }
    }
  }
  const std::set<std::string> detected = DetectImagePoints(&dataset, args.quiet);

  CalibrationProblemInput input;
  input.sensor = sensor.get();
  input.control_points = ValueOrThrow(DatasetControlPoints(dataset));
  input.captures = CapturesFromDataset(dataset);
  if (input.captures.empty()) {
    throw CommandError(kExitFailure, args.dataset + ": no capture has observed points");
  }
  input.start = StateLayoutFor(dataset, *sensor);
  CompleteCameraStart(dataset, *sensor, &input.start);
  input.estimated = EstimatedNames(dataset, *sensor, input.start, args);

  const InitializationResult initialization =
      ValueOrThrow(InitializePoses(input), kExitFailure);
  if (!args.quiet) {
    for (const std::string& note : initialization.notes) std::cout << note << "\n";
  }
  input.start = initialization.state;

  CalibrationOptions options;
  options.max_iterations = args.max_iterations;
  // Circle-centre bias (Section 5.6): the points detected here are raw
  // ellipse centres and are corrected unless switched off; pre-extracted
  // points only with --correct-pre-extracted (a simulated dataset holds
  // projected circle centres already).
  BiasCorrectionOptions bias_options;
  bool any_corrected = false;
  for (const CaptureObservations& capture : input.captures) {
    const bool correct = detected.count(capture.label) != 0 || args.correct_pre_extracted;
    bias_options.correct_capture.push_back(correct);
    any_corrected |= correct;
  }
  CalibrationResult result;
  if (!args.no_bias_correction && any_corrected && HasCircularMarks(input.control_points)) {
    const BiasCorrectedCalibration corrected = ValueOrThrow(
        CalibrateWithCircleBiasCorrection(input, options, bias_options), kExitFailure);
    result = corrected.result;  // its notes end with the correction summary
  } else {
    result = ValueOrThrow(Calibrate(input, options), kExitFailure);
  }
  if (!args.quiet) {
    for (const std::string& note : result.notes) std::cout << note << "\n";
    PrintSummary(result, static_cast<int>(input.captures.size()));
  }
  ThrowIfError(WriteCalibrationResult(result, dataset.path, args.output), kExitBadInput);
  if (!args.quiet) std::cout << "wrote " << args.output << "\n";
}

}  // namespace

void AddCalibrateCommand(CLI::App& app) {
  auto args = std::make_shared<CalibrateArguments>();
  CLI::App* command = app.add_subcommand(
      "calibrate", "calibrate robot kinematics, hand-eye and world-base poses and the camera "
                   "from a dataset (Gauss-Markov adjustment, paper Section 5)");
  command->add_option("dataset", args->dataset, "dataset file (docs/dataset-format.md)")
      ->required();
  command->add_option("-o,--output", args->output, "result file to write (result.json)")
      ->required();
  command->add_option("--fix", args->fix,
                      "do not estimate this parameter, e.g. joint2.theta or camera.kappa "
                      "(repeatable)");
  command->add_option("--free", args->free,
                      "estimate this parameter, e.g. camera.sy (repeatable)");
  command->add_option("--max-iterations", args->max_iterations,
                      "iteration limit of the adjustment")
      ->check(CLI::PositiveNumber);
  command->add_flag("--no-bias-correction", args->no_bias_correction,
                    "do not remove the perspective bias of circle centres (paper Section 5.6); "
                    "it is removed by default from the circular marks detected in images");
  command->add_flag("--correct-pre-extracted", args->correct_pre_extracted,
                    "also remove the circle-centre bias from the dataset's pre-extracted points "
                    "(raw ellipse centres, e.g. from another detector); simulated points are "
                    "projected centres already and must not be corrected");
  command->add_flag("--quiet", args->quiet, "print nothing but errors");
  command->callback([args] { RunCalibrate(*args); });
}

}  // namespace robocal::cli
