// Import of flange poses from a CSV file, as robot programs, ROS bags and
// other hand-eye tools export them, with the images beside it, into a
// hand-eye-only robocal dataset (docs/interop.md "Import: poses-csv").
//
//   # translation: mm                (m | mm; required)
//   # pose: flange_in_base           (flange_in_base: the six numbers are T_b_t,
//   #                                 p_b = R p_t + t; base_in_flange: T_t_b; required)
//   # angles: deg                    (rad | deg; required with rx, ry, rz)
//   image,x,y,z,qw,qx,qy,qz
//   images/0.png,412.5,-120.0,330.2,0.0131,0.7071,0.7068,0.0120
//
// Lines before the column header that start with '#' hold "key: value"
// settings (other comment lines are ignored); the header names the columns
// in any order: image, x, y, z, and either a unit quaternion qw, qx, qy, qz
// (either sign; its norm must be 1 within 1e-3: another order or a scaled
// quaternion is refused, not normalised silently) or a rotation vector rx,
// ry, rz (axis times angle). Other columns are listed and ignored. Image
// paths are relative to the CSV's folder. Every error is one line naming the
// file, its line and the column, e.g.
//   "poses.csv:7: qw: expected a number, got "n/a""
//   "poses.csv:9: qw, qx, qy, qz: expected a unit quaternion, got norm 2.00012".
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "robocal/status.h"

namespace robocal {

struct PosesCsvImportOptions {
  std::string target_plugin;      // e.g. "opencv_boards", "halcon_circles"
  std::string target_definition;  // its definition file
  std::string distortion = "division";  // a distortion model of the camera plugin (checked by the caller)
  double pixel_pitch = 5.0e-6;          // m, the assumed sy (c and sx scale with it)
  // The focal length guess; default: the image width (a 53 deg field of
  // view), which the adjustment refines.
  std::optional<double> focal_px;
  // Where the dataset will be written: its paths are made relative to its folder.
  std::string dataset_path;
};

struct PosesCsvImport {
  std::string dataset_json;              // format robocal-dataset, version 1
  std::vector<std::string> input_files;  // the CSV, the images, the target definition
  int observations = 0;
  int image_width = 0;
  int image_height = 0;
  double focal_px = 0.0;
  std::string rotation;                  // "quaternion" or "rotation vector"
  std::vector<std::string> ignored_columns;
};

// Reads the CSV and the first image (for its size). Nothing is written.
StatusOr<PosesCsvImport> ImportPosesCsv(const std::string& csv_path,
                                        const PosesCsvImportOptions& options);

}  // namespace robocal
