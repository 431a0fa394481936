// The evaluation metrics of camera-guided robots (paper Section 7.1, eq. 41;
// docs/evaluation.md). EvaluateModel runs them on a simulated cell: the TRUE
// system plays the real robot and camera, the model under test commands it.
// Its steps are the functions StartJoints (4), ReferenceJoints (5-7) and
// ScoreReferenceImage (9-10), which the real-robot stages `robocal evaluate
// plan | retarget | score` call with recorded images instead.
//
// Per evaluation pose j, with the model M under test (its offsets, hand-eye
// T_s_t, camera i_M) and the truth S:
//   4. q1 = IK_M(T_b_t1), the robot (S) moves there: T_b_t1' = FK_S(q1)
//   5. image with the true camera (+ noise), PnP with i_M  -> T_s1_w
//   6. T_b_w = FK_M(q1) * T_t_s,M * T_s1_w
//   7. T_t2_b = T_t_s,M * T_s2_w * T_w_b,  q2 = IK_M(T_b_t2), the robot (S) moves there
//   8. image with the true camera (+ noise) -> p_extr
//   3. p_proj = pi(T_s2_w * p_w, i_M) (synthetic, no image)
//   9. E_RMS = sqrt(1/n_w sum_k |p_extr,k - p_proj,k|^2)              (eq. 41)
//  10. PnP of p_extr with i_M -> T_s2_w^extr; D = T_s2_w (T_s2_w^extr)^-1:
//      E_R = angle(D), E_T = (|t(D)| + |t(T_s2_w^-1 T_s2_w^extr)|) / 2.
// The reference pose T_s2_w looks straight at the plate centre from distance d
// (alpha = beta = gamma = 0). Means over the poses give E_RMS, E_T, E_R bars.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "robocal/rigid3.h"
#include "robocal/scenario_io.h"
#include "robocal/sensor_model.h"
#include "robocal/status.h"
#include "robocal/system_state.h"
#include "robocal/target_model.h"

namespace robocal {

struct EvaluationOptions {
  int poses = 10;
  double distance = 0.5;       // d of the reference pose, m
  std::uint64_t seed = 1;
  double noise_px = 0.0;       // noise of the two simulated acquisitions
  int station = 0;             // the plate placement used
  PoseSampling sampling;       // how the poses T_b_t1 are drawn (visible plate)
  int max_attempts = 5000;     // per pose
};

struct PoseEvaluation {
  std::vector<double> joints_start;      // q1, rad
  std::vector<double> joints_reference;  // q2, rad
  double E_RMS_px = 0.0;
  double E_T_m = 0.0;
  double E_R_rad = 0.0;
  int num_points = 0;                    // n_w
};

struct ModelEvaluation {
  std::string model;                     // "nominal", "calibrated", ...
  std::vector<PoseEvaluation> poses;
  double mean_E_RMS_px = 0.0;
  double mean_E_T_m = 0.0;
  double mean_E_R_rad = 0.0;
  std::vector<std::string> notes;        // poses skipped and why
};

// Reference pose of Section 7.1 step 2: the camera parallel to the plate at
// distance d from the plate centre c, e.g. T_s2_w = (I, (-c_x, -c_y, d - c_z)).
// `printed_side` is PointTarget::PrintedSide(): the camera sits on that side
// of the plate, its optical axis along the plate normal (alpha = beta = gamma
// = 0 for -1; a half turn about x for +1).
Rigid3d ReferencePose(const std::vector<ControlPoint>& points, double distance,
                      int printed_side = -1);

// The pose drawing shared by the camera and the 3D-sensor evaluation: per
// pose j a reproducible stream of `seed` draws sensor poses T_s_w
// (SampleCameraPose with `sampling`: aim near centre_w, tilt <= max_tilt)
// until `sees(T_s_w)` holds and the TRUE robot reaches T_b_t = T_b_w T_w_s
// T_s_t; returns those T_b_t1. Error names the pose that found none.
StatusOr<std::vector<Rigid3d>> DrawReachableFlangePoses(
    const SystemState& truth, int station, const Eigen::Vector3d& centre_w,
    const PoseSampling& sampling, int poses, std::uint64_t seed, int max_attempts,
    const std::function<bool(const Rigid3d& T_s_w)>& sees, const std::string& what);

// Step 10 of Sections 7.1 and 7.2: D = T_s2_w (T_s2_w^extr)^-1, E_R = angle(D),
// E_T = (|t(D)| + |t(T_s2_w^-1 T_s2_w^extr)|) / 2.
void ReferencePoseErrors(const Rigid3d& T_s2_w, const Rigid3d& T_s2_w_extr, double* E_T_m,
                         double* E_R_rad);

// Draws the evaluation flange poses T_b_t1 (plate visible for the TRUE
// system, the same for every model so models are compared on equal poses).
StatusOr<std::vector<Rigid3d>> DrawEvaluationPoses(const SystemState& truth,
                                                   const ProjectiveSensor& sensor,
                                                   const std::vector<ControlPoint>& points,
                                                   const EvaluationOptions& options);

// The per-step functions below are shared by the simulated path
// (EvaluateModel) and the real-robot flow of `robocal evaluate plan |
// retarget | score` (docs/evaluation.md "Real robot").

// Step 4: q1 = IK_M(T_b_t1), seeded from the reproducible stream of pose
// `pose` (0-based) of `seed`, so every path draws the same q1.
StatusOr<std::vector<double>> StartJoints(const SystemState& model, const Rigid3d& T_b_t1,
                                          std::uint64_t seed, int pose);

// Step 3: p_proj = pi(T_s2_w * p_w, i_M), the synthetic reference image with
// the model's camera (visible marks only, no noise).
std::vector<ImagePoint> ReferenceProjection(const ProjectiveSensor& sensor, const SystemState& model,
                                            const std::vector<ControlPoint>& points,
                                            const Rigid3d& T_s2_w);

// Steps 5-7 from the image recorded at q1: T_s1_w = PnP(image1, i_M),
//   T_b_w = FK_M(q1) * T_t_s,M * T_s1_w,  T_b_t2 = T_b_w * T_w_s2 * T_s_t,M,
//   q2 = IK_M(T_b_t2) seeded with q1.
// Errors: the pose estimation or the inverse kinematics failed.
StatusOr<std::vector<double>> ReferenceJoints(const SystemState& model, const ProjectiveSensor& sensor,
                                              const std::vector<ControlPoint>& points,
                                              const std::vector<double>& q1,
                                              const std::vector<ImagePoint>& image1,
                                              const Rigid3d& T_s2_w);

// Steps 9-10 from the points p_extr extracted at q2: E_RMS (eq. 41) over the
// ids common to p_extr and p_proj; T_s2_w^extr = PnP(p_extr, i_M),
// D = T_s2_w (T_s2_w^extr)^-1, E_R = angle(D),
// E_T = (|t(D)| + |t(T_s2_w^-1 T_s2_w^extr)|) / 2. Fills the metrics and
// num_points of a PoseEvaluation (not its joints). Errors: no common id, PnP
// failed.
StatusOr<PoseEvaluation> ScoreReferenceImage(const SystemState& model, const ProjectiveSensor& sensor,
                                             const std::vector<ControlPoint>& points,
                                             const std::vector<ImagePoint>& projected,
                                             const Rigid3d& T_s2_w,
                                             const std::vector<ImagePoint>& extracted);

// Sets the means of `evaluation` over its poses. Error when it has none (the
// message carries the first note).
Status AverageEvaluation(ModelEvaluation* evaluation);

// Runs steps 3-10 for `model` on the given flange poses. A pose whose inverse
// kinematics or pose estimation fails is skipped with a note; error when all
// are skipped or the reference pose is unreachable.
StatusOr<ModelEvaluation> EvaluateModel(const std::string& name, const SystemState& truth,
                                        const SystemState& model, const ProjectiveSensor& sensor,
                                        const std::vector<ControlPoint>& points,
                                        const std::vector<Rigid3d>& flange_poses,
                                        const EvaluationOptions& options);

}  // namespace robocal
