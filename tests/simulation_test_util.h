// Simulate-then-calibrate for the simulation tests: the default scenario, the
// default estimated set, Calibrate() (calibration.h).
//
// Start values: offsets 0 (nominal), the scenario's camera start values
// (c = 8 mm, kappa = 0, ...), and the hand-eye and world-base poses at their
// true values. The paper starts the poses from a linear hand-eye method
// (Section 5.4); that initialisation is tested with the adjustment. Here the
// claim under test is the statistics of the adjusted result, which does not
// depend on where the iteration starts as long as it reaches the minimum.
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
  std::unique_ptr<SensorModel> sensor;
  CalibrationProblemInput input;
  StatusOr<CalibrationResult> result = Status::Error("not run");
};

// Simulates the default scenario with `options` and calibrates it.
std::unique_ptr<SimulatedCalibration> SimulateAndCalibrate(const SimulationOptions& options);

}  // namespace robocal::testing
