// The evaluation metrics of 3D-sensor-guided robots (paper Section 7.2,
// eq. 42; docs/evaluation.md "3D sensors"), beside the camera ones
// (evaluation.h, whose pose drawing, inverse kinematics and pose errors they
// share). The TRUE system plays the real robot and sensor, the model under
// test commands it. Per evaluation pose j:
//   4. q1 = IK_M(T_b_t1), the robot (S) moves there
//   5. scan at q1, surface matching -> T_s1_w
//   6. T_b_w = FK_M(q1) * T_t_s,M * T_s1_w
//   7. T_t2_b = T_t_s,M * T_s2_w * T_w_b,  q2 = IK_M(T_b_t2), the robot (S) moves there
//   8. scan at q2, matching -> T_s2_w^extr and the faces c(k) of the points p_k^extr
//   3. pi_i^ref = G_s2_w pi_i (the planes in s at the reference pose, synthetic)
//   9. E_RMS = sqrt(1/n_m sum_k ((pi_c(k)^ref)^T p_k^extr)^2)          (eq. 42)
//  10. E_R, E_T of T_s2_w (T_s2_w^extr)^-1 (ReferencePoseErrors).
// The reference pose looks perpendicularly down at the object centre from
// distance d (z_s = -z_w). Where the scans come from is the caller's: a
// ScanAcquisition (simulated: ray casting + matching; real robot: recorded
// scans + matching), so that these functions serve `robocal evaluate` for
// simulated cells and the real-robot flow alike.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "robocal/evaluation.h"
#include "robocal/rigid3.h"
#include "robocal/scan_plane_cost.h"
#include "robocal/scenario_io.h"
#include "robocal/status.h"
#include "robocal/system_state.h"

namespace robocal {

struct ScanEvaluationOptions {
  int poses = 10;
  double distance = 0.4;       // d of the reference pose, m (paper: 0.4 m)
  std::uint64_t seed = 1;
  int station = 0;
  Eigen::Vector3d centre_w = Eigen::Vector3d::Zero();  // object centre the sensor looks at
  PoseSampling sampling = DefaultScanSampling();
  int max_attempts = 5000;     // per pose

  // Sensors above the object (z_w > 0 side), tilt <= 60 deg, 0.3-0.45 m.
  static PoseSampling DefaultScanSampling();
};

// A scan after the surface matching: the object pose and the matched points
// with their faces (indices into the planes the evaluation was given).
struct MatchedScan {
  Rigid3d T_s_w;
  std::vector<Eigen::Vector3d> points_s;
  std::vector<int> faces;
};

// The scan the sensor takes when the TRUE sensor is at T_s_w (`pose`: the
// evaluation pose, `step`: 1 at q1, 2 at q2, for reproducible noise).
using ScanAcquisition =
    std::function<StatusOr<MatchedScan>(const Rigid3d& T_s_w_true, int pose, int step)>;

struct ScanPoseEvaluation {
  std::vector<double> joints_start;      // q1, rad
  std::vector<double> joints_reference;  // q2, rad
  double E_RMS_m = 0.0;
  double E_T_m = 0.0;
  double E_R_rad = 0.0;
  int num_points = 0;                    // n_m
};

struct ScanModelEvaluation {
  std::string model;
  std::vector<ScanPoseEvaluation> poses;
  double mean_E_RMS_m = 0.0;
  double mean_E_T_m = 0.0;
  double mean_E_R_rad = 0.0;
  std::vector<std::string> notes;
};

// Step 2: T_s2_w with z_s = -z_w (a half turn about x) and the centre at
// (0, 0, d) in s.
Rigid3d ScanReferencePose(const Eigen::Vector3d& centre_w, double distance);

// Flange poses T_b_t1 for which the TRUE sensor looks at the centre from
// within its working range [min_range, max_range] (DrawReachableFlangePoses).
StatusOr<std::vector<Rigid3d>> DrawScanEvaluationPoses(const SystemState& truth, double min_range,
                                                       double max_range,
                                                       const ScanEvaluationOptions& options);

// Steps 6-7: T_b_w = FK_M(q1) T_t_s,M T_s1_w; q2 = IK_M(T_b_w T_w_s2 T_s_t,M), seeded with q1.
StatusOr<std::vector<double>> ScanReferenceJoints(const SystemState& model,
                                                  const std::vector<double>& q1,
                                                  const Rigid3d& T_s1_w, const Rigid3d& T_s2_w);

// Step 9, eq. (42): RMS of the point-to-plane distances of `scan` against the
// planes moved to the reference pose T_s2_w. Error when no point has a face.
StatusOr<double> ScanEvaluationRms(const std::vector<WorldPlane>& planes_w, const Rigid3d& T_s2_w,
                                   const MatchedScan& scan, int* num_points);

// Steps 9-10 from the scan at q2 (fills the metrics and n_m).
StatusOr<ScanPoseEvaluation> ScoreReferenceScan(const std::vector<WorldPlane>& planes_w,
                                                const Rigid3d& T_s2_w, const MatchedScan& scan);

// Runs steps 3-10 for `model` on the given flange poses; a pose whose
// inverse kinematics or scan fails is skipped with a note; error when all fail.
StatusOr<ScanModelEvaluation> EvaluateScanModel(const std::string& name, const SystemState& truth,
                                                const SystemState& model,
                                                const std::vector<WorldPlane>& planes_w,
                                                const std::vector<Rigid3d>& flange_poses,
                                                const ScanEvaluationOptions& options,
                                                const ScanAcquisition& acquire);

}  // namespace robocal
