// Residual diagnostics of a fit (docs/discovery.md "Residual diagnostics"):
// binned statistics of the residuals f(x^) - l along diagnostic variables,
// each bin with its count, mean and a 95 % confidence band:
//   radial:           signed radial component v . r^ vs radius from (u0, v0), px
//   image_x, image_y: dx vs column, dy vs row, px
//   capture_order:    RMS of |v| vs capture index (band from chi^2: RMS (1 +- 1.96 / sqrt(2 n)))
//   joint<i>_angle:   RMS of |v| vs the reading of joint i, rad
// and, with the model (input.sensor, control points, joint readings):
//   joint<i>_direction:       mean of v . g^_i vs the reading of joint i, rad,
//                             g^_i = (d pixel / d q_i) / |d pixel / d q_i| the image
//                             direction joint i moves the point; with a periodogram
//   joint<i>_gravity_torque:  mean of v . g^_i vs the gravity-torque proxy tau_i, N m
//   capture_time:             RMS of |v| vs the capture time t (CaptureObservations::time_s), s
//   target_tilt:              RMS of |v| vs the angle of the optical axis to the plate normal, rad
//   target_distance:          RMS of |v| vs the distance of the camera to the observed
//                             control points' centroid, m
//   target_x, target_y:       RMS of |v| vs the position of the control point on the target, m
// Means have the band mean +- 1.96 sd / sqrt(n).
//
// Periodogram of joint<i>_direction over the angle: for k = 1..6 the least-
// squares fit y = c + a sin(k q) + b cos(k q) of the projected residuals y,
//   amplitude A_k = sqrt(a^2 + b^2),  T_k = (a, b) N_ab (a, b)^T / s^2 ~ chi^2(2)
// (N_ab the normal matrix of (a, b) with c eliminated, s^2 the variance of y),
// p_k = exp(-T_k / 2); significant when p_k < 0.05 / 6 (Bonferroni over the
// six frequencies); threshold_px = the amplitude in the estimate's direction
// that reaches that level, A_k sqrt(T_thr / T_k), T_thr = -2 ln(0.05 / 6).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "robocal/calibration.h"

namespace robocal {

struct DiagnosticBin {
  double centre = 0.0;   // of the variable
  int count = 0;
  double value = 0.0;    // mean or RMS, px
  double lower = 0.0, upper = 0.0;  // 95 % band
};

// One frequency of a periodogram over a joint angle.
struct PeriodogramLine {
  int k = 0;                  // sin(k q), cos(k q)
  double amplitude_px = 0.0;  // A_k
  double threshold_px = 0.0;  // amplitude of significance (see above)
  double T = 0.0;             // ~ chi^2(2) under no structure
  double p = 1.0;
  bool significant = false;   // p < 0.05 / 6
};

constexpr int kPeriodogramMaxOrder = 6;
constexpr double kPeriodogramAlpha = 0.05;  // family-wise over k = 1..6

struct ResidualDiagnostic {
  std::string variable;   // "radial", "image_x", "capture_order", "joint2_angle", ...
  std::string statistic;  // "mean" | "rms"
  std::string unit;       // of the variable
  std::vector<DiagnosticBin> bins;
  std::vector<PeriodogramLine> periodogram;  // joint<i>_direction only
};

// The periodogram of samples y over angles q (rad), k = 1..max_order.
std::vector<PeriodogramLine> AnglePeriodogram(const std::vector<double>& q,
                                              const std::vector<double>& y,
                                              int max_order = kPeriodogramMaxOrder);

// From a result of Calibrate() on `input` (residuals by capture and point
// id); the model-based variables use result.state with the extensions it
// holds, and are left out when input.sensor is null or no point projects.
// f(x) - l of every point of `input`'s captures at `state` (with the
// extensions it holds), unweighted, px, indexed like CalibrationResult::residuals
// (capture index into input.captures, point id); captures whose points do not
// all project are left out.
std::vector<ObservationResidual> ResidualsAt(const CalibrationProblemInput& input,
                                             const SystemState& state);

std::vector<ResidualDiagnostic> ResidualDiagnostics(const CalibrationProblemInput& input,
                                                    const CalibrationResult& result,
                                                    const Eigen::Vector2d& image_centre_px,
                                                    int bins = 8);

}  // namespace robocal
