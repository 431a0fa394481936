// What every robocal subcommand shares: failure reporting and exit codes
// (docs/cli.md). A command never aborts: it throws CommandError, which main()
// turns into one line on stderr and the exit code below.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "robocal/file_io.h"
#include "robocal/status.h"

namespace robocal {
struct Dataset;
enum class PipelineStage;
}  // namespace robocal

namespace robocal::cli {

enum ExitCode : int {
  kExitOk = 0,
  kExitFailure = 1,         // the computation failed (not converged, degenerate, ...)
  kExitBadInput = 2,        // a file, field or option is wrong
  kExitNotImplemented = 3,  // the feature is not there yet
};

// Upper bounds on counts a user passes (docs/cli.md "Limits"); a larger
// value is refused with exit code 2 before anything is allocated.
constexpr int kMaxSimulatedPoses = 10000;   // simulate --poses, per station
constexpr int kMaxEvaluationPoses = 10000;  // evaluate --poses, evaluate plan --poses

class CommandError : public std::runtime_error {
 public:
  CommandError(int exit_code, const std::string& message)
      : std::runtime_error(message), exit_code_(exit_code) {}
  int exit_code() const { return exit_code_; }

 private:
  int exit_code_;
};

// Throws CommandError(exit_code, status.message()) when status is an error.
void ThrowIfError(const Status& status, int exit_code = kExitBadInput);

// The exit code of a pipeline that failed at `stage` (robocal/pipeline_setup.h):
// 2 for bad input (the files, fields, names; detection), 1 for a computation
// that fails on good input (degenerate poses, no usable solution).
int ExitCodeOfStage(PipelineStage stage);

template <typename T>
T ValueOrThrow(StatusOr<T> result, int exit_code = kExitBadInput) {
  ThrowIfError(result.status(), exit_code);
  return std::move(result).value();
}

// "-" names standard output where an output is a single file (docs/cli.md
// "Standard output": `export`, `calibrate -o`, `evaluate -o`, ...).
constexpr const char* kStandardOutput = "-";
inline bool IsStandardOutput(const std::string& output) { return output == kStandardOutput; }

// Writes `text` to `path` with robocal::WriteFileAtomically, creating the
// folder of `path` first if needed (`-o out/result.json` works on a fresh
// folder; commands call this only once the output is computed, so a failed
// run creates nothing). `path` "-": the bytes go to standard output, which
// CheckOutput has claimed (an error when it has not).
Status WriteFileAtomically(const std::string& path, const std::string& text);

// The output rule of docs/cli.md: throws CommandError(kExitBadInput) with
// robocal::CheckOutputPath's message when `output` is one of `inputs`, a
// symlink, or exists and is not a regular file (kFile) / a folder (kFolder).
// Every command calls it for each output before any work.
// `output` "-" (kFile only; a folder is refused): standard output, refused
// when it is one of `inputs` (`>> result.json`); then claimed: robocal's
// messages (std::cout) and whatever libraries print on file descriptor 1 go
// to stderr from here on, so that standard output carries the file alone.
void CheckOutput(const std::string& output, const std::vector<std::string>& inputs,
                 OutputKind kind = OutputKind::kFile);

// Every file a dataset reads, for CheckOutput: the dataset itself (`path` as
// given and its absolute path), its target definition, images and clouds.
std::vector<std::string> DatasetInputFiles(const std::string& path, const Dataset* dataset);

// The fingerprint of a dataset (robocal/fingerprint.h; docs/cli.md
// "Fingerprints"): of the dataset file and every observation file it
// references (images, clouds), in capture order.
std::string DatasetFingerprint(const Dataset& dataset);

// Refuses with exit code 2 when `file` (result.json: "dataset_fingerprint",
// truth.json: "dataset_fingerprints") records the fingerprint of another
// dataset than `dataset_path`'s `fingerprint`; a file without one passes
// (written before fingerprints). `ignore` (--ignore-fingerprint) lets a
// mismatch pass. `also_accepted` lists fingerprints that belong as well: for a
// truth, those of the datasets this one was made from (Dataset::derived_from).
void CheckDatasetFingerprint(const std::string& file, const std::string& dataset_path,
                             const std::string& fingerprint, bool ignore,
                             const std::vector<std::string>& also_accepted = {});

// The fingerprint of result.json itself (robocal/fingerprint.h), which
// `evaluate` writes into evaluation.json as "result_fingerprint" (docs/cli.md
// "Fingerprints"); "" when the file cannot be read.
std::string ResultFileFingerprint(const std::string& result_path);

// Refuses with exit code 2 an evaluation.json whose "result_fingerprint" is
// not the fingerprint of `result_file` (an evaluation of another result, or of
// a result rewritten since), naming both files; an evaluation.json without
// one passes (written before fingerprints), as does any with `ignore`.
void CheckEvaluationFingerprint(const std::string& evaluation_file,
                                const std::string& result_file, bool ignore);

// Creates a directory (and parents); error names the path.
Status EnsureDirectory(const std::string& path);

// A --scenario value as LoadScenario takes it: names accept dashes for
// underscores (paper-3d is share/scenarios/paper_3d.json); paths are kept.
std::string ScenarioFileName(const std::string& name);

// Adds `name` (e.g. "--blur-px") for a value that must be >= 0 and keeps its
// initial value, shown as the default in --help.
// Validators for numeric options. CLI11's NonNegativeNumber and
// PositiveNumber let "nan" through (every comparison with NaN is false) and
// word a refusal as "not in range 0 to 1.79769e+308"; these refuse NaN and
// infinities too and say what they expected: "expected a finite number > 0,
// got \"nan\"".
extern const CLI::Validator kFiniteNonNegativeNumber;
extern const CLI::Validator kFinitePositiveNumber;

template <typename T>
CLI::Option* AddNonNegativeOption(CLI::App* command, const std::string& name, T* value,
                                  const std::string& description) {
  return command->add_option(name, *value, description)
      ->check(kFiniteNonNegativeNumber)
      ->capture_default_str();
}

// Registration of each subcommand (one file per command).
void AddSimulateCommand(CLI::App& app);
void AddDetectCommand(CLI::App& app);
void AddCalibrateCommand(CLI::App& app);
void AddEvaluateCommand(CLI::App& app);
void AddReportCommand(CLI::App& app);
void AddDiscoverCommand(CLI::App& app);
void AddBenchCommand(CLI::App& app);
void AddPluginsCommand(CLI::App& app);
void AddValidateCommand(CLI::App& app);
void AddExportCommand(CLI::App& app);
void AddImportCommand(CLI::App& app);

}  // namespace robocal::cli
