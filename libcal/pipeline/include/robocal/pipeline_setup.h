// What the camera pipeline (camera_calibration.h) and the scan pipeline
// (scan_pipeline.h) share before their adjustments differ: where a run
// stopped, the start values x^(0) from the sensor plugin, and the estimated
// set (paper Section 5.4; the same for both paths, issue 8: "same parameter
// selection, initialisation, names in result.json").
#pragma once

#include <string>
#include <vector>

#include "robocal/dataset.h"
#include "robocal/sensor_model.h"
#include "robocal/status.h"
#include "robocal/system_state.h"

namespace robocal {

// Where a pipeline stopped, so that a front end can tell bad input from a
// calibration that failed.
enum class PipelineStage { kInput, kDetection, kInitialization, kAdjustment, kDone };

// Start values of the sensor from the dataset and the sensor plugin
// (SensorModel::StartValues), laid out for the dataset (StateLayoutFor):
// nominal kinematics, zero offsets, zero poses.
StatusOr<SystemState> SensorStartState(const Dataset& dataset, const SensorModel& sensor);

// The estimated set: DefaultFreeParameterNames, then the dataset's fix/free,
// then the job's `fix` / `free` (ApplyFixFree in parameter_blocks.h).
StatusOr<std::vector<std::string>> EstimatedParameterNames(const Dataset& dataset,
                                                           const SystemState& start,
                                                           const std::vector<std::string>& fix,
                                                           const std::vector<std::string>& free);

}  // namespace robocal
