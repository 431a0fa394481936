#include "cli_common.h"

#include <algorithm>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <system_error>

#include <nlohmann/json.hpp>

#include "robocal/dataset.h"
#include "library_output.h"
#include "robocal/fingerprint.h"
#include "robocal/pipeline_setup.h"

namespace robocal::cli {

void ThrowIfError(const Status& status, int exit_code) {
  if (!status.ok()) throw CommandError(exit_code, status.message());
}

int ExitCodeOfStage(PipelineStage stage) {
  return stage == PipelineStage::kInput || stage == PipelineStage::kDetection ? kExitBadInput
                                                                               : kExitFailure;
}

namespace {

// The duplicate of the original standard output once claimed, else -1.
int claimed_stdout_fd = -1;

// Refuses a standard output that is one of `inputs` (same st_dev / st_ino).
void CheckStandardOutput(const std::vector<std::string>& inputs, OutputKind kind) {
  const std::string refuse = std::string(kStandardOutput) + ": refusing to write: ";
  if (kind == OutputKind::kFolder) {
    throw CommandError(kExitBadInput,
                       refuse + "\"-\" (standard output) stands for a single output file, and "
                                "this output is a folder (name the folder; ./- if you mean one "
                                "called -)");
  }
  if (claimed_stdout_fd >= 0) return;  // checked and claimed before
  struct stat out {};
  if (::fstat(STDOUT_FILENO, &out) != 0) {
    throw CommandError(kExitBadInput, refuse + "standard output is not open");
  }
  for (const std::string& input : inputs) {
    struct stat in {};
    if (input.empty() || ::stat(input.c_str(), &in) != 0) continue;
    if (in.st_dev == out.st_dev && in.st_ino == out.st_ino) {
      throw CommandError(kExitBadInput, refuse + "standard output is the input file " + input +
                                            " (redirect it to another file)");
    }
  }
}

// From here on standard output carries the output file alone: std::cout
// and printf (robocal's messages, and whatever a library prints on stdout)
// write where robocal's stderr lines go (library_output.h).
void ClaimStandardOutput() {
  if (claimed_stdout_fd >= 0) return;
  std::cout.flush();
  std::fflush(stdout);
  claimed_stdout_fd = ::fcntl(STDOUT_FILENO, F_DUPFD_CLOEXEC, 3);
  if (claimed_stdout_fd < 0 || ::dup2(RobocalStderrDescriptor(), STDOUT_FILENO) < 0) {
    throw CommandError(kExitBadInput, std::string(kStandardOutput) +
                                          ": cannot use standard output: " + std::strerror(errno));
  }
  // std::cout stays on C's stdout (synchronised with printf), now descriptor 1.
}

}  // namespace

void CheckOutput(const std::string& output, const std::vector<std::string>& inputs,
                 OutputKind kind) {
  if (IsStandardOutput(output)) {
    CheckStandardOutput(inputs, kind);
    ClaimStandardOutput();
    return;
  }
  ThrowIfError(CheckOutputPath(output, inputs, kind), kExitBadInput);
}

Status WriteFileAtomically(const std::string& path, const std::string& text) {
  if (!IsStandardOutput(path)) {
    return robocal::WriteFileAtomically(path, text, MissingFolder::kCreate);
  }
  if (claimed_stdout_fd < 0) {
    return Status::Error("-: standard output was not checked as an output (internal error)");
  }
  const char* data = text.data();
  size_t remaining = text.size();
  while (remaining > 0) {
    const ssize_t written = ::write(claimed_stdout_fd, data, remaining);
    if (written < 0 && errno == EINTR) continue;
    if (written < 0) {
      return Status::Error(std::string("-: write to standard output failed: ") +
                           std::strerror(errno));
    }
    data += written;
    remaining -= static_cast<size_t>(written);
  }
  return Status::Ok();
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

std::string ResultFileFingerprint(const std::string& result_path) {
  const StatusOr<std::string> fingerprint = FingerprintOfFiles({result_path});
  return fingerprint.ok() ? *fingerprint : std::string();
}

void CheckEvaluationFingerprint(const std::string& evaluation_file,
                                const std::string& result_file, bool ignore) {
  if (ignore) return;
  const StatusOr<std::string> text = ReadTextFile(evaluation_file);
  if (!text.ok()) return;  // the report's reader names the problem
  const nlohmann::json root = nlohmann::json::parse(*text, nullptr, false);
  if (!root.is_object()) return;
  const auto recorded = root.find("result_fingerprint");
  if (recorded == root.end() || !recorded->is_string()) return;  // written before fingerprints
  const std::string fingerprint = ResultFileFingerprint(result_file);
  if (fingerprint.empty() || *recorded == fingerprint) return;
  const auto named = root.find("result");
  const std::string recorded_result =
      named != root.end() && named->is_string() ? named->get<std::string>() : std::string();
  throw CommandError(
      kExitBadInput,
      evaluation_file + ": result_fingerprint: expected " + fingerprint + ", the fingerprint of " +
          result_file + ", got " + recorded->get<std::string>() +
          ": this evaluation belongs to another result" +
          (recorded_result.empty() ? std::string() : " (it names " + recorded_result + ")") +
          ", or " + result_file +
          " changed since (run robocal evaluate again, name another file with --evaluation, or "
          "--ignore-fingerprint to use it anyway)");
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
