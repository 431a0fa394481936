// robocal validate DATASET: loads a dataset with all of LoadDataset's checks
// (docs/dataset-format.md) and prints what it holds, or the first error.
#include <iostream>
#include <map>
#include <sstream>

#include "cli_common.h"
#include "robocal/camera_calibration.h"
#include "robocal/dataset.h"
#include "robocal/parameter_selection.h"
#include "robocal/plugin_context.h"
#include "robocal/plugin_registry.h"
#include "robocal/point_cloud_io.h"
#include "robocal/run_calibration.h"
#include "robocal/scan_pipeline.h"
#include "robocal/sensor_kind_registry.h"

namespace robocal::cli {
namespace {

std::string Summary(const Dataset& dataset) {
  std::ostringstream text;
  text << dataset.path << ": a valid robocal dataset, format version " << kDatasetFormatVersion
       << "\n";
  if (dataset.robot.NumJoints() > 0) {
    text << "  robot:    " << dataset.robot.name << ", " << dataset.robot.NumJoints()
         << " joints (" << dataset.robot.NumRevolute() << " revolute, "
         << dataset.robot.NumPrismatic() << " prismatic)"
         << (dataset.robot.Coupled()
                 ? ", coupled: " + std::to_string(dataset.robot.NumReadings()) + " readings, q = C r + q0"
                 : std::string())
         << "\n";
    text << "  offsets:  "
         << ParameterSelectionReport(dataset.robot, SelectEstimatedOffsets(dataset.robot)) << "\n";
  } else {
    text << "  robot:    none (hand-eye-only mode)\n";
  }
  text << "  sensor:   " << dataset.sensor.plugin;
  if (!dataset.sensor.distortion.empty()) text << ", " << dataset.sensor.distortion;
  if (dataset.sensor.image_width > 0) {
    text << ", " << dataset.sensor.image_width << " x " << dataset.sensor.image_height << " px";
  }
  text << ", " << dataset.sensor.start.size() << " start values\n";
  text << "  target:   " << (dataset.target.plugin.empty() ? "(no plugin)" : dataset.target.plugin)
       << ", " << dataset.target.control_points.size() << " explicit control points";
  if (!dataset.target.definition_file.empty()) text << ", " << dataset.target.definition_file;
  text << "\n";
  std::map<ObservationSource, int> by_source;
  for (const Station& station : dataset.stations) {
    for (const Capture& capture : station.captures) ++by_source[capture.source];
  }
  text << "  stations: " << dataset.stations.size() << ", captures: " << dataset.NumCaptures()
       << " (" << by_source[ObservationSource::kPoints] << " points, "
       << by_source[ObservationSource::kImage] << " images, "
       << by_source[ObservationSource::kCloud] << " clouds), image points: "
       << dataset.NumPoints() << "\n";
  text << "  robot poses: "
       << (dataset.HandEyeOnly() ? "flange poses (hand-eye-only mode)" : "joint readings") << "\n";
  if (!dataset.options.fix.empty() || !dataset.options.free.empty()) {
    text << "  calibration: " << dataset.options.fix.size() << " fixed, "
         << dataset.options.free.size() << " freed by name\n";
  }
  return text.str();
}

// The plugins the dataset names must be on the plugin search path:
// "<file>: sensor.plugin: expected an installed sensor plugin (plugin files
// found: camera, ...), got \"kamera\"".
void CheckPluginInstalled(const Dataset& dataset, PluginKind kind, const std::string& name,
                          const std::string& field) {
  if (name.empty()) return;
  // Loads only the plugin named (plugins are loaded on demand); the list of
  // the others comes from the file names on the search path.
  const StatusOr<PluginRecord> found = GlobalPluginRegistry().Find(name, kind);
  if (found.ok()) return;
  std::string installed;
  for (const std::string& file : GlobalPluginRegistry().Files()) {
    const std::string other = PluginRegistry::NameOfFile(file);
    if (installed.find(other) == std::string::npos) {
      installed += (installed.empty() ? "" : ", ") + other;
    }
  }
  throw CommandError(kExitBadInput,
                     dataset.path + ": " + field + ": expected an installed " +
                         PluginKindName(kind) + " plugin (plugin files found: " +
                         (installed.empty() ? "none" : installed) + "), got \"" + name +
                         "\" (see robocal plugins)");
}

// Every cloud file must be readable (not empty, not truncated, x y z fields);
// one line naming the file otherwise. Returns the number of valid points.
long long CheckCloudFiles(const Dataset& dataset) {
  long long points = 0;
  for (const Station& station : dataset.stations) {
    for (const Capture& capture : station.captures) {
      if (capture.source != ObservationSource::kCloud) continue;
      points += static_cast<long long>(
          ValueOrThrow(ReadPointCloud(capture.cloud_file), kExitBadInput).size());
    }
  }
  return points;
}

// A dataset of clouds goes through the input stages of `calibrate`
// (MatchScans, scan_pipeline.h: reading, unit check, matching): the same
// errors, and the scans without the object named as calibrate names them.
// Returns the number of valid points.
long long CheckScans(const Dataset& dataset) {
  const MatchedScans matched = ValueOrThrow(MatchScans(dataset, ScanCalibrationJob()), kExitBadInput);
  long long points = 0;
  int found = 0;
  for (const ScanCaptureReport& capture : matched.captures) {
    points += capture.cloud_points;
    found += capture.used ? 1 : 0;
    if (!capture.used) {
      std::cout << capture.cloud_file << ": object not found ("
                << (capture.message.empty() ? "no match" : capture.message) << "), left out\n";
    }
  }
  std::cout << "matching: object (" << matched.target->Name() << ") found in " << found << " of "
            << matched.captures.size() << " scans\n";
  for (const std::string& note : matched.notes) std::cout << note << "\n";
  return points;
}

}  // namespace

void AddValidateCommand(CLI::App& app) {
  CLI::App* command = app.add_subcommand(
      "validate",
      "Check a dataset file against the format and summarise what it holds (fields, types, files, "
      "joint counts)");
  command->footer(
      "Example: robocal validate cell/dataset.json\n"
      "Runs every check of the loader (docs/dataset-format.md), checks that the sensor and\n"
      "target plugins are installed, reads every point-cloud file, and runs the checks\n"
      "`calibrate` makes before the adjustment (plugin definitions, ids on the target, start\n"
      "values, calibration.fix/free; for point clouds the unit check and the surface matching,\n"
      "naming each scan without the object). Exit code 0 when valid, 2 with one line naming\n"
      "the file, the field and what was expected.");
  auto dataset_path = std::make_shared<std::string>();
  auto skip_plugins = std::make_shared<bool>(false);
  command->add_option("DATASET", *dataset_path, "dataset file (docs/dataset-format.md)")
      ->required();
  command->add_flag("--no-plugin-check", *skip_plugins,
                    "do not check that the sensor and target plugins are installed");
  auto skip_clouds = std::make_shared<bool>(false);
  command->add_flag("--no-cloud-check", *skip_clouds,
                    "do not read the point-cloud files (they are read and matched by default, so "
                    "that an empty, truncated or millimetre cloud, or one without the object, is "
                    "reported here)");
  command->callback([dataset_path, skip_plugins, skip_clouds] {
    // A dataset of a sensor kind with files of its own (sensor_kind_registry.h).
    if (const SensorKindEntry* kind = FindSensorKindOfDataset(*dataset_path)) {
      for (const std::string& line : ValueOrThrow(kind->validate(*dataset_path))) {
        std::cout << line << "\n";
      }
      return;
    }
    const Dataset dataset = ValueOrThrow(LoadDataset(*dataset_path));
    if (!*skip_plugins) {
      CheckPluginInstalled(dataset, PluginKind::kSensor, dataset.sensor.plugin, "sensor.plugin");
      CheckPluginInstalled(dataset, PluginKind::kTarget, dataset.target.plugin, "target.plugin");
      // The checks `calibrate` makes before the adjustment, the same code
      // (run_calibration.h, camera_calibration.h), so both give the same
      // verdict; the scans are checked below (CheckScans: MatchScans).
      if (ValueOrThrow(DatasetSensorKind(dataset)) == SensorKind::kCamera) {
        ThrowIfError(CheckCameraCalibrationInput(dataset, CameraCalibrationJob()));
      }
    }
    long long cloud_points = 0;
    if (!*skip_clouds) {
      cloud_points = !*skip_plugins && IsCloudDataset(dataset) ? CheckScans(dataset) : CheckCloudFiles(dataset);
    }
    std::cout << Summary(dataset);
    if (cloud_points > 0) std::cout << "  cloud points: " << cloud_points << " (all files read)\n";
  });
}

}  // namespace robocal::cli
