// SurfaceMatcher (robocal/scan_matching.h): the stages of docs/matching.md
// put together. The pieces are in face_geometry.h (exact distances to the
// used faces), surface_sampling.h (dense model samples), global_matching.h
// (FPFH + SampleConsensusPrerejective, PCL), point_to_plane_icp.h (the
// refinement) and scan_preprocessing.h (Section 6.5).
#include "robocal/scan_matching.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "face_geometry.h"
#include "global_matching.h"
#include "plane_anchored_starts.h"
#include "robocal/robust_scale.h"
#include "point_to_plane_icp.h"
#include "point_to_surface_icp.h"
#include "scan_preprocessing.h"
#include "surface_sampling.h"

namespace robocal {

using matching_internal::FaceGeometry;
using matching_internal::GlobalModel;
using matching_internal::GlobalSettings;
using matching_internal::IcpResult;
using matching_internal::IcpSettings;
using matching_internal::NearestFace;
using matching_internal::PreprocessResult;
using matching_internal::PreprocessSettings;
using matching_internal::SurfaceIcpResult;
using matching_internal::SurfaceIcpSettings;
using matching_internal::SurfaceSamples;

namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

void AddTime(ScanMatch* match, const std::string& stage, double seconds) {
  for (StageTime& time : match->stage_times) {
    if (time.stage == stage) {
      time.seconds += seconds;
      return;
    }
  }
  match->stage_times.push_back({stage, seconds});
}

std::string Number(double value) {
  std::ostringstream out;
  out.precision(3);
  out << value;
  return out.str();
}

bool Finite(const Eigen::Vector3d& p) { return p.allFinite(); }

// Every k-th point, about `count` of them (all when there are fewer).
std::vector<Eigen::Vector3d> EvenSubset(const std::vector<Eigen::Vector3d>& points, int count) {
  std::vector<Eigen::Vector3d> subset;
  const size_t stride = std::max<size_t>(1, (points.size() + count - 1) / count);
  subset.reserve(points.size() / stride + 1);
  for (size_t i = 0; i < points.size(); i += stride) subset.push_back(points[i]);
  return subset;
}

bool InsideBox(const Eigen::Vector3d& p, const Eigen::Vector3d& low, const Eigen::Vector3d& high) {
  return (p.array() >= low.array()).all() && (p.array() <= high.array()).all();
}

// A rejection caused by noise rather than by the pose names it: "" unless
// the scatter measured at the pose exceeds kNoiseDisagreement times the
// stated point_sigma_m.
constexpr double kNoiseDisagreement = 1.5;
std::string NoiseCause(const SurfaceMatcherOptions& o, double noise_sigma_m) {
  if (!(o.point_sigma_m > 0.0) || !(noise_sigma_m > kNoiseDisagreement * o.point_sigma_m)) return "";
  return "; the points scatter " + Number(noise_sigma_m * 1e3) +
         " mm about the faces at this pose (robust), " + Number(noise_sigma_m / o.point_sigma_m) +
         " times the stated sensor precision " + Number(o.point_sigma_m * 1e3) +
         " mm (point_sigma_m): the sensor is noisier than stated, or the pose is wrong";
}

}  // namespace

bool SurfaceMatcherOptions::IsValid(std::string* error) const {
  const auto fail = [&](const std::string& what) {
    if (error) *error = "SurfaceMatcherOptions: " + what;
    return false;
  };
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(model_sample_spacing_m)) return fail("model_sample_spacing_m must be > 0");
  if (!positive(global_voxel_m)) return fail("global_voxel_m must be > 0");
  if (global_min_points_per_voxel < 1) return fail("global_min_points_per_voxel must be >= 1");
  if (!positive(normal_radius_m) || !positive(feature_radius_m)) {
    return fail("normal_radius_m and feature_radius_m must be > 0");
  }
  if (feature_radius_m <= normal_radius_m) return fail("feature_radius_m must exceed normal_radius_m");
  if (!positive(table_distance_m) || !(table_min_area_factor >= 0.0)) {
    return fail("table_distance_m must be > 0 and table_min_area_factor >= 0");
  }
  if (plane_anchored_starts < 0) return fail("plane_anchored_starts must be >= 0");
  if (global_iterations < 1 || global_correspondence_randomness < 1 || global_attempts < 1) {
    return fail("global_iterations, global_correspondence_randomness and global_attempts must be >= 1");
  }
  if (!(global_similarity_threshold >= 0.0 && global_similarity_threshold < 1.0)) {
    return fail("global_similarity_threshold must be in [0, 1)");
  }
  if (!(global_inlier_fraction > 0.0 && global_inlier_fraction <= 1.0)) {
    return fail("global_inlier_fraction must be in (0, 1]");
  }
  if (!positive(prediction_margin_m)) return fail("prediction_margin_m must be > 0");
  if (icp_coarse_points < 6 || icp_max_points < 6 || icp_max_iterations < 0) {
    return fail("icp_coarse_points and icp_max_points must be >= 6, icp_max_iterations >= 0");
  }
  if (!positive(icp_trim_factor) || !positive(icp_min_trim_m)) {
    return fail("icp_trim_factor and icp_min_trim_m must be > 0");
  }
  if (!positive(icp_tolerance_m) || !positive(icp_tolerance_rad)) return fail("ICP tolerances must be > 0");
  if (!positive(max_rms_m) || !positive(inlier_distance_m)) {
    return fail("max_rms_m and inlier_distance_m must be > 0");
  }
  if (!(min_inlier_share >= 0.0 && min_inlier_share <= 1.0)) return fail("min_inlier_share must be in [0, 1]");
  if (!(icp_border_margin_m >= 0.0)) return fail("icp_border_margin_m must be >= 0");
  if (!(box_shrink_m >= 0.0)) return fail("box_shrink_m must be >= 0");
  if (min_inlier_points < 6) return fail("min_inlier_points must be >= 6");
  if (!(min_normal_spread >= 0.0 && min_normal_spread <= 1.0 / 3.0)) {
    return fail("min_normal_spread must be in [0, 1/3]");
  }
  if (!(max_extent_factor > 1.0)) return fail("max_extent_factor must be > 1");
  if (!positive(max_surface_distance_m) || !positive(median_factor)) {
    return fail("max_surface_distance_m and median_factor must be > 0");
  }
  if (!(point_sigma_m >= 0.0) || !std::isfinite(point_sigma_m)) return fail("point_sigma_m must be >= 0");
  if (!positive(inlier_sigmas) || !positive(max_rms_sigmas)) {
    return fail("inlier_sigmas and max_rms_sigmas must be > 0");
  }
  if (!positive(min_inlier_distance_m) || !positive(min_rms_threshold_m)) {
    return fail("min_inlier_distance_m and min_rms_threshold_m must be > 0");
  }
  if (target_point_count < 0) return fail("target_point_count must be >= 0 (0 keeps all)");
  if (icp_final_points < 0 || icp_final_iterations < 0 || icp_final_subset_points < 6) {
    return fail("icp_final_points (0: all) and icp_final_iterations must be >= 0, icp_final_subset_points >= 6");
  }
  if (!positive(icp_final_trim_sigmas)) return fail("icp_final_trim_sigmas must be > 0");
  if (!positive(icp_final_tolerance_m) || !positive(icp_final_tolerance_rad)) {
    return fail("icp_final_tolerance_m and icp_final_tolerance_rad must be > 0");
  }
  if (!positive(max_rotation_sigma_rad) || !positive(max_translation_sigma_m)) {
    return fail("max_rotation_sigma_rad and max_translation_sigma_m must be > 0");
  }
  return true;
}

double SurfaceMatcherOptions::InlierDistance() const {
  return point_sigma_m > 0.0 ? std::max(min_inlier_distance_m, inlier_sigmas * point_sigma_m)
                             : inlier_distance_m;
}

double SurfaceMatcherOptions::MaxRms() const {
  return point_sigma_m > 0.0 ? std::max(min_rms_threshold_m, max_rms_sigmas * point_sigma_m) : max_rms_m;
}

double ScanMatch::TotalSeconds() const {
  double total = 0.0;
  for (const StageTime& time : stage_times) total += time.seconds;
  return total;
}

namespace matching_internal {

// What the scan says about a pose (docs/matching.md "Acceptance").
struct PoseEvidence {
  int inliers = 0;
  double rms_m = 0.0;
  double inlier_share = 0.0;
  double normal_spread = 0.0;
  double noise_sigma_m = 0.0;  // ScanMatch::noise_sigma_m
};

// The scan points near the object at a pose, in both frames, with their
// nearest faces.
struct Neighbourhood {
  std::vector<Eigen::Vector3d> points_s, points_w;
  std::vector<NearestFace> nearest;
};

}  // namespace matching_internal

using matching_internal::Neighbourhood;
using matching_internal::PoseEvidence;

struct SurfaceMatcher::Model {
  const SurfaceTarget& target;
  SurfaceMatcherOptions options;
  FaceGeometry geometry;
  std::unique_ptr<GlobalModel> global;
  // The half turns about the principal axes of the used faces (through
  // their centroid), x -> R (x - c) + c, and the quarter turns about the
  // axis of least spread: the poses a nearly symmetric object is most
  // easily confused with; tried when a global hypothesis fails.
  std::vector<Rigid3d> half_turns_w;
  // Centroid of the dense samples, and the largest distance from it to a
  // corner of the faces' box.
  Eigen::Vector3d centroid_w = Eigen::Vector3d::Zero();
  double radius_m = 0.0;

  Model(const SurfaceTarget& t, const SurfaceMatcherOptions& o) : target(t), options(o), geometry(t) {}

  // The acceptance figures of a pose from the scan points; the points near
  // the object with their nearest faces into *near (optional).
  PoseEvidence Evaluate(const std::vector<Eigen::Vector3d>& points_s, const Rigid3d& T_w_s,
                        Neighbourhood* near) const;
  // Refines a start pose and decides whether to accept it; fills `match`.
  // `points_s` may be a part of the scan around the start (the global
  // path's ball); the final stage crops `whole_scan_s` again at the pose the
  // point-to-plane stages found, so that its points do not depend on the
  // start.
  void Refine(const std::vector<Eigen::Vector3d>& points_s, const Rigid3d& start_T_s_w,
              const std::vector<Eigen::Vector3d>& whole_scan_s, ScanMatch* match) const;
};

SurfaceMatcher::SurfaceMatcher(const SurfaceTarget& target, const SurfaceMatcherOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
  model_ = std::make_unique<Model>(target, options);
  if (model_->geometry.faces().empty()) {
    throw std::invalid_argument("SurfaceMatcher: target '" + target.Name() +
                                "' has no face used for calibration");
  }
  const SurfaceSamples dense = matching_internal::SampleFaces(model_->geometry, options.model_sample_spacing_m);
  GlobalSettings global;
  global.voxel_m = options.global_voxel_m;
  global.min_points_per_voxel = options.global_min_points_per_voxel;
  global.normal_radius_m = options.normal_radius_m;
  global.feature_radius_m = options.feature_radius_m;
  global.table_distance_m = options.table_distance_m;
  global.table_min_area_m2 = options.table_min_area_factor * model_->geometry.TotalArea();
  global.iterations = options.global_iterations;
  global.correspondence_randomness = options.global_correspondence_randomness;
  global.similarity_threshold = options.global_similarity_threshold;
  global.inlier_fraction = options.global_inlier_fraction;
  model_->global = std::make_unique<GlobalModel>(dense, global);
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : dense.points_w) centroid += p;
  centroid /= double(dense.points_w.size());
  model_->centroid_w = centroid;
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3d& low = model_->geometry.box_min_w();
    const Eigen::Vector3d& high = model_->geometry.box_max_w();
    const Eigen::Vector3d c((corner & 1) ? high.x() : low.x(), (corner & 2) ? high.y() : low.y(),
                            (corner & 4) ? high.z() : low.z());
    model_->radius_m = std::max(model_->radius_m, (c - centroid).norm());
  }
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& p : dense.points_w) scatter += (p - centroid) * (p - centroid).transpose();
  const Eigen::Matrix3d axes = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(scatter).eigenvectors();
  // Eigenvalues ascending: col(0) is the axis of least spread (the normal
  // of a flat object), about which quarter turns are tried as well.
  for (const auto& [axis, angle] : {std::pair<int, double>{0, M_PI}, {1, M_PI}, {2, M_PI},
                                    {0, M_PI / 2}, {0, -M_PI / 2}}) {
    const Eigen::Matrix3d r = Eigen::AngleAxisd(angle, axes.col(axis)).toRotationMatrix();
    model_->half_turns_w.push_back(Rigid3d(r, centroid - r * centroid));
  }
}

SurfaceMatcher::~SurfaceMatcher() = default;

const SurfaceMatcherOptions& SurfaceMatcher::options() const { return model_->options; }

double SurfaceMatcher::ObjectDiameter() const { return model_->geometry.Diameter(); }

PoseEvidence SurfaceMatcher::Model::Evaluate(const std::vector<Eigen::Vector3d>& points_s,
                                             const Rigid3d& T_w_s, Neighbourhood* near) const {
  const SurfaceMatcherOptions& o = options;
  const double reach = std::max({o.max_surface_distance_m, o.InlierDistance(), o.icp_min_trim_m});
  const Eigen::Vector3d grow = Eigen::Vector3d::Constant(reach);
  const Eigen::Vector3d near_low = geometry.box_min_w() - grow, near_high = geometry.box_max_w() + grow;
  const Eigen::Vector3d origin_w = T_w_s.translation;  // the sensor
  const Eigen::Vector3d shrink = Eigen::Vector3d::Constant(o.box_shrink_m);
  const Eigen::Vector3d inner_low = geometry.box_min_w() + shrink;
  const Eigen::Vector3d inner_high = geometry.box_max_w() - shrink;
  int seen_through = 0, inliers = 0, in_box = 0, in_box_on_surface = 0;
  Eigen::Matrix3d normal_moment = Eigen::Matrix3d::Zero();
  std::vector<double> inside_distances;
  for (const Eigen::Vector3d& p_s : points_s) {
    const Eigen::Vector3d p_w = T_w_s * p_s;
    if (!InsideBox(p_w, near_low, near_high)) {
      seen_through += geometry.Hides(origin_w, p_w, o.InlierDistance()) ? 1 : 0;
      continue;
    }
    NearestFace f = geometry.Nearest(p_w);
    // A point on the back of a face (facing away from the sensor) cannot
    // have been measured: at this pose it contradicts the object.
    const bool back_side =
        f.face >= 0 && geometry.faces()[f.face].normal_w.dot(p_w - origin_w) >= 0.0;
    const bool on_surface = f.face >= 0 && !back_side && f.distance_m <= o.InlierDistance();
    if (InsideBox(p_w, inner_low, inner_high)) {
      ++in_box;
      in_box_on_surface += on_surface ? 1 : 0;
    } else if (back_side && f.distance_m <= o.InlierDistance()) {
      ++seen_through;
    } else if (!on_surface) {
      seen_through += geometry.Hides(origin_w, p_w, o.InlierDistance()) ? 1 : 0;
    }
    if (back_side) f.face = -1;  // not a point of the object's surface
    if (on_surface) {
      ++inliers;
      const Eigen::Vector3d& n = geometry.faces()[f.face].normal_w;
      normal_moment += n * n.transpose();
    }
    if (f.face >= 0 && f.inside && f.border_distance_m >= o.icp_border_margin_m &&
        f.distance_m <= o.prediction_margin_m) {
      inside_distances.push_back(f.distance_m);
    }
    if (near) {
      near->points_s.push_back(p_s);
      near->points_w.push_back(p_w);
      near->nearest.push_back(f);
    }
  }
  // RMS over the trimmed inliers at the final pose, trimmed as in the ICP.
  double sum_d2 = 0.0;
  int trimmed = 0;
  {
    std::vector<double> sorted = inside_distances;
    const double trim = std::max(o.icp_min_trim_m, o.icp_trim_factor * matching_internal::Median(&sorted));
    for (const double d : inside_distances) {
      if (d <= trim) {
        sum_d2 += d * d;
        ++trimmed;
      }
    }
  }
  PoseEvidence evidence;
  evidence.inliers = inliers;
  evidence.rms_m = trimmed > 0 ? std::sqrt(sum_d2 / trimmed) : 0.0;
  evidence.inlier_share =
      in_box + seen_through > 0 ? double(in_box_on_surface) / (in_box + seen_through) : 0.0;
  evidence.normal_spread =
      inliers > 0 ? Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(normal_moment / inliers).eigenvalues()(0)
                  : 0.0;
  evidence.noise_sigma_m = WindowedRobustScale(std::move(inside_distances));
  return evidence;
}

void SurfaceMatcher::Model::Refine(const std::vector<Eigen::Vector3d>& points_s,
                                   const Rigid3d& start_T_s_w,
                                   const std::vector<Eigen::Vector3d>& whole_scan_s, ScanMatch* match) const {
  const SurfaceMatcherOptions& o = options;
  // Crop: the scan points inside the object's box grown by the margin.
  const Eigen::Vector3d margin = Eigen::Vector3d::Constant(o.prediction_margin_m);
  const Eigen::Vector3d crop_low = geometry.box_min_w() - margin;
  const Eigen::Vector3d crop_high = geometry.box_max_w() + margin;
  const auto crop_at = [&](const Rigid3d& T_w_s, const std::vector<Eigen::Vector3d>& from) {
    std::vector<Eigen::Vector3d> crop;
    for (const Eigen::Vector3d& p : from) {
      if (Finite(p) && InsideBox(T_w_s * p, crop_low, crop_high)) crop.push_back(p);
    }
    return crop;
  };
  auto start = Clock::now();
  const Rigid3d start_T_w_s = start_T_s_w.Inverse();
  std::vector<Eigen::Vector3d> crop_s = crop_at(start_T_w_s, points_s);
  AddTime(match, "crop", SecondsSince(start));
  if (static_cast<int>(crop_s.size()) < o.min_inlier_points) {
    match->message = "object not found: " + std::to_string(crop_s.size()) +
                     " scan points in the object's box around the start pose, expected at least " +
                     std::to_string(o.min_inlier_points) + " (min_inlier_points)";
    return;
  }

  // Every k-th point of the crop, about `count` of them.
  const auto even_subset = [&crop_s](int count) { return EvenSubset(crop_s, count); };

  // Coarse ICP on a few points, a quick look at the acceptance, then the
  // fine ICP on up to icp_max_points.
  start = Clock::now();
  IcpSettings icp;
  icp.first_max_distance_m = o.prediction_margin_m;
  icp.trim_factor = o.icp_trim_factor;
  icp.min_trim_m = o.icp_min_trim_m;
  icp.border_margin_m = o.icp_border_margin_m;
  icp.max_iterations = o.icp_max_iterations;
  icp.tolerance_m = o.icp_tolerance_m;
  icp.tolerance_rad = o.icp_tolerance_rad;
  // The coarse stage trims at no more than 3 x median (2 sigma): from a
  // start some millimetres off, points on unmodelled sides and the table
  // must not pull; the fine stage trims at icp_trim_factor (unbiased).
  IcpSettings coarse_settings = icp;
  coarse_settings.trim_factor = std::min(3.0, o.icp_trim_factor);
  const IcpResult coarse = matching_internal::RefinePointToPlane(geometry, even_subset(o.icp_coarse_points),
                                                                 start_T_w_s, coarse_settings);
  AddTime(match, "icp", SecondsSince(start));
  start = Clock::now();
  const PoseEvidence quick = Evaluate(even_subset(o.icp_coarse_points), coarse.T_w_s, nullptr);
  AddTime(match, "acceptance", SecondsSince(start));
  if (quick.inlier_share < o.min_inlier_share - 0.1) {
    match->T_s_w = coarse.T_w_s.Inverse();
    match->inlier_share = quick.inlier_share;
    match->noise_sigma_m = quick.noise_sigma_m;
    match->message = "pose rejected: " + Number(100.0 * quick.inlier_share) +
                     " % of the scan points inside the object's box or behind its visible faces lie on "
                     "them (coarse look), expected at least " + Number(100.0 * o.min_inlier_share) +
                     " % (min_inlier_share): a wrong or flipped pose, or not the object" +
                     NoiseCause(o, quick.noise_sigma_m);
    return;
  }
  start = Clock::now();
  IcpSettings fine = icp;
  fine.first_max_distance_m = std::max(3.0 * coarse.trim_m, o.InlierDistance());
  fine.max_iterations = std::min(o.icp_max_iterations, 10);
  const IcpResult refined =
      matching_internal::RefinePointToPlane(geometry, even_subset(o.icp_max_points), coarse.T_w_s, fine);
  AddTime(match, "icp", SecondsSince(start));

  // Final stage: point-to-surface on the points of the crop near the
  // surface, with a fixed, sigma-scaled trim: to convergence on an even
  // subset of icp_final_subset_points, then the last iterations on all of
  // them (or icp_final_points).
  start = Clock::now();
  crop_s = crop_at(refined.T_w_s, whole_scan_s);
  AddTime(match, "crop", SecondsSince(start));
  start = Clock::now();
  SurfaceIcpSettings final_settings;
  final_settings.trim_m = o.point_sigma_m > 0.0
                              ? std::max(o.icp_min_trim_m, o.icp_final_trim_sigmas * o.point_sigma_m)
                              : refined.trim_m;
  final_settings.max_iterations = std::min(o.icp_max_iterations, o.icp_final_iterations);
  final_settings.tolerance_m = o.icp_final_tolerance_m;
  final_settings.tolerance_rad = o.icp_final_tolerance_rad;
  final_settings.centre_w = centroid_w;
  final_settings.open_border_margin_m = o.icp_border_margin_m;
  // The pose moves by less than a millimetre from here: points farther than
  // trim + 2 mm from every used face cannot become inliers.
  std::vector<Eigen::Vector3d> near_surface_s = matching_internal::PointsNearSurface(
      geometry, crop_s, refined.T_w_s, final_settings.trim_m + 0.002);
  if (o.icp_final_points > 0 && static_cast<int>(near_surface_s.size()) > o.icp_final_points) {
    near_surface_s = EvenSubset(near_surface_s, o.icp_final_points);
  }
  SurfaceIcpResult final_stage;
  final_stage.T_w_s = refined.T_w_s;
  if (static_cast<int>(near_surface_s.size()) > o.icp_final_subset_points) {
    final_stage = matching_internal::RefinePointToSurface(
        geometry, EvenSubset(near_surface_s, o.icp_final_subset_points), refined.T_w_s, final_settings);
    final_settings.max_iterations = std::min(final_settings.max_iterations, 3);
  }
  const int subset_iterations = final_stage.iterations;
  final_stage = matching_internal::RefinePointToSurface(geometry, near_surface_s, final_stage.T_w_s, final_settings);
  final_stage.iterations += subset_iterations;
  const Rigid3d& T_w_s = final_stage.T_w_s;
  match->T_s_w = T_w_s.Inverse();
  match->icp_iterations = coarse.iterations + refined.iterations + final_stage.iterations;
  match->rotation_sigma_rad = final_stage.rotation_sigma_rad;
  match->translation_sigma_m = final_stage.translation_sigma_m;
  match->edge_points = final_stage.edge_inliers;
  AddTime(match, "final_icp", SecondsSince(start));

  // Distances of all points near the object at the final pose.
  start = Clock::now();
  Neighbourhood near;
  const PoseEvidence evidence = Evaluate(crop_s, T_w_s, &near);
  match->inlier_count = evidence.inliers;
  match->rms_m = evidence.rms_m;
  match->inlier_share = evidence.inlier_share;
  match->noise_sigma_m = evidence.noise_sigma_m;
  const double spread = evidence.normal_spread;
  const int inliers = evidence.inliers;
  const std::vector<Eigen::Vector3d>& near_s = near.points_s;
  const std::vector<Eigen::Vector3d>& near_w = near.points_w;
  const std::vector<NearestFace>& nearest = near.nearest;
  AddTime(match, "acceptance", SecondsSince(start));

  if (inliers < o.min_inlier_points) {
    match->message = "object not found: " + std::to_string(inliers) + " points within " +
                     Number(o.InlierDistance() * 1e3) + " mm of the surface, expected at least " +
                     std::to_string(o.min_inlier_points) + " (min_inlier_points)";
    return;
  }
  if (match->rms_m > o.MaxRms()) {
    match->message = "pose rejected: residual RMS " + Number(match->rms_m * 1e3) + " mm > " +
                     Number(o.MaxRms() * 1e3) + " mm (" + (o.point_sigma_m > 0.0 ? "max_rms_sigmas x point_sigma_m" : "max_rms_m") +
                     "): a wrong pose or not the object" + NoiseCause(o, match->noise_sigma_m);
    return;
  }
  if (match->inlier_share < o.min_inlier_share) {
    match->message = "pose rejected: " + Number(100.0 * match->inlier_share) +
                     " % of the scan points inside the object's box or behind its visible faces lie on them, expected at least " +
                     Number(100.0 * o.min_inlier_share) +
                     " % (min_inlier_share): a wrong or flipped pose, or not the object" +
                     NoiseCause(o, match->noise_sigma_m);
    return;
  }
  if (o.min_normal_spread > 0.0 && spread < o.min_normal_spread) {
    match->message = "pose rejected: the visible faces do not fix the pose (normal spread " +
                     Number(spread) + " < " + Number(o.min_normal_spread) + ", min_normal_spread)";
    return;
  }
  if (!(match->rotation_sigma_rad <= o.max_rotation_sigma_rad) ||
      !(match->translation_sigma_m <= o.max_translation_sigma_m)) {
    match->message = "pose rejected: the scan does not fix the pose (rotation sigma " +
                     Number(match->rotation_sigma_rad * 180.0 / M_PI) + " deg, max " +
                     Number(o.max_rotation_sigma_rad * 180.0 / M_PI) + " deg (max_rotation_sigma_rad); "
                     "translation sigma " + Number(match->translation_sigma_m * 1e3) + " mm, max " +
                     Number(o.max_translation_sigma_m * 1e3) + " mm (max_translation_sigma_m))";
    return;
  }
  match->found = true;

  // Section 6.5.
  start = Clock::now();
  PreprocessSettings preprocess;
  preprocess.max_surface_distance_m = o.max_surface_distance_m;
  preprocess.median_factor = o.median_factor;
  preprocess.target_count = o.target_point_count;
  preprocess.seed = o.random_seed;
  const PreprocessResult kept = matching_internal::PreprocessScan(near_w, nearest, preprocess);
  match->points_near_surface = kept.near_surface;
  match->points_after_median = kept.after_median;
  match->points_s.clear();
  match->face_ids.clear();
  for (size_t k = 0; k < kept.kept.size(); ++k) {
    match->points_s.push_back(near_s[kept.kept[k]]);
    match->face_ids.push_back(geometry.faces()[kept.faces[k]].face_id);
  }
  AddTime(match, "preprocess", SecondsSince(start));
}

ScanMatch SurfaceMatcher::Match(const std::vector<Eigen::Vector3d>& points_s,
                                const std::optional<Rigid3d>& predicted_T_s_w) const {
  const SurfaceMatcherOptions& o = model_->options;
  ScanMatch match;

  // Unit check: the extent of the scan (1st to 99th percentile per axis of
  // an even sample) against the object's diameter.
  auto start = Clock::now();
  size_t finite = 0;
  std::vector<double> axes[3];
  const size_t stride = std::max<size_t>(1, points_s.size() / 20000);
  for (size_t i = 0; i < points_s.size(); i += stride) {
    if (!Finite(points_s[i])) continue;
    ++finite;
    for (int a = 0; a < 3; ++a) axes[a].push_back(points_s[i](a));
  }
  if (static_cast<int>(finite) * static_cast<int>(stride) < o.min_inlier_points) {
    match.message = "object not found: the scan has " + std::to_string(finite * stride) +
                    " valid points, expected at least " + std::to_string(o.min_inlier_points);
    AddTime(&match, "unit_check", SecondsSince(start));
    return match;
  }
  Eigen::Vector3d extent;
  for (int a = 0; a < 3; ++a) {
    std::vector<double>& v = axes[a];
    const size_t low = v.size() / 100, high = v.size() - 1 - v.size() / 100;
    std::nth_element(v.begin(), v.begin() + low, v.end());
    const double lo = v[low];
    std::nth_element(v.begin(), v.begin() + high, v.end());
    extent(a) = v[high] - lo;
  }
  const double diameter = model_->geometry.Diameter();
  const double span = extent.norm();
  AddTime(&match, "unit_check", SecondsSince(start));
  if (span > o.max_extent_factor * diameter) {
    match.message = "the scan spans " + Number(span) + " m, " + Number(span / diameter) +
                    " times the object (" + Number(diameter) + " m), more than max_extent_factor " +
                    Number(o.max_extent_factor) + ": expected metres";
    if (span / 1000.0 <= o.max_extent_factor * diameter) {
      match.message += "; the points look like millimetres (divide by 1000)";
    }
    return match;
  }

  if (predicted_T_s_w) {
    model_->Refine(points_s, *predicted_T_s_w, points_s, &match);
    return match;
  }

  // Global matching.
  match.used_global_matching = true;
  std::string notes;
  double voxel_seconds = 0.0, table_seconds = 0.0, feature_seconds = 0.0;
  std::vector<Eigen::Vector3d> finite_points;
  const std::vector<Eigen::Vector3d>* input = &points_s;
  if (finite < (points_s.size() + stride - 1) / stride) {
    start = Clock::now();
    finite_points.reserve(points_s.size());
    for (const Eigen::Vector3d& p : points_s) {
      if (Finite(p)) finite_points.push_back(p);
    }
    input = &finite_points;
    AddTime(&match, "unit_check", SecondsSince(start));
  }
  const GlobalModel::ScanPtr scan =
      model_->global->PrepareScan(*input, &notes, &voxel_seconds, &table_seconds, &feature_seconds);
  AddTime(&match, "voxel_grid", voxel_seconds);
  AddTime(&match, "table_removal", table_seconds);
  AddTime(&match, "features", feature_seconds);
  if (GlobalModel::ScanSize(*scan) < 3) {
    match.message = "object not found: nothing left of the scan after the table removal" +
                    (notes.empty() ? std::string() : " (" + notes + ")");
    return match;
  }
  std::string first_rejection;
  // Refines each start (a T_w_s) on the scan points in a ball around the
  // object at it. Of the starts of one set (a hypothesis with its turns, or
  // the plane-anchored starts) every one is refined and the accepted pose
  // with the smallest residual RMS wins: the object is nearly symmetric
  // under the turns, and at high noise (2 mm) a flipped pose can pass every
  // acceptance test by itself (RMS 1.17 sigma against 1.0 sigma at the right
  // pose, inlier share 0.965 against 0.98), so the first accepted one
  // need not be the right one (docs/matching.md "Global matching").
  // (The half turns keep the centroid: their ball is cropped once.)
  std::vector<Eigen::Vector3d> ball_s;
  Eigen::Vector3d ball_centre_s = Eigen::Vector3d::Constant(1e300);
  const auto try_starts = [&](const std::vector<Rigid3d>& starts, ScanMatch* accepted) {
    bool any = false;
    for (const Rigid3d& start_T_w_s : starts) {
      auto crop_start = Clock::now();
      const Eigen::Vector3d centre_s = start_T_w_s.Inverse() * model_->centroid_w;
      if ((centre_s - ball_centre_s).norm() > 1e-3) {
        const double radius = model_->radius_m + o.prediction_margin_m;
        ball_s.clear();
        for (const Eigen::Vector3d& p : *input) {
          if ((p - centre_s).squaredNorm() <= radius * radius) ball_s.push_back(p);
        }
        ball_centre_s = centre_s;
      }
      AddTime(&match, "crop", SecondsSince(crop_start));
      ScanMatch attempt_match = match;
      model_->Refine(ball_s, start_T_w_s.Inverse(), *input, &attempt_match);
      match.stage_times = attempt_match.stage_times;
      if (attempt_match.found) {
        if (!any || attempt_match.rms_m < accepted->rms_m) *accepted = std::move(attempt_match);
        any = true;
        continue;
      }
      if (any) continue;
      match.rms_m = attempt_match.rms_m;
      match.inlier_share = attempt_match.inlier_share;
      match.inlier_count = attempt_match.inlier_count;
      // The refined start nearest the object scatters least.
      if (attempt_match.noise_sigma_m > 0.0 &&
          (match.noise_sigma_m == 0.0 || attempt_match.noise_sigma_m < match.noise_sigma_m)) {
        match.noise_sigma_m = attempt_match.noise_sigma_m;
      }
      if (first_rejection.empty()) first_rejection = attempt_match.message;
    }
    if (any) {
      accepted->message = notes;
      accepted->stage_times = match.stage_times;
    }
    return any;
  };
  for (int attempt = 0; attempt < o.global_attempts; ++attempt) {
    if (attempt == 1 && o.plane_anchored_starts > 0) {
      // Second source of hypotheses (plane_anchored_starts.h).
      start = Clock::now();
      matching_internal::PlaneAnchorSettings anchor;
      anchor.plane_distance_m = o.table_distance_m;
      anchor.inlier_distance_m = std::max(o.InlierDistance(), o.global_voxel_m);
      anchor.starts = o.plane_anchored_starts;
      anchor.seed = o.random_seed;
      const std::vector<Rigid3d> anchored = matching_internal::PlaneAnchoredStarts(
          model_->geometry, GlobalModel::ScanPoints(*scan), anchor);
      AddTime(&match, "plane_anchored", SecondsSince(start));
      ScanMatch accepted;
      if (try_starts(anchored, &accepted)) return accepted;
    }
    start = Clock::now();
    Rigid3d T_w_s;
    double fitness = 0.0;
    const bool aligned = model_->global->Align(*scan, o.random_seed + 7919u * attempt, &T_w_s, &fitness);
    AddTime(&match, "global_match", SecondsSince(start));
    if (!aligned) {
      if (first_rejection.empty()) {
        first_rejection = "object not found: the global matching found no pose (" +
                          std::to_string(GlobalModel::ScanSize(*scan)) + " scan voxels" +
                          (notes.empty() ? std::string() : ", " + notes) + ")";
      }
      continue;
    }
    std::vector<Rigid3d> starts = {T_w_s};
    for (const Rigid3d& turn : model_->half_turns_w) starts.push_back(turn * T_w_s);
    ScanMatch accepted;
    if (try_starts(starts, &accepted)) return accepted;
  }
  match.message = first_rejection + " (" + std::to_string(o.global_attempts) + " global attempt(s))";
  return match;
}

}  // namespace robocal
