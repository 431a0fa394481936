#include "robocal/plate_pose.h"

#include <algorithm>
#include <map>

#include <Eigen/Dense>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

namespace robocal {
namespace {

Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

}  // namespace

bool ProjectWithPoseJacobian(const ProjectiveSensor& sensor, const std::vector<double>& intrinsics,
                             const Rigid3d& T_s_w, const Eigen::Vector3d& p_w,
                             Eigen::Vector2d* pixel, Eigen::Matrix<double, 2, 6>* d_pixel_d_delta) {
  const Eigen::Vector3d p_s = T_s_w * p_w;
  Eigen::Matrix<double, 2, 3> d_pixel_d_point;
  if (!sensor.Project(intrinsics.data(), p_s, pixel, &d_pixel_d_point, nullptr)) return false;
  Eigen::Matrix<double, 3, 6> d_point_d_delta;
  d_point_d_delta << Eigen::Matrix3d::Identity(), -Skew(p_s);
  *d_pixel_d_delta = d_pixel_d_point * d_point_d_delta;
  return true;
}

namespace {

// The matched pairs (p_w, p_i).
struct Correspondences {
  std::vector<Eigen::Vector3d> p_w;
  std::vector<Eigen::Vector2d> p_i;
};

// Gauss-Newton on the pixel residuals (header comment). Returns false when a
// point leaves the sensor's domain.
bool RefineInPixels(const ProjectiveSensor& sensor, const std::vector<double>& intrinsics,
                    const Correspondences& pairs, Rigid3d* T_s_w) {
  for (int iteration = 0; iteration < 30; ++iteration) {
    Eigen::Matrix<double, 6, 6> normal = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> gradient = Eigen::Matrix<double, 6, 1>::Zero();
    for (size_t k = 0; k < pairs.p_w.size(); ++k) {
      Eigen::Vector2d pixel;
      Eigen::Matrix<double, 2, 6> jacobian;
      if (!ProjectWithPoseJacobian(sensor, intrinsics, *T_s_w, pairs.p_w[k], &pixel, &jacobian)) {
        return false;
      }
      const Eigen::Vector2d residual = pixel - pairs.p_i[k];
      normal += jacobian.transpose() * jacobian;
      gradient += jacobian.transpose() * residual;
    }
    const Eigen::Matrix<double, 6, 1> delta = -normal.ldlt().solve(gradient);
    if (!delta.allFinite()) return false;
    const Eigen::Vector3d w = delta.tail<3>();
    const double angle = w.norm();
    const Eigen::Matrix3d rotation =
        angle > 0.0 ? Eigen::AngleAxisd(angle, w / angle).toRotationMatrix()
                    : Eigen::Matrix3d::Identity();
    T_s_w->rotation = rotation * T_s_w->rotation;
    T_s_w->translation = rotation * T_s_w->translation + delta.head<3>();
    // Converged to the precision of the arithmetic: further steps are noise.
    if (delta.head<3>().norm() < 1e-12 * std::max(1.0, T_s_w->translation.norm()) &&
        angle < 1e-12) {
      break;
    }
  }
  return true;
}

}  // namespace

StatusOr<Rigid3d> EstimatePlatePose(const ProjectiveSensor& sensor, const std::vector<double>& intrinsics,
                                    const std::vector<ImagePoint>& observed,
                                    const std::vector<ControlPoint>& control_points) {
  std::map<int, Eigen::Vector3d> by_id;
  for (const ControlPoint& point : control_points) by_id[point.id] = point.p_w;
  Correspondences pairs;
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> rays;
  for (const ImagePoint& point : observed) {
    const auto it = by_id.find(point.id);
    if (it == by_id.end()) continue;
    Eigen::Vector3d ray_s;
    if (!sensor.Unproject(intrinsics.data(), point.p_i, &ray_s)) continue;
    pairs.p_w.push_back(it->second);
    pairs.p_i.push_back(point.p_i);
    object.emplace_back(it->second.x(), it->second.y(), it->second.z());
    rays.emplace_back(ray_s.x() / ray_s.z(), ray_s.y() / ray_s.z());
  }
  if (pairs.p_w.size() < 4) {
    return Status::Error("pose estimation: " + std::to_string(pairs.p_w.size()) +
                         " usable points, need at least 4");
  }
  // SQPnP (globally optimal, planar and non-planar targets alike, n >= 4;
  // the pixel refinement below replaces OpenCV's LM on the normalised
  // coordinates); OpenCV errors become a Status.
  const cv::Mat K = cv::Mat::eye(3, 3, CV_64F);
  cv::Mat rvec, tvec;
  bool solved = false;
  try {
    solved = cv::solvePnP(object, rays, K, cv::noArray(), rvec, tvec, false, cv::SOLVEPNP_SQPNP);
  } catch (const cv::Exception& e) {
    return Status::Error(std::string("pose estimation: solvePnP failed: ") + e.what());
  }
  if (!solved) return Status::Error("pose estimation: solvePnP failed");
  cv::Mat rotation;
  cv::Rodrigues(rvec, rotation);
  Rigid3d T_s_w;
  cv::cv2eigen(rotation, T_s_w.rotation);
  cv::cv2eigen(tvec, T_s_w.translation);
  if (!RefineInPixels(sensor, intrinsics, pairs, &T_s_w)) {
    return Status::Error("pose estimation: refinement left the sensor's domain");
  }
  return T_s_w;
}

}  // namespace robocal
