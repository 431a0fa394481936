// robocal discover DATASET -o DIR (docs/discovery.md, docs/cli.md): model-gap
// discovery on a camera dataset (a 3D-scan dataset: scan_discovery.h; a
// dataset of a kind with files of its own: that kind's entry,
// sensor_kind_registry.h).
//
//   1. load the dataset (exit 2 on any error), detect image captures;
//   2. the held-out split, before any fit (by capture, stratified by
//      station, seeded: --holdout, --seed);
//   3. the baseline: the camera-calibration pipeline on the fit captures;
//   4. the discovery loop (libcal discovery.h): score tests of the
//      candidate-effect library, Holm, add the winner, refit, held-out RMS;
//   5. the figures (app/report/discovery_figures.h) into DIR, then
//      DIR/discovery.json (listing them) and DIR/result.json (the extended
//      model, which evaluate and report read), written atomically once computed.
// Progress lines go to stderr.
#include <cstdio>
#include <map>
#include <iostream>
#include <memory>
#include <set>

#include "cli_common.h"
#include "staged_folder.h"
#include "discovery_figures.h"
#include "robocal/camera_calibration.h"
#include "robocal/dataset.h"
#include "robocal/dataset_discovery.h"
#include "robocal/discovery.h"
#include "robocal/discovery_io.h"
#include "robocal/effect_library.h"
#include "robocal/fingerprint.h"
#include "robocal/holdout_split.h"
#include "robocal/image_observations.h"
#include "robocal/nominal_model.h"
#include "robocal/plugin_context.h"
#include "robocal/residual_diagnostics.h"
#include "robocal/result_io.h"
#include "robocal/run_calibration.h"
#include "robocal/scan_discovery.h"
#include "robocal/sensor_kind_registry.h"

namespace robocal::cli {
namespace {

struct DiscoverArguments {
  std::string dataset;
  std::string output;
  double holdout = 0.3;
  std::uint64_t seed = 1;
  int folds = 0;
  int decision_folds = -1;  // -1: the default of the dataset kind
  double alpha = 0.01;
  double min_separability = 1e-3;
  int max_iterations = 6;
  bool no_fix_proposals = false;
  std::vector<std::string> fix;
  std::vector<std::string> free;
  bool quiet = false;
};

// Residual rows for the figures: `residuals` on `captures`, with the observed positions.
std::vector<report::ResidualRow> RowsOf(const std::vector<ObservationResidual>& residuals,
                                        const std::vector<CaptureObservations>& captures) {
  std::map<std::pair<int, int>, Eigen::Vector2d> observed;
  for (size_t j = 0; j < captures.size(); ++j) {
    for (const ImagePoint& point : captures[j].points) observed[{static_cast<int>(j), point.id}] = point.p_i;
  }
  std::vector<report::ResidualRow> rows;
  for (const ObservationResidual& r : residuals) {
    report::ResidualRow row;
    row.capture = r.capture;
    row.station = r.station;
    row.point_id = r.point_id;
    row.v_px = Eigen::Vector2d(r.dx_px, r.dy_px);
    const auto at = observed.find({r.capture, r.point_id});
    if (at != observed.end()) row.p_px = at->second;
    rows.push_back(row);
  }
  return rows;
}

// "held-out RMS a -> b unit", or that there is none: with --holdout 0 no
// capture is held out, and 0 would read as a measurement.
std::string HoldoutLine(const HoldoutOptions& holdout, double before, double after,
                        const char* unit) {
  if (!holdout.HoldsOut()) return "held-out RMS: none (--holdout 0 holds no capture out)";
  char line[128];
  std::snprintf(line, sizeof(line), "held-out RMS %.4f -> %.4f %s", before, after, unit);
  return line;
}

// A scan dataset (docs/discovery.md "Scan datasets"): the score test of the
// fixed parameters of the Gauss-Helmert model (sensor.depth_scale, ...).
void RunScanDiscover(const DiscoverArguments& args, const Dataset& dataset,
                     const HoldoutOptions& holdout, const std::string& discovery_path,
                     const std::string& result_path, StagedFolder* staged) {
  if (args.folds > 1) {
    throw CommandError(kExitBadInput, "discover --folds: not available for scan datasets yet");
  }
  ScanDiscoveryOptions options;
  if (args.decision_folds >= 0) options.decision_folds = args.decision_folds;
  options.alpha = args.alpha;
  options.min_separability = args.min_separability;
  options.max_iterations = args.max_iterations;
  ScanCalibrationJob job;
  job.fix = args.fix;
  job.free = args.free;
  const auto say = [&](const std::string& line) {
    if (!args.quiet) std::cerr << line << std::endl;
  };
  PipelineStage stage = PipelineStage::kInput;
  StatusOr<ScanDatasetDiscovery> run =
      DiscoverOnScanDataset(dataset, holdout, options, job, say, &stage);
  if (!run.ok()) {
    throw CommandError(stage == PipelineStage::kInput ? kExitBadInput : kExitFailure,
                       "discover: " + run.message());
  }
  run->report.final_result.dataset_fingerprint = DatasetFingerprint(dataset);
  const DiscoveryReport& report = run->report;
  ThrowIfError(WriteFileAtomically(staged->path() + "/discovery.json",
                                   ScanDiscoveryJson(*run, dataset.path, holdout, options)));
  ThrowIfError(WriteCalibrationResult(report.final_result, dataset.path,
                                      staged->path() + "/result.json"));
  ThrowIfError(staged->Commit(), kExitFailure);
  if (!args.quiet) {
    std::string named;
    for (const std::string& name : report.named) named += (named.empty() ? "" : ", ") + name;
    std::printf("named: %s\n", named.empty() ? "none" : named.c_str());
    for (const auto& [name, reason] : report.dropped) std::printf("dropped: %s (%s)\n", name.c_str(), reason.c_str());
    std::printf("%s; stop: %s\nwrote %s and %s\n",
                HoldoutLine(holdout, report.rms_holdout_baseline * 1e3,
                            report.rms_holdout_final * 1e3, "mm").c_str(),
                report.stop_reason.c_str(), discovery_path.c_str(), result_path.c_str());
  }
}

// A dataset of a sensor kind with files of its own
// (robocal/sensor_kind_registry.h): the same options and outputs, discovery.json and the
// extended model's result.json, written as a whole.
void RunKindDiscover(const SensorKindEntry& kind, const DiscoverArguments& args,
                     const std::string& discovery_path, const std::string& result_path) {
  for (const std::string& output : {discovery_path, result_path}) CheckOutput(output, {args.dataset});
  if (!args.fix.empty() || !args.free.empty()) {
    throw CommandError(kExitBadInput, "discover --fix/--free: " + args.dataset + " is a " +
                                          kind.name + " dataset; its baseline is the default "
                                          "estimated set");
  }
  KindDiscoverRequest request;
  request.dataset = args.dataset;
  request.holdout = args.holdout;
  request.seed = args.seed;
  request.folds = args.folds;
  request.decision_folds = args.decision_folds;
  request.alpha = args.alpha;
  request.min_separability = args.min_separability;
  request.max_iterations = args.max_iterations;
  request.propose_fixing = !args.no_fix_proposals;
  request.progress = [&](const std::string& line) {
    if (!args.quiet) std::cerr << line << std::endl;
  };
  PipelineStage stage = PipelineStage::kInput;
  StatusOr<KindDiscovery> run = kind.discover(request, &stage);
  if (!run.ok()) throw CommandError(ExitCodeOfStage(stage), "discover: " + run.message());
  run->final_result.dataset_fingerprint =
      ValueOrThrow(FingerprintOfFiles({args.dataset}), kExitBadInput);
  StagedFolder staged(args.output);  // written as a whole (staged_folder.h)
  ThrowIfError(WriteStagedFiles(staged, {{"discovery.json", run->discovery_json}}), kExitFailure);
  ThrowIfError(WriteCalibrationResult(run->final_result, args.dataset, staged.path() + "/result.json"),
               kExitFailure);
  ThrowIfError(staged.Commit(), kExitFailure);
  if (args.quiet) return;
  for (const std::string& line : run->lines) std::cout << line << "\n";
  std::cout << "wrote " << discovery_path << " and " << result_path << "\n";
}

void RunDiscover(const DiscoverArguments& args) {
  const std::string discovery_path = args.output + "/discovery.json";
  const std::string result_path = args.output + "/result.json";
  CheckOutput(args.output, {args.dataset}, OutputKind::kFolder);
  HoldoutOptions holdout{args.holdout, args.seed, args.folds};
  DiscoveryOptions options;
  if (args.decision_folds >= 0) options.decision_folds = args.decision_folds;
  options.alpha = args.alpha;
  options.min_separability = args.min_separability;
  options.max_iterations = args.max_iterations;
  options.propose_fixing = !args.no_fix_proposals;
  std::string error;
  if (!holdout.IsValid(&error) || !options.IsValid(&error)) {
    throw CommandError(kExitBadInput, "discover: " + error);
  }
  if (const SensorKindEntry* kind = FindSensorKindOfDataset(args.dataset)) {
    RunKindDiscover(*kind, args, discovery_path, result_path);
    return;
  }
  Dataset dataset = ValueOrThrow(LoadDataset(args.dataset));
  int num_captures = 0;
  for (const Station& station : dataset.stations) num_captures += static_cast<int>(station.captures.size());
  if (!holdout.FitsCaptures(num_captures, &error)) {
    throw CommandError(kExitBadInput, "discover --" + error + " (" + args.dataset + ")");
  }
  const std::vector<std::string> inputs = DatasetInputFiles(args.dataset, &dataset);
  CheckOutput(args.output, inputs, OutputKind::kFolder);
  CheckOutput(discovery_path, inputs);
  CheckOutput(result_path, inputs);
  for (const std::string& figure : report::DiscoveryFigureFiles()) {
    CheckOutput(args.output + "/" + figure, inputs);
  }
  // Written as a whole: two runs into one folder never mix (staged_folder.h).
  StagedFolder staged(args.output);
  if (ValueOrThrow(DatasetSensorKind(dataset)) == SensorKind::kPointSensor) {
    RunScanDiscover(args, dataset, holdout, discovery_path, result_path, &staged);
    return;
  }
  const auto say = [&](const std::string& line) {
    if (!args.quiet) std::cerr << line << std::endl;
  };
  CameraCalibrationJob job;
  job.fix = args.fix;
  job.free = args.free;
  PipelineStage stage = PipelineStage::kInput;
  StatusOr<DatasetDiscovery> run = DiscoverOnDataset(&dataset, holdout, options, job, say, &stage);
  if (!run.ok()) throw CommandError(ExitCodeOfStage(stage), "discover: " + run.message());
  run->report.final_result.dataset_fingerprint = DatasetFingerprint(dataset);
  const DiscoveryReport* report = &run->report;
  report::DiscoveryFigureInput figures;
  figures.report = report;
  figures.alpha = args.alpha;
  figures.baseline_residuals = RowsOf(ResidualsAt(run->fit, run->fit.start), run->fit.captures);
  figures.final_residuals = RowsOf(report->final_result.residuals, run->fit.captures);
  figures.image_width_px = run->sensor->ImageWidth();
  figures.image_height_px = run->sensor->ImageHeight();
  const Status rendered =
      report::RenderDiscoveryFigures(figures, staged.path(), &run->info.figures, &run->info.figure_notes);
  if (!rendered.ok()) run->info.figure_notes.push_back("no figures: " + rendered.message());
  for (const std::string& note : run->info.figure_notes) say("figure left out: " + note);
  ThrowIfError(WriteFileAtomically(staged.path() + "/discovery.json", DiscoveryJson(*report, run->info)));
  ThrowIfError(WriteCalibrationResult(report->final_result, dataset.path,
                                      staged.path() + "/result.json"));
  ThrowIfError(staged.Commit(), kExitFailure);
  if (!args.quiet) {
    std::string named;
    for (const std::string& name : report->named) named += (named.empty() ? "" : ", ") + name;
    std::printf("named: %s\n", named.empty() ? "none" : named.c_str());
    for (const auto& [name, reason] : report->dropped) std::printf("dropped: %s (%s)\n", name.c_str(), reason.c_str());
    for (const UnexplainedStructure& u : report->unexplained) {
      std::printf("unexplained: %s (%s)\n", u.name.c_str(), u.reason.c_str());
    }
    for (const FixProposal& f : report->fix_proposals) {
      if (f.proposed) std::printf("proposed for fixing: %s (Gruen T = %.2f)\n", f.parameter.c_str(), f.T);
    }
    std::printf("%s; stop: %s\nwrote %s and %s (%zu figures)\n",
                HoldoutLine(holdout, report->rms_holdout_baseline, report->rms_holdout_final,
                            "px").c_str(),
                report->stop_reason.c_str(), discovery_path.c_str(), result_path.c_str(),
                run->info.figures.size());
  }
}

}  // namespace

void AddDiscoverCommand(CLI::App& app) {
  // The candidate-effect library is registered at start-up, so that every
  // command (evaluate, report, calibrate) reads a result.json with its extensions.
  ThrowIfError(RegisterEffectLibrary(), kExitFailure);
  auto args = std::make_shared<DiscoverArguments>();
  CLI::App* command = app.add_subcommand(
      "discover",
      "model-gap discovery: score-test candidate effects the calibration model lacks, add the "
      "significant ones and show the held-out gap shrink (docs/discovery.md)");
  command->add_option("dataset", args->dataset,
                      "camera or 3D-scan dataset, or one of a sensor kind's own format "
                      "(docs/dataset-format.md)")
      ->required();
  command->add_option("-o,--output", args->output,
                      "folder to write discovery.json, result.json and the figures discovery_*.png into")
      ->required();
  command->add_option("--holdout", args->holdout,
                      "share of each station's captures held out of every fit, [0, 1)")
      ->capture_default_str();
  command->add_option("--seed", args->seed, "seed of the held-out split")->capture_default_str();
  command->add_option("--folds", args->folds,
                      "also compare baseline and final model by k-fold cross-validation over all "
                      "captures (0 = off, else 2..100)")
      ->capture_default_str();
  command->add_option("--decision-folds", args->decision_folds,
                      "decide whether to keep an added effect (and to drop one made redundant) by "
                      "k-fold cross-validation over the fit captures, stratified by station "
                      "(default 5 for images, 10 for scans; 0 = the held-out split decides)")
      ->check(CLI::Range(0, 50));
  command->add_option("--alpha", args->alpha, "family-wise level of the score tests (Holm)")
      ->capture_default_str();
  command->add_option("--min-separability", args->min_separability,
                      "least share of a candidate's signature the model must not absorb")
      ->capture_default_str();
  command->add_option("--max-iterations", args->max_iterations, "effects added at most")
      ->capture_default_str();
  command->add_flag("--no-fix-proposals", args->no_fix_proposals,
                    "do not test fixing insignificant parameters of the model");
  command->add_option("--fix", args->fix, "do not estimate this parameter (repeatable)");
  command->add_option("--free", args->free, "estimate this parameter (repeatable)");
  command->add_flag("--quiet", args->quiet, "no progress lines, no summary");
  command->footer(
      "Example: robocal discover cell/dataset.json -o cell/discovery\n"
      "Writes discovery.json (every candidate per iteration with T, p, p_holm, estimates, "
      "sigma, separability, class; what was added; held-out RMS; stop reason; unexplained "
      "structure) and result.json of the extended model, and the figures discovery_*.png "
      "(score bars, held-out RMS, residual profiles and fields). Exit 0 on success, 1 when a fit "
      "fails, 2 on bad input.");
  command->callback([args] { RunDiscover(*args); });
}

}  // namespace robocal::cli
