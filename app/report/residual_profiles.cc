#include "residual_profiles.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "robocal/robot_model.h"
#include "robocal/status.h"

namespace robocal::report {

std::vector<ProfileBin> BinProfile(const std::vector<double>& xs, const std::vector<double>& ys,
                                   int bins, int min_points) {
  ROBOCAL_CHECK(xs.size() == ys.size() && bins > 0, xs.size() << " x, " << ys.size() << " y");
  if (xs.empty()) return {};
  const auto [min_it, max_it] = std::minmax_element(xs.begin(), xs.end());
  const double x_min = *min_it;
  const double width = (*max_it - x_min) / bins;
  if (!(width > 0.0)) return {};
  std::vector<double> sum(bins, 0.0), square_sum(bins, 0.0);
  std::vector<int> count(bins, 0);
  for (size_t j = 0; j < xs.size(); ++j) {
    const int k = std::min(bins - 1, static_cast<int>((xs[j] - x_min) / width));
    sum[k] += ys[j];
    count[k] += 1;
  }
  for (size_t j = 0; j < xs.size(); ++j) {
    const int k = std::min(bins - 1, static_cast<int>((xs[j] - x_min) / width));
    const double deviation = ys[j] - sum[k] / count[k];
    square_sum[k] += deviation * deviation;
  }
  std::vector<ProfileBin> profile;
  for (int k = 0; k < bins; ++k) {
    if (count[k] < std::max(min_points, 1)) continue;
    ProfileBin bin;
    bin.x_centre = x_min + (k + 0.5) * width;
    bin.points = count[k];
    bin.mean = sum[k] / count[k];
    bin.std = count[k] > 1 ? std::sqrt(square_sum[k] / (count[k] - 1)) : 0.0;
    profile.push_back(bin);
  }
  return profile;
}

std::vector<JointProfile> JointResidualProfiles(const ReportInput& input, int bins) {
  if (!input.state) return {};
  const RobotModel& robot = input.state->robot;
  std::map<int, const std::vector<double>*> joints_of_capture;
  for (const CaptureScene& capture : input.captures) {
    if (capture.index >= 0 && capture.joints &&
        static_cast<int>(capture.joints->size()) == robot.NumJoints()) {
      joints_of_capture[capture.index] = &*capture.joints;
    }
  }
  std::vector<JointProfile> profiles;
  for (int i = 0; i < robot.NumJoints(); ++i) {
    const bool revolute = robot.joints[i].type == JointType::kRevolute;
    const double scale = revolute ? 180.0 / M_PI : 1e3;
    std::vector<double> xs, dxs, dys;
    for (const ResidualRow& row : input.residuals) {
      const auto it = joints_of_capture.find(row.capture);
      if (it == joints_of_capture.end()) continue;
      xs.push_back(scale * (*it->second)[i]);
      dxs.push_back(row.v_px.x());
      dys.push_back(row.v_px.y());
    }
    if (xs.empty()) continue;
    JointProfile profile;
    profile.joint = i;
    profile.x_unit = revolute ? "deg" : "mm";
    profile.dx = BinProfile(xs, dxs, bins, 3);
    profile.dy = BinProfile(xs, dys, bins, 3);
    profiles.push_back(profile);
  }
  return profiles;
}

RadialProfile RadialResidualProfile(const ReportInput& input, int bins) {
  const Eigen::Vector2d centre(0.5 * (input.camera.width_px - 1), 0.5 * (input.camera.height_px - 1));
  std::vector<double> rs, radial, tangential;
  for (const ResidualRow& row : input.residuals) {
    if (!row.p_px) continue;
    const Eigen::Vector2d offset = *row.p_px - centre;
    const double r = offset.norm();
    if (r <= 0.0) continue;
    rs.push_back(r);
    radial.push_back(row.v_px.dot(offset) / r);
    tangential.push_back((offset.x() * row.v_px.y() - offset.y() * row.v_px.x()) / r);
  }
  return {BinProfile(rs, radial, bins, 3), BinProfile(rs, tangential, bins, 3)};
}

}  // namespace robocal::report
