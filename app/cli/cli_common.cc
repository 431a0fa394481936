#include "cli_common.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <system_error>

#include <nlohmann/json.hpp>

#include "robocal/dataset.h"
#include "robocal/fingerprint.h"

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

std::string DatasetFingerprint(const Dataset& dataset) {
  std::vector<std::string> files = {dataset.path};
  for (const Station& station : dataset.stations) {
    for (const Capture& capture : station.captures) {
      if (!capture.image_file.empty()) files.push_back(capture.image_file);
      if (!capture.cloud_file.empty()) files.push_back(capture.cloud_file);
    }
  }
  return ValueOrThrow(FingerprintOfFiles(files), kExitBadInput);
}

void CheckDatasetFingerprint(const std::string& file, const std::string& dataset_path,
                             const std::string& fingerprint, bool ignore,
                             const std::vector<std::string>& also_accepted) {
  const StatusOr<std::string> text = ReadTextFile(file);
  if (!text.ok()) return;  // the command's own reader reports it
  const nlohmann::json root = nlohmann::json::parse(*text, nullptr, false);
  if (!root.is_object()) return;
  std::vector<std::string> recorded;
  std::string key;
  if (const auto it = root.find("dataset_fingerprint"); it != root.end() && it->is_string() && !it->get<std::string>().empty()) {
    key = "dataset_fingerprint";
    recorded.push_back(it->get<std::string>());
  } else if (const auto list = root.find("dataset_fingerprints");
             list != root.end() && list->is_array()) {
    key = "dataset_fingerprints";
    for (const nlohmann::json& item : *list) {
      if (item.is_string()) recorded.push_back(item.get<std::string>());
    }
  }
  if (recorded.empty() || ignore) return;
  const auto belongs = [&](const std::string& candidate) {
    return std::find(recorded.begin(), recorded.end(), candidate) != recorded.end();
  };
  if (belongs(fingerprint) || std::any_of(also_accepted.begin(), also_accepted.end(), belongs)) return;
  throw CommandError(kExitBadInput,
                     file + ": " + key + ": expected " + fingerprint + ", the fingerprint of " +
                         dataset_path + ", got " + recorded.front() +
                         (recorded.size() > 1 ? " (and others)" : "") +
                         ": it belongs to another dataset, or the dataset or its observation "
                         "files changed since (--ignore-fingerprint to use it anyway)");
}

Status EnsureDirectory(const std::string& path) {
  std::error_code ec;
  std::filesystem::create_directories(path, ec);
  if (ec) return Status::Error(path + ": cannot create directory: " + ec.message());
  return Status::Ok();
}

namespace {

CLI::Validator FiniteNumberValidator(bool positive) {
  const std::string expected = positive ? "a finite number > 0" : "a finite number >= 0";
  return CLI::Validator(
      [positive, expected](std::string& input) -> std::string {
        char* end = nullptr;
        errno = 0;
        const double value = std::strtod(input.c_str(), &end);
        const bool parsed = end != input.c_str() && *end == '\0' && errno != ERANGE;
        const bool in_range = positive ? value > 0.0 : value >= 0.0;
        if (parsed && std::isfinite(value) && in_range) return std::string();
        return "expected " + expected + ", got \"" + input + "\"";
      },
      positive ? "POSITIVE" : "NONNEGATIVE");
}

}  // namespace

const CLI::Validator kFiniteNonNegativeNumber = FiniteNumberValidator(false);
const CLI::Validator kFinitePositiveNumber = FiniteNumberValidator(true);

std::string ScenarioFileName(const std::string& name) {
  if (name.find('/') != std::string::npos) return name;
  std::string file = name;
  std::replace(file.begin(), file.end(), '-', '_');
  return file;
}

}  // namespace robocal::cli
