#include "robocal/residual_diagnostics.h"

#include <algorithm>
#include <cmath>
#include <map>

#include <Eigen/LU>

#include "robocal/effect_library.h"
#include "robocal/parameter_blocks.h"
#include "robocal/reprojection_cost.h"

namespace robocal {
namespace {

struct Sample {
  double x;  // the variable
  double y;  // the residual statistic's sample (signed component, or |v|^2 for RMS)
};

ResidualDiagnostic Bin(const std::string& variable, const std::string& statistic,
                       const std::string& unit, std::vector<Sample> samples, int bins) {
  ResidualDiagnostic diagnostic{variable, statistic, unit, {}, {}};
  if (samples.empty() || bins < 1) return diagnostic;
  double lo = samples[0].x, hi = samples[0].x;
  for (const Sample& s : samples) lo = std::min(lo, s.x), hi = std::max(hi, s.x);
  const double width = hi > lo ? (hi - lo) / bins : 1.0;
  std::vector<std::vector<double>> values(static_cast<size_t>(bins));
  for (const Sample& s : samples) {
    const int b = std::min(bins - 1, static_cast<int>((s.x - lo) / width));
    values[static_cast<size_t>(b)].push_back(s.y);
  }
  for (int b = 0; b < bins; ++b) {
    const std::vector<double>& v = values[static_cast<size_t>(b)];
    DiagnosticBin bin;
    bin.centre = lo + (b + 0.5) * width;
    bin.count = static_cast<int>(v.size());
    if (v.empty()) continue;
    const double n = static_cast<double>(v.size());
    double sum = 0.0, square = 0.0;
    for (double y : v) sum += y, square += y * y;
    if (statistic == "mean") {
      bin.value = sum / n;
      const double sd = n > 1 ? std::sqrt(std::max(0.0, (square - sum * sum / n) / (n - 1))) : 0.0;
      bin.lower = bin.value - 1.96 * sd / std::sqrt(n);
      bin.upper = bin.value + 1.96 * sd / std::sqrt(n);
    } else {
      bin.value = std::sqrt(sum / n);
      bin.lower = bin.value * std::max(0.0, 1.0 - 1.96 / std::sqrt(2.0 * n));
      bin.upper = bin.value * (1.0 + 1.96 / std::sqrt(2.0 * n));
    }
    diagnostic.bins.push_back(bin);
  }
  return diagnostic;
}

// The model's view of one capture: T_s_w and, per observed point, the image
// direction each joint moves it, d pixel / d q_i (joint-space effects act on
// q' = q + delta, so d pixel / d q_i = d pixel / d Delta_theta_i of the
// revolute joint, d pixel / d Delta_d_i of a prismatic one).
struct CaptureGeometry {
  bool valid = false;
  Rigid3d T_s_w;
  std::map<int, Eigen::MatrixXd> d_pixel_d_q;  // by point id, 2 x n
  std::map<int, Eigen::Vector3d> p_w;          // by point id
  std::map<int, Eigen::Vector2d> predicted_px; // f(x) by point id
};

CaptureGeometry GeometryOf(const CalibrationProblemInput& input, const SystemState& state,
                           const CaptureObservations& capture, int index,
                           const std::map<int, Eigen::Vector3d>& control_points) {
  CaptureGeometry geometry;
  if (input.sensor == nullptr || !capture.joints ||
      capture.station >= static_cast<int>(state.world_base.size())) {
    return geometry;
  }
  std::vector<Eigen::Vector3d> points;
  std::vector<int> ids;
  for (const ImagePoint& point : capture.points) {
    const auto found = control_points.find(point.id);
    if (found == control_points.end()) continue;
    points.push_back(found->second);
    ids.push_back(point.id);
  }
  if (points.empty()) return geometry;
  CaptureReprojectionCost cost(input.sensor, &state.robot, *capture.joints, points,
                               std::vector<Eigen::Vector2d>(points.size(), Eigen::Vector2d::Zero()),
                               std::vector<double>(points.size(), 1.0));
  cost.SetContext(capture.station, index, capture.time_s.value_or(static_cast<double>(index)));
  std::vector<const double*> blocks = {state.hand_eye.data(),
                                       state.world_base[static_cast<size_t>(capture.station)].data(),
                                       state.offsets.data(), state.intrinsics.data()};
  for (const auto& kind : ParameterBlockRegistry::Global().Kinds()) {
    const auto values = state.extensions.find(kind->Name());
    if (values == state.extensions.end()) continue;
    const CaptureReprojectionCost::Effect effect =
        CaptureReprojectionCost::Effect::Of(*kind, static_cast<int>(values->second.size()));
    if (!effect.HasHook()) continue;
    cost.AddEffect(effect);
    blocks.push_back(values->second.data());
  }
  const int n = state.robot.NumJoints();
  const int offsets = kParametersPerJoint * n;
  std::vector<double> residuals(2 * points.size());
  std::vector<double> d_offsets(2 * points.size() * static_cast<size_t>(offsets));
  std::vector<double*> jacobians(blocks.size(), nullptr);
  jacobians[2] = d_offsets.data();
  if (!cost.Evaluate(blocks.data(), residuals.data(), jacobians.data())) return geometry;
  geometry.T_s_w = cost.SensorFromWorld(blocks.data());
  for (size_t k = 0; k < points.size(); ++k) {
    Eigen::MatrixXd d_q(2, n);
    for (int i = 0; i < n; ++i) {
      const bool revolute = state.robot.joints[static_cast<size_t>(i)].type == JointType::kRevolute;
      const int column = kParametersPerJoint * i + (revolute ? kJointTheta : kJointD);
      for (int row = 0; row < 2; ++row) {
        d_q(row, i) = d_offsets[(2 * k + static_cast<size_t>(row)) * static_cast<size_t>(offsets) +
                                static_cast<size_t>(column)];
      }
    }
    geometry.d_pixel_d_q[ids[k]] = d_q;
    geometry.p_w[ids[k]] = points[k];
    geometry.predicted_px[ids[k]] = Eigen::Vector2d(residuals[2 * k], residuals[2 * k + 1]);
  }
  geometry.valid = true;
  return geometry;
}

}  // namespace

std::vector<PeriodogramLine> AnglePeriodogram(const std::vector<double>& q,
                                              const std::vector<double>& y, int max_order) {
  std::vector<PeriodogramLine> lines;
  const size_t n = std::min(q.size(), y.size());
  if (n < 4) return lines;
  double mean = 0.0;
  for (size_t m = 0; m < n; ++m) mean += y[m];
  mean /= static_cast<double>(n);
  double variance = 0.0;
  for (size_t m = 0; m < n; ++m) variance += (y[m] - mean) * (y[m] - mean);
  variance /= static_cast<double>(n - 1);
  const double T_threshold = -2.0 * std::log(kPeriodogramAlpha / max_order);
  for (int k = 1; k <= max_order; ++k) {
    // Normal equations of y = c + a sin(k q) + b cos(k q).
    Eigen::Matrix3d N = Eigen::Matrix3d::Zero();
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    for (size_t m = 0; m < n; ++m) {
      const Eigen::Vector3d a(1.0, std::sin(k * q[m]), std::cos(k * q[m]));
      N += a * a.transpose();
      g += a * y[m];
    }
    PeriodogramLine line;
    line.k = k;
    // (a, b) with c eliminated: the Schur complement N_ab - N_ac N_cc^-1 N_ca.
    const Eigen::Matrix2d N_ab =
        N.bottomRightCorner<2, 2>() - N.block<2, 1>(1, 0) * N.block<1, 2>(0, 1) / N(0, 0);
    Eigen::FullPivLU<Eigen::Matrix2d> lu(N_ab);
    if (variance > 0.0 && lu.rank() == 2) {
      const Eigen::Vector2d g_ab = g.tail<2>() - N.block<2, 1>(1, 0) * g(0) / N(0, 0);
      const Eigen::Vector2d ab = lu.solve(g_ab);
      line.amplitude_px = ab.norm();
      line.T = ab.dot(N_ab * ab) / variance;
      line.p = std::exp(-0.5 * line.T);
      line.significant = line.p < kPeriodogramAlpha / max_order;
      line.threshold_px = line.T > 0.0 ? line.amplitude_px * std::sqrt(T_threshold / line.T) : 0.0;
    }
    lines.push_back(line);
  }
  return lines;
}

std::vector<ObservationResidual> ResidualsAt(const CalibrationProblemInput& input,
                                             const SystemState& state) {
  std::map<int, Eigen::Vector3d> control_points;
  for (const ControlPoint& point : input.control_points) control_points[point.id] = point.p_w;
  std::vector<ObservationResidual> residuals;
  for (size_t j = 0; j < input.captures.size(); ++j) {
    const CaptureObservations& capture = input.captures[j];
    const CaptureGeometry geometry =
        GeometryOf(input, state, capture, static_cast<int>(j), control_points);
    if (!geometry.valid) continue;
    for (const ImagePoint& point : capture.points) {
      const auto predicted = geometry.predicted_px.find(point.id);
      if (predicted == geometry.predicted_px.end()) continue;
      const Eigen::Vector2d v = predicted->second - point.p_i;
      residuals.push_back({static_cast<int>(j), capture.station, point.id, v.x(), v.y()});
    }
  }
  return residuals;
}

std::vector<ResidualDiagnostic> ResidualDiagnostics(const CalibrationProblemInput& input,
                                                    const CalibrationResult& result,
                                                    const Eigen::Vector2d& image_centre_px,
                                                    int bins) {
  std::map<std::pair<int, int>, Eigen::Vector2d> observed;
  for (size_t j = 0; j < input.captures.size(); ++j) {
    for (const ImagePoint& point : input.captures[j].points) {
      observed[{static_cast<int>(j), point.id}] = point.p_i;
    }
  }
  std::vector<Sample> radial, image_x, image_y, order;
  const int joints = input.start.robot.NumJoints();
  std::vector<std::vector<Sample>> angle(static_cast<size_t>(joints));
  for (const ObservationResidual& r : result.residuals) {
    const auto at = observed.find({r.capture, r.point_id});
    if (at == observed.end()) continue;
    const Eigen::Vector2d v(r.dx_px, r.dy_px), from = at->second - image_centre_px;
    const double radius = from.norm();
    if (radius > 0.0) radial.push_back({radius, v.dot(from) / radius});
    image_x.push_back({at->second.x(), v.x()});
    image_y.push_back({at->second.y(), v.y()});
    order.push_back({static_cast<double>(r.capture), v.squaredNorm()});
    const CaptureObservations& capture = input.captures[static_cast<size_t>(r.capture)];
    if (!capture.joints) continue;
    for (int i = 0; i < joints; ++i) {
      angle[static_cast<size_t>(i)].push_back({(*capture.joints)[static_cast<size_t>(i)], v.squaredNorm()});
    }
  }
  // The model-based variables.
  std::map<int, Eigen::Vector3d> control_points;
  for (const ControlPoint& point : input.control_points) control_points[point.id] = point.p_w;
  std::vector<CaptureGeometry> geometry;
  for (size_t j = 0; j < input.captures.size(); ++j) {
    geometry.push_back(GeometryOf(input, result.state, input.captures[j], static_cast<int>(j),
                                  control_points));
  }
  std::vector<std::vector<Sample>> direction(static_cast<size_t>(joints)),
      torque(static_cast<size_t>(joints));
  std::vector<Sample> time, tilt, distance, target_x, target_y;
  std::vector<double> centroid_distance(input.captures.size(), 0.0);
  for (size_t j = 0; j < geometry.size(); ++j) {
    if (!geometry[j].valid) continue;
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (const auto& [id, p] : geometry[j].p_w) centroid += p;
    centroid /= static_cast<double>(geometry[j].p_w.size());
    centroid_distance[j] = (geometry[j].T_s_w * centroid).norm();
  }
  for (const ObservationResidual& r : result.residuals) {
    if (r.capture < 0 || r.capture >= static_cast<int>(input.captures.size())) continue;
    const CaptureObservations& capture = input.captures[static_cast<size_t>(r.capture)];
    const Eigen::Vector2d v(r.dx_px, r.dy_px);
    time.push_back({capture.time_s.value_or(static_cast<double>(r.capture)), v.squaredNorm()});
    const CaptureGeometry& g = geometry[static_cast<size_t>(r.capture)];
    if (!g.valid) continue;
    const auto d_q = g.d_pixel_d_q.find(r.point_id);
    if (d_q == g.d_pixel_d_q.end()) continue;
    const Eigen::Vector3d normal_s = g.T_s_w.rotation.col(2);
    tilt.push_back({std::acos(std::min(1.0, std::abs(normal_s.z()))), v.squaredNorm()});
    distance.push_back({centroid_distance[static_cast<size_t>(r.capture)], v.squaredNorm()});
    const Eigen::Vector3d& p_w = g.p_w.at(r.point_id);
    target_x.push_back({p_w.x(), v.squaredNorm()});
    target_y.push_back({p_w.y(), v.squaredNorm()});
    for (int i = 0; i < joints; ++i) {
      const Eigen::Vector2d moves = d_q->second.col(i);
      if (moves.norm() <= 0.0) continue;
      const double along = v.dot(moves) / moves.norm();
      const double q = (*capture.joints)[static_cast<size_t>(i)];
      direction[static_cast<size_t>(i)].push_back({q, along});
      torque[static_cast<size_t>(i)].push_back(
          {GravityTorqueProxy(result.state.robot, capture.joints->data(), i), along});
    }
  }

  std::vector<ResidualDiagnostic> diagnostics;
  diagnostics.push_back(Bin("radial", "mean", "px", radial, bins));
  diagnostics.push_back(Bin("image_x", "mean", "px", image_x, bins));
  diagnostics.push_back(Bin("image_y", "mean", "px", image_y, bins));
  diagnostics.push_back(Bin("capture_order", "rms", "1", order, bins));
  for (int i = 0; i < joints; ++i) {
    diagnostics.push_back(Bin("joint" + std::to_string(i + 1) + "_angle", "rms", "rad",
                              angle[static_cast<size_t>(i)], bins));
  }
  diagnostics.push_back(Bin("capture_time", "rms", "s", time, bins));
  if (tilt.empty()) return diagnostics;
  for (int i = 0; i < joints; ++i) {
    const std::string joint = "joint" + std::to_string(i + 1);
    const std::vector<Sample>& along = direction[static_cast<size_t>(i)];
    ResidualDiagnostic projected = Bin(joint + "_direction", "mean", "rad", along, bins);
    std::vector<double> q, y;
    for (const Sample& sample : along) q.push_back(sample.x), y.push_back(sample.y);
    projected.periodogram = AnglePeriodogram(q, y);
    diagnostics.push_back(std::move(projected));
    diagnostics.push_back(
        Bin(joint + "_gravity_torque", "mean", "N m", torque[static_cast<size_t>(i)], bins));
  }
  diagnostics.push_back(Bin("target_tilt", "rms", "rad", tilt, bins));
  diagnostics.push_back(Bin("target_distance", "rms", "m", distance, bins));
  diagnostics.push_back(Bin("target_x", "rms", "m", target_x, bins));
  diagnostics.push_back(Bin("target_y", "rms", "m", target_y, bins));
  return diagnostics;
}

}  // namespace robocal
