// robocal report RESULT.json --out DIR: renders the calibration report
// (docs/report.md) offscreen: the figures (PNG), report.json and index.html.
#include <iostream>
#include <memory>

#include "cli_common.h"
#include "report_command.h"
#include "report_input.h"
#include "report_renderer.h"

namespace robocal::cli {

void WriteReport(const ReportRequest& request) {
  CheckOutput(request.out_dir, {}, OutputKind::kFolder);
  const report::ReportInput input = ValueOrThrow(
      report::LoadReportInput(request.result_file, request.dataset_file, request.evaluation_file,
                              request.look_for_evaluation),
      kExitBadInput);
  for (const std::string& name : report::ReportOutputFiles(input)) {
    CheckOutput(request.out_dir + "/" + name,
                {request.result_file, request.dataset_file, request.evaluation_file});
  }
  ThrowIfError(report::RenderReport(input, request.out_dir), kExitFailure);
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
      "images plus report.json. Renders offscreen (starts its own Xvfb when no X display is "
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
  command->add_flag("--quiet", request->quiet, "print nothing but errors");
  command->callback([request] { WriteReport(*request); });
}

}  // namespace robocal::cli
