#include "robocal/scan_pipeline.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

#include <Eigen/Geometry>

#include "robocal/initialization.h"
#include "robocal/parameter_blocks.h"
#include "robocal/plugin_context.h"
#include "robocal/point_cloud_io.h"
#include "robocal/scan_noise.h"
#include "robocal/surface_target_index.h"

namespace robocal {
namespace {

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// One cloud capture of the dataset, in dataset order.
struct CloudCapture {
  int station = 0;
  const Capture* capture = nullptr;
  std::string label;
  std::vector<Eigen::Vector3d> points_s;
};

// T_b_t of a capture with the start offsets (zero) or its flange pose.
Rigid3d FlangePose(const SystemState& state, const Capture& capture) {
  return capture.T_b_t ? *capture.T_b_t : state.T_b_t(*capture.joints);
}

// Hand-eye and world-base pose of one station from its matched scans
// (Daniilidis, as InitializeScanPoses), for the prediction of its other scans.
StatusOr<SystemState> StationPoses(const SystemState& start, const std::vector<SensorView>& views) {
  SystemState station = start;
  station.world_base.assign(1, Pose6d::Zero());
  std::vector<SensorView> local = views;
  for (SensorView& view : local) view.station = 0;
  ROBOCAL_RETURN_IF_ERROR(PosesFromViews(local, HandEyeMethod::kDaniilidis, "scans", &station));
  return station;
}

// Matching, station by station: global until the station's poses can be
// initialised (global_scans_per_station matched scans), then with the
// prediction (global again when that fails). Fills each capture's report
// and match.
void MatchEveryScan(const SurfaceTarget& target, const SurfaceMatcherOptions& options,
                    const std::vector<CloudCapture>& clouds, size_t num_stations,
                    const SystemState& start, const ScanCalibrationJob& job,
                    std::vector<ScanCaptureReport>* reports, std::vector<ScanMatch>* matches) {
  const SurfaceMatcher matcher(target, options);
  matches->assign(clouds.size(), ScanMatch());
  for (size_t l = 0; l < num_stations; ++l) {
    std::vector<SensorView> views;
    std::optional<SystemState> station_poses;
    for (size_t c = 0; c < clouds.size(); ++c) {
      if (clouds[c].station != static_cast<int>(l)) continue;
      ScanCaptureReport& report = (*reports)[c];
      const Rigid3d T_b_t = FlangePose(start, *clouds[c].capture);
      const auto match_start = std::chrono::steady_clock::now();
      ScanMatch match;
      if (station_poses) {
        const Rigid3d predicted =
            SensorFromWorld(station_poses->T_s_t(), T_b_t, station_poses->T_b_w(0));
        match = matcher.Match(clouds[c].points_s, predicted);
      }
      if (!match.found) match = matcher.Match(clouds[c].points_s);
      report.match_seconds = SecondsSince(match_start);
      report.global = match.used_global_matching;
      report.message = match.message;
      report.used = match.found;
      report.points = match.found ? static_cast<int>(match.points_s.size()) : 0;
      if (!match.found) {
        (*matches)[c] = std::move(match);
        continue;
      }
      views.push_back({0, T_b_t, match.T_s_w});
      if (!station_poses && static_cast<int>(views.size()) >= job.global_scans_per_station) {
        StatusOr<SystemState> poses = StationPoses(start, views);
        if (poses.ok()) station_poses = std::move(poses).value();
      }
      (*matches)[c] = std::move(match);
    }
  }
}

// The gates' sigma when the scans measure less (noise-free simulations):
// the acceptance is then at its floors (min_inlier_distance_m, ...).
constexpr double kMinGateSigma_m = 1e-6;

// A median factor so large that the matcher's median filter keeps every point.
constexpr double kNoMedianFilter = 1e300;

// d_k = n_s . m_k - o_s of each point against its face at T_s_w (unit
// interior parameters: the matcher's distances).
std::vector<double> DistancesAtPose(const std::vector<SurfaceFace>& faces, const Rigid3d& T_s_w,
                                    const std::vector<Eigen::Vector3d>& points_s,
                                    const std::vector<int>& face_of) {
  std::vector<double> distances(points_s.size(), 0.0);
  for (size_t k = 0; k < points_s.size(); ++k) {
    if (face_of[k] < 0 || face_of[k] >= static_cast<int>(faces.size())) {
      distances[k] = std::numeric_limits<double>::infinity();  // no face: never selected
      continue;
    }
    const SurfaceFace& face = faces[static_cast<size_t>(face_of[k])];
    const Eigen::Vector3d normal_s = T_s_w.rotation * face.normal_w;
    distances[k] = normal_s.dot(points_s[k]) - face.offset_m - normal_s.dot(T_s_w.translation);
  }
  return distances;
}

// The gaussian selection's preprocessing of one matched scan (all points
// within max_surface_distance_m): each point assigned at the matched pose by
// input.assign_face (the interior rule: points near face edges left out),
// then about `count` of them spread over their positions on the faces
// (SpreadOverFaces), independent of their distances from the faces.
void SpreadOnFaces(const ScanCalibrationInput& input, int count, unsigned seed,
                   ScanObservations* scan) {
  const Rigid3d T_w_s = scan->T_s_w->Inverse();
  std::vector<Eigen::Vector3d> on_face_w(scan->points_s.size());
  for (size_t k = 0; k < scan->points_s.size(); ++k) {
    const Eigen::Vector3d p_w = T_w_s * scan->points_s[k];
    const int face = input.assign_face(p_w);
    scan->faces[k] = face;
    if (face < 0) continue;
    const SurfaceFace& plane = input.faces[static_cast<size_t>(face)];
    on_face_w[k] = p_w - (plane.normal_w.dot(p_w) - plane.offset_m) * plane.normal_w;
  }
  const std::vector<int> kept = SpreadOverFaces(on_face_w, scan->faces, count, seed);
  std::vector<Eigen::Vector3d> points;
  std::vector<int> faces;
  for (const int k : kept) {
    points.push_back(scan->points_s[static_cast<size_t>(k)]);
    faces.push_back(scan->faces[static_cast<size_t>(k)]);
  }
  scan->points_s = std::move(points);
  scan->faces = std::move(faces);
}

// CalibrateScans with re-assigned faces (the matcher's are the first
// assignment; CalibrateScans keeps them after max_reassignments).
StatusOr<CalibrationResult> AdjustScans(const ScanCalibrationJob& job, ScanCalibrationInput* input) {
  ScanCalibrationOptions options = job.options;
  options.reassign_given = true;
  return CalibrateScans(*input, options);
}

// The scans whose matched pose the hand-eye and world-base poses of `state`
// do not reproduce, T_s_w(match) against T_s_t T_b_t(q)^-1 T_b_w, by more
// than 10 mm or 5 deg (a wrong or flipped match, which ruins Daniilidis's
// solution for every scan), as a note "<what> do not reproduce ..." naming
// the worst; empty when none. Judged at the initialisation only to explain a
// failed adjustment: Daniilidis's translation from the matched rotations
// misses right matches by some millimetres (the clean paper-3d cell, seed 1:
// 2 of 15 scans by 11.2 mm and 0.085 deg, a false alarm), while the adjusted
// poses reproduce every right match to well below a millimetre and a flipped
// one (half a turn, some 11 mm) not at all.
std::string PoseDisagreement(const ScanCalibrationInput& input, const SystemState& state,
                             const std::string& what) {
  constexpr double kMaxTranslation_m = 0.01, kMaxRotation_rad = 5.0 * M_PI / 180.0;
  int count = 0;
  double worst_m = 0.0, worst_rad = 0.0;
  std::string worst;
  for (size_t j = 0; j < input.scans.size(); ++j) {
    const ScanObservations& scan = input.scans[j];
    if (!scan.T_s_w) continue;
    const Rigid3d T_b_t = scan.T_b_t ? *scan.T_b_t : state.T_b_t(*scan.joints);
    const Rigid3d difference =
        SensorFromWorld(state.T_s_t(), T_b_t, state.T_b_w(scan.station)).Inverse() * *scan.T_s_w;
    const double translation = difference.translation.norm();
    const double rotation = Eigen::AngleAxisd(difference.rotation).angle();
    if (translation <= kMaxTranslation_m && rotation <= kMaxRotation_rad) continue;
    ++count;
    if (translation > worst_m) {
      worst_m = translation;
      worst_rad = rotation;
      worst = scan.label;
    }
  }
  if (count == 0) return "";
  std::ostringstream note;
  note.precision(3);
  note << what << " do not reproduce the matched pose of "
       << count << " of " << input.scans.size() << " scans by 10 mm / 5 deg (worst " << worst
       << ": " << worst_m * 1e3 << " mm, " << worst_rad * 180.0 / M_PI
       << " deg): a wrong or flipped match?";
  return note.str();
}

// Diameter of the used faces' bounding box (SurfaceMatcher::ObjectDiameter).
double UsedFacesDiameter(const SurfaceTarget& target) {
  Eigen::Vector3d low = Eigen::Vector3d::Constant(1e300), high = -low;
  for (const SurfaceFace& face : target.Faces()) {
    if (!face.used_for_calibration) continue;
    for (const int t : face.triangles) {
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3d& v = target.Vertices()[target.Triangles()[t](k)];
        low = low.cwiseMin(v);
        high = high.cwiseMax(v);
      }
    }
  }
  return (high.array() >= low.array()).all() ? (high - low).norm() : 0.0;
}

}  // namespace

int ScanCalibrationRun::NumLeftOut() const {
  int count = 0;
  for (const ScanCaptureReport& capture : captures) count += capture.used ? 0 : 1;
  return count;
}

StatusOr<CalibrationResult> CalibrateNominalScanModel(const ScanCalibrationRun& run,
                                                      const ScanCalibrationJob& job) {
  ScanCalibrationInput input = run.input;  // with the run's assignment rule
  std::fill(input.start.offsets.begin(), input.start.offsets.end(), 0.0);
  input.estimated = DefaultFreeParameterNames(input.start, /*with_offsets=*/false);
  return AdjustScans(job, &input);
}

bool IsCloudDataset(const Dataset& dataset) {
  bool any = false;
  for (const Station& station : dataset.stations) {
    for (const Capture& capture : station.captures) {
      if (capture.source != ObservationSource::kCloud) return false;
      any = true;
    }
  }
  return any;
}

Status CheckCloudUnits(const std::string& file, const std::vector<Eigen::Vector3d>& points,
                       double object_diameter_m, double max_extent_factor) {
  const double extent = BoundingBoxExtent(points).maxCoeff();
  if (extent <= max_extent_factor * object_diameter_m) return Status::Ok();
  std::ostringstream message;
  message << file << ": the cloud spans " << extent << " (file units), "
          << std::lround(extent / object_diameter_m) << " times the object's size ("
          << object_diameter_m << " m): expected metres (is it in millimetres?)";
  return Status::Error(message.str());
}

double EdgeMarginFor(const ScanCalibrationJob& job, const SurfaceIndex& index, double sigma_m) {
  if (job.edge_margin_m >= 0.0) return job.edge_margin_m;
  if (job.options.selection.rule != ScanPointRule::kGaussian) return 0.0;
  return DefaultEdgeMargin(FacePolygons(index), sigma_m, job.options.selection.sigma_factor);
}

FaceAssignment SurfaceIndexAssignment(std::shared_ptr<const SurfaceIndex> index,
                                      double max_distance_m) {
  SurfaceIndex::ClosestOptions options;
  options.used_faces_only = true;
  options.max_distance = max_distance_m;
  return [index = std::move(index), options](const Eigen::Vector3d& p_w) {
    const std::optional<SurfaceIndex::ClosestHit> hit = index->Closest(p_w, options);
    return hit ? hit->face : -1;
  };
}

SurfaceMatcherOptions MatchingOptionsFor(const SurfaceMatcherOptions& given, const PointSensor& sensor,
                                         double depth_m) {
  SurfaceMatcherOptions options = given;
  if (options.point_sigma_m > 0.0) return options;
  const Eigen::Matrix3d covariance = sensor.PointCovariance(Eigen::Vector3d(0.0, 0.0, depth_m));
  const double variance = covariance.trace() / 3.0;
  options.point_sigma_m = std::isfinite(variance) && variance > 0.0 ? std::sqrt(variance) : 0.0;
  return options;
}

StatusOr<MatchedScans> MatchScans(const Dataset& dataset, const ScanCalibrationJob& job) {
  StatusOr<std::unique_ptr<PointSensor>> sensor = DatasetPointSensor(dataset);
  if (!sensor.ok()) return sensor.status();
  return MatchScans(dataset, std::move(sensor).value(), job);
}

StatusOr<MatchedScans> MatchScans(const Dataset& dataset, std::unique_ptr<PointSensor> sensor,
                                  const ScanCalibrationJob& job) {
  ROBOCAL_CHECK(sensor != nullptr, "null point sensor");
  if (!IsCloudDataset(dataset)) {
    return Status::Error(dataset.path + ": stations: expected point-cloud captures only "
                                        "(\"cloud\") for a 3D sensor");
  }
  if (job.global_scans_per_station < 3) {
    return Status::Error("scan pipeline: global_scans_per_station must be at least 3");
  }
  MatchedScans run;
  run.sensor = std::move(sensor);
  StatusOr<std::unique_ptr<SurfaceTarget>> target = CreateDatasetSurfaceTarget(dataset);
  if (!target.ok()) return target.status();
  run.target = std::move(target).value();
  run.index = std::make_shared<const SurfaceIndex>(MakeSurfaceIndex(*run.target));
  std::string error;
  if (!job.matching.IsValid(&error)) return Status::Error("matching options: " + error);
  const double object_diameter = UsedFacesDiameter(*run.target);

  StatusOr<SystemState> start = SensorStartState(dataset, *run.sensor);
  if (!start.ok()) return start.status();
  run.start = std::move(start).value();

  // Read every cloud first: bad files are input errors, before any work.
  std::vector<CloudCapture> clouds;
  std::vector<double> depths;
  for (size_t l = 0; l < dataset.stations.size(); ++l) {
    const Station& station = dataset.stations[l];
    for (size_t j = 0; j < station.captures.size(); ++j) {
      CloudCapture cloud;
      cloud.station = static_cast<int>(l);
      cloud.capture = &station.captures[j];
      cloud.label = "stations[" + std::to_string(l) + "].captures[" + std::to_string(j) + "]";
      ScanCaptureReport report;
      report.label = cloud.label;
      report.cloud_file = job.clouds_s == nullptr ? cloud.capture->cloud_file : cloud.label;
      const auto read_start = std::chrono::steady_clock::now();
      const size_t index = clouds.size();
      StatusOr<std::vector<Eigen::Vector3d>> points =
          job.clouds_s == nullptr ? ReadPointCloud(cloud.capture->cloud_file)
          : index < job.clouds_s->size()
              ? StatusOr<std::vector<Eigen::Vector3d>>((*job.clouds_s)[index])
              : StatusOr<std::vector<Eigen::Vector3d>>(
                    Status::Error("scan pipeline: " + std::to_string(job.clouds_s->size()) +
                                  " clouds given for more captures"));
      if (!points.ok()) return points.status();
      ROBOCAL_RETURN_IF_ERROR(CheckCloudUnits(report.cloud_file, *points, object_diameter,
                                              job.matching.max_extent_factor));
      report.read_seconds = SecondsSince(read_start);
      report.cloud_points = static_cast<int>(points->size());
      cloud.points_s = std::move(points).value();
      const size_t stride = std::max<size_t>(1, cloud.points_s.size() / 200);
      for (size_t i = 0; i < cloud.points_s.size(); i += stride) {
        if (cloud.points_s[i].allFinite()) depths.push_back(cloud.points_s[i].z());
      }
      run.stations.push_back(cloud.station);
      run.dataset_captures.push_back(cloud.capture);
      clouds.push_back(std::move(cloud));
      run.captures.push_back(report);
    }
  }
  // The acceptance scales with the sensor's precision at the scans' median
  // depth (docs/matching.md "Acceptance").
  double depth = 0.5 * (run.sensor->MinRange() + run.sensor->MaxRange());
  if (!depths.empty()) {
    std::nth_element(depths.begin(), depths.begin() + depths.size() / 2, depths.end());
    depth = depths[depths.size() / 2];
  }
  run.matching = MatchingOptionsFor(job.matching, *run.sensor, depth);
  // With the Gaussian-consistent point selection the matcher keeps every
  // point within max_surface_distance_m; the paper's median filter is then
  // applied in RunScanCalibration, at the matched pose, for the first outer
  // iteration only.
  // The subsampling to about target_point_count points is then done by the
  // pipeline too, over the points' positions on their faces (SpreadOverFaces).
  if (job.options.selection.rule == ScanPointRule::kGaussian) {
    run.matching.median_factor = kNoMedianFilter;
    run.matching.target_point_count = 0;
  }
  std::vector<ScanCaptureReport> read_reports = run.captures;
  MatchEveryScan(*run.target, run.matching, clouds, dataset.stations.size(), run.start, job,
                 &run.captures, &run.matches);
  // The noise measured in the scans against the stated one (scan_noise.h):
  // when they disagree, every scan is matched again with the measured one.
  run.noise = EstimateScanNoise(run.matches, run.matching.point_sigma_m);
  if (run.noise.Disagrees()) {
    run.notes.push_back(ScanNoiseNote(run.noise));
    run.matching.point_sigma_m = std::max(run.noise.data_m, kMinGateSigma_m);
    std::vector<ScanCaptureReport> first = std::move(run.captures);
    run.captures = std::move(read_reports);
    MatchEveryScan(*run.target, run.matching, clouds, dataset.stations.size(), run.start, job,
                   &run.captures, &run.matches);
    for (size_t c = 0; c < first.size(); ++c) run.captures[c].match_seconds += first[c].match_seconds;
  }
  int used = 0;
  for (const ScanCaptureReport& report : run.captures) used += report.used ? 1 : 0;
  if (used == 0) {
    return Status::Error((dataset.path.empty() ? "dataset" : dataset.path) + ": the object (" + run.target->Name() +
                         ") was found in none of the " + std::to_string(clouds.size()) +
                         " clouds (first: " + run.captures.front().cloud_file + ": " +
                         run.captures.front().message + ")");
  }
  return run;
}

StatusOr<ScanCalibrationRun> RunScanCalibration(const Dataset& dataset,
                                                const ScanCalibrationJob& job,
                                                PipelineStage* stage) {
  if (stage != nullptr) *stage = PipelineStage::kInput;
  StatusOr<std::unique_ptr<PointSensor>> sensor = DatasetPointSensor(dataset);
  if (!sensor.ok()) return sensor.status();
  return RunScanCalibration(dataset, std::move(sensor).value(), job, stage);
}

StatusOr<ScanCalibrationRun> RunScanCalibration(const Dataset& dataset,
                                                std::unique_ptr<PointSensor> sensor,
                                                const ScanCalibrationJob& job,
                                                PipelineStage* stage) {
  PipelineStage ignored;
  if (stage == nullptr) stage = &ignored;
  *stage = PipelineStage::kInput;
  StatusOr<MatchedScans> matched = MatchScans(dataset, std::move(sensor), job);
  if (!matched.ok()) return matched.status();
  ScanCalibrationRun run;
  run.sensor = std::move(matched->sensor);
  run.target = std::move(matched->target);
  run.index = matched->index;
  run.captures = matched->captures;
  run.noise = matched->noise;
  run.gate_sigma_m = matched->matching.point_sigma_m;
  std::vector<ScanMatch>& matches = matched->matches;
  const std::optional<SystemState> start = matched->start;

  ScanCalibrationInput& input = run.input;
  input.sensor = run.sensor.get();
  input.faces = run.target->Faces();
  const double edge_margin = EdgeMarginFor(job, *run.index, matched->matching.point_sigma_m);
  input.assign_face =
      edge_margin > 0.0
          ? InteriorFaceAssignment(run.index, job.correspondence_distance_m, edge_margin)
          : SurfaceIndexAssignment(run.index, job.correspondence_distance_m);
  const bool gaussian_selection = job.options.selection.rule == ScanPointRule::kGaussian;
  for (size_t c = 0; c < matches.size(); ++c) {
    if (!run.captures[c].used) continue;
    ScanObservations scan;
    scan.station = matched->stations[c];
    scan.joints = matched->dataset_captures[c]->joints;
    scan.T_b_t = matched->dataset_captures[c]->T_b_t;
    scan.points_s = std::move(matches[c].points_s);
    scan.faces = std::move(matches[c].face_ids);
    scan.T_s_w = matches[c].T_s_w;
    if (gaussian_selection) {
      SpreadOnFaces(input, job.matching.target_point_count,
                    job.matching.random_seed + static_cast<unsigned>(c), &scan);
      run.captures[c].points = static_cast<int>(scan.points_s.size());
      scan.selected = WithinMedianFactor(
          DistancesAtPose(input.faces, scan.T_s_w.value(), scan.points_s, scan.faces),
          job.matching.median_factor);
    }
    scan.label = run.captures[c].label;
    input.scans.push_back(std::move(scan));
  }
  input.start = *start;
  if (job.nominal_kinematics) {
    input.estimated = DefaultFreeParameterNames(input.start, /*with_offsets=*/false);
  } else {
    StatusOr<std::vector<std::string>> estimated =
        EstimatedParameterNames(dataset, input.start, job.fix, job.free);
    if (!estimated.ok()) return estimated.status();
    input.estimated = std::move(estimated).value();
  }

  *stage = PipelineStage::kInitialization;
  StatusOr<InitializationResult> initialization = InitializeScanPoses(input);
  if (!initialization.ok()) return initialization.status();
  run.initialization_notes = initialization->notes;
  input.start = initialization->state;
  const std::string disagreement =
      PoseDisagreement(input, input.start, "initialisation: the hand-eye and world-base poses");

  *stage = PipelineStage::kAdjustment;
  StatusOr<CalibrationResult> result = AdjustScans(job, &input);
  if (!result.ok()) {
    return disagreement.empty() ? result.status()
                                : Status::Error(result.message() + " (" + disagreement + ")");
  }
  run.result = std::move(result).value();
  const std::string calibrated_disagreement = PoseDisagreement(
      input, run.result.state, "calibration: the calibrated hand-eye and world-base poses");
  if (!calibrated_disagreement.empty()) run.initialization_notes.push_back(calibrated_disagreement);
  run.result.notes.insert(run.result.notes.begin(), matched->notes.begin(), matched->notes.end());
  if (job.options.sensor_covariance) {
    const std::string sigma0 = Sigma0DisagreementNote(
        run.result.sigma0, std::sqrt(ReferenceVariance(input, /*sensor_covariance=*/true)));
    if (!sigma0.empty()) run.result.notes.push_back(sigma0);
  }
  for (const ScanCaptureReport& report : run.captures) {
    if (report.used) continue;
    run.result.notes.push_back("left out " + report.label + " (" + report.cloud_file +
                               "): " + (report.message.empty() ? "object not found" : report.message));
  }
  int changed = 0;
  for (int count : run.result.correspondence_changes) changed += count;
  run.result.notes.push_back("correspondences: " + std::to_string(changed) +
                             " re-assigned over " +
                             std::to_string(run.result.correspondence_changes.size()) +
                             " outer iteration(s)");
  *stage = PipelineStage::kDone;
  return run;
}

}  // namespace robocal
