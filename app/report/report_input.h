// What the report shows, gathered from a result.json (written by
// `robocal calibrate`, docs/adjustment.md) and, when it can be found, the
// dataset it was computed from (docs/report.md).
//
// result.json is read defensively: every field is optional and what is
// missing is listed in `notes` instead of failing. Read:
//   parameters [{name, value, std, unit, estimated, T}], sigma0, redundancy,
//   iterations, converged, rms_px, num_observations,
//   residuals [{capture, station, point_id|id, dx_px, dy_px, [x_px, y_px]}],
//   dataset (path, relative to result.json), and for a dataset-free report
//   captures [{station, T_b_t | T_b_s: 4x4 row-major}], image_width_px, image_height_px.
// Scene geometry: T_b_w,l from world_base[l].*, T_s_t from hand_eye.*, per
// capture T_b_s = T_b_t * T_s_t^-1 with T_b_t from the joints and the
// estimated offsets (ForwardKinematics) or from the flange pose.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "robocal/rigid3.h"
#include "robocal/status.h"

namespace robocal::report {

struct ParameterRow {
  std::string name;
  double value = 0.0;
  std::optional<double> std;
  std::string unit;
  bool estimated = false;
  std::optional<double> T;  // Gruen's test statistic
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
  int station = 0;
  Rigid3d T_b_s;
};

struct CameraShape {
  int width_px = 0;
  int height_px = 0;
  // Half-angles of the field of view (rad), from c, sx, sy and the image size.
  std::optional<double> half_fov_x;
  std::optional<double> half_fov_y;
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
  std::vector<ResidualRow> residuals;

  std::optional<Rigid3d> T_s_t;
  std::vector<StationScene> stations;
  std::vector<CaptureScene> captures;
  CameraShape camera;

  std::vector<std::string> notes;  // what could not be shown, and why
};

// Reads result.json (an error only when the file is unreadable or not a JSON
// object) and, if `dataset_file` is given or result.json names one, the
// dataset; a dataset that fails to load becomes a note.
StatusOr<ReportInput> LoadReportInput(const std::string& result_file,
                                      const std::string& dataset_file = "");

}  // namespace robocal::report
