#include "cli_common.h"

#include <filesystem>
#include <system_error>

#include "robocal/dataset.h"

namespace robocal::cli {

void ThrowIfError(const Status& status, int exit_code) {
  if (!status.ok()) throw CommandError(exit_code, status.message());
}

void CheckOutput(const std::string& output, const std::vector<std::string>& inputs,
                 OutputKind kind) {
  ThrowIfError(CheckOutputPath(output, inputs, kind), kExitBadInput);
}

std::vector<std::string> DatasetInputFiles(const std::string& path, const Dataset* dataset) {
  std::vector<std::string> files = {path};
  if (dataset == nullptr) return files;
  files.push_back(dataset->path);
  if (!dataset->target.definition_file.empty()) files.push_back(dataset->target.definition_file);
  for (const Station& station : dataset->stations) {
    for (const Capture& capture : station.captures) {
      if (!capture.image_file.empty()) files.push_back(capture.image_file);
      if (!capture.cloud_file.empty()) files.push_back(capture.cloud_file);
    }
  }
  return files;
}

Status EnsureDirectory(const std::string& path) {
  std::error_code ec;
  std::filesystem::create_directories(path, ec);
  if (ec) return Status::Error(path + ": cannot create directory: " + ec.message());
  return Status::Ok();
}

}  // namespace robocal::cli
