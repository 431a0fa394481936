#include "simulation_test_util.h"

#include "robocal/initialization.h"
#include "robocal/nominal_model.h"
#include "robocal/plugin_context.h"

namespace robocal::testing {

std::unique_ptr<SimulatedCalibration> SimulateAndCalibrate(const SimulationOptions& options) {
  auto run = std::make_unique<SimulatedCalibration>();
  run->scenario = LoadDefaultScenario().value();
  run->simulation = Simulate(run->scenario, options).value();
  run->sensor = CreateScenarioSensor(run->scenario).value();
  const Dataset& dataset = run->simulation.dataset;
  CalibrationProblemInput& input = run->input;
  input.start = StateLayoutFor(dataset, *run->sensor);
  input.estimated = DefaultEstimatedNames(input.start, *run->sensor, /*with_offsets=*/true);
  input.captures = CapturesFromDataset(dataset);
  input.control_points = run->scenario.control_points;
  input.sensor = run->sensor.get();
  StatusOr<InitializationResult> initial = InitializePoses(input);
  if (!initial.ok()) {
    run->result = initial.status();
    return run;
  }
  input.start = initial->state;
  run->result = Calibrate(input, CalibrationOptions());
  return run;
}

}  // namespace robocal::testing
