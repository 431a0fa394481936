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
#include "robocal/poses_csv_import.h"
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
  // poses-csv
  std::string target_plugin;
  std::string target_definition;
  double focal_px = 0.0;  // 0: the image width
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

// The camera plugin knows its distortion models: ask it.
void CheckDistortion(const std::string& distortion) {
  nlohmann::json camera_config = {{"plugin", "camera"}, {"distortion", distortion}, {"image_size_px", {1, 1}}};
  const StatusOr<std::unique_ptr<ProjectiveSensor>> camera =
      GlobalPluginRegistry().CreateCamera("camera", camera_config.dump());
  if (!camera.ok()) throw CommandError(kExitBadInput, "--distortion: " + camera.status().message());
}

// Writes an imported dataset and checks that robocal reads it (else removes it).
void WriteImportedDataset(const ImportOptions& options, const std::string& dataset_json,
                          const std::vector<std::string>& extra_outputs = {}) {
  ThrowIfError(WriteFileAtomically(options.output_path, dataset_json));
  const StatusOr<Dataset> check = LoadDataset(options.output_path);
  if (!check.ok()) {
    std::error_code ignored;
    fs::remove(options.output_path, ignored);
    for (const std::string& output : extra_outputs) fs::remove(output, ignored);
    throw CommandError(kExitBadInput, options.input_path + ": the imported dataset is not valid: " +
                                          check.status().message());
  }
}

// robocal import poses-csv (robocal/poses_csv_import.h).
void RunPosesCsvImport(const ImportOptions& options) {
  if (!options.target_path.empty() || !options.config_files.empty() || options.mark_diameter_mm > 0.0 ||
      options.origin_dot_diameter_mm > 0.0) {
    throw CommandError(kExitBadInput, "import poses-csv: --target-out, --config and the mark "
                                      "diameters belong to industrial-calibration; poses-csv takes "
                                      "--target-plugin and --target-definition");
  }
  if (options.target_plugin.empty() || options.target_definition.empty()) {
    throw CommandError(kExitBadInput, "import poses-csv: expected --target-plugin (e.g. opencv_boards) "
                                      "and --target-definition FILE (docs/targets.md)");
  }
  if (IsStandardOutput(options.output_path)) {
    throw CommandError(kExitBadInput, "-: refusing to write: the dataset's image paths are relative to "
                                      "its folder, so -o names a file, not standard output");
  }
  CheckOutput(options.output_path, {options.input_path, options.target_definition});
  CheckDistortion(options.distortion);
  PosesCsvImportOptions import_options;
  import_options.target_plugin = options.target_plugin;
  import_options.target_definition = options.target_definition;
  import_options.distortion = options.distortion;
  import_options.pixel_pitch = options.pixel_pitch_um * 1e-6;
  if (options.focal_px > 0.0) import_options.focal_px = options.focal_px;
  import_options.dataset_path = options.output_path;
  const PosesCsvImport imported = ValueOrThrow(ImportPosesCsv(options.input_path, import_options));
  CheckOutput(options.output_path, imported.input_files);
  WriteImportedDataset(options, imported.dataset_json);
  std::cout << "imported " << imported.observations << " flange poses (" << imported.rotation
            << "), images " << imported.image_width << " x " << imported.image_height
            << " px, focal length guess " << imported.focal_px << " px\n";
  if (!imported.ignored_columns.empty()) {
    std::cout << "ignored columns:";
    for (const std::string& column : imported.ignored_columns) std::cout << " " << column;
    std::cout << "\n";
  }
  std::cout << "wrote " << options.output_path << " (hand-eye-only dataset)\n";
}

void RunImport(const ImportOptions& options) {
  if (const KindImporter* importer = FindKindImporter(options.format)) {
    RunKindImport(*importer, options);
    return;
  }
  if (options.format == "poses-csv") {
    if (!options.robot.empty()) {
      throw CommandError(kExitBadInput, "import --robot: poses-csv holds flange poses; the dataset "
                                        "is hand-eye-only and needs no robot");
    }
    RunPosesCsvImport(options);
    return;
  }
  if (!options.target_plugin.empty() || !options.target_definition.empty() || options.focal_px > 0.0) {
    throw CommandError(kExitBadInput, "import " + options.format + ": --target-plugin, "
                                      "--target-definition and --focal-px belong to poses-csv");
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
  CheckDistortion(options.distortion);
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
  WriteImportedDataset(options, imported.dataset_json, {import_options.target_path});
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
                "industrial_calibration, a CSV of flange poses)");
  std::vector<std::string> formats = {"industrial-calibration", "poses-csv"};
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
      "  poses-csv               a CSV of flange poses (image, x, y, z and a quaternion or a\n"
      "                          rotation vector; '# translation:', '# pose:', '# angles:' header\n"
      "                          lines) with the images beside it, and the target you name:\n"
      "  robocal import poses-csv cell/poses.csv --target-plugin opencv_boards \\\n"
      "      --target-definition cell/board.yaml -o out/dataset.json\n"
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
  command->add_option("INPUT", options->input_path, "the data set file (cal_data.yaml, poses.csv)")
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
  command->add_option("--target-plugin", options->target_plugin,
                      "poses-csv: the target plugin (halcon_circles, apriltag_board, opencv_boards)");
  command->add_option("--target-definition", options->target_definition,
                      "poses-csv: the target's definition file (docs/targets.md)");
  command->add_option("--focal-px", options->focal_px,
                      "poses-csv: focal length guess in pixels (default: the image width)")
      ->check(kFinitePositiveNumber);
  command->callback([options] { RunImport(*options); });
}

}  // namespace robocal::cli
