// Simulate-then-calibrate for the simulation tests: the default scenario, the
// default estimated set, Calibrate() (calibration.h).
//
// Start values as in the paper (Section 5.4): offsets 0 (nominal), the
// scenario's camera start values (c = 8 mm, kappa = 0, ...), hand-eye and
// world-base poses from InitializePoses (initialization.h).
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "robocal/calibration.h"
#include "robocal/simulator.h"

namespace robocal::testing {

struct SimulatedCalibration {
  Scenario scenario;
  Simulation simulation;
  std::unique_ptr<ProjectiveSensor> sensor;
  CalibrationProblemInput input;
  StatusOr<CalibrationResult> result = Status::Error("not run");
};

// Simulates the default scenario with `options` and calibrates it.
std::unique_ptr<SimulatedCalibration> SimulateAndCalibrate(const SimulationOptions& options);

}  // namespace robocal::testing
