// The one calibration entry for every sensor kind (issue 22): the dataset's
// sensor, created once from its plugin, chooses the pipeline
//
//   camera (pixels)        --> RunCameraCalibration (camera_calibration.h):
//                              detection, Gauss-Markov, gross errors,
//                              circle-centre bias correction
//   3D sensor (points)     --> RunScanCalibration (scan_pipeline.h):
//                              matching, preprocessing, Gauss-Helmert
//
// and what a job says for every kind (the estimated set's fix/free, the
// adjustment options, the dataset fingerprint) reaches either pipeline the
// same way. Front ends (robocal calibrate, evaluate, ...) call this instead
// of choosing themselves.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "robocal/camera_calibration.h"
#include "robocal/dataset.h"
#include "robocal/gross_errors.h"
#include "robocal/pipeline_setup.h"
#include "robocal/scan_pipeline.h"
#include "robocal/status.h"

namespace robocal {

enum class SensorKind { kCamera, kPointSensor };

struct CalibrationJob {
  // Applied after the dataset's calibration.fix / calibration.free.
  std::vector<std::string> fix;
  std::vector<std::string> free;
  // Of every adjustment (3D: of each outer iteration): iteration limit,
  // sigma-step tolerance, threads, significance level.
  AdjustmentOptions adjustment;
  // Recorded in the result (robocal/fingerprint.h; computed by the front
  // end, which reads the files); empty: none.
  std::string dataset_fingerprint;
  // Data snooping of the observations (gross_errors.h): of the camera's
  // points and captures, and of a registered kind's observations and
  // captures (sensor_kind_registry.h). The 3D path tests its scans while
  // matching (ScanCalibrationJob).
  OutlierRejectionOptions outlier_rejection;
  // What only one kind has. Their fix, free, adjustment and gross-error
  // options are replaced by the fields above.
  CameraCalibrationJob camera;  // bias correction, point selection
  ScanCalibrationJob scan;      // point selection, matching, correspondences
};

struct CalibrationRun {
  SensorKind kind = SensorKind::kCamera;
  std::optional<CameraCalibrationRun> camera;  // kind == kCamera
  std::optional<ScanCalibrationRun> scan;      // kind == kPointSensor

  const CalibrationResult& Result() const;
  CalibrationResult& Result();
  // Images or scans in the adjustment.
  int NumAdjustedCaptures() const;
  const std::vector<std::string>& InitializationNotes() const;
};

// The camera job and the scan job that RunCalibration passes on.
CameraCalibrationJob CameraJobOf(const CalibrationJob& job);
ScanCalibrationJob ScanJobOf(const CalibrationJob& job);

// The dataset's sensor kind; errors: the sensor plugin's ("<dataset>:
// sensor: ..."), or a camera with point-cloud captures.
StatusOr<SensorKind> DatasetSensorKind(const Dataset& dataset);

// Runs the pipeline of the dataset's sensor kind (image captures of a camera
// dataset get their detected points in place). On failure *stage (may be
// null) says where; the message names the dataset, the field or the capture.
StatusOr<CalibrationRun> RunCalibration(Dataset* dataset, const CalibrationJob& job,
                                        PipelineStage* stage = nullptr);

}  // namespace robocal
