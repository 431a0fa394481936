// robocal report RESULT.json --out DIR: renders the calibration report
// (docs/report.md) offscreen: scene.png, residuals_per_image.png,
// residual_vectors.png and report.json.
#include <filesystem>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "cli_common.h"
#include "robocal/dataset.h"
#include "report_input.h"
#include "report_renderer.h"

namespace robocal::cli {
namespace {

struct ReportOptions {
  std::string result_file;
  std::string out_dir;
  std::string dataset_file;
  bool ignore_fingerprint = false;
};

// The dataset of the report: --dataset, else result.json's "dataset" (as
// written, then relative to result.json's folder); "" when none exists.
std::string ReportDataset(const ReportOptions& options) {
  if (!options.dataset_file.empty()) return options.dataset_file;
  const StatusOr<std::string> text = ReadTextFile(options.result_file);
  if (!text.ok()) return "";
  const nlohmann::json root = nlohmann::json::parse(*text, nullptr, false);
  if (!root.is_object() || !root.contains("dataset") || !root["dataset"].is_string()) return "";
  const std::filesystem::path named = root["dataset"].get<std::string>();
  std::error_code ec;
  if (std::filesystem::is_regular_file(named, ec)) return named.string();
  const std::filesystem::path beside =
      std::filesystem::path(options.result_file).parent_path() / named;
  return std::filesystem::is_regular_file(beside, ec) ? beside.string() : "";
}

// A result of another dataset is refused (docs/cli.md "Fingerprints").
void CheckReportFingerprint(const ReportOptions& options) {
  const std::string dataset_file = ReportDataset(options);
  if (dataset_file.empty()) return;
  const StatusOr<Dataset> dataset = LoadDataset(dataset_file);
  if (!dataset.ok()) return;  // the report shows what it can, with a note
  CheckDatasetFingerprint(options.result_file, dataset_file, DatasetFingerprint(*dataset),
                          options.ignore_fingerprint);
}

}  // namespace

void AddReportCommand(CLI::App& app) {
  auto options = std::make_shared<ReportOptions>();
  CLI::App* command = app.add_subcommand(
      "report",
      "Render a calibration report from result.json: the 3D scene (base frame, object "
      "placements, camera frusta), the RMS residual per image and the residual vectors, as PNG "
      "images plus report.json. Renders offscreen (starts its own Xvfb when no X display is "
      "reachable).");
  command->add_option("result", options->result_file, "result.json of `robocal calibrate`")
      ->required();
  command->add_option("--out,-o", options->out_dir, "Output folder (created if missing)")
      ->required();
  command->add_option("--dataset", options->dataset_file,
                      "Dataset the result was computed from (default: the \"dataset\" field of "
                      "result.json); gives camera poses, target and image size");
  command->add_flag("--ignore-fingerprint", options->ignore_fingerprint,
                    "report a result whose dataset fingerprint is not the dataset's "
                    "(docs/cli.md \"Fingerprints\")");
  command->callback([options] {
    CheckOutput(options->out_dir, {}, OutputKind::kFolder);
    for (const char* name : {"scene.png", "residuals_per_image.png", "residual_vectors.png",
                             "residual_field.png", "report.json"}) {
      CheckOutput(options->out_dir + "/" + name, {options->result_file, options->dataset_file});
    }
    CheckReportFingerprint(*options);
    const report::ReportInput input = ValueOrThrow(
        report::LoadReportInput(options->result_file, options->dataset_file), kExitBadInput);
    ThrowIfError(report::RenderReport(input, options->out_dir), kExitFailure);
    for (const std::string& note : input.notes) {
      std::cerr << "robocal report: note: " << note << "\n";
    }
    std::cout << "report written to " << options->out_dir << "\n";
  });
}

}  // namespace robocal::cli
