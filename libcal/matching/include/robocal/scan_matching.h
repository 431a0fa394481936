// Surface-based matching of a 3D scan with a surface target, and the
// preprocessing of the scan for the Gauss-Helmert adjustment (paper
// Section 6.5; docs/matching.md).
//
// Frames (docs/conventions.md): the scan is in the sensor frame s, metres;
// the target's faces are in the world (object) frame w. The result T_s_w maps
// object points into the scan: p_s = T_s_w * p_w.
//
//   SurfaceMatcher matcher(target, options);     // once per target
//   ScanMatch m = matcher.Match(points_s);         // first scans: global
//   ScanMatch m = matcher.Match(points_s, T_s_w);  // with a prediction
//
// Without a prediction: voxel subsampling, removal of the dominant plane
// (the table) when it is larger than the whole object could be, FPFH
// descriptors and pcl::SampleConsensusPrerejective against the model,
// then the same refinement as with a prediction. With a prediction: crop to
// the object's box around the prediction, trimmed point-to-plane ICP on the
// used faces (Gauss-Newton on the 6 pose parameters), acceptance tests, and
// the Section 6.5 filters. A scan without the object is a normal outcome:
// found = false and a message, never an exception.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "robocal/rigid3.h"
#include "robocal/target_model.h"

namespace robocal {

struct SurfaceMatcherOptions {
  // --- model preparation --------------------------------------------------
  // Spacing of the dense samples of the used faces (for descriptors and the
  // coverage of the faces).
  double model_sample_spacing_m = 0.001;

  // --- global matching (no prediction) ------------------------------------
  // Voxel size of the subsampled scan and model for the descriptors; a scan
  // voxel with fewer points than global_min_points_per_voxel is dropped
  // (isolated outliers, flying pixels).
  double global_voxel_m = 0.004;
  int global_min_points_per_voxel = 3;
  // Radii of the normal estimation and of the FPFH descriptor.
  double normal_radius_m = 0.010;
  double feature_radius_m = 0.020;
  // Dominant-plane (table) removal: RANSAC inlier distance; the plane is
  // removed only when its area exceeds table_min_area_factor times the area
  // of all used faces (so a large face of the object is never removed).
  double table_distance_m = 0.003;
  double table_min_area_factor = 1.5;
  // pcl::SampleConsensusPrerejective.
  int global_iterations = 5000;
  int global_correspondence_randomness = 3;
  double global_similarity_threshold = 0.9;
  double global_inlier_fraction = 0.15;
  // Hypotheses tried (with different random seeds) until one is accepted;
  // each is refined as found, turned by half a turn about each principal
  // axis of the used faces and by a quarter turn both ways about the axis
  // of least spread.
  int global_attempts = 3;
  unsigned random_seed = 1;
  // After the first FPFH hypothesis fails: this many start poses anchored on
  // the largest plane of the scan (the object's largest used face), scored
  // by a visibility-aware count and refined like the hypotheses (0: off).
  int plane_anchored_starts = 4;

  // --- refinement: trimmed point-to-plane ICP -----------------------------
  // How far the prediction may be off: the scan is cropped to the object's
  // box grown by this margin, and the first iteration uses it as the
  // inlier distance.
  double prediction_margin_m = 0.02;
  // Scan points the ICP iterates with (even subsets of the crop): a coarse
  // stage on icp_coarse_points, a quick look at the inlier share (a pose
  // more than 0.1 below min_inlier_share is rejected there), then up to 10
  // iterations on icp_max_points.
  int icp_coarse_points = 1500;
  int icp_max_points = 20000;
  int icp_max_iterations = 40;
  // Trimming: after the first iteration a point is an inlier when its
  // distance to the surface is below max(icp_min_trim_m,
  // icp_trim_factor * median distance).
  double icp_trim_factor = 6.0;
  double icp_min_trim_m = 0.001;
  // Points that project into a face closer than this to its border are not
  // used (points on unmodelled sides below an edge project just inside it);
  // in the final stage only the open border counts.
  double icp_border_margin_m = 0.0015;
  // Converged when the update is below these.
  double icp_tolerance_m = 1e-7;
  double icp_tolerance_rad = 1e-7;
  // Final stage: point-to-surface ICP (closest point on the used faces'
  // polygons, so points past a face's edge pull the pose back) on the points
  // of the crop near the surface (an even subset of icp_final_points of them;
  // 0: all): at most icp_final_iterations on an even subset of
  // icp_final_subset_points, then at most 3 on all, each converged when the
  // update is below icp_final_tolerance_m and _rad; inliers within
  // icp_final_trim_sigmas * point_sigma_m (at least icp_min_trim_m; the fine
  // stage's trim when point_sigma_m is 0).
  int icp_final_points = 0;
  int icp_final_subset_points = 40000;
  int icp_final_iterations = 10;
  double icp_final_trim_sigmas = 4.0;
  double icp_final_tolerance_m = 1e-6;
  double icp_final_tolerance_rad = 1e-5;

  // --- acceptance -----------------------------------------------------------
  // The sensor's stated per-point precision sigma (m; the pipeline takes it
  // from PointSensor::PointCovariance). When > 0 the acceptance scales with
  // it (docs/matching.md "Acceptance"):
  //   inlier distance = max(min_inlier_distance_m, inlier_sigmas  * sigma)
  //   RMS threshold   = max(min_rms_threshold_m,   max_rms_sigmas * sigma)
  // When 0 (not stated) the fixed inlier_distance_m and max_rms_m are used.
  double point_sigma_m = 0.0;
  double inlier_sigmas = 3.0;
  double max_rms_sigmas = 1.5;
  double min_inlier_distance_m = 0.001;
  double min_rms_threshold_m = 0.0005;
  // RMS of the inliers' point-to-surface distances (fixed threshold).
  double max_rms_m = 0.002;
  // Inlier share: of the scan points inside the object's box (shrunk by
  // box_shrink_m) or behind it (a used face facing the sensor lies in front
  // of them by more than inlier_distance_m, or they lie on the back of a
  // face), the share that lies on a face facing the sensor, within
  // inlier_distance_m. At a wrong or flipped pose the sensor sees through
  // the object, or points lie inside the object's box off its surface.
  double min_inlier_share = 0.95;
  double inlier_distance_m = 0.003;
  double box_shrink_m = 0.003;
  // At least this many points on the surface, and their normals spread
  // enough to fix the pose: the smallest eigenvalue of mean(n n^T) over the
  // inliers (0 for a single plane, 1/3 for isotropic normals).
  int min_inlier_points = 100;
  double min_normal_spread = 0.0;
  // The pose must be fixed by the scan: from the final stage's information
  // H = sum J J^T, C = rms^2 H^-1; the largest standard deviation of the
  // rotation (about the used faces' centroid) and of the translation must not
  // exceed these (a direction the faces and their edges leave free gives an
  // infinite one).
  double max_rotation_sigma_rad = 8.7266463e-3;  // 0.5 deg
  double max_translation_sigma_m = 0.001;
  // Unit check: a scan wider than this many object diameters is refused as
  // being in another unit (or not a scan of this object).
  double max_extent_factor = 100.0;

  // --- preprocessing after the match (Section 6.5) ------------------------
  // Drop points farther than this from the surface ...
  double max_surface_distance_m = 0.010;
  // ... then those beyond median_factor times the median distance ...
  double median_factor = 2.0;
  // ... then subsample to about this many points, spread over the used faces
  // (0 keeps all).
  int target_point_count = 500;

  // The thresholds in force: from point_sigma_m when stated, else the
  // fixed inlier_distance_m and max_rms_m.
  double InlierDistance() const;
  double MaxRms() const;

  bool IsValid(std::string* error) const;
};

// Wall-clock seconds of one stage of a match ("crop", "icp", ...).
struct StageTime {
  std::string stage;
  double seconds = 0.0;
};

struct ScanMatch {
  bool found = false;
  // Why nothing was found, or notes (e.g. "table plane removed").
  std::string message;
  // The object's pose in the scan, p_s = T_s_w * p_w (valid when found).
  Rigid3d T_s_w;
  // Acceptance figures of the final pose (also filled when rejected, where
  // they could be computed).
  double rms_m = 0.0;
  double inlier_share = 0.0;
  int inlier_count = 0;
  int icp_iterations = 0;
  // How well the scan fixes the pose (the final stage's covariance): the
  // largest standard deviation of the rotation (rad) and of the translation
  // (m), and how many points past a face's edge took part.
  double rotation_sigma_rad = 0.0;
  double translation_sigma_m = 0.0;
  int edge_points = 0;
  // The noise measured at the pose (also when rejected; for a global search
  // that accepted nothing, the smallest of its refined starts): the robust
  // scatter of the scan points about the faces they project into,
  //   noise_sigma_m = WindowedRobustScale({d_k})      (robust_scale.h, 5 s window)
  // d_k the distance of point k to its nearest used face facing the sensor,
  // points inside the face polygon by icp_border_margin_m and within
  // prediction_margin_m. At the right pose the sensor's noise along the face
  // normals, whatever point_sigma_m says (the pipeline compares the two,
  // docs/matching.md "Noise from the data"); 0 when not measured.
  double noise_sigma_m = 0.0;
  // True when the global method (no prediction) found the start pose.
  bool used_global_matching = false;
  // The preprocessed points (sensor frame) and the index, into
  // SurfaceTarget::Faces(), of the face each belongs to.
  std::vector<Eigen::Vector3d> points_s;
  std::vector<int> face_ids;
  // Point counts after each Section 6.5 step.
  int points_near_surface = 0;   // within max_surface_distance_m
  int points_after_median = 0;   // within median_factor * median
  std::vector<StageTime> stage_times;
  double TotalSeconds() const;
};

class SurfaceMatcher {
 public:
  // Prepares the model once: dense samples of the used faces, the
  // subsampled model with its FPFH descriptors. `target` must outlive the
  // matcher. Throws std::invalid_argument when the options are invalid or
  // the target has no used face.
  SurfaceMatcher(const SurfaceTarget& target, const SurfaceMatcherOptions& options = {});
  ~SurfaceMatcher();
  SurfaceMatcher(const SurfaceMatcher&) = delete;
  SurfaceMatcher& operator=(const SurfaceMatcher&) = delete;

  // Finds the object in `points_s` (sensor frame, metres; non-finite points
  // are skipped). With a prediction the global method is not run.
  ScanMatch Match(const std::vector<Eigen::Vector3d>& points_s,
                  const std::optional<Rigid3d>& predicted_T_s_w = std::nullopt) const;

  const SurfaceMatcherOptions& options() const;
  // Diameter of the used faces' bounding box (m), the size the unit check
  // compares the scan with.
  double ObjectDiameter() const;

 private:
  struct Model;
  std::unique_ptr<Model> model_;
};

}  // namespace robocal
