// What every importer of a hand-eye data set writes the same way
// (industrial_calibration_import.h, poses_csv_import.h): the dataset's paths
// relative to its folder, a flange pose in robocal's convention and the
// camera's start values from a pinhole guess.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "robocal/rigid3.h"

namespace robocal::interop_import {

// `path` relative to `folder` (both made absolute), for portable datasets;
// the absolute path when there is no relative one.
std::string RelativeTo(const std::string& path, const std::string& folder);

// Where a file named in `from_file` (relative to its folder) is.
std::string Resolve(const std::string& from_file, const std::string& name);

// A capture's flange_pose, T_b_t: {"tx", "ty", "tz"} in m and
// {"alpha_deg", "beta_deg", "gamma_deg"}, R = Rx(alpha) Ry(beta) Rz(gamma)
// (paper eq. 1; docs/dataset-format.md).
nlohmann::json FlangePoseJson(const Rigid3d& T_b_t);

// "(x, y, z) m, (alpha, beta, gamma) deg" of a pose, for descriptions.
std::string PoseText(const Rigid3d& pose);

// The camera's start values in HALCON units (conventions.md) from a pinhole
// guess fx, fy, cx, cy [px] with an assumed pixel pitch p (SI): sy = p,
// c = fy p, sx = c / fx; the distortion starts at the camera's own
// zero-effect values (SensorModel::StartValues).
nlohmann::ordered_json CameraStartJson(double fx, double fy, double cx, double cy,
                                       double pixel_pitch);

}  // namespace robocal::interop_import
