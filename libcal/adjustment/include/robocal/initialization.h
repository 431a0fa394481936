// Start values of the unknowns (paper Sections 5.4 and 6.4; docs/adjustment.md
// "Initialisation"). Camera path: nominal kinematics with zero offsets and the camera
// start values are taken from the start state as they are; the hand-eye pose
// T_s_t and the world-base poses T_b_w,l come from
//   1. one pose T_s_w per image by EstimatePlatePose (robocal/plate_pose.h:
//      PnP on the pixels undistorted with the start camera, refined on the
//      pixel residuals); images with < 4 points are skipped;
//   2. per station, the linear robot-world/hand-eye method of Shah (2013)
//      (cv::calibrateRobotWorldHandEye) on the pairs (T_s_w, T_t_b);
//   3. T_s_t averaged over the stations (rotation: quaternion average,
//      weighted by the number of images), then each T_b_w,l averaged over
//      its images as T_b_t * T_s_t^-1 * T_s_w.
//
// OpenCV's names in our frames (p_a = T_a_b p_b):
//   R_world2cam, t_world2cam   = T_s_w   (object -> camera)
//   R_base2gripper             = T_t_b   (base -> flange)
//   R_base2world  (output)     = T_w_b   = (T_b_w)^-1
//   R_gripper2cam (output)     = T_s_t   (the hand-eye pose)
// and their model "cTw * wTb = cTg * gTb" is T_s_w T_w_b = T_s_t T_t_b.
//
// Scan path (InitializeScanPoses): the object pose T_s_w per scan comes from
// the surface matching (ScanObservations::T_s_w); per station the hand-eye
// pose by Daniilidis (1999, dual quaternions; cv::calibrateHandEye with
// CALIB_HAND_EYE_DANIILIDIS) on the pairs (T_b_t, T_s_w); then step 3 as
// above. Steps 2-3 are one function for both paths (PosesFromViews).
// OpenCV's names there: R_gripper2base = T_b_t, R_target2cam = T_s_w,
// R_cam2gripper (output) = T_t_s = (T_s_t)^-1.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "robocal/calibration.h"
#include "robocal/rigid3.h"
#include "robocal/scan_calibration.h"

namespace robocal {

struct InitializationResult {
  SystemState state;                          // start state with hand_eye, world_base set
  std::vector<std::optional<Rigid3d>> T_s_w;  // per capture; empty when skipped
  std::vector<std::string> notes;             // skipped images, stations
};

// Estimates hand_eye and world_base of input.start from the observations
// (kinematic mode: T_b_t from the start offsets; hand-eye-only mode: the
// given flange poses). Errors: a station with fewer than 3 usable images.
// The images' plate poses are estimated on num_threads threads.
StatusOr<InitializationResult> InitializePoses(const CalibrationProblemInput& input,
                                               int num_threads = 2);

// One view of the object by the sensor: the flange pose and, when the
// image or scan gave one, the object pose T_s_w.
struct SensorView {
  int station = 0;
  Rigid3d T_b_t;
  std::optional<Rigid3d> T_s_w;
};

enum class HandEyeMethod {
  kShahRobotWorld,  // cv::calibrateRobotWorldHandEye, CALIB_ROBOT_WORLD_HAND_EYE_SHAH
  kDaniilidis,      // cv::calibrateHandEye, CALIB_HAND_EYE_DANIILIDIS
};

// Steps 2-3 shared by both paths: hand-eye per station with `method` from the
// views with a pose, T_s_t averaged over the stations (weighted by their
// views), each T_b_w,l averaged over its views; written into state->hand_eye
// and state->world_base. Errors: a station with fewer than 3 views with a
// pose (`what` names them: "images", "scans"), or the method failed.
Status PosesFromViews(const std::vector<SensorView>& views, HandEyeMethod method,
                      const std::string& what, SystemState* state);

// Estimates hand_eye and world_base of input.start from the scans' object
// poses (kinematic mode: T_b_t from the start offsets; hand-eye-only mode:
// the given flange poses). Scans without T_s_w are skipped with a note.
StatusOr<InitializationResult> InitializeScanPoses(const ScanCalibrationInput& input);

// Mean translation and averaged rotation (AverageRotation) of several
// estimates of one transform.
Rigid3d AverageRigid(const std::vector<Rigid3d>& transforms, const std::vector<double>& weights);

// Weighted rotation average: the unit quaternion maximising sum w_k (q_k . q)^2
// (eigenvector of sum w_k q_k q_k^T with the largest eigenvalue; sign-invariant).
Eigen::Matrix3d AverageRotation(const std::vector<Eigen::Matrix3d>& rotations,
                                const std::vector<double>& weights);

}  // namespace robocal
