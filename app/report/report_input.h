// What the report shows, gathered from a result.json (written by
// `robocal calibrate`, docs/adjustment.md) and, when it can be found, the
// dataset it was computed from (docs/report.md).
//
// result.json is read defensively: every field is optional and what is
// missing is listed in `notes` instead of failing. Read:
//   parameters [{name, value, std, unit, estimated, T}], sigma0, redundancy,
//   iterations, converged, rms_px, num_observations,
//   residuals [{capture, station, point_id|id, dx_px, dy_px, [x_px, y_px]}],
//   dataset (path, relative to result.json), estimated_names + correlation,
//   notes, rejected_points, rejected_captures, state (robot and offsets, for
//   the forward kinematics), and for a dataset-free report
//   captures [{station, T_b_t | T_b_s: 4x4 row-major}], image_width_px, image_height_px.
// Scene geometry: T_b_w,l from world_base[l].*, T_s_t from hand_eye.*, per
// capture T_b_s = T_b_t * T_s_t^-1 with T_b_t from the joints and the
// estimated offsets (ForwardKinematics) or from the flange pose.
// evaluation.json (`robocal evaluate`, beside result.json or named) gives the
// nominal vs calibrated E_RMS, E_T, E_R.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "robocal/rigid3.h"
#include "robocal/status.h"
#include "robocal/system_state.h"

namespace robocal::report {

struct ParameterRow {
  std::string name;
  double value = 0.0;
  std::optional<double> std;
  std::string unit;
  bool estimated = false;
  std::optional<double> T;  // Gruen's test statistic
  std::optional<bool> significant;         // T > F(0.99; 1, r)
  std::optional<bool> highly_significant;  // T > F(0.999; 1, r)
};

// An observation or a whole capture that the gross-error test removed.
struct RejectedRow {
  int capture = 0;
  std::string label;
  std::optional<int> point_id;  // none: the whole capture
  std::optional<double> T;
  std::optional<double> critical;
  std::string reason;
};

// Mean errors of one model over the evaluation poses (paper Section 7.1).
struct EvaluationRow {
  std::string model;  // "nominal" | "calibrated"
  double E_RMS = 0.0;  // in E_RMS_unit: px (cameras) or mm (3D sensors, eq. 42)
  double E_T_m = 0.0;
  double E_R_rad = 0.0;
  int poses = 0;
  std::string E_RMS_unit = "px";
};

struct ResidualRow {
  int capture = 0;
  int station = 0;
  int point_id = 0;
  Eigen::Vector2d v_px = Eigen::Vector2d::Zero();  // f(x^) - l
  std::optional<Eigen::Vector2d> p_px;             // observed position, when known
};

struct StationScene {
  Rigid3d T_b_w;
  // Plate outline in w: [x0, x1] x [y0, y1] at z = 0, when known.
  std::optional<Eigen::Vector4d> plate_extent_w;
  std::vector<Eigen::Vector3d> control_points_w;
};

struct CaptureScene {
  int index = -1;  // capture index in dataset order (as in the residuals), -1 unknown
  int station = 0;
  Rigid3d T_b_s;
  std::optional<std::vector<double>> joints;  // SI readings, when known
};

struct CameraShape {
  int width_px = 0;
  int height_px = 0;
  // Half-angles of the field of view (rad), from c, sx, sy and the image size.
  std::optional<double> half_fov_x;
  std::optional<double> half_fov_y;
};

// A point of a scan in the object frame and its signed point-to-plane
// residual under the calibrated model (scan_scene.h).
struct ScanResidualPoint {
  int capture = 0;  // index in dataset order
  int station = 0;
  int face = 0;
  Eigen::Vector3d p_w = Eigen::Vector3d::Zero();
  double distance_m = 0.0;  // n_w . p_w - offset of the nearest used face (eq. 28), signed
};

// 3D sensors (a dataset of point clouds): the CAD object, one scan in the
// cell and every scan's residuals (scan_scene.h).
struct ScanScene {
  std::string target;  // plugin name, e.g. "cad_frustum"
  std::vector<Eigen::Vector3d> vertices_w;
  std::vector<Eigen::Vector3i> triangles;
  std::vector<bool> triangle_used;  // on a face the point-to-plane conditions use
  int drawn_capture = -1;           // index into ReportInput::captures, -1: none read
  std::vector<Eigen::Vector3d> drawn_scan_b;  // its points in b (subsampled)
  std::vector<ScanResidualPoint> residual_points;  // all scans, subsampled
  int scans_read = 0;
  int cloud_points = 0;  // points read over all scans
  double max_distance_m = 0.01;  // points farther from every used face are not residuals
  // Frustum of the sensor, from the extent of the drawn scan in s.
  double half_fov_x = 0.0, half_fov_y = 0.0, depth_m = 0.0;
};

// A figure a sensor kind with files of its own computed for the report
// (SensorKindEntry::report, robocal/sensor_kind_registry.h).
struct KindFigure {
  std::string file, title, caption;
  std::string content;  // the file's bytes
};

struct ReportInput {
  std::string result_file;
  std::vector<ParameterRow> parameters;
  std::optional<double> sigma0;
  std::optional<int> redundancy;
  std::optional<int> iterations;
  std::optional<bool> converged;
  std::optional<double> rms_px;
  std::optional<int> num_observations;
  // 3D sensors (Gauss-Helmert): sigma0 is in sigma0_unit ("m"), and the RMS
  // of the point-to-plane distances d at x^.
  std::string sigma0_unit;
  std::optional<double> rms_distance_m;
  std::vector<ResidualRow> residuals;
  std::vector<std::string> result_notes;  // the calibration's own notes and warnings
  std::vector<RejectedRow> rejected;
  std::optional<double> F_threshold_01;   // F(0.99; 1, r)
  std::optional<double> F_threshold_001;  // F(0.999; 1, r)

  // Correlation of the estimated parameters, in the order of estimated_names.
  std::vector<std::string> estimated_names;
  Eigen::MatrixXd correlation;

  // The estimated system (robot, offsets, poses), when result.json has "state".
  std::optional<SystemState> state;

  std::string evaluation_file;  // "" when there is none
  std::vector<EvaluationRow> evaluation;

  std::optional<Rigid3d> T_s_t;
  std::vector<StationScene> stations;
  std::vector<CaptureScene> captures;
  CameraShape camera;
  std::optional<ScanScene> scans;  // 3D sensors only
  // A dataset of a registered sensor kind (sensor_kind_registry.h): its
  // name and its figures, shown instead of the image residual figures.
  std::string sensor_kind;
  std::vector<KindFigure> kind_figures;

  std::vector<std::string> notes;  // what could not be shown, and why
};

// Reads result.json (an error only when the file is unreadable or not a JSON
// object) and, if `dataset_file` is given or result.json names one, the
// dataset; a dataset that fails to load becomes a note. `evaluation_file`
// defaults to evaluation.json beside result.json when that exists and
// `look_beside_result` (a fresh calibration passes false: an evaluation.json
// there belongs to an older result); a named one that cannot be read is an
// error.
StatusOr<ReportInput> LoadReportInput(const std::string& result_file,
                                      const std::string& dataset_file = "",
                                      const std::string& evaluation_file = "",
                                      bool look_beside_result = true);

}  // namespace robocal::report
