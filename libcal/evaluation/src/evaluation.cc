#include "robocal/evaluation.h"

#include <cmath>
#include <map>
#include <random>

#include "robocal/model_inverse_kinematics.h"
#include "robocal/plate_pose.h"
#include "robocal/simulator.h"

namespace robocal {
namespace {

// Reproducible per-pose random streams, equal for every model under test.
std::mt19937_64 PoseStream(std::uint64_t seed, int pose, std::uint64_t purpose) {
  std::seed_seq sequence{seed, static_cast<std::uint64_t>(pose), purpose};
  return std::mt19937_64(sequence);
}

constexpr std::uint64_t kStreamDraw = 1, kStreamSeed = 2, kStreamNoise = 3;

// T_s_w the true system sees after moving to joint readings q:
//   T_s_w = T_s_t,S * FK_S(q)^-1 * T_b_w,S.
Rigid3d TrueCameraPose(const SystemState& truth, const std::vector<double>& joints, int station) {
  return SensorFromWorld(truth.T_s_t(), truth.T_b_t(joints), truth.T_b_w(station));
}

// Eq. (41) over the ids present in both lists; false when none is common.
bool RmsDifference(const std::vector<ImagePoint>& extracted, const std::vector<ImagePoint>& projected,
                   double* rms, int* count) {
  std::map<int, Eigen::Vector2d> by_id;
  for (const ImagePoint& point : projected) by_id[point.id] = point.p_i;
  double sum = 0.0;
  int n = 0;
  for (const ImagePoint& point : extracted) {
    const auto it = by_id.find(point.id);
    if (it == by_id.end()) continue;
    sum += (point.p_i - it->second).squaredNorm();
    ++n;
  }
  if (n == 0) return false;
  *rms = std::sqrt(sum / n);
  *count = n;
  return true;
}

}  // namespace

Rigid3d ReferencePose(const std::vector<ControlPoint>& points, double distance,
                      int printed_side) {
  const Eigen::Vector3d centre = PlateCentre(points);
  Rigid3d T_s2_w = printed_side > 0 ? RotationX(M_PI) : Rigid3d::Identity();
  // The plate centre lands on the optical axis at depth d: T_s2_w * centre = (0, 0, d).
  T_s2_w.translation = Eigen::Vector3d(0.0, 0.0, distance) - T_s2_w.rotation * centre;
  return T_s2_w;
}

StatusOr<std::vector<Rigid3d>> DrawReachableFlangePoses(
    const SystemState& truth, int station, const Eigen::Vector3d& centre_w,
    const PoseSampling& sampling, int poses, std::uint64_t seed, int max_attempts,
    const std::function<bool(const Rigid3d& T_s_w)>& sees, const std::string& what) {
  ROBOCAL_CHECK(station >= 0 && station < static_cast<int>(truth.world_base.size()),
                "station " << station);
  const Rigid3d T_b_w = truth.T_b_w(station);
  std::vector<Rigid3d> flange_poses;
  for (int j = 0; j < poses; ++j) {
    std::mt19937_64 rng = PoseStream(seed, j, kStreamDraw);
    bool found = false;
    for (int attempt = 0; attempt < max_attempts && !found; ++attempt) {
      const Rigid3d T_s_w = SampleCameraPose(sampling, centre_w, &rng);
      if (PlateTilt(T_s_w) > sampling.max_tilt) continue;
      if (!sees(T_s_w)) continue;
      const Rigid3d T_b_t = BaseFromTool(T_b_w, T_s_w, truth.T_s_t());
      if (!SolveModelInverseKinematics(truth.robot, truth.offsets, T_b_t,
                                       RandomJointSeed(truth.robot, &rng))
               .ok()) {
        continue;
      }
      flange_poses.push_back(T_b_t);
      found = true;
    }
    if (!found) {
      return Status::Error("evaluation: no reachable pose with the " + what + " for pose " +
                           std::to_string(j + 1) + " in " + std::to_string(max_attempts) +
                           " attempts");
    }
  }
  return flange_poses;
}

void ReferencePoseErrors(const Rigid3d& T_s2_w, const Rigid3d& T_s2_w_extr, double* E_T_m,
                         double* E_R_rad) {
  const Rigid3d forward = T_s2_w * T_s2_w_extr.Inverse();
  const Rigid3d backward = T_s2_w.Inverse() * T_s2_w_extr;
  *E_R_rad = RotationAngleBetween(Eigen::Matrix3d::Identity(), forward.rotation);
  *E_T_m = 0.5 * (forward.translation.norm() + backward.translation.norm());
}

StatusOr<std::vector<Rigid3d>> DrawEvaluationPoses(const SystemState& truth,
                                                   const ProjectiveSensor& sensor,
                                                   const std::vector<ControlPoint>& points,
                                                   const EvaluationOptions& options) {
  const size_t min_visible = static_cast<size_t>(
      std::ceil(options.sampling.min_visible_fraction * static_cast<double>(points.size())));
  return DrawReachableFlangePoses(
      truth, options.station, PlateCentre(points), options.sampling, options.poses, options.seed,
      options.max_attempts,
      [&](const Rigid3d& T_s_w) {
        return ProjectVisiblePoints(sensor, truth.intrinsics, T_s_w, points, 0.0, nullptr).size() >=
               min_visible;
      },
      "plate in view");
}

StatusOr<std::vector<double>> StartJoints(const SystemState& model, const Rigid3d& T_b_t1,
                                          std::uint64_t seed, int pose) {
  std::mt19937_64 seed_rng = PoseStream(seed, pose, kStreamSeed);
  return SolveModelInverseKinematics(model.robot, model.offsets, T_b_t1,
                                     RandomJointSeed(model.robot, &seed_rng));
}

std::vector<ImagePoint> ReferenceProjection(const ProjectiveSensor& sensor, const SystemState& model,
                                            const std::vector<ControlPoint>& points,
                                            const Rigid3d& T_s2_w) {
  return ProjectVisiblePoints(sensor, model.intrinsics, T_s2_w, points, 0.0, nullptr);
}

StatusOr<std::vector<double>> ReferenceJoints(const SystemState& model, const ProjectiveSensor& sensor,
                                              const std::vector<ControlPoint>& points,
                                              const std::vector<double>& q1,
                                              const std::vector<ImagePoint>& image1,
                                              const Rigid3d& T_s2_w) {
  // Step 5: the plate pose with the model's camera.
  StatusOr<Rigid3d> T_s1_w = EstimatePlatePose(sensor, model.intrinsics, image1, points);
  if (!T_s1_w.ok()) return T_s1_w.status();
  // Steps 6-7: T_b_w = T_b_t1 T_t_s T_s1_w; T_b_t2 = T_b_w T_w_s2 T_s_t.
  const Rigid3d T_b_w = BaseFromWorld(model.T_b_t(q1), model.T_s_t(), *T_s1_w);
  const Rigid3d T_b_t2 = BaseFromTool(T_b_w, T_s2_w, model.T_s_t());
  return SolveModelInverseKinematics(model.robot, model.offsets, T_b_t2, q1);
}

StatusOr<PoseEvaluation> ScoreReferenceImage(const SystemState& model, const ProjectiveSensor& sensor,
                                             const std::vector<ControlPoint>& points,
                                             const std::vector<ImagePoint>& projected,
                                             const Rigid3d& T_s2_w,
                                             const std::vector<ImagePoint>& extracted) {
  PoseEvaluation pose;
  // Step 9, eq. (41).
  if (!RmsDifference(extracted, projected, &pose.E_RMS_px, &pose.num_points)) {
    return Status::Error("no mark of the reference view was seen");
  }
  // Step 10.
  StatusOr<Rigid3d> T_s2_w_extr = EstimatePlatePose(sensor, model.intrinsics, extracted, points);
  if (!T_s2_w_extr.ok()) return T_s2_w_extr.status();
  ReferencePoseErrors(T_s2_w, *T_s2_w_extr, &pose.E_T_m, &pose.E_R_rad);
  return pose;
}

Status AverageEvaluation(ModelEvaluation* evaluation) {
  if (evaluation->poses.empty()) {
    std::string message = "evaluation of the " + evaluation->model + " model: every pose failed";
    if (!evaluation->notes.empty()) message += " (first: " + evaluation->notes.front() + ")";
    return Status::Error(message);
  }
  evaluation->mean_E_RMS_px = evaluation->mean_E_T_m = evaluation->mean_E_R_rad = 0.0;
  for (const PoseEvaluation& pose : evaluation->poses) {
    evaluation->mean_E_RMS_px += pose.E_RMS_px;
    evaluation->mean_E_T_m += pose.E_T_m;
    evaluation->mean_E_R_rad += pose.E_R_rad;
  }
  const double count = static_cast<double>(evaluation->poses.size());
  evaluation->mean_E_RMS_px /= count;
  evaluation->mean_E_T_m /= count;
  evaluation->mean_E_R_rad /= count;
  return Status::Ok();
}

StatusOr<ModelEvaluation> EvaluateModel(const std::string& name, const SystemState& truth,
                                        const SystemState& model, const ProjectiveSensor& sensor,
                                        const std::vector<ControlPoint>& points,
                                        const std::vector<Rigid3d>& flange_poses,
                                        const EvaluationOptions& options) {
  ModelEvaluation evaluation;
  evaluation.model = name;
  const int station = options.station;
  const Rigid3d T_s2_w = ReferencePose(points, options.distance, options.sampling.printed_side);
  const std::vector<ImagePoint> projected = ReferenceProjection(sensor, model, points, T_s2_w);
  if (projected.size() < 4) {
    return Status::Error("evaluation: the reference pose at d = " +
                         std::to_string(options.distance) + " m shows fewer than 4 marks");
  }
  for (size_t j = 0; j < flange_poses.size(); ++j) {
    const int index = static_cast<int>(j);
    const std::string label = name + " pose " + std::to_string(j + 1) + ": ";
    std::mt19937_64 noise_rng = PoseStream(options.seed, index, kStreamNoise);
    // Step 4: command the pose with the model, the true robot moves.
    StatusOr<std::vector<double>> q1 = StartJoints(model, flange_poses[j], options.seed, index);
    if (!q1.ok()) { evaluation.notes.push_back(label + q1.message()); continue; }
    // Step 5: the true camera takes the image at q1; steps 5-7 with the model.
    const std::vector<ImagePoint> image1 = ProjectVisiblePoints(
        sensor, truth.intrinsics, TrueCameraPose(truth, *q1, station), points, options.noise_px,
        &noise_rng);
    StatusOr<std::vector<double>> q2 = ReferenceJoints(model, sensor, points, *q1, image1, T_s2_w);
    if (!q2.ok()) { evaluation.notes.push_back(label + q2.message()); continue; }
    // Step 8: the true robot at q2, the true camera takes the image.
    const std::vector<ImagePoint> extracted = ProjectVisiblePoints(
        sensor, truth.intrinsics, TrueCameraPose(truth, *q2, station), points, options.noise_px,
        &noise_rng);
    // Steps 9-10.
    StatusOr<PoseEvaluation> pose =
        ScoreReferenceImage(model, sensor, points, projected, T_s2_w, extracted);
    if (!pose.ok()) { evaluation.notes.push_back(label + pose.message()); continue; }
    pose->joints_start = *q1;
    pose->joints_reference = *q2;
    evaluation.poses.push_back(*pose);
  }
  const Status averaged = AverageEvaluation(&evaluation);
  if (!averaged.ok()) return averaged;
  return evaluation;
}

}  // namespace robocal
