// Detection of image captures and the circle-centre bias correction loop
// (robocal/image_observations.h; paper Section 5.6).
#include "robocal/image_observations.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <exception>
#include <mutex>
#include <optional>
#include <thread>
#include <unordered_map>

#include "robocal/circle_bias.h"
#include "robocal/image_renderer.h"

namespace robocal {

StatusOr<std::vector<ImageDetectionResult>> DetectImages(
    const std::vector<const PointTarget*>& targets, const std::vector<std::string>& image_files,
    const DetectedImageCallback& on_detected) {
  ROBOCAL_CHECK(!targets.empty(), "no target to detect with");
  std::vector<ImageDetectionResult> results(image_files.size());
  std::atomic<size_t> next{0};
  std::mutex error_mutex;
  std::optional<Status> first_error;
  auto worker = [&](const PointTarget& target) {
    for (size_t i = next++; i < image_files.size(); i = next++) {
      ImageDetectionResult& result = results[i];
      Status status = Status::Ok();
      try {
        StatusOr<GrayImage> image = ReadGrayImage(image_files[i]);
        if (image.ok()) {
          result.detection = target.Detect(*image);
        } else {
          result.read = image.status();
        }
        if (on_detected) status = on_detected(i, image.ok() ? *image : GrayImage(), result);
      } catch (const std::exception& e) {
        status = Status::Error(image_files[i] + ": detection failed: " + e.what());
      }
      if (!status.ok()) {
        const std::lock_guard<std::mutex> lock(error_mutex);
        if (!first_error) first_error = status;
        next = image_files.size();
      }
    }
  };
  if (targets.size() == 1) {
    worker(*targets[0]);
  } else {
    std::vector<std::thread> threads;
    for (const PointTarget* target : targets) threads.emplace_back(worker, std::cref(*target));
    for (std::thread& thread : threads) thread.join();
  }
  if (first_error) return *first_error;
  return results;
}

StatusOr<ImageDetectionSummary> DetectImageCaptures(const std::vector<const PointTarget*>& targets,
                                                    Dataset* dataset) {
  ROBOCAL_CHECK(dataset != nullptr, "dataset is null");
  std::vector<Capture*> captures;
  std::vector<std::string> labels, files;
  for (size_t l = 0; l < dataset->stations.size(); ++l) {
    for (size_t k = 0; k < dataset->stations[l].captures.size(); ++k) {
      Capture& capture = dataset->stations[l].captures[k];
      if (capture.source != ObservationSource::kImage || !capture.points.empty()) continue;
      captures.push_back(&capture);
      labels.push_back("stations[" + std::to_string(l) + "].captures[" + std::to_string(k) + "]");
      files.push_back(capture.image_file);
    }
  }
  StatusOr<std::vector<ImageDetectionResult>> results = DetectImages(targets, files);
  if (!results.ok()) return Status::Error(dataset->path + ": " + results.message());
  ImageDetectionSummary summary;
  for (size_t j = 0; j < captures.size(); ++j) {
    const ImageDetectionResult& result = (*results)[j];
    if (!result.read.ok()) {
      return Status::Error(dataset->path + ": " + labels[j] + ".image: " + result.read.message());
    }
  }
  for (size_t j = 0; j < captures.size(); ++j) {
    Capture& capture = *captures[j];
    const Detection& detection = (*results)[j].detection;
    ++summary.images;
    if (!detection.found || detection.points.empty()) {
      summary.skipped.push_back(labels[j] + " (" + capture.image_file + "): target not found" +
                                (detection.message.empty() ? "" : ": " + detection.message));
      continue;
    }
    capture.points = detection.points;
    summary.detected_captures.push_back(labels[j]);
    // Weights given for an image capture cannot refer to detected points.
    if (capture.point_weights.size() != capture.points.size()) capture.point_weights.clear();
    ++summary.detected;
    summary.points += static_cast<int>(capture.points.size());
  }
  return summary;
}

StatusOr<ImageDetectionSummary> DetectImageCaptures(const PointTarget& target, Dataset* dataset) {
  return DetectImageCaptures(std::vector<const PointTarget*>{&target}, dataset);
}

bool HasCircularMarks(const std::vector<ControlPoint>& control_points) {
  return std::any_of(control_points.begin(), control_points.end(),
                     [](const ControlPoint& point) { return point.radius > 0.0; });
}

// T_s_w = T_s_t * T_t_b * T_b_w,l   (eq. 19), T_t_b = (T_b_t)^-1.
Rigid3d CaptureSensorFromWorld(const SystemState& state, const CaptureObservations& capture) {
  const Rigid3d T_b_t = capture.T_b_t ? *capture.T_b_t : state.T_b_t(*capture.joints);
  return SensorFromWorld(state.T_s_t(), T_b_t, state.T_b_w(capture.station));
}

bool BiasCorrectionOptions::IsValid(std::string* error) const {
  if (!(tolerance_px > 0.0)) {
    *error = "tolerance_px: expected > 0";
    return false;
  }
  if (max_rounds < 1) {
    *error = "max_rounds: expected >= 1";
    return false;
  }
  if (boundary_points < 8) {
    *error = "boundary_points: expected >= 8";
    return false;
  }
  return true;
}

namespace {

bool IsSelected(const BiasCorrectionOptions& options, size_t capture) {
  return options.correct_capture.empty() || options.correct_capture[capture];
}

// b per observed point of every capture (zero for points without a radius),
// from the estimated `state`: b = centre(ellipse of the projected circle)
// - pi(T_s_w p_w)  (circle_bias.h).
// Captures not selected (BiasCorrectionOptions::correct_capture) get zeros.
StatusOr<std::vector<std::vector<Eigen::Vector2d>>> ComputeBiases(
    const CalibrationProblemInput& input, const SystemState& state,
    const std::unordered_map<int, const ControlPoint*>& by_id,
    const BiasCorrectionOptions& options) {
  const int boundary_points = options.boundary_points;
  std::vector<std::vector<Eigen::Vector2d>> biases(input.captures.size());
  for (size_t j = 0; j < input.captures.size(); ++j) {
    const CaptureObservations& capture = input.captures[j];
    biases[j].assign(capture.points.size(), Eigen::Vector2d::Zero());
    if (!IsSelected(options, j)) continue;
    const Rigid3d T_s_w = CaptureSensorFromWorld(state, capture);
    for (size_t k = 0; k < capture.points.size(); ++k) {
      const auto it = by_id.find(capture.points[k].id);
      if (it == by_id.end() || it->second->radius <= 0.0) continue;
      StatusOr<Eigen::Vector2d> bias = CircleCentreBias(*input.sensor, state.intrinsics.data(),
                                                        T_s_w, *it->second, boundary_points);
      if (!bias.ok()) {
        return Status::Error(capture.label + ": point " + std::to_string(capture.points[k].id) +
                             ": circle-centre bias: " + bias.message());
      }
      biases[j][k] = *bias;
    }
  }
  return biases;
}

}  // namespace

std::string DescribeBiasCorrection(const BiasCorrectionSummary& bias, double sigma0) {
  char text[320];
  std::snprintf(text, sizeof(text),
                "circle-centre bias correction: %d points corrected, mean %.4f px, max %.4f px; "
                "%d round(s), last change %.2g px%s; sigma0 %.4f -> %.4f px",
                bias.corrected_points, bias.mean_correction_px, bias.max_correction_px,
                bias.rounds, bias.last_change_px, bias.converged ? "" : " (NOT converged)",
                bias.sigma0_uncorrected, sigma0);
  return text;
}

StatusOr<BiasCorrectedCalibration> CalibrateWithCircleBiasCorrection(
    const CalibrationProblemInput& input, const CalibrationOptions& options,
    const BiasCorrectionOptions& bias_options) {
  StatusOr<CalibrationResult> first = Calibrate(input, options);
  if (!first.ok()) return first.status();
  return CalibrateWithCircleBiasCorrection(input, options, bias_options, std::move(first).value());
}

StatusOr<BiasCorrectedCalibration> CalibrateWithCircleBiasCorrection(
    const CalibrationProblemInput& input, const CalibrationOptions& options,
    const BiasCorrectionOptions& bias_options, CalibrationResult raw_fit) {
  std::string error;
  ROBOCAL_CHECK(bias_options.IsValid(&error), error);
  ROBOCAL_CHECK(input.sensor != nullptr, "input.sensor is null");
  ROBOCAL_CHECK(bias_options.correct_capture.empty() ||
                    bias_options.correct_capture.size() == input.captures.size(),
                "correct_capture has " << bias_options.correct_capture.size() << " flags for "
                                       << input.captures.size() << " captures");

  BiasCorrectedCalibration out;
  out.result = std::move(raw_fit);
  out.bias.sigma0_uncorrected = out.result.sigma0;

  std::unordered_map<int, const ControlPoint*> by_id;
  for (const ControlPoint& point : input.control_points) by_id[point.id] = &point;
  for (size_t j = 0; j < input.captures.size(); ++j) {
    if (!IsSelected(bias_options, j)) continue;
    for (const ImagePoint& point : input.captures[j].points) {
      const auto it = by_id.find(point.id);
      if (it != by_id.end() && it->second->radius > 0.0) ++out.bias.corrected_points;
    }
  }
  if (out.bias.corrected_points == 0) {
    out.bias.converged = true;
    return out;
  }

  // Each round corrects the RAW observations with the biases of the current
  // solution (never cumulatively): l_corrected = l_raw - b(x^).
  std::vector<std::vector<Eigen::Vector2d>> previous(input.captures.size());
  for (size_t j = 0; j < input.captures.size(); ++j) {
    previous[j].assign(input.captures[j].points.size(), Eigen::Vector2d::Zero());
  }
  CalibrationProblemInput corrected = input;
  for (int round = 1; round <= bias_options.max_rounds; ++round) {
    StatusOr<std::vector<std::vector<Eigen::Vector2d>>> biases =
        ComputeBiases(input, out.result.state, by_id, bias_options);
    if (!biases.ok()) return biases.status();
    double change = 0.0;
    for (size_t j = 0; j < input.captures.size(); ++j) {
      for (size_t k = 0; k < input.captures[j].points.size(); ++k) {
        change = std::max(change, ((*biases)[j][k] - previous[j][k]).norm());
        corrected.captures[j].points[k].p_i = input.captures[j].points[k].p_i - (*biases)[j][k];
      }
    }
    previous = std::move(biases).value();
    out.bias.last_change_px = change;
    if (change < bias_options.tolerance_px) {
      // The current solution was computed on points corrected with biases
      // that differ from these by < tolerance: done without another solve.
      out.bias.converged = true;
      break;
    }
    corrected.start = out.result.state;
    StatusOr<CalibrationResult> next = Calibrate(corrected, options);
    if (!next.ok()) {
      return next.status().WithPrefix("bias-correction round " + std::to_string(round) + ": ");
    }
    next->rejected_points = std::move(out.result.rejected_points);
    next->rejected_captures = std::move(out.result.rejected_captures);
    out.result = std::move(next).value();
    out.bias.rounds = round;
  }

  double sum = 0.0, max = 0.0;
  for (size_t j = 0; j < input.captures.size(); ++j) {
    if (!IsSelected(bias_options, j)) continue;
    for (size_t k = 0; k < input.captures[j].points.size(); ++k) {
      const auto it = by_id.find(input.captures[j].points[k].id);
      if (it == by_id.end() || it->second->radius <= 0.0) continue;
      const double norm = previous[j][k].norm();
      sum += norm;
      max = std::max(max, norm);
    }
  }
  out.bias.mean_correction_px = sum / out.bias.corrected_points;
  out.bias.max_correction_px = max;
  out.result.notes.push_back(DescribeBiasCorrection(out.bias, out.result.sigma0));
  return out;
}

}  // namespace robocal
