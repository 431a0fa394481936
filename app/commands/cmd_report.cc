// robocal report RESULT.json --out DIR: renders the calibration report
// (docs/report.md) offscreen: scene.png, residuals_per_image.png,
// residual_vectors.png and report.json.
#include <iostream>
#include <memory>

#include "cli_common.h"
#include "report_input.h"
#include "report_renderer.h"

namespace robocal::cli {
namespace {

struct ReportOptions {
  std::string result_file;
  std::string out_dir;
  std::string dataset_file;
};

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
  command->callback([options] {
    CheckOutput(options->out_dir, {}, OutputKind::kFolder);
    for (const char* name : {"scene.png", "residuals_per_image.png", "residual_vectors.png",
                             "residual_field.png", "report.json"}) {
      CheckOutput(options->out_dir + "/" + name, {options->result_file, options->dataset_file});
    }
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
