#include "simulation_test_util.h"

#include "robocal/camera_calibration.h"
#include "robocal/plugin_context.h"

namespace robocal::testing {

std::unique_ptr<SimulatedCalibration> SimulateAndCalibrate(const SimulationOptions& options) {
  auto run = std::make_unique<SimulatedCalibration>();
  run->scenario = LoadDefaultScenario().value();
  run->simulation = Simulate(run->scenario, options).value();
  Dataset dataset = run->simulation.dataset;
  StatusOr<CameraCalibrationRun> calibration =
      RunCameraCalibration(&dataset, CameraCalibrationJob());
  if (!calibration.ok()) {
    run->sensor = CreateScenarioSensor(run->scenario).value();
    run->result = calibration.status();
    return run;
  }
  run->sensor = std::move(calibration->sensor);
  run->input = std::move(calibration->input);
  run->input.sensor = run->sensor.get();
  run->result = std::move(calibration->result);
  return run;
}

}  // namespace robocal::testing
