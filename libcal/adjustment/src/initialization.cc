#include "robocal/initialization.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include "robocal/kinematics.h"
#include "robocal/parallel_chunks.h"
#include "robocal/plate_pose.h"

namespace robocal {
namespace {

constexpr int kMinImagesPerStation = 3;

cv::Mat ToCv(const Eigen::Matrix3d& m) {
  cv::Mat out;
  cv::eigen2cv(m, out);
  return out;
}
cv::Mat ToCv(const Eigen::Vector3d& v) {
  cv::Mat out;
  cv::eigen2cv(v, out);
  return out;
}

Rigid3d RigidFromCv(const cv::Mat& R, const cv::Mat& t) {
  Eigen::Matrix3d rotation;
  Eigen::Vector3d translation;
  cv::cv2eigen(R, rotation);
  cv::cv2eigen(t, translation);
  return Rigid3d(rotation, translation);
}

// Below these, two flange orientations count as equal and two rotation axes
// as parallel (the hand-eye method needs two motions about non-parallel
// axes, Tsai & Lenz 1989; Shah 2013).
constexpr double kMinRelativeRotation_rad = 2.0 * M_PI / 180.0;
constexpr double kMinAxisAngle_rad = 3.0 * M_PI / 180.0;

// The rotations of the flange relative to the first view of a station,
// R_j = R_b_t,0^T R_b_t,j (axes in flange frame 0): all about one axis, or
// none, leaves the hand-eye pose undetermined (about that axis: its rotation
// and the translation along it). `where` names the station, `what` the views.
Status CheckFlangeRotations(const std::vector<Rigid3d>& T_b_t, const std::string& where,
                            const std::string& what) {
  std::vector<Eigen::Vector3d> axes;
  for (size_t j = 1; j < T_b_t.size(); ++j) {
    const Eigen::AngleAxisd relative(T_b_t[0].rotation.transpose() * T_b_t[j].rotation);
    if (relative.angle() > kMinRelativeRotation_rad) axes.push_back(relative.axis());
  }
  const std::string views = std::to_string(T_b_t.size()) + " " + what;
  if (axes.empty()) {
    return Status::Error("degenerate pose set: " + where + ": the flange orientations of its " +
                         views + " differ by less than 2 deg, so the hand-eye rotation and "
                         "translation are undetermined; add poses rotated about two different "
                         "axes");
  }
  for (const Eigen::Vector3d& axis : axes) {
    const double sine = axis.cross(axes.front()).norm();  // sign-invariant
    if (std::asin(std::min(1.0, sine)) > kMinAxisAngle_rad) return Status::Ok();
  }
  const Eigen::Vector3d& axis = axes.front();
  char text[96];
  std::snprintf(text, sizeof(text), "(%.2f, %.2f, %.2f)", axis.x(), axis.y(), axis.z());
  return Status::Error("degenerate pose set: " + where + ": every flange rotation of its " +
                       views + " is about one axis " + text +
                       " of the flange, so the hand-eye rotation about it and the translation "
                       "along it are undetermined; add poses rotated about a second axis");
}

}  // namespace

Eigen::Matrix3d AverageRotation(const std::vector<Eigen::Matrix3d>& rotations,
                                const std::vector<double>& weights) {
  ROBOCAL_CHECK(!rotations.empty() && rotations.size() == weights.size(),
                rotations.size() << " rotations, " << weights.size() << " weights");
  Eigen::Matrix4d M = Eigen::Matrix4d::Zero();
  for (size_t k = 0; k < rotations.size(); ++k) {
    const Eigen::Quaterniond q(rotations[k]);
    const Eigen::Vector4d v(q.w(), q.x(), q.y(), q.z());
    M += weights[k] * v * v.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eigen(M);
  const Eigen::Vector4d v = eigen.eigenvectors().col(3);
  return Eigen::Quaterniond(v(0), v(1), v(2), v(3)).normalized().toRotationMatrix();
}

Rigid3d AverageRigid(const std::vector<Rigid3d>& transforms, const std::vector<double>& weights) {
  ROBOCAL_CHECK(!transforms.empty() && transforms.size() == weights.size(),
                transforms.size() << " transforms, " << weights.size() << " weights");
  std::vector<Eigen::Matrix3d> rotations;
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  double total = 0.0;
  for (size_t k = 0; k < transforms.size(); ++k) {
    rotations.push_back(transforms[k].rotation);
    translation += weights[k] * transforms[k].translation;
    total += weights[k];
  }
  return Rigid3d(AverageRotation(rotations, weights), translation / total);
}

Status PosesFromViews(const std::vector<SensorView>& views, HandEyeMethod method,
                      const std::string& what, SystemState* state) {
  const int num_stations = static_cast<int>(state->world_base.size());
  std::vector<Rigid3d> hand_eye_per_station;
  std::vector<double> station_weights;
  for (int l = 0; l < num_stations; ++l) {
    std::vector<cv::Mat> R_world2cam, t_world2cam, R_base2gripper, t_base2gripper;
    std::vector<cv::Mat> R_gripper2base, t_gripper2base;
    std::vector<Rigid3d> flange_poses;
    for (const SensorView& view : views) {
      if (view.station != l || !view.T_s_w) continue;
      flange_poses.push_back(view.T_b_t);
      const Rigid3d T_t_b = view.T_b_t.Inverse();
      R_world2cam.push_back(ToCv(view.T_s_w->rotation));
      t_world2cam.push_back(ToCv(view.T_s_w->translation));
      R_base2gripper.push_back(ToCv(T_t_b.rotation));
      t_base2gripper.push_back(ToCv(T_t_b.translation));
      R_gripper2base.push_back(ToCv(view.T_b_t.rotation));
      t_gripper2base.push_back(ToCv(view.T_b_t.translation));
    }
    if (static_cast<int>(R_world2cam.size()) < kMinImagesPerStation) {
      return Status::Error("initialisation: station " + std::to_string(l) + " has " +
                           std::to_string(R_world2cam.size()) + " " + what +
                           " with a pose; the hand-eye method needs at least " +
                           std::to_string(kMinImagesPerStation));
    }
    const std::string station = "station " + std::to_string(l);
    ROBOCAL_RETURN_IF_ERROR(CheckFlangeRotations(flange_poses, station, what));
    try {
      if (method == HandEyeMethod::kShahRobotWorld) {
        cv::Mat R_base2world, t_base2world, R_gripper2cam, t_gripper2cam;
        cv::calibrateRobotWorldHandEye(R_world2cam, t_world2cam, R_base2gripper, t_base2gripper,
                                       R_base2world, t_base2world, R_gripper2cam, t_gripper2cam,
                                       cv::CALIB_ROBOT_WORLD_HAND_EYE_SHAH);
        hand_eye_per_station.push_back(RigidFromCv(R_gripper2cam, t_gripper2cam));  // T_s_t
      } else {
        cv::Mat R_cam2gripper, t_cam2gripper;
        cv::calibrateHandEye(R_gripper2base, t_gripper2base, R_world2cam, t_world2cam,
                             R_cam2gripper, t_cam2gripper, cv::CALIB_HAND_EYE_DANIILIDIS);
        hand_eye_per_station.push_back(RigidFromCv(R_cam2gripper, t_cam2gripper).Inverse());
      }
    } catch (const cv::Exception& e) {
      // OpenCV finds a singular system ("determinant(R) is null") when the
      // poses do not determine the hand-eye pose.
      return Status::Error("degenerate pose set: " + station + ": the hand-eye method has no "
                           "unique solution for its " + std::to_string(flange_poses.size()) +
                           " " + what + " (OpenCV: " + e.err +
                           "); add poses that differ in rotation about two axes");
    }
    station_weights.push_back(static_cast<double>(R_world2cam.size()));
  }

  // Average T_s_t, then T_b_w,l = mean over the views of BaseFromWorld.
  const Rigid3d T_s_t = AverageRigid(hand_eye_per_station, station_weights);
  state->hand_eye = PoseFromRigid(T_s_t);
  for (int l = 0; l < num_stations; ++l) {
    std::vector<Rigid3d> estimates;
    for (const SensorView& view : views) {
      if (view.station != l || !view.T_s_w) continue;
      estimates.push_back(BaseFromWorld(view.T_b_t, T_s_t, *view.T_s_w));
    }
    state->world_base[static_cast<size_t>(l)] =
        PoseFromRigid(AverageRigid(estimates, std::vector<double>(estimates.size(), 1.0)));
  }
  return Status::Ok();
}

StatusOr<InitializationResult> InitializeScanPoses(const ScanCalibrationInput& input) {
  ROBOCAL_RETURN_IF_ERROR(ValidateScanCalibrationInput(input));
  InitializationResult result;
  result.state = input.start;
  SystemState& state = result.state;
  if (state.offsets.empty()) {
    state.offsets.assign(static_cast<size_t>(kParametersPerJoint * state.robot.NumJoints()), 0.0);
  }
  std::vector<SensorView> views;
  for (size_t j = 0; j < input.scans.size(); ++j) {
    const ScanObservations& scan = input.scans[j];
    const Rigid3d T_b_t = scan.T_b_t ? *scan.T_b_t : state.T_b_t(*scan.joints);
    if (!scan.T_s_w) {
      result.notes.push_back((scan.label.empty() ? "scan " + std::to_string(j) : scan.label) +
                             ": skipped for initialisation: no object pose from the matching");
    }
    result.T_s_w.push_back(scan.T_s_w);
    views.push_back({scan.station, T_b_t, scan.T_s_w});
  }
  ROBOCAL_RETURN_IF_ERROR(PosesFromViews(views, HandEyeMethod::kDaniilidis, "scans", &state));
  return result;
}

StatusOr<InitializationResult> InitializePoses(const CalibrationProblemInput& input,
                                               int num_threads) {
  ROBOCAL_RETURN_IF_ERROR(ValidateCalibrationInput(input));
  InitializationResult result;
  result.state = input.start;
  SystemState& state = result.state;
  const int num_joints = state.robot.NumJoints();
  if (state.offsets.empty()) state.offsets.assign(kParametersPerJoint * num_joints, 0.0);

  // 1. PnP per image; T_b_t per image from the kinematics or the flange pose.
  const size_t num_captures = input.captures.size();
  std::vector<Rigid3d> T_b_t(num_captures);
  result.T_s_w.resize(num_captures);
  std::vector<std::string> skipped(num_captures);
  RunInChunks(num_captures, num_threads, [&](size_t begin, size_t end) {
    for (size_t j = begin; j < end; ++j) {
      const CaptureObservations& capture = input.captures[j];
      T_b_t[j] = capture.T_b_t ? *capture.T_b_t
                               : ForwardKinematics<double>(state.robot, capture.joints->data(),
                                                           state.offsets.data());
      StatusOr<Rigid3d> pose = EstimatePlatePose(*input.sensor, state.intrinsics, capture.points,
                                                 input.control_points);
      if (pose.ok()) {
        result.T_s_w[j] = *pose;
      } else {
        skipped[j] = pose.message();
      }
    }
  });
  for (size_t j = 0; j < num_captures; ++j) {
    if (skipped[j].empty()) continue;
    const CaptureObservations& capture = input.captures[j];
    const std::string where = capture.label.empty() ? "capture " + std::to_string(j) : capture.label;
    result.notes.push_back(where + ": skipped for initialisation: " + skipped[j]);
  }

  // 2-3. Hand-eye per station, averaged; world-base poses averaged.
  std::vector<SensorView> views;
  for (size_t j = 0; j < input.captures.size(); ++j) {
    views.push_back({input.captures[j].station, T_b_t[j], result.T_s_w[j]});
  }
  ROBOCAL_RETURN_IF_ERROR(
      PosesFromViews(views, HandEyeMethod::kShahRobotWorld, "images", &state));
  return result;
}

}  // namespace robocal
