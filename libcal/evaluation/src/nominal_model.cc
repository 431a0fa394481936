#include "robocal/nominal_model.h"

#include <algorithm>

#include "robocal/parameter_blocks.h"

#include "robocal/parameter_selection.h"

namespace robocal {

std::vector<double> CaptureTimes(const Dataset& dataset) {
  std::vector<double> times;
  bool all_timed = true;
  for (const Station& station : dataset.stations) {
    for (const Capture& capture : station.captures) {
      all_timed &= capture.time_s.has_value();
      times.push_back(capture.time_s.value_or(0.0));
    }
  }
  if (times.empty()) return times;
  if (!all_timed) {
    for (size_t k = 0; k < times.size(); ++k) times[k] = static_cast<double>(k);
    return times;
  }
  const double first = *std::min_element(times.begin(), times.end());
  for (double& t : times) t -= first;
  return times;
}

std::vector<CaptureObservations> CapturesFromDataset(const Dataset& dataset) {
  std::vector<CaptureObservations> captures;
  const std::vector<double> times = CaptureTimes(dataset);
  size_t order = 0;
  for (size_t l = 0; l < dataset.stations.size(); ++l) {
    const Station& station = dataset.stations[l];
    for (size_t k = 0; k < station.captures.size(); ++k, ++order) {
      const Capture& capture = station.captures[k];
      if (capture.points.empty()) continue;
      CaptureObservations observations;
      observations.station = static_cast<int>(l);
      observations.joints = capture.joints;
      observations.T_b_t = capture.T_b_t;
      observations.points = capture.points;
      observations.weights = capture.point_weights;
      observations.time_s = times[order];
      observations.label =
          "stations[" + std::to_string(l) + "].captures[" + std::to_string(k) + "]";
      captures.push_back(std::move(observations));
    }
  }
  return captures;
}

SystemState StateLayoutFor(const Dataset& dataset, const SensorModel& sensor) {
  SystemState state;
  state.robot = dataset.robot;
  state.offsets.assign(static_cast<size_t>(kParametersPerJoint * dataset.robot.NumJoints()), 0.0);
  state.world_base.assign(dataset.stations.size(), Pose6d::Zero());
  SetIntrinsicLayout(sensor, &state);
  for (size_t k = 0; k < state.intrinsic_names.size(); ++k) {
    const auto it = dataset.sensor.start.find(state.intrinsic_names[k]);
    state.intrinsics[k] = it == dataset.sensor.start.end() ? 0.0 : it->second;
  }
  return state;
}

StatusOr<CalibrationResult> CalibrateNominalModel(const Dataset& dataset, const ProjectiveSensor& sensor,
                                                  const std::vector<ControlPoint>& control_points,
                                                  const SystemState& start) {
  CalibrationProblemInput input;
  input.start = start;
  input.start.offsets.assign(static_cast<size_t>(kParametersPerJoint * start.robot.NumJoints()),
                             0.0);
  input.estimated = DefaultFreeParameterNames(input.start, /*with_offsets=*/false);
  input.captures = CapturesFromDataset(dataset);
  input.control_points = control_points;
  input.sensor = &sensor;
  CalibrationOptions options;
  StatusOr<CalibrationResult> result = Calibrate(input, options);
  if (!result.ok()) return result.status().WithPrefix("nominal model (hand-eye calibration): ");
  return result;
}

}  // namespace robocal
