// The one 3D-sensor calibration pipeline (paper Section 6), used by
// `robocal calibrate`, `robocal evaluate`, the benches and the tests; the
// camera pipeline's twin (camera_calibration.h), sharing its start values and
// parameter selection (pipeline_setup.h):
//
//   dataset --> point sensor and surface target from their plugins
//           --> each capture's cloud read (point_cloud_io.h); a cloud far
//               larger than the object is refused as being in another unit
//           --> surface matching (scan_matching.h): without a prediction
//               (global) for a station's first scans; once a station has
//               `global_scans_per_station` matched scans its hand-eye and
//               world-base poses are initialised from them and the other
//               scans are matched with the prediction
//               T_s_w = T_s_t T_b_t(q)^-1 T_b_w (global again if that fails)
//           --> the noise measured in the scans against the sensor's stated
//               sigma: more than 1.5 times apart, every scan is matched
//               again with the measured one, and a note says so (scan_noise.h)
//           --> Section 6.5 preprocessing (~500 points per scan, face ids)
//           --> a scan without the object is left out with a note, never fatal
//           --> start values and the estimated set as for cameras
//           --> initialisation: object pose per scan -> Daniilidis per
//               station -> world-base averaged (InitializeScanPoses)
//           --> (gaussian point selection, the default) each point assigned
//               by the interior rule at the matched pose, ~500 spread over
//               the faces (InteriorFaceAssignment, SpreadOverFaces)
//           --> the Gauss-Helmert adjustment (CalibrateScans) with the
//               target's SurfaceIndex as the correspondence callback (kept
//               once a re-assignment changes no face, or after
//               options.max_reassignments outer iterations)
//           --> the result, with notes on left-out scans and re-assigned
//               correspondences.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "robocal/calibration.h"
#include "robocal/dataset.h"
#include "robocal/pipeline_setup.h"
#include "robocal/scan_calibration.h"
#include "robocal/scan_matching.h"
#include "robocal/scan_noise.h"
#include "robocal/sensor_model.h"
#include "robocal/status.h"
#include "robocal/surface_index.h"
#include "robocal/target_model.h"

namespace robocal {

// ScanCalibrationOptions with selection.rule = kGaussian.
inline ScanCalibrationOptions GaussianSelectionOptions() {
  ScanCalibrationOptions options;
  options.selection.rule = ScanPointRule::kGaussian;
  return options;
}

struct ScanCalibrationJob {
  // Applied after the dataset's calibration.fix / calibration.free.
  std::vector<std::string> fix;
  std::vector<std::string> free;
  // Estimate hand-eye and world-base poses only, the offsets fixed at 0
  // (the nominal model of the evaluation, as CalibrateNominalModel for cameras).
  bool nominal_kinematics = false;
  // The pipeline's point selection defaults to the Gaussian-consistent rule
  // (docs/scan-pipeline.md "Point selection"); the adjustment's own default
  // (ScanPointSelection) keeps the given points.
  ScanCalibrationOptions options = GaussianSelectionOptions();
  // point_sigma_m 0 (the default): taken from the sensor (MatchingOptionsFor).
  SurfaceMatcherOptions matching;
  // Matched scans per station found without a prediction before the
  // station's poses are initialised and the prediction is used (>= 3, the
  // hand-eye method's minimum).
  int global_scans_per_station = 3;
  // The correspondence callback assigns a point to the nearest used face
  // within this distance (else it is left out of that iteration).
  double correspondence_distance_m = 0.01;
  // The interior rule's edge margin (scan_correspondence.h,
  // InteriorFaceAssignment): a point is assigned to a face only when its
  // projection lies this far inside the face. Negative (the default):
  // DefaultEdgeMargin from the sensor's sigma (MatchingOptionsFor) and the
  // selection's sigma_factor for the gaussian selection, 0 (the plain
  // nearest face) for the paper's; 0: off.
  double edge_margin_m = -1.0;
  // The captures' clouds in dataset order (station by station), instead of
  // reading their cloud files: a simulation kept in memory
  // (SimulatedCapture::cloud_s). Not owned; null: read the files.
  const std::vector<std::vector<Eigen::Vector3d>>* clouds_s = nullptr;
};

// What happened to one capture's cloud.
struct ScanCaptureReport {
  std::string label;       // "stations[0].captures[3]"
  std::string cloud_file;
  bool used = false;       // the object was found; the scan is in the adjustment
  bool global = false;     // matched without a prediction
  int cloud_points = 0;    // valid points read
  int points = 0;          // after the preprocessing
  double read_seconds = 0.0;
  double match_seconds = 0.0;  // matching and preprocessing
  std::string message;     // why it was left out, or the matcher's notes
};

struct ScanCalibrationRun {
  std::unique_ptr<PointSensor> sensor;     // input.sensor points here
  std::unique_ptr<SurfaceTarget> target;
  std::shared_ptr<const SurfaceIndex> index;  // the correspondence callback's
  ScanCalibrationInput input;              // what was adjusted, with the initialised start
  std::vector<ScanCaptureReport> captures; // every cloud capture, dataset order
  std::vector<std::string> initialization_notes;
  ScanNoiseEstimate noise;                 // MatchedScans::noise
  double gate_sigma_m = 0.0;               // the matcher's point_sigma_m as used
  CalibrationResult result;

  int NumLeftOut() const;
};

// The input stages of the pipeline, what `robocal validate` runs too: the
// sensor and target from their plugins, every cloud read and unit-checked,
// and every scan matched (global for a station's first scans, then with the
// prediction) and preprocessed. A scan without the object is a capture with
// used = false and its reason in `message`; no scan with the object, an
// unreadable cloud or one in another unit is an error naming the file or
// the dataset.
struct MatchedScans {
  std::unique_ptr<PointSensor> sensor;
  std::unique_ptr<SurfaceTarget> target;
  std::shared_ptr<const SurfaceIndex> index;
  SystemState start;                         // SensorStartState
  std::vector<ScanCaptureReport> captures;   // every cloud capture, dataset order
  std::vector<int> stations;                 // station of each capture
  std::vector<const Capture*> dataset_captures;  // into the dataset
  std::vector<ScanMatch> matches;            // of each capture
  // As used: point_sigma_m from the sensor, or the noise measured in the
  // scans when the two disagree (scan_noise.h; then every scan was matched
  // again with it, and `notes` says so).
  SurfaceMatcherOptions matching;
  ScanNoiseEstimate noise;                   // measured against the sensor's sigma
  std::vector<std::string> notes;            // for result.json's notes
};
StatusOr<MatchedScans> MatchScans(const Dataset& dataset, const ScanCalibrationJob& job);
// The same with the dataset's point sensor already created (DatasetPointSensor).
StatusOr<MatchedScans> MatchScans(const Dataset& dataset, std::unique_ptr<PointSensor> sensor,
                                  const ScanCalibrationJob& job);

// `given` with point_sigma_m from the sensor's PointCovariance at depth_m
// on the optical axis (sqrt(trace / 3)) unless `given` states it.
SurfaceMatcherOptions MatchingOptionsFor(const SurfaceMatcherOptions& given, const PointSensor& sensor,
                                         double depth_m);

// Runs the pipeline on `dataset` (every capture must be a cloud). On failure
// *stage (may be null) says where: kInput for unreadable, empty or truncated
// clouds, clouds in another unit and no scan with the object; the message
// names the file or the dataset.
StatusOr<ScanCalibrationRun> RunScanCalibration(const Dataset& dataset,
                                                const ScanCalibrationJob& job,
                                                PipelineStage* stage = nullptr);
// The same with the dataset's point sensor already created; the run owns it.
StatusOr<ScanCalibrationRun> RunScanCalibration(const Dataset& dataset,
                                                std::unique_ptr<PointSensor> sensor,
                                                const ScanCalibrationJob& job,
                                                PipelineStage* stage = nullptr);

// The nominal model of the evaluation from a finished run: the same matched
// scans and initialisation, hand-eye and world-base poses adjusted with the
// offsets fixed at 0 (as CalibrateNominalModel for cameras).
StatusOr<CalibrationResult> CalibrateNominalScanModel(const ScanCalibrationRun& run,
                                                      const ScanCalibrationJob& job);

// True when every capture of the dataset is a point cloud.
bool IsCloudDataset(const Dataset& dataset);

// The unit check: an error naming `file` when the cloud's bounding box is
// larger than max_extent_factor object diameters (a cloud in millimetres is
// 1000 times too large).
Status CheckCloudUnits(const std::string& file, const std::vector<Eigen::Vector3d>& points,
                       double object_diameter_m, double max_extent_factor);

// The edge margin `job` asks for at point noise sigma_m (see
// ScanCalibrationJob::edge_margin_m).
double EdgeMarginFor(const ScanCalibrationJob& job, const SurfaceIndex& index, double sigma_m);

// FaceAssignment through `index`: the nearest used face within max_distance_m.
FaceAssignment SurfaceIndexAssignment(std::shared_ptr<const SurfaceIndex> index,
                                      double max_distance_m);

}  // namespace robocal
