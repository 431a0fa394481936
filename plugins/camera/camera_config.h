// The camera plugin's part of the dataset's "sensor" object
// (docs/camera-models.md, docs/dataset-format.md), e.g.
//
//   {"plugin": "camera", "distortion": "division", "image_size_px": [1280, 1024], ...}
//
// Keys this plugin does not use (start values, notes) are left to the host.
#pragma once

#include <string>

#include "robocal/status.h"

namespace robocal::camera {

enum class DistortionKind { kDivision, kPolynomial };

// "division" | "polynomial"
const char* DistortionName(DistortionKind kind);

struct CameraConfig {
  DistortionKind distortion = DistortionKind::kDivision;
  int image_width = 0;   // px
  int image_height = 0;  // px
};

// Parses and validates the "sensor" JSON text. Errors name the field, e.g.
// `sensor.distortion: expected one of "division", "polynomial", got "brown"`.
StatusOr<CameraConfig> ParseCameraConfig(const std::string& sensor_json);

}  // namespace robocal::camera
