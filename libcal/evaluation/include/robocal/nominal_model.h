// The "uncalibrated robot" the evaluation compares against (paper Section
// 7.4, experiment 1): the nominal kinematics (all offsets 0) with the hand-eye
// pose, the world-base poses and the camera adjusted to the same data, i.e.
// a hand-eye calibration with the kinematics fixed at nominal
// (docs/evaluation.md "Models compared").
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "robocal/calibration.h"
#include "robocal/dataset.h"
#include "robocal/sensor_model.h"
#include "robocal/status.h"
#include "robocal/system_state.h"
#include "robocal/target_model.h"

namespace robocal {

// The captures of a points-level dataset as adjustment observations (joint
// readings or flange poses). Captures without points are skipped. time_s is
// CaptureTimes(dataset) of the capture.
std::vector<CaptureObservations> CapturesFromDataset(const Dataset& dataset);

// The capture time of every capture, in dataset order (station by station),
// for time-dependent model extensions (docs/discovery.md "Capture time"):
// when every capture has a time_s, t = time_s - min(time_s); otherwise the
// capture order, t = 0, 1, 2, ... (in "s", one per capture).
std::vector<double> CaptureTimes(const Dataset& dataset);

// A SystemState laid out for `dataset` and `sensor`: its robot, zero offsets,
// one world-base pose per station, the sensor's parameters with the dataset's
// start values (0 where none is given).
SystemState StateLayoutFor(const Dataset& dataset, const SensorModel& sensor);

// Adjusts hand_eye, world_base and camera with all offsets fixed at 0, from
// `start` (its offsets are ignored). Errors from Calibrate().
StatusOr<CalibrationResult> CalibrateNominalModel(const Dataset& dataset, const ProjectiveSensor& sensor,
                                                  const std::vector<ControlPoint>& control_points,
                                                  const SystemState& start);

}  // namespace robocal
