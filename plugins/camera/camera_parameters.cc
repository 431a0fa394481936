#include "camera_parameters.h"

#include "camera_model.h"
#include "division_distortion.h"
#include "polynomial_distortion.h"

namespace robocal::camera {

const char* DistortionName(DistortionKind kind) {
  return kind == DistortionKind::kDivision ? "division" : "polynomial";
}

const std::vector<ParameterInfo>& CameraParameters(DistortionKind kind) {
  static const std::vector<ParameterInfo> kDivision = {
      {"c", "m", false},     {"kappa", "m^-2", false}, {"sx", "m/px", false},
      {"sy", "m/px", true},  {"cx", "px", false},      {"cy", "px", false}};
  static const std::vector<ParameterInfo> kPolynomial = {
      {"c", "m", false},     {"K1", "m^-2", false}, {"K2", "m^-4", false},
      {"K3", "m^-6", false}, {"P1", "m^-1", false}, {"P2", "m^-1", false},
      {"sx", "m/px", false}, {"sy", "m/px", true},  {"cx", "px", false},
      {"cy", "px", false}};
  return kind == DistortionKind::kDivision ? kDivision : kPolynomial;
}

// The lists above and the layouts of camera_model.h must agree.
static_assert(IntrinsicsLayout<DivisionDistortion>::kNumParameters == 6);
static_assert(IntrinsicsLayout<PolynomialDistortion>::kNumParameters == 10);

}  // namespace robocal::camera
