// Internal (not installed): the pieces of the dataset loader, one per section
// of the file (docs/dataset-format.md). Each reads one JSON section into the
// Dataset and returns the first error, already naming file and JSON path.
#pragma once

#include <string>

#include "json_node.h"
#include "robocal/dataset.h"

namespace robocal::internal {

// Absolute, normalised path of `text` relative to `base_dir`.
std::string ResolvePath(const std::string& base_dir, const std::string& text);

// Reads a string field that names a file, resolves it and checks that the
// file exists: "<file>: target.definition: expected an existing file, got
// \"plate.json\" (/abs/plate.json: No such file or directory)".
Status ReadExistingFile(const JsonNode& node, const std::string& base_dir, std::string* path);

// "robot": a model name from share/robots/, a robot file, or an inline object.
Status ReadRobotSection(const JsonNode& node, const std::string& base_dir, RobotModel* robot);

// The inline robot object SaveDataset writes (the form "robot" reads back).
nlohmann::json RobotToJson(const RobotModel& robot);

// "sensor": plugin, image size, distortion model, start values; keeps the text.
Status ReadSensorSection(const JsonNode& node, SensorConfig* sensor);

// "target": plugin, definition file and/or explicit control points.
Status ReadTargetSection(const JsonNode& node, const std::string& base_dir, TargetConfig* target);

// "stations": the placements of the object, each with its captures. Needs the
// robot (joint count and types) when captures carry joint readings;
// `has_robot` is false when the dataset gives none.
Status ReadStationsSection(const JsonNode& node, const std::string& base_dir,
                           const RobotModel& robot, bool has_robot,
                           std::vector<Station>* stations);

// "calibration": {fix: [...], free: [...]}.
Status ReadCalibrationSection(const JsonNode& node, JobOptions* options);

}  // namespace robocal::internal
