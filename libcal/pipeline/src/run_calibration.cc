#include "robocal/run_calibration.h"

#include <memory>

#include "robocal/plugin_context.h"

namespace robocal {
namespace {

// A camera dataset must not hold point clouds (the scan pipeline refuses the
// converse itself: MatchScans).
Status CheckCameraCaptures(const Dataset& dataset, const SensorModel& sensor) {
  for (const Station& station : dataset.stations) {
    for (const Capture& capture : station.captures) {
      if (capture.source == ObservationSource::kCloud) {
        return Status::Error(dataset.path + ": sensor: \"" + sensor.Name() +
                             "\" is a camera, but the dataset has point-cloud captures");
      }
    }
  }
  return Status::Ok();
}

// A robocal-dataset holds pixels or point clouds: its sensor must be a camera
// or a 3D point sensor. Other kinds have files of their own, which the
// sensor-kind registry hands to them (sensor_kind_registry.h).
Status CheckDatasetSensorKind(const Dataset& dataset, const SensorModel& sensor) {
  if (sensor.IsProjective() || sensor.AsPoint() != nullptr) return Status::Ok();
  return Status::Error(dataset.path + ": sensor.plugin: expected a camera or a 3D point sensor, got \"" +
                       sensor.Name() + "\" (another sensor kind, whose datasets have a format of their own: "
                       "docs/dataset-format.md)");
}

}  // namespace

const CalibrationResult& CalibrationRun::Result() const {
  return kind == SensorKind::kCamera ? camera->result : scan->result;
}

CalibrationResult& CalibrationRun::Result() {
  return kind == SensorKind::kCamera ? camera->result : scan->result;
}

int CalibrationRun::NumAdjustedCaptures() const {
  return static_cast<int>(kind == SensorKind::kCamera ? camera->input.captures.size()
                                                      : scan->input.scans.size());
}

const std::vector<std::string>& CalibrationRun::InitializationNotes() const {
  return kind == SensorKind::kCamera ? camera->initialization_notes : scan->initialization_notes;
}

CameraCalibrationJob CameraJobOf(const CalibrationJob& job) {
  CameraCalibrationJob camera = job.camera;
  camera.fix = job.fix;
  camera.free = job.free;
  camera.options = job.adjustment;
  camera.outlier_rejection = job.outlier_rejection;
  return camera;
}

ScanCalibrationJob ScanJobOf(const CalibrationJob& job) {
  ScanCalibrationJob scan = job.scan;
  scan.fix = job.fix;
  scan.free = job.free;
  scan.options.adjustment = job.adjustment;
  return scan;
}

StatusOr<SensorKind> DatasetSensorKind(const Dataset& dataset) {
  StatusOr<std::unique_ptr<SensorModel>> sensor = DatasetSensor(dataset);
  if (!sensor.ok()) return sensor.status();
  ROBOCAL_RETURN_IF_ERROR(CheckDatasetSensorKind(dataset, **sensor));
  if (!(*sensor)->IsProjective()) return SensorKind::kPointSensor;
  ROBOCAL_RETURN_IF_ERROR(CheckCameraCaptures(dataset, **sensor));
  return SensorKind::kCamera;
}

StatusOr<CalibrationRun> RunCalibration(Dataset* dataset, const CalibrationJob& job,
                                        PipelineStage* stage) {
  ROBOCAL_CHECK(dataset != nullptr, "null dataset");
  if (stage != nullptr) *stage = PipelineStage::kInput;
  StatusOr<std::unique_ptr<SensorModel>> sensor = DatasetSensor(*dataset);
  if (!sensor.ok()) return sensor.status();
  ROBOCAL_RETURN_IF_ERROR(CheckDatasetSensorKind(*dataset, **sensor));
  CalibrationRun run;
  if ((*sensor)->IsProjective()) {
    ROBOCAL_RETURN_IF_ERROR(CheckCameraCaptures(*dataset, **sensor));
    run.kind = SensorKind::kCamera;
    StatusOr<CameraCalibrationRun> camera =
        RunCameraCalibration(dataset, TakeProjective(&*sensor), CameraJobOf(job), stage);
    if (!camera.ok()) return camera.status();
    run.camera = std::move(camera).value();
  } else {
    run.kind = SensorKind::kPointSensor;
    StatusOr<ScanCalibrationRun> scan =
        RunScanCalibration(*dataset, TakePoint(&*sensor), ScanJobOf(job), stage);
    if (!scan.ok()) return scan.status();
    run.scan = std::move(scan).value();
  }
  run.Result().dataset_fingerprint = job.dataset_fingerprint;
  return run;
}

}  // namespace robocal
