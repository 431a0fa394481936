#include "robocal/camera_calibration.h"

#include "robocal/initialization.h"
#include "robocal/nominal_model.h"
#include "robocal/parameter_blocks.h"
#include "robocal/pipeline_setup.h"
#include "robocal/plugin_context.h"

namespace robocal {

StatusOr<SystemState> CameraStartState(const Dataset& dataset, const ProjectiveSensor& sensor) {
  return SensorStartState(dataset, sensor);
}

StatusOr<std::vector<std::string>> EstimatedParameterNames(const Dataset& dataset,
                                                           const SystemState& start,
                                                           const CameraCalibrationJob& job) {
  return EstimatedParameterNames(dataset, start, job.fix, job.free);
}

StatusOr<CameraCalibrationRun> RunCameraCalibration(Dataset* dataset,
                                                    const CameraCalibrationJob& job,
                                                    PipelineStage* stage) {
  ROBOCAL_CHECK(dataset != nullptr, "null dataset");
  PipelineStage ignored;
  if (stage == nullptr) stage = &ignored;
  *stage = PipelineStage::kInput;
  CameraCalibrationRun run;
  StatusOr<std::unique_ptr<ProjectiveSensor>> camera = DatasetCamera(*dataset);
  if (!camera.ok()) return camera.status();
  run.sensor = std::move(camera).value();

  // Detection of the image captures (raw ellipse centres for circles).
  std::set<std::string> detected;
  if (dataset->HasUndetectedImages()) {
    StatusOr<std::unique_ptr<PointTarget>> target = CreateDatasetTarget(*dataset);
    if (!target.ok()) return target.status();
    *stage = PipelineStage::kDetection;
    StatusOr<ImageDetectionSummary> summary = DetectImageCaptures(**target, dataset);
    if (!summary.ok()) return summary.status();
    run.detection = std::move(summary).value();
    detected.insert(run.detection.detected_captures.begin(),
                    run.detection.detected_captures.end());
    *stage = PipelineStage::kInput;
  }

  CalibrationProblemInput& input = run.input;
  input.sensor = run.sensor.get();
  StatusOr<std::vector<ControlPoint>> control_points = DatasetControlPoints(*dataset);
  if (!control_points.ok()) return control_points.status();
  input.control_points = std::move(control_points).value();
  input.captures = CapturesFromDataset(*dataset);
  if (input.captures.empty()) {
    *stage = PipelineStage::kAdjustment;
    return Status::Error(dataset->path + ": no capture has observed points");
  }
  StatusOr<SystemState> start = CameraStartState(*dataset, *run.sensor);
  if (!start.ok()) return start.status();
  input.start = std::move(start).value();
  StatusOr<std::vector<std::string>> estimated = EstimatedParameterNames(*dataset, input.start, job);
  if (!estimated.ok()) return estimated.status();
  input.estimated = std::move(estimated).value();

  *stage = PipelineStage::kInitialization;
  StatusOr<InitializationResult> initialization = InitializePoses(input);
  if (!initialization.ok()) return initialization.status();
  run.initialization_notes = initialization->notes;
  input.start = initialization->state;

  *stage = PipelineStage::kAdjustment;
  BiasCorrectionOptions bias_options;
  bool any_corrected = false;
  for (const CaptureObservations& capture : input.captures) {
    const bool correct = detected.count(capture.label) != 0 || job.correct_pre_extracted;
    bias_options.correct_capture.push_back(correct);
    any_corrected |= correct;
  }
  if (job.bias_correction && any_corrected && HasCircularMarks(input.control_points)) {
    StatusOr<BiasCorrectedCalibration> corrected =
        CalibrateWithCircleBiasCorrection(input, job.options, bias_options);
    if (!corrected.ok()) return corrected.status();
    run.bias = corrected->bias;
    run.result = std::move(corrected->result);  // its notes end with the correction summary
  } else {
    StatusOr<CalibrationResult> result =
        CalibrateWithOutlierRejection(input, job.options, job.outlier_rejection);
    if (!result.ok()) return result.status();
    run.result = std::move(result).value();
  }
  *stage = PipelineStage::kDone;
  return run;
}

}  // namespace robocal
