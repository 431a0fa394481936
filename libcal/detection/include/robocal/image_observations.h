// Image captures -> observations (docs/adjustment.md "Image datasets and
// circle-centre bias"):
//
//   1. detection: the dataset's target plugin finds and identifies the
//      control points in every image capture; an image without the target is
//      one line in the summary and the capture is skipped;
//   2. the perspective bias of circle centres (paper Section 5.6): the
//      detector measures ellipse centres, the adjustment models projected
//      circle centres pi(T_s_w p_w). After a first adjustment on the raw
//      ellipse centres, each circular mark's bias b (circle_bias.h) is
//      computed with the estimated camera i^ and pose
//        T_s_w = T_s_t * T_t_b(q, Delta^) * T_b_w,l        (eq. 19)
//      of its capture, the observation is corrected to l - b, and the
//      adjustment is re-run from the previous solution, until the biases
//      change by less than a tolerance (usually 1-2 rounds).
#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "robocal/calibration.h"
#include "robocal/dataset.h"
#include "robocal/status.h"
#include "robocal/target_model.h"

namespace robocal {

struct ImageDetectionSummary {
  int images = 0;            // image captures looked at
  int detected = 0;          // ... in which the target was found
  int points = 0;            // control points identified in all images
  // Labels "stations[l].captures[k]" of the captures whose points were
  // detected here (CaptureObservations::label of CapturesFromDataset): their
  // points are raw ellipse centres.
  std::vector<std::string> detected_captures;
  // One line per image without the target:
  // "stations[0].captures[3] (img/0003.png): target not found: <reason>".
  std::vector<std::string> skipped;
};

// One image of DetectImages.
struct ImageDetectionResult {
  Status read;          // "<file>: cannot read image ..." when unreadable
  Detection detection;  // default (found = false) when unreadable
};

// Called once per image (also an unreadable one) right after its detection,
// on the worker thread that detected it: calls run concurrently and must be
// thread-safe. A non-OK status stops the run (images not yet started are not
// detected) and is what DetectImages returns.
using DetectedImageCallback = std::function<Status(
    std::size_t index, const GrayImage& image, const ImageDetectionResult& result)>;

// The project's one detection loop. Detects the target in each of
// `image_files` on targets.size() threads (std::thread; none when there is
// one target): thread t calls only targets[t]->Detect, so plugins need not
// make Detect thread-safe; threads take the next image index from a shared
// counter. result[i] belongs to image_files[i] (input order); each detection
// depends only on its image, so the results do not depend on the number of
// threads or their timing. An unreadable image is a result with a read
// error, not a failure. Errors: the first error of `on_detected`, or an
// exception thrown by a plugin ("<file>: detection failed: <what>").
StatusOr<std::vector<ImageDetectionResult>> DetectImages(
    const std::vector<const PointTarget*>& targets, const std::vector<std::string>& image_files,
    const DetectedImageCallback& on_detected = nullptr);

// Fills the points of every image capture (source kImage, no points yet) of
// `dataset` in place with `target`'s detection. Captures whose image shows no
// target keep no points (CapturesFromDataset skips them). Detection runs
// through DetectImages, on one thread per element of `targets` (the one-target
// overload: serial). Error: an image file that cannot be read (the message
// names it and the first such capture).
StatusOr<ImageDetectionSummary> DetectImageCaptures(const std::vector<const PointTarget*>& targets,
                                                    Dataset* dataset);
StatusOr<ImageDetectionSummary> DetectImageCaptures(const PointTarget& target, Dataset* dataset);

// True when some control point is a circular mark (radius > 0).
bool HasCircularMarks(const std::vector<ControlPoint>& control_points);

// T_s_w of one capture in `state` (eq. 19): T_s_t * T_b_t^-1 * T_b_w,l, with
// T_b_t from the forward kinematics of the joints or the given flange pose.
Rigid3d CaptureSensorFromWorld(const SystemState& state, const CaptureObservations& capture);

struct BiasCorrectionOptions {
  // Stop when no bias changed by more than this between two rounds, px.
  double tolerance_px = 1e-4;
  // Upper bound on correction rounds (each one is an adjustment).
  int max_rounds = 5;
  int boundary_points = 64;  // circle points projected per bias (circle_bias.h)
  // Which captures hold ellipse centres, one flag per input capture; empty =
  // all. Points that are already projected circle centres (a simulated
  // observation-level dataset) must not be corrected.
  std::vector<bool> correct_capture;

  bool IsValid(std::string* error) const;
};

struct BiasCorrectionSummary {
  int rounds = 0;             // adjustments after the first (uncorrected) one
  bool converged = false;     // last change < tolerance_px
  int corrected_points = 0;   // observations of circular marks
  double mean_correction_px = 0.0;  // mean |b| of the final correction
  double max_correction_px = 0.0;   // max |b|
  double last_change_px = 0.0;      // max |b_k - b_{k-1}| of the last round
  double sigma0_uncorrected = 0.0;  // sigma0 of the first adjustment, px
};

struct BiasCorrectedCalibration {
  CalibrationResult result;    // the final adjustment (on corrected points)
  BiasCorrectionSummary bias;  // rounds = 0 when no point is circular
};

// One line for the summary and result.json notes, e.g. "circle-centre bias
// correction: 5617 points corrected, mean 0.0255 px, max 0.1351 px; 1
// round(s), last change 4.7e-05 px; sigma0 0.0155 -> 0.0154 px".
std::string DescribeBiasCorrection(const BiasCorrectionSummary& bias, double sigma0);

// Calibrate(input) on the raw points, then the bias-correction rounds above.
// Only control points with radius > 0 of the selected captures are corrected.
// When points were corrected, result.notes ends with DescribeBiasCorrection(). Errors: those of
// Calibrate(), or a bias that cannot be computed (mark behind the camera).
StatusOr<BiasCorrectedCalibration> CalibrateWithCircleBiasCorrection(
    const CalibrationProblemInput& input, const CalibrationOptions& options,
    const BiasCorrectionOptions& bias_options);

// The bias-correction rounds above from `raw_fit`, a Calibrate() of `input`
// on the raw points already made (the last fit of the gross-error screening,
// gross_errors.h, whose rejected points and captures the result keeps).
StatusOr<BiasCorrectedCalibration> CalibrateWithCircleBiasCorrection(
    const CalibrationProblemInput& input, const CalibrationOptions& options,
    const BiasCorrectionOptions& bias_options, CalibrationResult raw_fit);

}  // namespace robocal
