// The camera's distortion models, in one table (docs/camera-models.md): each
// entry is a model's name in the dataset ("sensor.distortion"), its interior
// orientation parameters and its projection and unprojection. Everything in
// the plugin that depends on the model (config validation, parameter lists,
// Project, Unproject) looks the model up here; a new model is one entry.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "robocal/sensor_model.h"

namespace robocal::camera {

struct DistortionModel {
  // p_i = pi(p_s, i), eqs. (15)-(18) with this model: ProjectToPixel<D>.
  using ProjectFunction = bool (*)(const double* intrinsics, const Eigen::Vector3d& p_s,
                                   Eigen::Vector2d* p_i, Eigen::Matrix<double, 2, 3>* d_pi_d_ps,
                                   Eigen::Matrix<double, 2, Eigen::Dynamic>* d_pi_d_intrinsics);
  // The ray with z = 1 through a pixel: RayFromPixel<D>.
  using UnprojectFunction = bool (*)(const double* intrinsics, const Eigen::Vector2d& p_i,
                                     Eigen::Vector3d* ray_s);

  std::string name;  // "division", "polynomial"
  // Interior orientation parameters in the layout of camera_model.h,
  // [c, distortion..., sx, sy, cx, cy]; units m, m^-2, m^-4, m^-6, m^-1,
  // m/px, px. sy is fixed by default: c, sx and sy are not jointly
  // determinable, only c/sx and c/sy are.
  std::vector<ParameterInfo> parameters;
  ProjectFunction project;
  UnprojectFunction unproject;
};

// Every model, in the order error messages list them:
//   division:   c, kappa, sx, sy, cx, cy                   (eq. 16)
//   polynomial: c, K1, K2, K3, P1, P2, sx, sy, cx, cy      (eq. 17)
const std::vector<DistortionModel>& DistortionModels();

// The model called `name`, or null.
const DistortionModel* FindDistortionModel(const std::string& name);

// The models' names, e.g. {"division", "polynomial"}.
std::vector<std::string> DistortionModelNames();

}  // namespace robocal::camera
