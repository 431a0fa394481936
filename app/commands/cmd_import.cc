// robocal import FORMAT INPUT -o DATASET: another tool's data set as a
// robocal dataset (docs/interop.md "Import"); a sensor kind's formats
// (sensor_kind_registry.h) go to that kind's importer. Everything is read and
// checked first; the outputs are written atomically, never over an input, and
// a dataset that robocal's loader would refuse is removed again.
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli_common.h"
#include "robocal/dataset.h"
#include "robocal/industrial_calibration_import.h"
#include "robocal/plugin_context.h"
#include "robocal/sensor_kind_registry.h"

namespace robocal::cli {
namespace {

namespace fs = std::filesystem;

struct ImportOptions {
  std::string format;
  std::string input_path;
  std::string output_path;
  std::string target_path;  // default: <dataset stem>_target.json beside the dataset
  std::vector<std::string> config_files;
  std::string distortion = "division";
  double pixel_pitch_um = 5.0;
  double mark_diameter_mm = 0.0;        // 0: default
  double origin_dot_diameter_mm = 0.0;  // 0: default
  std::string robot;                    // a sensor kind's importer: overrides the input's robot
};

// A format a sensor kind imports (robocal/sensor_kind_registry.h): one dataset, written atomically, never over the input.
void RunKindImport(const KindImporter& importer, const ImportOptions& options) {
  CheckOutput(options.output_path, {options.input_path});
  const KindImport imported =
      ValueOrThrow(importer.run({options.input_path, options.output_path, options.robot}));
  ThrowIfError(WriteFileAtomically(options.output_path, imported.dataset_text), kExitFailure);
  for (const std::string& line : imported.lines) std::cout << line << "\n";
}

std::string DefaultTargetPath(const std::string& dataset_path) {
  const fs::path path(dataset_path);
  return (path.parent_path() / (path.stem().string() + "_target.json")).string();
}

void RunImport(const ImportOptions& options) {
  if (const KindImporter* importer = FindKindImporter(options.format)) {
    RunKindImport(*importer, options);
    return;
  }
  if (!options.robot.empty()) {
    throw CommandError(kExitBadInput, "import --robot: the format " + options.format +
                                          " reads the robot from its input");
  }
  // The outputs against what is known before reading; all inputs below.
  if (IsStandardOutput(options.output_path)) {
    throw CommandError(kExitBadInput,
                       "-: refusing to write: import writes two files (the dataset and the target "
                       "definition beside it, with paths relative to the dataset's folder), so -o "
                       "names a file, not standard output");
  }
  CheckOutput(options.output_path, {options.input_path});
  // The camera plugin knows its distortion models: ask it.
  nlohmann::json camera_config = {{"plugin", "camera"},
                                  {"distortion", options.distortion},
                                  {"image_size_px", {1, 1}}};
  const StatusOr<std::unique_ptr<ProjectiveSensor>> camera =
      GlobalPluginRegistry().CreateCamera("camera", camera_config.dump());
  if (!camera.ok()) {
    throw CommandError(kExitBadInput, "--distortion: " + camera.status().message());
  }
  IndustrialCalibrationImportOptions import_options;
  import_options.config_files = options.config_files;
  import_options.distortion = options.distortion;
  import_options.pixel_pitch = options.pixel_pitch_um * 1e-6;
  if (options.mark_diameter_mm > 0.0) {
    import_options.mark_diameter = options.mark_diameter_mm * 1e-3;
  }
  if (options.origin_dot_diameter_mm > 0.0) {
    import_options.origin_dot_diameter = options.origin_dot_diameter_mm * 1e-3;
  }
  import_options.dataset_path = options.output_path;
  import_options.target_path =
      options.target_path.empty() ? DefaultTargetPath(options.output_path) : options.target_path;

  const IndustrialCalibrationImport imported =
      ValueOrThrow(ImportIndustrialCalibration(options.input_path, import_options));
  CheckOutput(options.output_path, imported.input_files);
  std::vector<std::string> target_inputs = imported.input_files;
  target_inputs.push_back(options.output_path);
  CheckOutput(import_options.target_path, target_inputs);

  ThrowIfError(WriteFileAtomically(import_options.target_path, imported.target_json));
  ThrowIfError(WriteFileAtomically(options.output_path, imported.dataset_json));
  const StatusOr<Dataset> check = LoadDataset(options.output_path);
  if (!check.ok()) {
    std::error_code ignored;
    fs::remove(options.output_path, ignored);
    fs::remove(import_options.target_path, ignored);
    throw CommandError(kExitBadInput, options.input_path + ": the imported dataset is not valid: " +
                                          check.status().message());
  }
  std::cout << "imported " << imported.observations << " observations of a " << imported.rows
            << " x " << imported.cols << " modified circle grid (" << imported.spacing * 1000.0
            << " mm), images " << imported.image_width << " x " << imported.image_height
            << " px\n";
  if (!imported.ignored.empty()) {
    std::cout << "ignored (no robocal counterpart):";
    for (const std::string& field : imported.ignored) std::cout << " " << field;
    std::cout << "\n";
  }
  std::cout << "wrote " << options.output_path << " (hand-eye-only dataset) and "
            << import_options.target_path << " (target definition)\n";
}

}  // namespace

void AddImportCommand(CLI::App& app) {
  CLI::App* command = app.add_subcommand(
      "import", "Read another tool's data set as a robocal dataset (ROS-Industrial "
                "industrial_calibration)");
  std::vector<std::string> formats = {"industrial-calibration"};
  std::string kind_formats;
  for (const SensorKindEntry& kind : SensorKinds()) {
    for (const KindImporter& importer : kind.importers) {
      formats.push_back(importer.format);
      kind_formats += "  " + importer.format + ": " + importer.description + "\n";
    }
  }
  command->footer(
      "Formats:\n"
      "  industrial-calibration  cal_data.yaml of ROS-Industrial industrial_calibration: the\n"
      "                          image/pose list, intrinsics guess, modified circle grid finder\n"
      "Writes a hand-eye-only dataset (flange poses, images) and the grid's halcon_circles\n"
      "definition beside it; `robocal calibrate DATASET` then runs on it. Example:\n"
      "  robocal import industrial-calibration data/cal_data.yaml -o out/dataset.json\n"
      "(docs/interop.md).\n" + kind_formats);
  auto options = std::make_shared<ImportOptions>();
  std::string format_names;
  for (const std::string& format : formats) format_names += (format_names.empty() ? "" : ", ") + format;
  command->add_option("FORMAT", options->format, format_names)
      ->required()
      ->check(CLI::IsMember(formats));
  command->add_option("--robot", options->robot,
                      "a sensor kind's format: robot name or file, overrides "
                      "the input's robot");
  command->add_option("INPUT", options->input_path, "the data set file (cal_data.yaml)")
      ->required();
  command->add_option("-o,--output", options->output_path, "dataset file to write")->required();
  command->add_option("--target-out", options->target_path,
                      "target definition to write (default: <dataset stem>_target.json beside "
                      "the dataset)");
  command->add_option("--config", options->config_files,
                      "more YAML files with configuration sections (intrinsics, target_finder, "
                      "pose guesses), read after INPUT; repeatable (--config A --config B)")
      ->allow_extra_args(false);
  command->add_option("--distortion", options->distortion,
                      "distortion model of the camera plugin to estimate (docs/camera-models.md)")
      ->capture_default_str();
  command->add_option("--pixel-pitch-um", options->pixel_pitch_um,
                      "assumed pixel pitch sy in um (c = fy * sy, sx = c / fx)")
      ->check(kFinitePositiveNumber)
      ->capture_default_str();
  command->add_option("--mark-diameter-mm", options->mark_diameter_mm,
                      "diameter of the grid dots (default: spacing / 2)")
      ->check(kFinitePositiveNumber);
  command->add_option("--origin-dot-diameter-mm", options->origin_dot_diameter_mm,
                      "diameter of the big origin dot (default: the spacing)")
      ->check(kFinitePositiveNumber);
  command->callback([options] { RunImport(*options); });
}

}  // namespace robocal::cli
