#include "robocal/camera_calibration.h"

#include <set>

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

Status CheckCameraCalibrationInput(const Dataset& dataset, const CameraCalibrationJob& job) {
  StatusOr<std::unique_ptr<ProjectiveSensor>> camera = DatasetCamera(dataset);
  if (!camera.ok()) return camera.status();
  return CheckCameraCalibrationInput(dataset, **camera, job);
}

Status CheckCameraCalibrationInput(const Dataset& dataset, const ProjectiveSensor& camera,
                                   const CameraCalibrationJob& job) {
  // The target definition is checked by its plugin even when explicit
  // control points make it unnecessary for pre-extracted captures.
  if (!dataset.target.plugin.empty() && !dataset.target.definition_file.empty()) {
    StatusOr<std::unique_ptr<PointTarget>> target = CreateDatasetTarget(dataset);
    if (!target.ok()) return target.status();
  }
  StatusOr<std::vector<ControlPoint>> control_points = DatasetControlPoints(dataset);
  if (!control_points.ok()) return control_points.status();
  std::set<int> ids;
  for (const ControlPoint& point : *control_points) ids.insert(point.id);
  for (size_t l = 0; l < dataset.stations.size(); ++l) {
    for (size_t k = 0; k < dataset.stations[l].captures.size(); ++k) {
      const Capture& capture = dataset.stations[l].captures[k];
      for (size_t i = 0; i < capture.points.size(); ++i) {
        if (ids.count(capture.points[i].id) != 0) continue;
        return Status::Error(dataset.path + ": stations[" + std::to_string(l) + "].captures[" +
                             std::to_string(k) + "].points[" + std::to_string(i) +
                             "][0]: expected the id of a control point of the target, got " +
                             std::to_string(capture.points[i].id));
      }
    }
  }
  StatusOr<SystemState> start = CameraStartState(dataset, camera);
  if (!start.ok()) return start.status();
  StatusOr<std::vector<std::string>> estimated = EstimatedParameterNames(dataset, *start, job);
  if (!estimated.ok()) return estimated.status();
  CalibrationProblemInput input;
  input.sensor = &camera;
  input.start = std::move(start).value();
  input.estimated = std::move(estimated).value();
  input.control_points = std::move(control_points).value();
  input.captures = CapturesFromDataset(dataset);
  if (input.captures.empty()) return Status::Ok();  // image captures: detection comes first
  return ValidateCalibrationInput(input).WithPrefix(dataset.path + ": ");
}

StatusOr<CameraCalibrationRun> RunCameraCalibration(Dataset* dataset,
                                                    const CameraCalibrationJob& job,
                                                    PipelineStage* stage) {
  ROBOCAL_CHECK(dataset != nullptr, "null dataset");
  if (stage != nullptr) *stage = PipelineStage::kInput;
  StatusOr<std::unique_ptr<ProjectiveSensor>> camera = DatasetCamera(*dataset);
  if (!camera.ok()) return camera.status();
  return RunCameraCalibration(dataset, std::move(camera).value(), job, stage);
}

StatusOr<CameraCalibrationRun> RunCameraCalibration(Dataset* dataset,
                                                    std::unique_ptr<ProjectiveSensor> camera,
                                                    const CameraCalibrationJob& job,
                                                    PipelineStage* stage) {
  ROBOCAL_CHECK(dataset != nullptr && camera != nullptr, "null dataset or camera");
  PipelineStage ignored;
  if (stage == nullptr) stage = &ignored;
  *stage = PipelineStage::kInput;
  ROBOCAL_RETURN_IF_ERROR(CheckCameraCalibrationInput(*dataset, *camera, job));
  CameraCalibrationRun run;
  run.sensor = std::move(camera);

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
  StatusOr<InitializationResult> initialization = InitializePoses(input, job.options.num_threads);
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
    // The gross errors are found on the raw centres (a bias is below 0.2 px),
    // the bias-correction rounds then run on the inliers. Not the
    // capture-level test: the uncorrected perspective bias (mean 0.02 px,
    // up to 0.1 px) is itself a systematic per-capture pattern, far above
    // the ~0.015 px point noise of detected circles, and would reject clean
    // captures (open: the capture-level test after the correction).
    OutlierRejectionOptions raw_rejection = job.outlier_rejection;
    raw_rejection.capture_test = false;
    StatusOr<GrossErrorScreening> screening =
        ScreenGrossErrors(input, job.options, raw_rejection);
    if (!screening.ok()) return screening.status();
    StatusOr<BiasCorrectedCalibration> corrected = CalibrateWithCircleBiasCorrection(
        screening->inliers, job.options, bias_options, std::move(screening->fit));
    if (!corrected.ok()) return corrected.status();
    run.bias = corrected->bias;
    run.result = std::move(corrected->result);
    NoteGrossErrors(job.outlier_rejection, screening->tested, screening->warnings, &run.result);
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
