// The one camera-calibration pipeline (paper Section 5), used by
// `robocal calibrate`, the benches and the tests:
//
//   dataset --> sensor and target from their plugins
//           --> detection of image captures (image_observations.h)
//           --> start values x^(0): nominal kinematics, zero offsets, the
//               sensor plugin's StartValues() from the dataset's sensor.start
//           --> the estimated set: the defaults of the parameter blocks,
//               then the dataset's calibration.fix/free, then the job's
//           --> initialisation of hand-eye and world-base poses (Section 5.4)
//           --> the Gauss-Markov adjustment (calibration.h) with
//               gross-error detection (gross_errors.h), then, for circular
//               marks detected in images, the circle-centre bias correction
//               rounds on the inliers (Section 5.6)
//           --> the result.
// No knowledge of a particular sensor or target lives here: defaults and
// start values come from the plugins and the parameter-block registry.
#pragma once

#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "robocal/calibration.h"
#include "robocal/dataset.h"
#include "robocal/gross_errors.h"
#include "robocal/image_observations.h"
#include "robocal/pipeline_setup.h"
#include "robocal/sensor_model.h"
#include "robocal/status.h"

namespace robocal {

struct CameraCalibrationJob {
  // Applied after the dataset's calibration.fix / calibration.free.
  std::vector<std::string> fix;
  std::vector<std::string> free;
  CalibrationOptions options;
  // Section 5.6: remove the perspective bias of circle centres detected here
  // in images; pre-extracted points only with correct_pre_extracted (a
  // simulated dataset holds projected circle centres already).
  bool bias_correction = true;
  bool correct_pre_extracted = false;
  // Gross-error detection (gross_errors.h), before any circle-centre bias
  // correction.
  OutlierRejectionOptions outlier_rejection;
};

struct CameraCalibrationRun {
  std::unique_ptr<ProjectiveSensor> sensor;  // the dataset's camera (input.sensor points here)
  CalibrationProblemInput input;             // what was adjusted, with the initialised start
  ImageDetectionSummary detection;           // images = 0 when the dataset has no images
  std::vector<std::string> initialization_notes;
  std::optional<BiasCorrectionSummary> bias;  // set when the bias correction ran
  CalibrationResult result;
};

// Every check the pipeline makes before the adjustment, in its order, and
// what `robocal validate` runs (one set of checks, docs/cli.md): the sensor
// plugin and its configuration, the target plugin and its definition, the
// control points, every observed point id on the target, the start values,
// the estimated set (calibration.fix/free, then the job's), and
// ValidateCalibrationInput on the captures with points. Image captures are
// checked by the loader (readable PNG header, size = sensor.image_size_px);
// their detection is not a check. RunCameraCalibration() starts with it.
Status CheckCameraCalibrationInput(const Dataset& dataset, const CameraCalibrationJob& job);
// The same with the dataset's camera already created (DatasetCamera).
Status CheckCameraCalibrationInput(const Dataset& dataset, const ProjectiveSensor& camera,
                                   const CameraCalibrationJob& job);

// Runs the pipeline on `dataset` (image captures get their detected points
// in place). On failure *stage (may be null) says where; the message names the
// dataset, the field or the capture.
StatusOr<CameraCalibrationRun> RunCameraCalibration(Dataset* dataset,
                                                    const CameraCalibrationJob& job,
                                                    PipelineStage* stage = nullptr);
// The same with the dataset's camera already created (DatasetCamera); the
// run owns it.
StatusOr<CameraCalibrationRun> RunCameraCalibration(Dataset* dataset,
                                                    std::unique_ptr<ProjectiveSensor> camera,
                                                    const CameraCalibrationJob& job,
                                                    PipelineStage* stage = nullptr);

// SensorStartState (pipeline_setup.h) of the camera.
StatusOr<SystemState> CameraStartState(const Dataset& dataset, const ProjectiveSensor& sensor);

// EstimatedParameterNames (pipeline_setup.h) with the job's fix / free.
StatusOr<std::vector<std::string>> EstimatedParameterNames(const Dataset& dataset,
                                                           const SystemState& start,
                                                           const CameraCalibrationJob& job);

}  // namespace robocal
