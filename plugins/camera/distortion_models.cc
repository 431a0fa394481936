#include "distortion_models.h"

#include "camera_model.h"
#include "division_distortion.h"
#include "polynomial_distortion.h"
#include "robocal/status.h"

namespace robocal::camera {
namespace {

// One entry: the parameter list must have the layout's size.
template <typename Distortion>
DistortionModel Entry(const std::string& name, std::vector<ParameterInfo> parameters) {
  ROBOCAL_CHECK(static_cast<int>(parameters.size()) ==
                    IntrinsicsLayout<Distortion>::kNumParameters,
                "camera: the parameter list of \"" << name << "\" does not match its layout");
  return {name, std::move(parameters), &ProjectToPixel<Distortion>, &RayFromPixel<Distortion>};
}

}  // namespace

const std::vector<DistortionModel>& DistortionModels() {
  static const std::vector<DistortionModel> kModels = {
      Entry<DivisionDistortion>("division",
                                {{"c", "m", false},
                                 {"kappa", "m^-2", false},
                                 {"sx", "m/px", false},
                                 {"sy", "m/px", true},
                                 {"cx", "px", false},
                                 {"cy", "px", false}}),
      Entry<PolynomialDistortion>("polynomial",
                                  {{"c", "m", false},
                                   {"K1", "m^-2", false},
                                   {"K2", "m^-4", false},
                                   {"K3", "m^-6", false},
                                   {"P1", "m^-1", false},
                                   {"P2", "m^-1", false},
                                   {"sx", "m/px", false},
                                   {"sy", "m/px", true},
                                   {"cx", "px", false},
                                   {"cy", "px", false}}),
  };
  return kModels;
}

const DistortionModel* FindDistortionModel(const std::string& name) {
  for (const DistortionModel& model : DistortionModels()) {
    if (model.name == name) return &model;
  }
  return nullptr;
}

std::vector<std::string> DistortionModelNames() {
  std::vector<std::string> names;
  for (const DistortionModel& model : DistortionModels()) names.push_back(model.name);
  return names;
}

}  // namespace robocal::camera
