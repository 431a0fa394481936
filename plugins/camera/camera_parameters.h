// The camera's distortion models and their interior-orientation parameters
// (docs/camera-models.md).
#pragma once

#include <vector>

#include "robocal/sensor_model.h"

namespace robocal::camera {

enum class DistortionKind { kDivision, kPolynomial };

// "division" | "polynomial"
const char* DistortionName(DistortionKind kind);

// Interior orientation parameters of a distortion model, in order:
//   division:   c, kappa, sx, sy, cx, cy
//   polynomial: c, K1, K2, K3, P1, P2, sx, sy, cx, cy
// Units m, m^-2, m^-4, m^-6, m^-1, m/px, px. sy is fixed by default: c, sx
// and sy are not jointly determinable, only c/sx and c/sy are. The order is
// the layout of camera_model.h: [c, distortion..., sx, sy, cx, cy].
const std::vector<ParameterInfo>& CameraParameters(DistortionKind kind);

}  // namespace robocal::camera
