// The report step shared by `robocal report` and `robocal calibrate
// --report DIR` (docs/report.md): reads result.json (and its dataset and
// evaluation.json), checks every output, renders the figures, report.json
// and index.html into `out_dir`.
#pragma once

#include <string>

namespace robocal::cli {

struct ReportRequest {
  std::string result_file;
  std::string out_dir;
  std::string dataset_file;     // "" = result.json's "dataset"
  std::string evaluation_file;  // "" = evaluation.json beside result.json, if any
  bool quiet = false;
  bool look_for_evaluation = true;  // evaluation.json beside result.json
  bool ignore_fingerprint = false;  // report a result of another dataset (docs/cli.md)
};

// Throws CommandError: exit 2 for unreadable input or a bad output path,
// 1 when nothing could be rendered.
void WriteReport(const ReportRequest& request);

}  // namespace robocal::cli
