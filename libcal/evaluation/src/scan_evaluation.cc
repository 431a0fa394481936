#include "robocal/scan_evaluation.h"

#include <cmath>

#include "robocal/model_inverse_kinematics.h"

namespace robocal {

PoseSampling ScanEvaluationOptions::DefaultScanSampling() {
  PoseSampling sampling;
  sampling.max_tilt = 60.0 * M_PI / 180.0;
  sampling.min_distance = 0.30;
  sampling.max_distance = 0.45;
  sampling.aim_jitter = 0.02;
  sampling.printed_side = +1;
  return sampling;
}

Rigid3d ScanReferencePose(const Eigen::Vector3d& centre_w, double distance) {
  Rigid3d T_s2_w = RotationX(M_PI);
  T_s2_w.translation = Eigen::Vector3d(0.0, 0.0, distance) - T_s2_w.rotation * centre_w;
  return T_s2_w;
}

StatusOr<std::vector<Rigid3d>> DrawScanEvaluationPoses(const SystemState& truth, double min_range,
                                                       double max_range,
                                                       const ScanEvaluationOptions& options) {
  const Eigen::Vector3d centre_w = options.centre_w;
  return DrawReachableFlangePoses(
      truth, options.station, centre_w, options.sampling, options.poses, options.seed,
      options.max_attempts,
      [&](const Rigid3d& T_s_w) {
        const Eigen::Vector3d centre_s = T_s_w * centre_w;
        return centre_s.z() >= min_range && centre_s.z() <= max_range;
      },
      "object in the sensor's range");
}

StatusOr<std::vector<double>> ScanReferenceJoints(const SystemState& model,
                                                  const std::vector<double>& q1,
                                                  const Rigid3d& T_s1_w, const Rigid3d& T_s2_w) {
  const Rigid3d T_b_w = BaseFromWorld(model.T_b_t(q1), model.T_s_t(), T_s1_w);
  const Rigid3d T_b_t2 = BaseFromTool(T_b_w, T_s2_w, model.T_s_t());
  return SolveModelInverseKinematics(model.robot, model.offsets, T_b_t2, q1);
}

StatusOr<double> ScanEvaluationRms(const std::vector<WorldPlane>& planes_w, const Rigid3d& T_s2_w,
                                   const MatchedScan& scan, int* num_points) {
  // pi^ref = G_s2_w pi: n_s = R n_w, o_s = o_w + n_s . t.
  std::vector<WorldPlane> reference(planes_w.size());
  for (size_t f = 0; f < planes_w.size(); ++f) {
    reference[f].normal_w = T_s2_w.rotation * planes_w[f].normal_w;
    reference[f].offset_m = planes_w[f].offset_m + reference[f].normal_w.dot(T_s2_w.translation);
  }
  double sum = 0.0;
  int n = 0;
  for (size_t k = 0; k < scan.points_s.size() && k < scan.faces.size(); ++k) {
    const int f = scan.faces[k];
    if (f < 0 || f >= static_cast<int>(reference.size())) continue;
    const double d = reference[static_cast<size_t>(f)].normal_w.dot(scan.points_s[k]) -
                     reference[static_cast<size_t>(f)].offset_m;
    sum += d * d;
    ++n;
  }
  if (n == 0) return Status::Error("no point of the reference scan was matched to a face");
  if (num_points != nullptr) *num_points = n;
  return std::sqrt(sum / n);
}

StatusOr<ScanPoseEvaluation> ScoreReferenceScan(const std::vector<WorldPlane>& planes_w,
                                                const Rigid3d& T_s2_w, const MatchedScan& scan) {
  ScanPoseEvaluation pose;
  const StatusOr<double> rms = ScanEvaluationRms(planes_w, T_s2_w, scan, &pose.num_points);
  if (!rms.ok()) return rms.status();
  pose.E_RMS_m = *rms;
  ReferencePoseErrors(T_s2_w, scan.T_s_w, &pose.E_T_m, &pose.E_R_rad);
  return pose;
}

StatusOr<ScanModelEvaluation> EvaluateScanModel(const std::string& name, const SystemState& truth,
                                                const SystemState& model,
                                                const std::vector<WorldPlane>& planes_w,
                                                const std::vector<Rigid3d>& flange_poses,
                                                const ScanEvaluationOptions& options,
                                                const ScanAcquisition& acquire) {
  ScanModelEvaluation evaluation;
  evaluation.model = name;
  const int station = options.station;
  const Rigid3d T_s2_w = ScanReferencePose(options.centre_w, options.distance);
  for (size_t j = 0; j < flange_poses.size(); ++j) {
    const int index = static_cast<int>(j);
    const std::string label = name + " pose " + std::to_string(j + 1) + ": ";
    // Step 4.
    StatusOr<std::vector<double>> q1 = StartJoints(model, flange_poses[j], options.seed, index);
    if (!q1.ok()) { evaluation.notes.push_back(label + q1.message()); continue; }
    // Step 5: the true sensor scans at q1.
    const StatusOr<MatchedScan> scan1 = acquire(
        SensorFromWorld(truth.T_s_t(), truth.T_b_t(*q1), truth.T_b_w(station)), index, 1);
    if (!scan1.ok()) { evaluation.notes.push_back(label + scan1.message()); continue; }
    // Steps 6-7.
    StatusOr<std::vector<double>> q2 = ScanReferenceJoints(model, *q1, scan1->T_s_w, T_s2_w);
    if (!q2.ok()) { evaluation.notes.push_back(label + q2.message()); continue; }
    // Step 8: the true sensor scans at q2.
    const StatusOr<MatchedScan> scan2 = acquire(
        SensorFromWorld(truth.T_s_t(), truth.T_b_t(*q2), truth.T_b_w(station)), index, 2);
    if (!scan2.ok()) { evaluation.notes.push_back(label + scan2.message()); continue; }
    // Steps 9-10.
    StatusOr<ScanPoseEvaluation> pose = ScoreReferenceScan(planes_w, T_s2_w, *scan2);
    if (!pose.ok()) { evaluation.notes.push_back(label + pose.message()); continue; }
    pose->joints_start = *q1;
    pose->joints_reference = *q2;
    evaluation.poses.push_back(*pose);
  }
  if (evaluation.poses.empty()) {
    std::string message = "evaluation of the " + name + " model: every pose failed";
    if (!evaluation.notes.empty()) message += " (first: " + evaluation.notes.front() + ")";
    return Status::Error(message);
  }
  for (const ScanPoseEvaluation& pose : evaluation.poses) {
    evaluation.mean_E_RMS_m += pose.E_RMS_m;
    evaluation.mean_E_T_m += pose.E_T_m;
    evaluation.mean_E_R_rad += pose.E_R_rad;
  }
  const double count = static_cast<double>(evaluation.poses.size());
  evaluation.mean_E_RMS_m /= count;
  evaluation.mean_E_T_m /= count;
  evaluation.mean_E_R_rad /= count;
  return evaluation;
}

}  // namespace robocal
