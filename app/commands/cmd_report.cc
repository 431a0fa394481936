// robocal report RESULT.json --out DIR: renders the calibration report
// (docs/report.md) offscreen: the figures (PNG), report.json and index.html.
#include <filesystem>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "cli_common.h"
#include "report_command.h"
#include "report_input.h"
#include "report_renderer.h"
#include "robocal/dataset.h"
#include "robocal/fingerprint.h"
#include "robocal/sensor_kind_registry.h"
#include "staged_folder.h"

namespace robocal::cli {
namespace {

// The dataset of the report: --dataset, else result.json's "dataset" (as
// written, then relative to result.json's folder); "" when none exists.
std::string ReportDataset(const ReportRequest& request) {
  if (!request.dataset_file.empty()) return request.dataset_file;
  const StatusOr<std::string> text = ReadTextFile(request.result_file);
  if (!text.ok()) return "";
  const nlohmann::json root = nlohmann::json::parse(*text, nullptr, false);
  if (!root.is_object() || !root.contains("dataset") || !root["dataset"].is_string()) return "";
  const std::filesystem::path named = root["dataset"].get<std::string>();
  std::error_code ec;
  if (std::filesystem::is_regular_file(named, ec)) return named.string();
  const std::filesystem::path beside =
      std::filesystem::path(request.result_file).parent_path() / named;
  return std::filesystem::is_regular_file(beside, ec) ? beside.string() : "";
}

// A result of another dataset is refused (docs/cli.md "Fingerprints").
void CheckReportFingerprint(const ReportRequest& request) {
  const std::string dataset_file = ReportDataset(request);
  if (dataset_file.empty()) return;
  if (FindSensorKindOfDataset(dataset_file) != nullptr) {
    CheckDatasetFingerprint(request.result_file, dataset_file,
                            ValueOrThrow(FingerprintOfFiles({dataset_file}), kExitBadInput),
                            request.ignore_fingerprint);
    return;
  }
  const StatusOr<Dataset> dataset = LoadDataset(dataset_file);
  if (!dataset.ok()) return;  // the report shows what it can, with a note
  CheckDatasetFingerprint(request.result_file, dataset_file, DatasetFingerprint(*dataset),
                          request.ignore_fingerprint);
}

// The evaluation the report embeds (--evaluation, else evaluation.json beside
// result.json, as LoadReportInput finds it) must be of this result.
void CheckReportEvaluation(const ReportRequest& request) {
  std::string evaluation = request.evaluation_file;
  if (evaluation.empty() && request.look_for_evaluation) {
    const std::filesystem::path beside =
        std::filesystem::path(request.result_file).parent_path() / "evaluation.json";
    std::error_code ec;
    if (std::filesystem::is_regular_file(beside, ec)) evaluation = beside.string();
  }
  if (!evaluation.empty()) {
    CheckEvaluationFingerprint(evaluation, request.result_file, request.ignore_fingerprint);
  }
}

}  // namespace

void WriteReport(const ReportRequest& request) {
  CheckOutput(request.out_dir, {}, OutputKind::kFolder);
  CheckReportFingerprint(request);
  CheckReportEvaluation(request);
  const report::ReportInput input = ValueOrThrow(
      report::LoadReportInput(request.result_file, request.dataset_file, request.evaluation_file,
                              request.look_for_evaluation),
      kExitBadInput);
  for (const std::string& name : report::ReportOutputFiles(input)) {
    CheckOutput(request.out_dir + "/" + name,
                {request.result_file, request.dataset_file, request.evaluation_file});
  }
  // Written as a whole: two reports into one folder never mix (staged_folder.h).
  StagedFolder staged(request.out_dir);
  ThrowIfError(report::RenderReport(input, staged.path()), kExitFailure);
  ThrowIfError(staged.Commit(), kExitFailure);
  if (request.quiet) return;
  for (const std::string& note : input.notes) {
    std::cerr << "robocal report: note: " << note << "\n";
  }
  std::cout << "report written to " << request.out_dir << " (open " << request.out_dir
            << "/index.html)\n";
}

void AddReportCommand(CLI::App& app) {
  auto request = std::make_shared<ReportRequest>();
  CLI::App* command = app.add_subcommand(
      "report",
      "Render a calibration report from result.json: index.html (key numbers, parameter table, "
      "warnings, every figure), the 3D robot cell, residual plots, residual profiles, the "
      "correlation matrix and, with an evaluation.json, nominal vs calibrated errors, as PNG "
      "images plus report.json; for 3D sensors the CAD object and a scan in the cell and the "
      "scans coloured by their point-to-plane residual instead of the image residuals. Renders offscreen (starts its own Xvfb when no X display is "
      "reachable).");
  command->add_option("result", request->result_file, "result.json of `robocal calibrate`")
      ->required();
  command->add_option("--out,-o", request->out_dir, "Output folder (created if missing)")
      ->required();
  command->add_option("--dataset", request->dataset_file,
                      "Dataset the result was computed from (default: the \"dataset\" field of "
                      "result.json); gives camera poses, joints, target and image size");
  command->add_option("--evaluation", request->evaluation_file,
                      "evaluation.json of `robocal evaluate` (default: evaluation.json beside "
                      "result.json, when it exists)");
  command->add_flag("--ignore-fingerprint", request->ignore_fingerprint,
                    "report a result whose dataset fingerprint is not the dataset's, or with an "
                    "evaluation.json of another result (docs/cli.md \"Fingerprints\")");
  command->add_flag("--quiet", request->quiet, "print nothing but errors");
  command->callback([request] { WriteReport(*request); });
}

}  // namespace robocal::cli
