#include "robocal/simulated_scan_evaluation.h"

#include "robocal/scan_correspondence.h"
#include "robocal/surface_target_index.h"

namespace robocal {

StatusOr<SimulatedScanEvaluation> EvaluateSimulatedScanCell(
    const SystemState& truth, const std::vector<std::pair<std::string, SystemState>>& models,
    const PointSensor& sensor, const SurfaceTarget& target,
    const SimulatedScanEvaluationOptions& options) {
  const SurfaceIndex index = MakeSurfaceIndex(target);
  const SurfaceMatcher matcher(target, options.matching);
  const std::vector<WorldPlane> planes = PlanesOfFaces(target.Faces());

  ScanEvaluationOptions evaluation = options.evaluation;
  const SurfaceSamples samples = SampleUsedFaces(index, 2000);
  if (samples.points_w.empty()) return Status::Error("evaluation: the target has no used face");
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : samples.points_w) centre += p;
  evaluation.centre_w = centre / static_cast<double>(samples.points_w.size());

  ScanOptions scan_options;
  scan_options.geometry.min_range_m = sensor.MinRange();
  scan_options.geometry.max_range_m = sensor.MaxRange();
  scan_options.geometry.pixel_stride = options.pixel_stride;
  scan_options.add_noise = options.add_noise;

  SimulatedScanEvaluation result;
  StatusOr<std::vector<Rigid3d>> flange_poses =
      DrawScanEvaluationPoses(truth, sensor.MinRange(), sensor.MaxRange(), evaluation);
  if (!flange_poses.ok()) return flange_poses.status();
  result.flange_poses = std::move(flange_poses).value();
  const Rigid3d T_s2_w = ScanReferencePose(evaluation.centre_w, evaluation.distance);

  for (size_t m = 0; m < models.size(); ++m) {
    const SystemState& model = models[m].second;
    const ScanAcquisition acquire = [&](const Rigid3d& T_s_w_true, int pose,
                                        int step) -> StatusOr<MatchedScan> {
      ScanOptions scan = scan_options;
      scan.seed = evaluation.seed * 1000003u + static_cast<std::uint64_t>(m * 1000 + pose * 2 + step);
      const SimulatedScan simulated = SimulateScan(index, T_s_w_true, sensor, scan);
      const Rigid3d predicted =
          step == 1 ? SensorFromWorld(model.T_s_t(), result.flange_poses.at(pose),
                                      model.T_b_w(evaluation.station))
                    : T_s2_w;
      const ScanMatch match = matcher.Match(simulated.points_s, predicted);
      if (!match.found) {
        return Status::Error("evaluation pose " + std::to_string(pose) + ", scan " +
                             std::to_string(step) + ": object not found (" + match.message + ")");
      }
      MatchedScan matched;
      matched.T_s_w = match.T_s_w;
      matched.points_s = match.points_s;
      matched.faces = match.face_ids;
      return matched;
    };
    StatusOr<ScanModelEvaluation> scored = EvaluateScanModel(
        models[m].first, truth, model, planes, result.flange_poses, evaluation, acquire);
    if (!scored.ok()) return scored.status();
    result.models.push_back(std::move(scored).value());
  }
  return result;
}

}  // namespace robocal
