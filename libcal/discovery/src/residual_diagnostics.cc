#include "robocal/residual_diagnostics.h"

#include <algorithm>
#include <cmath>
#include <map>

namespace robocal {
namespace {

struct Sample {
  double x;  // the variable
  double y;  // the residual statistic's sample (signed component, or |v|^2 for RMS)
};

ResidualDiagnostic Bin(const std::string& variable, const std::string& statistic,
                       const std::string& unit, std::vector<Sample> samples, int bins) {
  ResidualDiagnostic diagnostic{variable, statistic, unit, {}};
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

}  // namespace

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
  std::vector<ResidualDiagnostic> diagnostics;
  diagnostics.push_back(Bin("radial", "mean", "px", radial, bins));
  diagnostics.push_back(Bin("image_x", "mean", "px", image_x, bins));
  diagnostics.push_back(Bin("image_y", "mean", "px", image_y, bins));
  diagnostics.push_back(Bin("capture_order", "rms", "1", order, bins));
  for (int i = 0; i < joints; ++i) {
    diagnostics.push_back(Bin("joint" + std::to_string(i + 1) + "_angle", "rms", "rad",
                              angle[static_cast<size_t>(i)], bins));
  }
  return diagnostics;
}

}  // namespace robocal
