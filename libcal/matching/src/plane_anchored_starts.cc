#include "plane_anchored_starts.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

namespace robocal::matching_internal {
namespace {

struct Plane {
  Eigen::Vector3d normal_s = Eigen::Vector3d::UnitZ();  // towards the sensor
  Eigen::Vector3d centroid_s = Eigen::Vector3d::Zero();
  int inliers = 0;
};

// RANSAC on three-point samples, then a least-squares refit on the inliers.
Plane LargestPlane(const std::vector<Eigen::Vector3d>& points, double distance_m, unsigned seed) {
  Plane best;
  if (points.size() < 3) return best;
  std::mt19937 random(seed);
  std::uniform_int_distribution<size_t> pick(0, points.size() - 1);
  Eigen::Vector3d best_n = Eigen::Vector3d::UnitZ();
  double best_d = 0.0;
  for (int iteration = 0; iteration < 300; ++iteration) {
    const Eigen::Vector3d& a = points[pick(random)];
    const Eigen::Vector3d& b = points[pick(random)];
    const Eigen::Vector3d& c = points[pick(random)];
    Eigen::Vector3d n = (b - a).cross(c - a);
    if (n.norm() < 1e-9) continue;
    n.normalize();
    const double d = n.dot(a);
    int count = 0;
    for (const Eigen::Vector3d& p : points) count += std::abs(n.dot(p) - d) <= distance_m ? 1 : 0;
    if (count > best.inliers) {
      best.inliers = count;
      best_n = n;
      best_d = d;
    }
  }
  if (best.inliers < 3) return best;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> inliers;
  for (const Eigen::Vector3d& p : points) {
    if (std::abs(best_n.dot(p) - best_d) <= distance_m) inliers.push_back(p);
  }
  for (const Eigen::Vector3d& p : inliers) centroid += p;
  centroid /= double(inliers.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& p : inliers) scatter += (p - centroid) * (p - centroid).transpose();
  Eigen::Vector3d n = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(scatter).eigenvectors().col(0);
  if (n.dot(centroid) > 0.0) n = -n;  // the sensor is at the origin of s
  best.normal_s = n;
  best.centroid_s = centroid;
  best.inliers = static_cast<int>(inliers.size());
  return best;
}

// The largest used face (the anchor) and its area-weighted centroid.
int AnchorFace(const FaceGeometry& geometry, Eigen::Vector3d* centroid_w) {
  int anchor = 0;
  for (size_t k = 1; k < geometry.faces().size(); ++k) {
    if (geometry.faces()[k].area_m2 > geometry.faces()[anchor].area_m2) anchor = static_cast<int>(k);
  }
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double area = 0.0;
  for (const auto& triangle : geometry.faces()[anchor].triangles_w) {
    const double a = 0.5 * (triangle[1] - triangle[0]).cross(triangle[2] - triangle[0]).norm();
    sum += a * (triangle[0] + triangle[1] + triangle[2]) / 3.0;
    area += a;
  }
  *centroid_w = area > 0.0 ? Eigen::Vector3d(sum / area) : Eigen::Vector3d::Zero();
  return anchor;
}

}  // namespace

std::vector<Rigid3d> PlaneAnchoredStarts(const FaceGeometry& geometry,
                                         const std::vector<Eigen::Vector3d>& voxels_s,
                                         const PlaneAnchorSettings& settings) {
  std::vector<Rigid3d> starts;
  if (geometry.faces().empty()) return starts;
  const Plane plane = LargestPlane(voxels_s, settings.plane_distance_m, settings.seed);
  if (plane.inliers < settings.min_plane_points) return starts;
  Eigen::Vector3d c_w;
  const int anchor = AnchorFace(geometry, &c_w);
  const Eigen::Vector3d& n_w = geometry.faces()[anchor].normal_w;
  const Eigen::Matrix3d R0 = Eigen::Quaterniond::FromTwoVectors(n_w, plane.normal_s).toRotationMatrix();
  Eigen::Vector3d e1 = plane.normal_s.unitOrthogonal();
  const Eigen::Vector3d e2 = plane.normal_s.cross(e1);

  // The score's subset: every k-th voxel.
  std::vector<Eigen::Vector3d> subset;
  const size_t stride = std::max<size_t>(1, voxels_s.size() / std::max(1, settings.score_points));
  for (size_t i = 0; i < voxels_s.size(); i += stride) subset.push_back(voxels_s[i]);

  struct Scored {
    Rigid3d T_w_s;
    double score = 0.0;
    double theta = 0.0;
    Eigen::Vector2d offset = Eigen::Vector2d::Zero();
  };
  std::vector<Scored> scored;
  for (int k = 0; k < settings.yaw_steps; ++k) {
    const double theta = 2.0 * M_PI * k / settings.yaw_steps;
    const Eigen::Matrix3d R = Eigen::AngleAxisd(theta, plane.normal_s).toRotationMatrix() * R0;
    for (int iu = -settings.offset_steps; iu <= settings.offset_steps; ++iu) {
      for (int iv = -settings.offset_steps; iv <= settings.offset_steps; ++iv) {
        const Eigen::Vector2d offset(iu * settings.offset_step_m, iv * settings.offset_step_m);
        Rigid3d T_s_w(R, plane.centroid_s + offset.x() * e1 + offset.y() * e2 - R * c_w);
        const Rigid3d T_w_s = T_s_w.Inverse();
        const Eigen::Vector3d origin_w = T_w_s.translation;
        int on_surface = 0, hidden = 0;
        for (const Eigen::Vector3d& p_s : subset) {
          const Eigen::Vector3d p_w = T_w_s * p_s;
          const NearestFace f = geometry.Nearest(p_w);
          if (f.face >= 0 && f.distance_m <= settings.inlier_distance_m &&
              geometry.faces()[f.face].normal_w.dot(p_w - origin_w) < 0.0) {
            ++on_surface;
          } else if (geometry.Hides(origin_w, p_w, settings.inlier_distance_m)) {
            ++hidden;
          }
        }
        scored.push_back({T_w_s, double(on_surface) - 2.0 * hidden, theta, offset});
      }
    }
  }
  std::sort(scored.begin(), scored.end(), [](const Scored& a, const Scored& b) { return a.score > b.score; });
  // The best starts, at least 20 deg or 20 mm apart from those taken.
  std::vector<const Scored*> taken;
  for (const Scored& s : scored) {
    if (static_cast<int>(taken.size()) >= settings.starts) break;
    bool distinct = true;
    for (const Scored* t : taken) {
      double dtheta = std::abs(std::remainder(s.theta - t->theta, 2.0 * M_PI));
      if (dtheta < 20.0 * M_PI / 180.0 && (s.offset - t->offset).norm() < 0.02) distinct = false;
    }
    if (!distinct) continue;
    taken.push_back(&s);
    starts.push_back(s.T_w_s);
  }
  return starts;
}

}  // namespace robocal::matching_internal
