#include "simulation_test_util.h"

#include "robocal/nominal_model.h"

namespace robocal::testing {

std::unique_ptr<SimulatedCalibration> SimulateAndCalibrate(const SimulationOptions& options) {
  auto run = std::make_unique<SimulatedCalibration>();
  run->scenario = LoadDefaultScenario().value();
  run->simulation = Simulate(run->scenario, options).value();
  run->sensor = CreateScenarioSensor(run->scenario).value();
  const Dataset& dataset = run->simulation.dataset;
  CalibrationProblemInput& input = run->input;
  input.start = StateLayoutFor(dataset, *run->sensor);
  input.start.hand_eye = run->simulation.truth.hand_eye;
  input.start.world_base = run->simulation.truth.world_base;
  input.estimated = DefaultEstimatedNames(input.start, *run->sensor, /*with_offsets=*/true);
  input.captures = CapturesFromDataset(dataset);
  input.control_points = run->scenario.control_points;
  input.sensor = run->sensor.get();
  run->result = Calibrate(input, CalibrationOptions());
  return run;
}

}  // namespace robocal::testing
