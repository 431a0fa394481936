// The camera plugin's part of the dataset's "sensor" object
// (docs/camera-models.md, docs/dataset-format.md), e.g.
//
//   {"plugin": "camera", "distortion": "division", "image_size_px": [1280, 1024], ...}
//
// The start values ("start": {"c": 0.008, ...}) are read by the host; the
// plugin only checks that each names one of its parameters. Other keys are
// left to the host.
#pragma once

#include <string>

#include "camera_parameters.h"
#include "robocal/status.h"

namespace robocal::camera {

struct CameraConfig {
  DistortionKind distortion = DistortionKind::kDivision;
  int image_width = 0;   // px
  int image_height = 0;  // px
};

// Parses and validates the "sensor" JSON text ("distortion" and
// "image_size_px" required, "plugin" if present must be "camera"). Errors
// name the field, e.g.
// `sensor.distortion: expected one of "division", "polynomial", got "brown"`.
StatusOr<CameraConfig> ParseCameraConfig(const std::string& sensor_json);

}  // namespace robocal::camera
