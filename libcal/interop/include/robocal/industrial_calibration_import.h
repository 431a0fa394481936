// Import of a ROS-Industrial `industrial_calibration` extrinsic hand-eye data
// set (docs/interop.md "Import: industrial_calibration") into a hand-eye-only
// robocal dataset (docs/dataset-format.md) and the halcon_circles definition
// of its modified circle grid (docs/targets.md, layout rect_grid_origin_dot).
//
// The observation file (CAL_DATA.yaml) lists image/pose pairs,
//   data: [{pose: poses/0.yaml, image: images/0.png}, ...]
// (or, in the older layout, the bare list), paths relative to the file. A
// pose file holds the flange in the base frame, T_b_t, as
//   x, y, z [m], qx, qy, qz, qw   (p_b = R(q) p_t + (x, y, z)).
// The configuration (intrinsics fx, fy, cx, cy [px]; the pose guesses
// camera_mount_to_camera_guess = T_t_s and target_mount_to_target_guess =
// T_b_w; target_finder; static_camera; homography_threshold) is read from
// CAL_DATA.yaml itself and then from the extra configuration files, first
// occurrence wins. target_finder is a map or the name of a YAML file holding
// it (either as `target_finder:` or at its top level).
//
// Camera start values in HALCON units (conventions.md) from the pinhole guess
// with an assumed pixel pitch p (SI): sy = p, c = fy p, sx = c / fx, cx, cy as
// given, distortion 0. The pose guesses are checked and recorded in the
// dataset description only: robocal initialises hand-eye and world-base from
// the images (initialization.h), which needs no guess.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "robocal/rigid3.h"
#include "robocal/status.h"

namespace robocal {

struct IndustrialCalibrationImportOptions {
  // More YAML files with configuration sections (e.g. camera_intr.yaml,
  // target_finder.yaml, pose_initial_guesses.yaml), after CAL_DATA.yaml.
  std::vector<std::string> config_files;
  std::string distortion = "division";  // a distortion model of the camera plugin (checked by the caller)
  double pixel_pitch = 5.0e-6;          // m, the assumed sy (c and sx scale with it)
  // Mark sizes of the printed grid; industrial_calibration does not record
  // them. Default: mark diameter = spacing / 2, origin dot = spacing (the
  // published sheet, realdata/ros-industrial-circle-grid).
  std::optional<double> mark_diameter;        // m
  std::optional<double> origin_dot_diameter;  // m
  // Where the two outputs will be written (absolute or relative to the
  // working folder); paths inside the dataset are made relative to the
  // folder of dataset_path.
  std::string dataset_path;
  std::string target_path;
};

struct IndustrialCalibrationImport {
  std::string dataset_json;  // the robocal dataset (format robocal-dataset, version 1)
  std::string target_json;   // the halcon_circles definition of the grid
  std::vector<std::string> input_files;  // every file read, for CheckOutputPath
  int observations = 0;
  int rows = 0;
  int cols = 0;
  double spacing = 0.0;  // m
  int image_width = 0;
  int image_height = 0;
  std::optional<Rigid3d> T_t_s_guess;  // camera_mount_to_camera_guess
  std::optional<Rigid3d> T_b_w_guess;  // target_mount_to_target_guess
  std::vector<std::string> ignored;    // fields read but without a robocal counterpart
};

// Reads CAL_DATA.yaml, the pose files, the configuration and the first image
// (for its size). Every error is one line naming the file, the field and what
// was expected, e.g.
//   "poses/3.yaml: qw: expected a number, got the string "one""
//   "cal_data.yaml: data[2].pose: expected an existing pose file, got
//    "poses/2.yaml" (/abs/poses/2.yaml: No such file or directory)".
// Nothing is written.
StatusOr<IndustrialCalibrationImport> ImportIndustrialCalibration(
    const std::string& cal_data_path, const IndustrialCalibrationImportOptions& options);

// The target finder types read as the modified circle grid (with or without
// a namespace prefix such as "industrial_calibration::").
bool IsModifiedCircleGridFinderType(const std::string& type);

}  // namespace robocal
