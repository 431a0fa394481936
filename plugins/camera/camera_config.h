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

#include "distortion_models.h"
#include "robocal/status.h"

namespace robocal::camera {

struct CameraConfig {
  const DistortionModel* distortion = nullptr;  // an entry of DistortionModels()
  int image_width = 0;   // px
  int image_height = 0;  // px
};

// Parses and validates the "sensor" JSON text ("distortion" and
// "image_size_px" required, "plugin" if present must be "camera"). Errors
// name the field, e.g.
// `sensor.distortion: expected one of "division", "polynomial", got "brown"`
// (the names of DistortionModels()).
StatusOr<CameraConfig> ParseCameraConfig(const std::string& sensor_json);

}  // namespace robocal::camera
