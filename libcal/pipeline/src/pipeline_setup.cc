#include "robocal/pipeline_setup.h"

#include "robocal/nominal_model.h"
#include "robocal/parameter_blocks.h"

namespace robocal {

StatusOr<SystemState> SensorStartState(const Dataset& dataset, const SensorModel& sensor) {
  SystemState start = StateLayoutFor(dataset, sensor);
  std::string error;
  std::vector<double> values;
  if (!sensor.StartValues(dataset.sensor.start, &values, &error)) {
    return Status::Error(dataset.path + ": " + error);
  }
  ROBOCAL_CHECK(values.size() == start.intrinsics.size(),
                "sensor " << sensor.Name() << " gave " << values.size() << " start values for "
                          << start.intrinsics.size() << " parameters");
  start.intrinsics = values;
  return start;
}

StatusOr<std::vector<std::string>> EstimatedParameterNames(const Dataset& dataset,
                                                           const SystemState& start,
                                                           const std::vector<std::string>& fix,
                                                           const std::vector<std::string>& free) {
  std::vector<std::string> names = DefaultFreeParameterNames(start, !dataset.HandEyeOnly());
  StatusOr<std::vector<std::string>> from_dataset =
      ApplyFixFree(start, names, dataset.options.fix, dataset.options.free,
                   dataset.path + ": calibration.fix/free");
  if (!from_dataset.ok()) return from_dataset.status();
  return ApplyFixFree(start, *from_dataset, fix, free, "--fix/--free");
}

}  // namespace robocal
