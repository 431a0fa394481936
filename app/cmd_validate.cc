// robocal validate DATASET: loads a dataset with all of LoadDataset's checks
// (docs/dataset-format.md) and prints what it holds, or the first error.
#include <iostream>
#include <map>
#include <sstream>

#include "cli_common.h"
#include "robocal/dataset.h"

namespace robocal::cli {
namespace {

std::string Summary(const Dataset& dataset) {
  std::ostringstream text;
  text << dataset.path << ": a valid robocal dataset, format version " << kDatasetFormatVersion
       << "\n";
  if (dataset.robot.NumJoints() > 0) {
    text << "  robot:    " << dataset.robot.name << ", " << dataset.robot.NumJoints()
         << " joints (" << dataset.robot.NumRevolute() << " revolute, "
         << dataset.robot.NumPrismatic() << " prismatic)\n";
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

}  // namespace

void AddValidateCommand(CLI::App& app) {
  CLI::App* command = app.add_subcommand(
      "validate",
      "Check a dataset file (fields, types, referenced files, joint counts) and summarise it");
  command->footer("Example: robocal validate cell/dataset.json\n"
                  "Exit code 0 when valid, 2 with one line naming file, field and expectation.");
  auto dataset_path = std::make_shared<std::string>();
  command->add_option("DATASET", *dataset_path, "dataset file (docs/dataset-format.md)")
      ->required();
  command->callback([dataset_path] {
    const Dataset dataset = ValueOrThrow(LoadDataset(*dataset_path));
    std::cout << Summary(dataset);
  });
}

}  // namespace robocal::cli
